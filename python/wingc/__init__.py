"""wingc for Python: flapping-wing rectifier models as numpy and scipy objects.

    import wingc
    m = wingc.load("triangular", k=6e-3)       # a .wing path or a built-in name; tunables as keywords
    K, J0 = m.K, m.J0                         # scipy.sparse / ComOperator (E^T C E, never densified)
    g = m.gait_optimal(search=(1, 100))       # fields of gait.json; g.gamma, g.omega, g.z, g.theta
    s = m.simulate(g, model="nonlinear", periods=10)   # fields of summary.json; s.series["v_y"]

See docs/python.md.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Dict, Iterable, Mapping, Optional, Tuple, Union

import numpy as np
import scipy.sparse as sp

from . import _native
from ._errors import ModelError, SolveError
from ._matrices import ComOperator, _csc

__all__ = [
    "load", "builtin_models", "Model", "Record", "Gait", "Modes", "Simulation",
    "ComOperator", "ModelError", "SolveError", "sweep",
]
__version__ = _native.__version__

#: Matrices of the bilinear model, named as `wingc export`'s files.
MATRICES = ("J0", "K", "D", "Lambda", "Q_y", "B")
#: The ones kept as a structured ``E^T C E`` operator; ``K`` and ``B`` are plain sparse.
STRUCTURED = ("J0", "D", "Lambda", "Q_y")


def builtin_models() -> list:
    """The names of the models compiled into wingc."""
    return list(_native.builtin_names())


def _convert(value: Any) -> Any:
    """JSON values for Python users: lists of numbers become numpy arrays, objects Records."""
    if isinstance(value, dict):
        return Record(value)
    if isinstance(value, list):
        if value and all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            # indices and counts (JSON writes every float with a point): usable as indices
            return np.asarray(value, dtype=np.int64)
        if value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            return np.asarray(value, dtype=np.float64)
        if value and all(isinstance(v, list) for v in value):
            try:
                arr = np.asarray(value, dtype=np.float64)
                if arr.dtype == np.float64 and arr.ndim >= 2:
                    return arr
            except (TypeError, ValueError):
                pass
        return [_convert(v) for v in value]
    return value


class Record:
    """A JSON object of a result file: fields as attributes (numbers, strings, numpy
    arrays for lists of numbers, Records for objects); ``r["name"]`` and ``r.data`` give
    the raw JSON values."""

    def __init__(self, data: Mapping[str, Any]) -> None:
        object.__setattr__(self, "data", dict(data))

    def __getattr__(self, name: str) -> Any:
        data = object.__getattribute__(self, "data")
        if name in data:
            return _convert(data[name])
        raise AttributeError(f"{type(self).__name__} has no field `{name}` (fields: {', '.join(data)})")

    def __getitem__(self, name: str) -> Any:
        return self.data[name]

    def __contains__(self, name: str) -> bool:
        return name in self.data

    def keys(self):
        """The field names."""
        return self.data.keys()

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.data))

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {', '.join(list(self.data)[:8])}{', ...' if len(self.data) > 8 else ''}>"


class Gait(Record):
    """A gait: the fields of gait.json (docs/gait-json.md), and as numpy arrays

    - ``z``: the complex input amplitudes, one per actuator (``u(t) = Re[z e^{jwt}]``);
    - ``theta``: the complex amplitudes of theta (masses, then the free angles);
    - ``curve_arrays()``: a search's cost curve gamma(w) as arrays.

    ``gait["theta"]`` is gait.json's own ``theta`` object.
    """

    @property
    def gamma(self) -> Optional[float]:
        """The least mean cost to swim at v_y (None for a basic gait)."""
        return self.data.get("gamma")

    @property
    def omega(self) -> float:
        """The frequency, rad/s."""
        return self.data["omega"]

    @property
    def branch(self) -> str:
        """``full``, ``symmetric`` or ``antisymmetric``."""
        return self.data["branch"]

    @property
    def z(self) -> np.ndarray:
        """Complex input amplitudes (N m), in input order."""
        return np.array([e["re"] + 1j * e["im"] for e in self.data["inputs"]], dtype=np.complex128)

    @property
    def theta(self) -> np.ndarray:
        """Complex amplitudes of theta: the masses (metres) then the free angles (radians)."""
        t = self.data["theta"]
        vals = [m["re"] + 1j * m["im"] for m in t["masses"]] + [a["re"] + 1j * a["im"] for a in t["angles"]]
        return np.array(vals, dtype=np.complex128)

    def curve_arrays(self) -> Dict[str, np.ndarray]:
        """A search's curve: ``omega``, ``gamma`` (the optimum at each frequency over what
        was computed, as curve.csv has it), ``gamma_sym``, ``gamma_anti`` (NaN where
        infeasible or not computed)."""
        curve = self.data.get("curve")
        if not curve:
            raise ValueError("this gait was solved at one frequency: it has no curve (use search=(lo, hi))")
        pts = curve["points"]
        f = lambda k: np.array([np.nan if p.get(k) is None else p[k] for p in pts], dtype=np.float64)
        sym, anti, full = f("gamma_sym"), f("gamma_anti"), f("gamma")
        stacked = np.vstack([full, sym, anti])
        best = np.where(np.isnan(stacked).all(axis=0), np.nan,
                        np.nanmin(np.where(np.isnan(stacked), np.inf, stacked), axis=0))
        return {"omega": f("omega"), "gamma": best, "gamma_sym": sym, "gamma_anti": anti}

    def to_json(self) -> str:
        """The gait.json text."""
        return json.dumps(self.data, indent=2)

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Writes gait.json to ``path`` (a temporary file renamed into place)."""
        _write_atomic(path, self.to_json() + "\n")

    @classmethod
    def from_file(cls, path: Union[str, os.PathLike]) -> "Gait":
        """Reads a gait.json written by ``wingc gait ... --out DIR`` or :meth:`save`."""
        with open(path, encoding="utf-8") as f:
            return cls(json.load(f))


