"""The lattice-plant FMUs (`wingc fmu --plant bilinear|nonlinear`: the bilinear model (7) and
the nonlinear equations (6) over all 403 coordinates of the triangular model) against
`wingc simulate --model bilinear|nonlinear` of the same gait, amplitude and start speed, to
1e-6 relative (of the largest component of each output vector).

The gait is the optimal one at w = 4 rad/s; the bilinear plant takes it at half its
amplitude: at full amplitude the bilinear model's drag polynomial Q(theta) loses positivity
and (7) diverges (docs/model.md, choices and departures), in `wingc simulate` as in the FMU.
The nonlinear plant takes it at full amplitude."""

import json

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import ROOT, V0, drive, input_signals, model_exchange, simulate_wingc

OUTPUTS = ["v_x", "v_y", "v_z", "x", "y", "z", "yaw", "roll", "pitch",
           "z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]
PERIODS = 3
STEPS = 200
REL = 1e-6
# per plant: the FMU fixtures (FMI 3, FMI 2), the amplitude scale, and the Model Exchange
# horizon in periods
PLANTS = {
    "bilinear": ("bil3", "bil2", 0.5, 1.0),
    "nonlinear": ("nl3", "nl2", 1.0, 1.0),
}


def model_args(plant):
    return ("--model", plant, "--amplitude-scale", PLANTS[plant][2])


def co_simulate(fmu, gait, scale, periods, start_values):
    """One communication step per simulator step, the input set before the step being the
    one `wingc simulate` takes at the step's midpoint."""
    h = 2 * np.pi / gait["omega"] / STEPS
    t = np.arange(periods * STEPS + 1) * h
    sig = input_signals(gait, t, drive(gait, t + h / 2, scale))
    return simulate_fmu(
        str(fmu), fmi_type="CoSimulation", start_time=0.0, stop_time=t[-1], output_interval=h,
        input=sig, start_values=start_values, output=OUTPUTS,
    )


# The components of one vector share its scale: under the symmetric gait the side motion
# (v_x, x) and the yaw and roll stay at rounding level (1e-15), which is compared against
# the largest component (the forward motion, the pitch), not against itself.
GROUPS = [("v_x", "v_y", "v_z"), ("x", "y", "z"), ("yaw", "roll", "pitch")]


def rel_error(got, ref, name):
    """max |got - ref| over the largest value of the vector `name` belongs to."""
    group = next((g for g in GROUPS if name in g), (name,))
    scale = max(np.max(np.abs(ref[n])) for n in group)
    return np.max(np.abs(np.asarray(got[name]) - np.asarray(ref[name]))) / scale


def compare(what, res, ref):
    assert len(res) == len(ref["t"]), (len(res), len(ref["t"]))
    worst = {}
    for name in OUTPUTS:
        err = rel_error(res, ref, name)
        worst[name] = err
        print(f"{what} {name}: {err:.2e}")
        assert err <= REL, f"{what} {name}: relative error {err:.3e}"
    print(f"{what}: worst relative error {max(worst.values()):.2e} ({max(worst, key=worst.get)})")


@pytest.mark.parametrize("plant,version", [(p, v) for p in PLANTS for v in (3, 2)])
def test_co_simulation_equals_wingc_simulate(plant, version, request, work, gait):
    fixture = PLANTS[plant][0 if version == 3 else 1]
    ref = simulate_wingc(work, gait, f"{plant}_cs", PERIODS, STEPS, *model_args(plant))
    res = co_simulate(request.getfixturevalue(fixture), gait, PLANTS[plant][2], PERIODS, {"v0": V0})
    assert np.allclose(res["time"], ref["t"], rtol=0, atol=1e-12)
    compare(f"{fixture} co-simulation", res, ref)
    # the run moved: the body swims, heaves and pitches, the wing deflects
    assert ref["v_y"][-1] > V0 and abs(ref["z_right_tip"]).max() > 1e-3
    assert abs(ref["v_z"]).max() > 1e-4 and abs(ref["pitch"]).max() > 1e-3


@pytest.mark.parametrize("plant", list(PLANTS))
def test_a_tunable_parameter_changes_the_plant(plant, request, work, gait):
    """The tunables are parameters: the FMU with tunable_k = 1.5 k equals `wingc simulate
    --set k=...`, and differs from the default plant."""
    fmu = request.getfixturevalue(PLANTS[plant][0])
    md = read_model_description(str(fmu))
    k = 1.5 * float(next(v.start for v in md.modelVariables if v.name == "tunable_k"))
    args = model_args(plant)
    ref = simulate_wingc(work, gait, f"{plant}_k", 1, STEPS, *args, "--set", f"k={k!r}", "--allow-foreign-gait")
    res = co_simulate(fmu, gait, PLANTS[plant][2], 1, {"v0": V0, "tunable_k": k})
    compare(f"{plant} tunable_k", res, ref)
    default = simulate_wingc(work, gait, f"{plant}_k0", 1, STEPS, *args)
    assert abs(default["z_right_tip"] - ref["z_right_tip"]).max() > 1e-2 * abs(ref["z_right_tip"]).max()


@pytest.mark.parametrize("plant", list(PLANTS))
def test_model_exchange_equals_wingc_simulate(plant, request, work, gait):
    """The Model Exchange interface through FMPy's FMI 3 API, integrated by scipy's LSODA
    with the input set at the exact time of every right-hand-side evaluation, against
    `wingc simulate` Richardson-extrapolated from 3200 and 6400 steps per period onto the
    grid of 200 (what the second-order rule leaves is far below 1e-6)."""
    fixture, _, scale, periods = PLANTS[plant]
    fmu = request.getfixturevalue(fixture)
    coarse = simulate_wingc(work, gait, f"{plant}_me_1", 1, 3200, *model_args(plant))
    fine = simulate_wingc(work, gait, f"{plant}_me_2", 1, 6400, *model_args(plant))
    n_out = int(round(periods * STEPS)) + 1
    ref = {n: ((4 * fine[n][::32] - coarse[n][::16]) / 3)[:n_out] for n in OUTPUTS}
    period = 2 * np.pi / gait["omega"]
    t_out = np.arange(n_out) * (period / STEPS)
    got = model_exchange(fmu, gait, scale, t_out, OUTPUTS)
    assert got["n_states"] == 2 * 403 + 2 * 3
    for name in OUTPUTS:
        err = rel_error(got, ref, name)
        print(f"{plant} model exchange {name}: {err:.2e}")
        assert err <= REL, f"{plant} model exchange {name}: relative error {err:.3e}"


@pytest.mark.parametrize("plant", list(PLANTS))
def test_the_lattice_fmu_lists_its_variables(plant, request):
    fmu3, fmu2 = (request.getfixturevalue(f) for f in PLANTS[plant][:2])
    md = read_model_description(str(fmu3))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert inputs == [f"u_{j}" for j in range(400)]
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs == OUTPUTS
    params = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    assert set(params) == {"v0", "stiffness_scale", "tunable_v_y", "tunable_k"}
    assert params["tunable_v_y"] == pytest.approx(0.4)
    assert not [v for v in md.modelVariables if v.variability == "constant"]
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[:2] == ["th_0", "th_1"] and states[-6:] == ["v_x", "v_y", "v_z", "x", "y", "z"]
    md2 = read_model_description(str(fmu2))
    assert md2.modelExchange is None and md2.coSimulation is not None
    assert [v.name for v in md2.modelVariables if v.causality == "output"] == OUTPUTS


SINGLE_WINGS = {
    # uniform: the per-wing coefficients of the model header
    "low_aspect_single": ("low_aspect_single", ["z_right_root", "z_right_tip"]),
    # graded over the planform: the per-mass and per-joint coefficients
    "graded_fin": (str(ROOT / "models" / "designs" / "graded_fin.wing"), ["z_fin_root", "z_fin_tip"]),
}


@pytest.mark.parametrize("plant,model", [(p, m) for p in PLANTS for m in SINGLE_WINGS])
def test_a_single_wing_model(plant, model, work):
    """A single-wing model (rotation and x, z fixed: one free translation, no orientation)
    through the same core, uniform and graded: FMI 3 Co-Simulation against `wingc simulate`
    to 1e-6."""
    from conftest import wingc

    source, deflections = SINGLE_WINGS[model]
    gdir = work / f"gait_{model}"
    if not (gdir / "gait.json").exists():
        wingc("gait", "optimal", source, "--omega", 4.0, "--out", gdir)
    g = json.loads((gdir / "gait.json").read_text())
    gait = {"path": gdir / "gait.json", "omega": g["omega"],
            "z": np.array([complex(a["re"], a["im"]) for a in g["inputs"]])}
    fmu = work / f"{model}_{plant}.fmu"
    wingc("fmu", source, "--plant", plant, "--out", fmu)
    out = work / f"{model}_{plant}_sim"
    wingc("simulate", source, "--gait", gait["path"], "--model", plant, "--amplitude-scale", 0.5,
          "--periods", 2, "--steps-per-period", STEPS, "--average-periods", 1, "--initial-velocity", V0,
          "--out", out)
    data = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    names = ["v_y", "y", *deflections]
    md = read_model_description(str(fmu))
    assert [v.name for v in md.modelVariables if v.causality == "output"] == names
    h = 2 * np.pi / gait["omega"] / STEPS
    t = np.arange(2 * STEPS + 1) * h
    res = simulate_fmu(str(fmu), fmi_type="CoSimulation", start_time=0.0, stop_time=t[-1], output_interval=h,
                       input=input_signals(gait, t, drive(gait, t + h / 2, 0.5)), start_values={"v0": V0},
                       output=names)
    for name in names:
        err = np.max(np.abs(res[name] - data[name])) / np.max(np.abs(data[name]))
        print(f"{model} {plant} {name}: {err:.2e}")
        assert err <= REL, f"{model} {plant} {name}: relative error {err:.3e}"
    assert data["v_y"][-1] > V0
