"""The package's exceptions (raised by the native module too)."""

from __future__ import annotations

import json
from typing import Any, List, Tuple


class ModelError(Exception):
    """A model could not be loaded: it does not exist, or its text has errors.

    ``str(err)`` is the rendered diagnostic, exactly as ``wingc check`` prints it (without
    colour). ``message`` is the first headline, ``diagnostics`` the located diagnostics of
    ``wingc check --json`` (file, line, column, message, labels, hint, notes), ``spans``
    every labelled place as ``(start, end)`` byte offsets into ``source_name``'s text.
    """

    def __init__(self, message: str, rendered: str, diagnostics_json: str = "[]",
                 spans: List[Tuple[int, int]] = (), source_name: str = "") -> None:
        super().__init__(rendered.rstrip("\n") if rendered else message)
        self.message: str = message
        self.rendered: str = rendered
        self.diagnostics: List[dict[str, Any]] = json.loads(diagnostics_json)
        self.spans: List[Tuple[int, int]] = [tuple(s) for s in spans]
        self.source_name: str = source_name

    def __reduce__(self):
        # pickled whole (a process pool sends errors back so): the default would call
        # ModelError(text) alone
        args = (self.message, self.rendered, json.dumps(self.diagnostics), self.spans, self.source_name)
        return (type(self), args)


class SolveError(RuntimeError):
    """A computation has no answer (an infeasible gait, a diverged simulation, ...)."""