class Modes(Record):
    """Natural modes: the fields of ``wingc modes --json``; ``omega`` and ``shapes`` as arrays."""

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, ascending, rad/s."""
        return np.array([m["omega"] for m in self.data["modes"]], dtype=np.float64)

    @property
    def shapes(self) -> np.ndarray:
        """Mode shapes as columns, ``n_theta x n_modes``."""
        return np.array([m["shape"] for m in self.data["modes"]], dtype=np.float64).T


class Simulation(Record):
    """A simulation: the fields of summary.json (docs/simulate.md) and ``series``, the
    columns of timeseries.csv as numpy arrays (``t``, ``v_x``, ``v_y``, ...)."""

    def __init__(self, summary: Mapping[str, Any], series: Dict[str, np.ndarray]) -> None:
        super().__init__(summary)
        object.__setattr__(self, "series", series)

    @property
    def t(self) -> np.ndarray:
        """Sample times, s."""
        return self.series["t"]


def _write_atomic(path, text: str) -> None:
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _structured(rows: Iterable[tuple], dtype) -> np.ndarray:
    return np.array(list(rows), dtype=dtype)


class Model:
    """A compiled model at one set of parameter values (see :func:`load`).

    Sizes: ``n_theta``, ``n_masses``, ``n_inputs``. Tables as numpy structured arrays:
    ``masses``, ``joints``, ``actuators``. Matrices named as `wingc export`'s files:
    ``K`` and ``B`` as ``scipy.sparse.csc_array``, ``J0``, ``D``, ``Lambda``, ``Q_y`` as
    :class:`ComOperator` (``E^T C E``). ``info`` is `wingc export`'s model.json.
    """

    def __init__(self, native: "_native.NativeModel") -> None:
        self._native = native
        self.info: Record = Record(json.loads(native.export_json()))
        self._matrices: Dict[str, Any] = {}

    def __reduce__(self):
        # pickled as the text that was compiled and the tunables used (for Dask and
        # multiprocessing): the copy is compiled again and has the same model hash
        return (_model_from_text, (self.file_name, self.source, self.tunables))

    # sizes and provenance -------------------------------------------------------------
    @property
    def name(self) -> str:
        """The model's name."""
        return self._native.name

    @property
    def file_name(self) -> str:
        """The path it was read from, or ``<builtin>/NAME.wing``."""
        return self._native.file_name

    @property
    def source(self) -> str:
        """The text that was compiled (after parameter replacements)."""
        return self._native.source

    @property
    def model_hash(self) -> str:
        """The model hash gait.json records."""
        return self._native.model_hash

    @property
    def tunables(self) -> Dict[str, float]:
        """Every tunable with the value used."""
        return dict(self._native.tunables)

    @property
    def params(self) -> Dict[str, float]:
        """Every declared parameter's value in SI units (model.json's `params`)."""
        return {p["name"]: p["value"] for p in self.info["params"]}

    @property
    def n_theta(self) -> int:
        """Number of generalized coordinates theta."""
        return self.info["n_theta"]

    @property
    def n_masses(self) -> int:
        """Number of lattice masses."""
        return self.info["n_masses"]

    @property
    def n_inputs(self) -> int:
        """Number of actuator inputs."""
        return self.info["n_inputs"]

    @property
    def sizes(self) -> Dict[str, int]:
        """``n_theta``, ``n_masses``, ``n_inputs``."""
        return {"n_theta": self.n_theta, "n_masses": self.n_masses, "n_inputs": self.n_inputs}

    @property
    def theta_order(self) -> list:
        """Names of the coordinates, ``z[wing:row:span]`` then ``yaw``, ``roll``, ``pitch``."""
        return list(self.info["theta_order"])

    # tables ---------------------------------------------------------------------------
    @property
    def masses(self) -> np.ndarray:
        """One row per mass: index, wing, row, span_index, x, y, z (body frame, m), mass (kg)."""
        dt = [("index", "i8"), ("wing", "O"), ("row", "i8"), ("span_index", "i8"),
              ("x", "f8"), ("y", "f8"), ("z", "f8"), ("mass", "f8")]
        return _structured(((m["index"], m["wing"], m["row"], m["span_index"], *m["position"], m["mass"])
                            for m in self.info["masses"]), dt)

    @property
    def joints(self) -> np.ndarray:
        """One row per joint: index, kind (root/span/chord), wing, stiffness, actuated,
        input (-1 when not actuated). The stencils are in ``info["joints"]``."""
        dt = [("index", "i8"), ("kind", "U5"), ("wing", "O"), ("stiffness", "f8"),
              ("actuated", "?"), ("input", "i8")]
        return _structured(((j["index"], j["kind"], j["wing"], j["stiffness"], j["actuated"],
                             -1 if j["input"] is None else j["input"]) for j in self.info["joints"]), dt)

    @property
    def actuators(self) -> np.ndarray:
        """One row per input of u: input, joint, kind, wing, stiffness."""
        dt = [("input", "i8"), ("joint", "i8"), ("kind", "U5"), ("wing", "O"), ("stiffness", "f8")]
        rows = sorted(((j["input"], j["index"], j["kind"], j["wing"], j["stiffness"])
                       for j in self.info["joints"] if j["input"] is not None))
        return _structured(rows, dt)

    @property
    def mu(self) -> np.ndarray:
        """``mu = m / m_t`` on the masses, 0 on the angles."""
        return np.asarray(self._native.mu(), dtype=np.float64)

    # matrices -------------------------------------------------------------------------
    def matrix(self, name: str):
        """A matrix by its export name (see :data:`MATRICES`)."""
        if name not in self._matrices:
            structured, parts = self._native.matrix(name)
            if structured:
                op = ComOperator(name, _csc(parts), self.mu)
                self._matrices[name] = op if name in STRUCTURED else op.to_sparse()
            else:
                self._matrices[name] = _csc(parts)
        return self._matrices[name]

    J0 = property(lambda self: self.matrix("J0"), doc="``J(0)``, the inertia of theta (ComOperator).")
    K = property(lambda self: self.matrix("K"), doc="The stiffness (scipy.sparse.csc_array).")
    D = property(lambda self: self.matrix("D"), doc="``R_theta,theta(0)``, the drag (ComOperator).")
    Lambda = property(lambda self: self.matrix("Lambda"), doc="``d(L(theta) e_y)/d theta`` (ComOperator).")
    Q_y = property(lambda self: self.matrix("Q_y"), doc="1/2 Hessian of ``R_yy`` at 0 (ComOperator).")
    B = property(lambda self: self.matrix("B"), doc="The actuator matrix, n_theta x n_inputs (scipy.sparse.csc_array).")

    @property
    def a_y(self) -> float:
        """``R_yy(0)``."""
        return self.info["a_y"]

    @property
    def v_y(self) -> float:
        """The target forward speed, m/s."""
        return self.info["v_y"]

    # computations ---------------------------------------------------------------------
    def modes(self) -> Modes:
        """Undamped natural modes, ``(K - w^2 J0) x = 0`` (``wingc modes``)."""
        return Modes(json.loads(self._native.modes()))

    def gait_basic(self, omega: Optional[float] = None) -> Gait:
        """The basic gait (8), scaled to swim at v_y at ``omega`` (default: the model's gait
        block; the unit shape without one) (``wingc gait basic``)."""
        return Gait(json.loads(self._native.gait_basic(omega)))

    def gait_optimal(self, omega: Optional[float] = None, *, search: Optional[Tuple[float, float]] = None,
                     grid: int = 96, cost: Union[None, str, Mapping[str, float]] = None,
                     branch: str = "both", surrogate: bool = False) -> Gait:
        """The optimal gait of Theorem 1 at ``omega``, or the global optimum over
        ``search=(lo, hi)`` rad/s on ``grid`` log-spaced points (``wingc gait optimal``).

        ``cost``: ``"effort"``, ``"curvature"``, ``"power"`` or weights such as
        ``{"effort": 1, "power": 0.1}`` (default: the model's gait block, else effort).
        ``branch``: ``both``, ``sym``, ``anti`` or ``full``. ``surrogate=True`` searches with
        the surrogate (``--surrogate``: the same optimum from fewer evaluations; ``grid`` is
        then unused). Ctrl-C stops a search.
        """
        return Gait(json.loads(self._native.gait_optimal(omega, None if search is None else tuple(search),
                                                         _count("grid", grid), _cost_weights(cost), branch,
                                                         surrogate)))

    def simulate(self, gait: Union[Gait, str, os.PathLike], model: str = "nonlinear", *, periods: int = 10,
                 steps_per_period: int = 200, average_periods: Optional[int] = None, amplitude_scale: float = 1.0,
                 initial_velocity: Optional[float] = None, allow_foreign_gait: bool = False,
                 scheme: str = "midpoint", record_every: int = 1) -> Simulation:
        """Drives the ``reduced``, ``bilinear`` or ``nonlinear`` equations with a gait (a
        :class:`Gait` or a gait.json path) for ``periods`` periods (``wingc simulate``).
        ``record_every`` keeps every N-th step in the series (``--record-every``; a series
        holds at most a million rows). ``scheme`` is the time step, ``"midpoint"`` or the L-stable ``"sdirk2"``
        (``--scheme``). A gait solved for another model or other tunables is refused unless
        ``allow_foreign_gait``. The mean velocity is taken over the last ``average_periods``
        periods (default: 2, or 1 for a run of one period)."""
        periods = _count("periods", periods)
        steps_per_period = _count("steps_per_period", steps_per_period)
        record_every = _count("record_every", record_every)
        if average_periods is None:
            average_periods = min(2, periods)
        average_periods = _count("average_periods", average_periods)
        if isinstance(gait, Gait):
            text = json.dumps(gait.data)
        else:
            with open(gait, encoding="utf-8") as f:
                text = f.read()
        summary, names, columns = self._native.simulate(
            text, model, periods, steps_per_period, average_periods, amplitude_scale, initial_velocity,
            allow_foreign_gait, scheme, record_every)
        series = {n: np.asarray(c, dtype=np.float64) for n, c in zip(names, columns)}
        return Simulation(json.loads(summary), series)

    def __repr__(self) -> str:
        return f"<wingc.Model {self.name}: {self.n_masses} masses, {self.n_theta} coordinates, {self.n_inputs} inputs>"


