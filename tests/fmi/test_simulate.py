"""`fmpy simulate` of each FMU against `wingc simulate --model reduced --modes 24` of the
same plant, gait and start speed, to 1e-6 relative (of each output's largest value)."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import MODES, V0, close, drive, input_signals, model_exchange, simulate_wingc

OUTPUTS = ["v_y", "y", "yaw", "roll", "pitch", "z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]
PERIODS = 3
STEPS = 200
REL = 1e-6
# what FMPy's zero-order hold of the inputs in Model Exchange leaves: 3.1e-4 measured (z_right_tip)
HOLD_REL = 1e-3


@pytest.fixture(scope="module")
def reference(work, gait):
    return simulate_wingc(work, gait, "sim_cs", PERIODS, STEPS)


def co_simulate(fmu, gait):
    """One communication step per simulator step: the input set before the step is the one
    `wingc simulate` takes at the step's midpoint."""
    h = 2 * np.pi / gait["omega"] / STEPS
    t = np.arange(PERIODS * STEPS + 1) * h
    sig = input_signals(gait, t, drive(gait, t + h / 2))
    return simulate_fmu(
        str(fmu), fmi_type="CoSimulation", start_time=0.0, stop_time=t[-1], output_interval=h,
        input=sig, start_values={"v0": V0}, output=OUTPUTS,
    )


@pytest.mark.parametrize("kind", ["fmu3", "fmu2"])
def test_co_simulation_equals_wingc_simulate(kind, request, gait, reference):
    res = co_simulate(request.getfixturevalue(kind), gait)
    n = len(reference["t"])
    assert len(res) == n, (len(res), n)
    assert np.allclose(res["time"], reference["t"], rtol=0, atol=1e-12)
    worst = {}
    for name in OUTPUTS:
        err, ok = close(res[name], reference[name], REL, name)
        worst[name] = err
        print(f"{kind} co-simulation {name}: {err:.2e}")
        assert ok, f"{kind} {name}: relative error {err:.3e}"
    print(f"{kind}: worst relative error {max(worst.values()):.2e} ({max(worst, key=worst.get)})")
    # the run moved: the comparison is not of two zero series
    assert reference["v_y"][-1] > V0 and abs(reference["z_right_tip"]).max() > 1e-4


def me_reference(work, gait, periods):
    """`wingc simulate` Richardson-extrapolated from 3200 and 6400 steps per period onto the
    grid of 200 steps per period: the midpoint rule is second order, so what is left is far
    below 1e-6."""
    coarse = simulate_wingc(work, gait, "sim_me_1", periods, 3200)
    fine = simulate_wingc(work, gait, "sim_me_2", periods, 6400)
    return {n: (4 * fine[n][::32] - coarse[n][::16]) / 3 for n in OUTPUTS}


def test_model_exchange_equals_wingc_simulate(work, fmu3, gait):
    """The FMU's Model Exchange interface through FMPy's FMI 3 API, integrated by scipy's
    LSODA with the input set at the exact time of every right-hand-side evaluation, against
    `wingc simulate`. (`fmpy simulate` itself holds the inputs between output points: its
    CVode right-hand side does not re-apply them, see the next test.)"""
    periods = 2
    ref = me_reference(work, gait, periods)
    period = 2 * np.pi / gait["omega"]
    t_out = np.minimum(np.arange(periods * STEPS + 1) * (period / STEPS), periods * period)
    got = model_exchange(fmu3, gait, 1.0, t_out, OUTPUTS)
    assert got["n_states"] == 2 * MODES + 2
    for name in OUTPUTS:
        err, ok = close(got[name], ref[name], REL, name)
        print(f"model exchange {name}: {err:.2e}")
        assert ok, f"model exchange {name}: relative error {err:.3e}"


def test_fmpy_simulate_model_exchange(work, fmu3, gait):
    """`fmpy simulate` in Model Exchange (CVode): FMPy sets the inputs at the output points
    only, so with the inputs given at the midpoints of output intervals of T/4000 the result
    is a zero-order hold of the gait; against `wingc simulate` it agrees to the hold's error."""
    periods = 2
    ref = me_reference(work, gait, periods)
    period = 2 * np.pi / gait["omega"]
    n = 4000
    dt = period / n
    t = np.arange(periods * n + 1) * dt
    res = simulate_fmu(
        str(fmu3), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-9,
        start_time=0.0, stop_time=t[-1], output_interval=dt, input=input_signals(gait, t, drive(gait, t + dt / 2)),
        start_values={"v0": V0}, output=OUTPUTS, record_events=False,
    )
    assert len(res) == len(t)
    sub = n // STEPS
    for name in OUTPUTS:
        err, _ = close(res[name][::sub], ref[name], REL, name)
        print(f"fmpy simulate model exchange {name}: {err:.2e}")
        assert err < HOLD_REL, f"{name}: {err:.3e}"
