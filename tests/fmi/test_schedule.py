"""A scheduled FMU at a grid speed against the plain FMU driven by that grid gait.

At a grid speed the schedule's interpolation returns the grid gait itself, so the scheduled
FMU must equal the torque-driven FMU (itself checked against `wingc simulate`) fed with
u(t) = Re[z_k e^{j w (t + h/2)}] computed here from schedule.json (no ramp: the schedule
switches the gait on at once)."""

import json

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import close, input_signals

OUTPUTS = ["v_y", "y", "roll", "z_right_tip", "z_left_root"]
STEPS = 200
PERIODS = 2


@pytest.mark.parametrize("kind,plain_kind", [("fmu3_schedule", "fmu3"), ("fmu2_schedule", "fmu3"),
                                             ("nl3_schedule", "nl3")])
def test_schedule_at_a_grid_speed_equals_its_grid_gait(kind, plain_kind, request, schedule):
    fmu3 = request.getfixturevalue(plain_kind)
    s = json.loads(schedule.read_text())
    point = s["points"][1]
    v, w = point["speed"], point["omega"]
    z = np.array([complex(h["re"], h["im"]) for h in point["z"]])
    h = 2 * np.pi / w / STEPS
    t = np.arange(PERIODS * STEPS + 1) * h
    u = (z[None, :] * np.exp(1j * w * (t + h / 2))[:, None]).real
    plain = simulate_fmu(str(fmu3), fmi_type="CoSimulation", stop_time=t[-1], output_interval=h,
                         input=input_signals(None, t, u), start_values={"v0": v}, output=OUTPUTS)
    cmd = np.array([(0.0, v), (t[-1], v)], dtype=[("time", np.float64), ("v_cmd", np.float64)])
    sched = simulate_fmu(str(request.getfixturevalue(kind)), fmi_type="CoSimulation", stop_time=t[-1],
                         output_interval=h, input=cmd, start_values={"v0": v}, output=OUTPUTS)
    for name in OUTPUTS:
        err, ok = close(sched[name], plain[name], 1e-6, name)
        assert ok, f"{kind} {name}: relative error {err:.3e}"
    # the gait swims: the speed stays near the command
    assert abs(plain["v_y"][-1] / v - 1) < 0.2