def _count(name: str, value: Any) -> int:
    """``value`` as a count: a whole number of at least 0, else ``ValueError`` naming the
    keyword (the native layer would raise ``OverflowError`` for a negative one)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be a whole number, got {value!r}")
    if value < 0:
        raise ValueError(f"{name} must be a whole number of at least 0, got {value}")
    return int(value)


def _cost_weights(cost) -> Optional[Tuple[float, float, float]]:
    if cost is None:
        return None
    if isinstance(cost, str):
        cost = {cost: 1.0}
    unknown = set(cost) - {"effort", "curvature", "power"}
    if unknown:
        raise ValueError(f"unknown cost criterion {sorted(unknown)} (expected effort, curvature or power)")
    return (float(cost.get("effort", 0.0)), float(cost.get("curvature", 0.0)), float(cost.get("power", 0.0)))


def _model_from_text(file_name: str, source: str, tunables: Mapping[str, float]) -> Model:
    """A pickled :class:`Model` again (see ``Model.__reduce__``)."""
    return Model(_native.load_text(file_name, source, [(str(k), float(v)) for k, v in tunables.items()]))


def load(path_or_name: Union[str, os.PathLike], *, params: Optional[Mapping[str, float]] = None,
         **tunables: float) -> Model:
    """Loads a model: a ``.wing`` path or the name of a built-in model.

    Keywords set tunable parameters (``k=6e-3``); ``params={"l_w": 0.2}`` replaces the
    value of any declared parameter, geometry included (in its declared unit), before the
    model is compiled. Raises :class:`ModelError` with the rendered diagnostics when the
    model has errors, ``ValueError`` for a name that is not a parameter or tunable.
    """
    spec = os.fspath(path_or_name)
    p = [(str(k), float(v)) for k, v in (params or {}).items()]
    t = [(str(k), float(v)) for k, v in tunables.items()]
    return Model(_native.load(spec, p, t))


from . import sweep  # noqa: E402  (needs the names above)
