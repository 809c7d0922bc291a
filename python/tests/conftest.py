"""Shared fixtures: the wingc command line (the oracle the package is compared with) and
small models written to a temporary folder, so that every test runs in seconds."""

import os
import pathlib
import subprocess

import pytest

import wingc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def default_ctrl_c() -> None:
    """Gives a child process the default SIGINT action, as a terminal would.

    A process started with `&` by a shell without job control inherits SIGINT (and
    SIGQUIT) ignored, and keeps it ignored: wingc then runs on through a
    Ctrl-C, and Python installs no KeyboardInterrupt handler. The tests of Ctrl-C pass this
    as `preexec_fn` so that they test what a user's terminal does, whatever started them.
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def wingc_bin() -> str:
    path = os.environ.get("WINGC", str(ROOT / "target" / "release" / "wingc"))
    if not os.path.exists(path):
        pytest.fail(f"the wingc binary is needed as the oracle: {path} (build it, or set WINGC)")
    return path


def run_cli(*args, check=True):
    """Runs `wingc ARGS...` without colour; returns the CompletedProcess, its output as text
    exactly as written (no newline translation: a diagnostic may quote a lone `\\r`)."""
    r = subprocess.run([wingc_bin(), "--no-color", *map(str, args)], capture_output=True)
    r.stdout, r.stderr = r.stdout.decode("utf-8"), r.stderr.decode("utf-8")
    if check and r.returncode != 0:
        raise AssertionError(f"wingc {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr}")
    return r


def coarse(tmp_path: pathlib.Path, name: str, spacing: float = 0.02) -> pathlib.Path:
    """A built-in model at a coarser lattice spacing, as a file both sides read."""
    m = wingc.load(name, params={"d": spacing})
    path = tmp_path / f"{name}_coarse.wing"
    path.write_text(m.source)
    return path


@pytest.fixture(scope="session")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("models")
    return {
        "pair": coarse(d, "triangular"),
        "single": coarse(d, "high_aspect_single"),
    }
