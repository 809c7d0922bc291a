"""Modes, gaits and simulations equal the command line's results."""

import json

import numpy as np
import pytest

import wingc
from conftest import run_cli


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)


def test_optimal_gait_at_one_frequency_equals_the_cli(models):
    path = models["pair"]
    g = wingc.load(path).gait_optimal(omega=4.0)
    ref = cli_json("gait", "optimal", path, "--omega", "4", "--json")
    assert g.data == ref
    assert g.gamma == ref["gamma"] and g.omega == 4.0 and g.branch == ref["branch"]
    z = np.array([e["re"] + 1j * e["im"] for e in ref["inputs"]])
    assert np.array_equal(g.z, z)
    assert g.theta.shape == (len(ref["theta"]["masses"]) + len(ref["theta"]["angles"]),)
    # the cost of the gait is its mean effort: gamma = mean(u^T u) = |z|^2 / 2
    assert abs(0.5 * np.vdot(g.z, g.z).real - g.gamma) <= 1e-12 * g.gamma


def test_search_basic_gait_and_tunables_equal_the_cli(tmp_path, models):
    path = models["pair"]
    m = wingc.load(path, k=6e-3)
    g = m.gait_optimal(search=(1.0, 100.0), grid=16)
    assert g.data == cli_json("gait", "optimal", path, "--search", "1..100", "--grid", "16", "--set", "k=6e-3", "--json")
    curve = g.curve_arrays()
    assert curve["omega"].shape == (16,) and np.nanmin(curve["gamma"]) >= g.gamma * (1 - 1e-9)
    # the same numbers as the curve.csv the command line writes
    run_cli("gait", "optimal", path, "--search", "1..100", "--grid", "16", "--set", "k=6e-3", "--out", tmp_path / "s")
    csv = np.genfromtxt(tmp_path / "s" / "curve.csv", delimiter=",", names=True)
    for k in ("omega", "gamma", "gamma_sym", "gamma_anti"):
        assert np.array_equal(curve[k], csv[k], equal_nan=True), k
    b = m.gait_basic(omega=20.0)
    assert b.data == cli_json("gait", "basic", path, "--omega", "20", "--set", "k=6e-3", "--json")
    assert b.gamma is None
    # a grid that could not be allocated is refused up front; at one frequency it is unused
    for grid in (2, 2**61):
        with pytest.raises(ValueError, match="^grid needs 3 to 1000000 points"):
            m.gait_optimal(search=(1.0, 100.0), grid=grid)
    assert m.gait_optimal(omega=4.0, grid=2).omega == 4.0


def test_surrogate_search_equals_the_cli_and_the_grid_optimum(models):
    path = models["pair"]
    m = wingc.load(path)
    s = m.gait_optimal(search=(1.0, 100.0), surrogate=True)
    assert s.data == cli_json("gait", "optimal", path, "--search", "1..100", "--surrogate", "--json")
    g = m.gait_optimal(search=(1.0, 100.0))
    assert abs(s.gamma / g.gamma - 1) <= 1e-9 and abs(s.omega / g.omega - 1) <= 4e-6
    summary = s.data["curve"]["surrogate"]
    assert summary["samples"] == len(s.data["curve"]["points"]) and not summary["capped"]
    assert s.data["curve"]["evaluations"] < g.data["curve"]["evaluations"]
    with pytest.raises(ValueError, match="applies to a search"):
        m.gait_optimal(omega=4.0, surrogate=True)


def test_modes_equal_the_cli(models):
    path = models["single"]
    modes = wingc.load(path).modes()
    assert modes.data == cli_json("modes", path, "--json")
    assert np.all(np.diff(modes.omega) >= 0) and modes.shapes.shape[0] == modes.n_theta


def test_simulations_equal_the_cli(tmp_path, models):
    path = models["pair"]
    run_cli("gait", "optimal", path, "--omega", "4", "--out", tmp_path / "g")
    gait_file = tmp_path / "g" / "gait.json"
    m = wingc.load(path)
    for eq in ("nonlinear", "bilinear", "reduced"):
        out = tmp_path / f"sim-{eq}"
        ref = cli_json("simulate", path, "--gait", gait_file, "--model", eq, "--periods", "2",
                       "--steps-per-period", "60", "--average-periods", "1", "--out", out, "--json")
        s = m.simulate(wingc.Gait.from_file(gait_file), model=eq, periods=2, steps_per_period=60, average_periods=1)
        mine = dict(s.data)
        for k in ("gait", "files"):
            mine.pop(k), ref.pop(k)
        assert mine == ref, eq
        series = np.load(out / "timeseries.npy")
        header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
        assert list(s.series) == header
        assert np.array_equal(np.column_stack([s.series[c] for c in header]), series), eq
    # the L-stable step, as `--scheme sdirk2` gives it
    out = tmp_path / "sim-sdirk2"
    ref = cli_json("simulate", path, "--gait", gait_file, "--model", "nonlinear", "--periods", "2",
                   "--steps-per-period", "60", "--average-periods", "1", "--scheme", "sdirk2", "--out", out, "--json")
    s = m.simulate(gait_file, model="nonlinear", periods=2, steps_per_period=60, average_periods=1, scheme="sdirk2")
    mine = dict(s.data)
    for k in ("gait", "files"):
        mine.pop(k), ref.pop(k)
    assert mine == ref and mine["scheme"] == "sdirk2"
    with pytest.raises(ValueError, match="no time-stepping scheme"):
        m.simulate(gait_file, model="nonlinear", periods=2, scheme="euler")
    # a gait object solved in Python drives the same run as its file
    g = m.gait_optimal(omega=4.0)
    again = m.simulate(g, model="bilinear", periods=2, steps_per_period=60, average_periods=1)
    assert again.mean_velocity == m.simulate(gait_file, model="bilinear", periods=2, steps_per_period=60,
                                             average_periods=1).mean_velocity


def test_a_gait_for_other_tunables_is_refused(models):
    g = wingc.load(models["pair"]).gait_optimal(omega=4.0)
    other = wingc.load(models["pair"], k=7e-3)
    with pytest.raises(wingc.SolveError, match="tunable") as refused:
        other.simulate(g, model="bilinear", periods=2, steps_per_period=60, average_periods=1)
    # the way out named is the Python keyword, not the command line's flag
    assert "allow_foreign_gait=True" in str(refused.value), str(refused.value)
    other.simulate(g, model="bilinear", periods=2, steps_per_period=60, average_periods=1, allow_foreign_gait=True)
