"""`fmpy validate` on every FMU kind wingc writes, and the variables they list."""

import subprocess
import sys
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

KINDS = ["fmu3", "fmu2", "fmu3_schedule", "fmu2_schedule", "bil3", "bil2", "nl3", "nl2", "nl3_schedule"]


@pytest.mark.parametrize("kind", KINDS)
def test_fmpy_validate_reports_no_problem(kind, request):
    fmu = request.getfixturevalue(kind)
    problems = validate_fmu(str(fmu))
    assert problems == [], "\n".join(problems)
    # the command line importers run, too
    p = subprocess.run([sys.executable, "-m", "fmpy.cli", "validate", str(fmu)], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


@pytest.mark.parametrize("kind", KINDS)
def test_source_fmu_with_a_linux_binary(kind, request):
    fmu = request.getfixturevalue(kind)
    names = zipfile.ZipFile(fmu).namelist()
    md = read_model_description(str(fmu))
    ident = (md.coSimulation or md.modelExchange).modelIdentifier
    binary = "binaries/x86_64-linux/" if md.fmiVersion == "3.0" else "binaries/linux64/"
    assert binary + ident + ".so" in names
    assert "sources/wingc_fmu_core.h" in names and "sources/LICENSE_fmi_headers.txt" in names
    if md.fmiVersion == "3.0":
        assert "sources/buildDescription.xml" in names
    else:
        assert b"wingc_fmi2.c" in zipfile.ZipFile(fmu).read("modelDescription.xml")


def test_the_triangular_fmu_lists_its_variables(fmu3):
    md = read_model_description(str(fmu3))
    by = {v.name: v for v in md.modelVariables}
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    assert [v.name for v in inputs] == [f"u_{j}" for j in range(400)]
    assert all(v.unit == "N.m" for v in inputs)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs == ["v_y", "y", "yaw", "roll", "pitch",
                       "z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]
    assert by["v_y"].unit == "m/s" and by["yaw"].unit == "rad" and by["z_right_tip"].unit == "m"
    params = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    assert set(params) == {"v0", "stiffness_scale"}
    assert float(params["stiffness_scale"].start) == 1.0
    consts = {v.name: float(v.start) for v in md.modelVariables if v.variability == "constant"}
    assert set(consts) == {"tunable_k", "tunable_v_y"}
    assert consts["tunable_v_y"] == pytest.approx(0.4)
    # Model Exchange: th, th', v_y and y are the continuous states
    assert md.modelExchange is not None and md.coSimulation is not None
    assert len(md.derivatives) == 2 * 24 + 2
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[-2:] == ["v_y", "y"]


def test_a_scheduled_fmu_takes_the_commanded_speed(fmu3_schedule):
    md = read_model_description(str(fmu3_schedule))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert inputs == ["v_cmd"]
    assert md.modelExchange is None
