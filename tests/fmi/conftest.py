"""FMUs of the triangular model built once per session, and the gait that drives them.

`wingc` is target/release/wingc of this repository unless WINGC names another binary.
The oracle of every comparison is `wingc simulate`, a separate code path (the Rust plant
stepper, the Rust drive of the gait), driven by the same gait and started at the same speed.
"""

import ctypes
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
WINGC = os.environ.get("WINGC", str(ROOT / "target" / "release" / "wingc"))
MODEL = "triangular"
OMEGA = 4.0
MODES = 24
# a start speed away from rest, so that the speed equation is exercised from the first step
V0 = 0.05


def wingc(*args):
    """Runs wingc; returns the completed process (raises with its stderr on failure)."""
    p = subprocess.run([WINGC, *map(str, args)], capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError(f"wingc {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
    return p


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("fmi")


@pytest.fixture(scope="session")
def gait(work):
    """The optimal gait of the triangular model at w = 4 rad/s."""
    wingc("gait", "optimal", MODEL, "--omega", OMEGA, "--out", work / "gait")
    path = work / "gait" / "gait.json"
    g = json.loads(path.read_text())
    z = np.array([complex(a["re"], a["im"]) for a in g["inputs"]])
    return {"path": path, "omega": g["omega"], "z": z}


def build(work, name, *extra):
    out = work / f"{name}.fmu"
    wingc("fmu", MODEL, "--modes", MODES, "--omega", OMEGA, *extra, "--out", out)
    return out


@pytest.fixture(scope="session")
def fmu3(work):
    """FMI 3.0, Co-Simulation and Model Exchange."""
    return build(work, "tri3")


@pytest.fixture(scope="session")
def fmu2(work):
    """FMI 2.0 Co-Simulation."""
    return build(work, "tri2", "--fmi", "2")


@pytest.fixture(scope="session")
def schedule(work):
    """A speed schedule of the triangular model and its FMU."""
    wingc("gait", "schedule", MODEL, "--speeds", "0.1..0.3", "--n", "3", "--omega", OMEGA, "--out", work / "sched")
    return work / "sched" / "schedule.json"


@pytest.fixture(scope="session")
def fmu3_schedule(work, schedule):
    return build(work, "tri3s", "--schedule", schedule)


@pytest.fixture(scope="session")
def fmu2_schedule(work, schedule):
    return build(work, "tri2s", "--schedule", schedule, "--fmi", "2")


def lattice_fmu(work, plant, fmi, *extra):
    """`wingc fmu triangular --plant PLANT --fmi FMI`: a plant over the whole lattice."""
    out = work / f"{plant}{fmi}{'s' if extra else ''}.fmu"
    wingc("fmu", MODEL, "--plant", plant, "--fmi", fmi, *extra, "--out", out)
    return out


@pytest.fixture(scope="session")
def nl3_schedule(work, schedule):
    """FMI 3.0 nonlinear plant driven by its speed schedule (Co-Simulation)."""
    return lattice_fmu(work, "nonlinear", 3, "--schedule", schedule)


@pytest.fixture(scope="session")
def bil3(work):
    """FMI 3.0 bilinear plant (7), Co-Simulation and Model Exchange."""
    return lattice_fmu(work, "bilinear", 3)


@pytest.fixture(scope="session")
def bil2(work):
    """FMI 2.0 bilinear plant (7), Co-Simulation."""
    return lattice_fmu(work, "bilinear", 2)


@pytest.fixture(scope="session")
def nl3(work):
    """FMI 3.0 nonlinear plant (6), Co-Simulation and Model Exchange."""
    return lattice_fmu(work, "nonlinear", 3)


@pytest.fixture(scope="session")
def nl2(work):
    """FMI 2.0 nonlinear plant (6), Co-Simulation."""
    return lattice_fmu(work, "nonlinear", 2)


def ramp(t, period):
    """The C2 smoothstep over the first period, as `wingc simulate` ramps its input in."""
    x = np.clip(t / period, 0.0, 1.0)
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


def drive(gait, t, scale=1.0):
    """u(t) = ramp(t) Re[S z e^{jwt}], one column per actuator: an independent evaluation of
    the gait's input from gait.json (S: `wingc simulate --amplitude-scale`)."""
    w = gait["omega"]
    period = 2 * np.pi / w
    e = np.exp(1j * w * np.asarray(t))
    return ramp(np.asarray(t), period)[:, None] * (scale * gait["z"][None, :] * e[:, None]).real


def input_signals(gait, times, values):
    """An FMPy input: a structured array with `time` and u_0 .. u_{l-1}."""
    names = ["time"] + [f"u_{j}" for j in range(values.shape[1])]
    sig = np.zeros(len(times), dtype=[(n, np.float64) for n in names])
    sig["time"] = times
    for j in range(values.shape[1]):
        sig[f"u_{j}"] = values[:, j]
    return sig


def simulate_wingc(work, gait, name, periods, steps_per_period, *extra):
    """`wingc simulate --model reduced --modes R` (or, with `extra`, the model and options it
    names): the time series as a dict of columns."""
    out = work / name
    model = list(extra) if extra else ["--model", "reduced", "--modes", MODES]
    wingc(
        "simulate", MODEL, "--gait", gait["path"], *model,
        "--periods", periods, "--steps-per-period", steps_per_period, "--average-periods", 1,
        "--initial-velocity", V0, "--out", out,
    )
    data = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    return {n: data[n] for n in data.dtype.names}


# A symmetric gait leaves yaw and roll at rounding level (1e-15 rad); such a column is
# compared against this floor instead of its own largest value.
ANGLE_FLOOR = 1e-9
ANGLES = ("yaw", "roll", "pitch")


def close(a, b, rel, name=""):
    """max |a - b| <= rel max |b| (an angle's scale at least ANGLE_FLOOR rad)."""
    a, b = np.asarray(a), np.asarray(b)
    scale = max(np.max(np.abs(b)), ANGLE_FLOOR if name in ANGLES else 1e-300)
    err = np.max(np.abs(a - b)) / scale
    return err, err <= rel


def model_exchange(fmu, gait, scale, t_out, outputs):
    """The FMU's Model Exchange interface through FMPy's FMI 3 API, integrated by scipy's
    LSODA (rtol 1e-11) with the input u(t) set at the exact time of every right-hand-side
    evaluation, from rest at speed V0: the outputs at the times `t_out`, as a dict."""
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Model
    from scipy.integrate import solve_ivp

    md = read_model_description(str(fmu))
    by = {v.name: v.valueReference for v in md.modelVariables}
    m = FMU3Model(guid=md.instantiationToken, unzipDirectory=extract(str(fmu)),
                  modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
    m.instantiate()
    m.setFloat64([by["v0"]], [V0])
    m.enterInitializationMode(startTime=0.0)
    m.exitInitializationMode()
    m.enterContinuousTimeMode()
    nx = len(md.derivatives)
    x0 = (ctypes.c_double * nx)()
    m.getContinuousStates(x0, nx)
    u_vr = [by[f"u_{j}"] for j in range(len(gait["z"]))]
    out_vr = [by[n] for n in outputs]
    xb, dxb = (ctypes.c_double * nx)(), (ctypes.c_double * nx)()

    def rhs(t, x):
        m.setTime(t)
        m.setFloat64(u_vr, list(drive(gait, np.array([t]), scale)[0]))
        xb[:] = list(x)
        m.setContinuousStates(xb, nx)
        m.getContinuousStateDerivatives(dxb, nx)
        return np.array(dxb[:])

    sol = solve_ivp(rhs, (0.0, t_out[-1]), np.array(x0[:]), method="LSODA", rtol=1e-11, atol=1e-14, t_eval=t_out)
    assert sol.success, sol.message
    got = {n: [] for n in outputs}
    for k in range(len(t_out)):
        xb[:] = list(sol.y[:, k])
        m.setContinuousStates(xb, nx)
        for n, v in zip(outputs, m.getFloat64(out_vr)):
            got[n].append(v)
    m.terminate()
    m.freeInstance()
    got["n_states"] = nx
    return got
