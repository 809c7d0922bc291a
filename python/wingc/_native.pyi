"""Type stubs of the compiled module `wingc._native` (docs/python.md). Users call the
wrappers in `wingc` and `wingc.sweep`; these are the functions they call."""

import numpy as np
from os import PathLike
from typing import List, Optional, Sequence, Tuple, Union

__version__: str

#: (nrows, ncols, col_ptr, row_idx, values): compressed sparse columns
CscParts = Tuple[int, int, "np.ndarray", "np.ndarray", "np.ndarray"]  # int64, int64, float64

def builtin_names() -> List[str]:
    """The names of the models compiled into wingc."""

def load(spec: str, params: Sequence[Tuple[str, float]], tunables: Sequence[Tuple[str, float]]) -> NativeModel:
    """Loads a .wing path or built-in model with parameters replaced and tunables set.

    Raises wingc.ModelError (diagnostics), ValueError (unknown names)."""

def load_text(file_name: str, source: str, tunables: Sequence[Tuple[str, float]]) -> NativeModel:
    """Compiles the model text `source` (read from `file_name`) with tunables set: what a
    pickled wingc.Model is rebuilt from."""

class NativeModel:
    """A compiled model at one set of parameter values."""

    @property
    def name(self) -> str: ...
    @property
    def file_name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def model_hash(self) -> str: ...
    @property
    def tunables(self) -> List[Tuple[str, float]]: ...
    def export_json(self) -> str:
        """`wingc export`'s model.json."""
    def mu(self) -> "np.ndarray":
        """m / m_t on the masses, 0 on the angles."""
    def matrix(self, name: str) -> Tuple[bool, CscParts]:
        """(structured, parts): the core of E^T C E when structured, else the matrix."""
    def modes(self) -> str:
        """`wingc modes --json`."""
    def gait_basic(self, omega: Optional[float] = None) -> str:
        """`wingc gait basic --json`."""
    def gait_optimal(
        self,
        omega: Optional[float] = None,
        search: Optional[Tuple[float, float]] = None,
        grid: int = 96,
        cost: Optional[Tuple[float, float, float]] = None,
        branch: str = "both",
        surrogate: bool = False,
    ) -> str:
        """`wingc gait optimal --json`; a search stops on Ctrl-C."""
    def simulate(
        self,
        gait_json: str,
        equations: str,
        periods: int,
        steps_per_period: int,
        average_periods: int,
        amplitude_scale: float,
        initial_velocity: Optional[float],
        allow_foreign_gait: bool,
        scheme: str,
        record_every: int,
    ) -> Tuple[str, List[str], List["np.ndarray"]]:
        """(summary.json text, timeseries column names, columns)."""

def sweep_from_file(path: Union[str, PathLike]) -> NativeSweep:
    """Reads and checks a sweep file."""

def sweep_from_parts(file_name: str, text: str, model_name: str, model_text: str) -> NativeSweep:
    """A sweep from its file's and its model's texts (what a cluster worker gets)."""

class NativeSweep:
    """A checked sweep file and its model."""

    @property
    def parts(self) -> Tuple[str, str, str, str]: ...
    @property
    def n_points(self) -> int: ...
    @property
    def hash(self) -> str: ...
    def point_hash(self, index: int) -> str: ...
    def point(self, index: int) -> List[Tuple[str, float]]: ...
    def run_point(self, index: int) -> str:
        """One point's result file (JSON text)."""
    def pending(self, out: Union[str, PathLike]) -> List[int]: ...
    def write_point(self, out: Union[str, PathLike], result_json: str) -> None: ...
    def finish(self, out: Union[str, PathLike]) -> Tuple[List[str], "np.ndarray"]: ...
    def run_local(self, out: Union[str, PathLike], jobs: int) -> Tuple[int, int, int]:
        """(computed, reused, failed)."""
