"""Bad parameters at instantiation and bad steps return an error status with a log message;
the importer (this Python process) keeps running."""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

KINDS = ["fmu3", "fmu2", "bil3", "bil2", "nl3", "nl2"]


class Log:
    """Collects the FMU's log messages (FMI 3 and FMI 2 loggers)."""

    def __init__(self):
        self.messages = []

    def __call__(self, *args):
        text = args[-1]
        self.messages.append(text.decode() if isinstance(text, bytes) else str(text))

    def has(self, words):
        return any(words in m for m in self.messages)


def run(fmu, log, **kw):
    kw.setdefault("stop_time", 0.01)
    kw.setdefault("output_interval", 1e-3)
    return simulate_fmu(str(fmu), fmi_type="CoSimulation", logger=log, debug_logging=False, **kw)


@pytest.mark.parametrize("kind", KINDS)
def test_negative_stiffness_is_refused_at_initialization(kind, request):
    log = Log()
    with pytest.raises(Exception):
        run(request.getfixturevalue(kind), log, start_values={"stiffness_scale": -1.0})
    assert log.has("stiffness_scale = -1"), log.messages


@pytest.mark.parametrize("kind", KINDS)
def test_nan_initial_speed_is_refused(kind, request):
    log = Log()
    with pytest.raises(Exception):
        run(request.getfixturevalue(kind), log, start_values={"v0": float("nan")})
    assert log.has("v0 = nan"), log.messages


@pytest.mark.parametrize("kind", KINDS)
def test_nan_input_is_refused_during_the_run(kind, request):
    log = Log()
    sig = np.array([(0.0, 0.0), (0.005, 0.0), (0.0051, math.nan), (0.01, math.nan)],
                   dtype=[("time", np.float64), ("u_3", np.float64)])
    with pytest.raises(Exception):
        run(request.getfixturevalue(kind), log, input=sig)
    assert log.has("u_3 = nan"), log.messages


def instance(fmu, log):
    """A Co-Simulation instance through FMPy's low-level API, initialized."""
    md = read_model_description(str(fmu))
    d = extract(str(fmu))
    if md.fmiVersion == "3.0":
        s = FMU3Slave(guid=md.instantiationToken, unzipDirectory=d,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
        s.instantiate(loggingOn=True, logMessage=lambda env, status, cat, msg: log(msg))
        s.enterInitializationMode(startTime=0.0)
        s.exitInitializationMode()
        step = lambda t, h: s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    else:
        s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="t")
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
            fmi2CallbackFreeMemoryTYPE
        from fmpy import calloc, free
        from fmpy.logging import addLoggerProxy
        from ctypes import byref
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: log(msg))
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        s._keep = cb
        s.instantiate(callbacks=cb, loggingOn=True)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        step = lambda t, h: s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    return md, s, step


@pytest.mark.parametrize("kind", KINDS)
def test_steps_the_integrator_cannot_take(kind, request):
    log = Log()
    md, s, step = instance(request.getfixturevalue(kind), log)
    by = {v.name: v.valueReference for v in md.modelVariables}
    for h in (0.0, -1e-3, math.inf, math.nan):
        with pytest.raises(Exception):
            step(0.0, h)
    assert log.has("communication step size"), log.messages
    # a huge torque and a step of an hour: the speed iteration cannot follow; the state
    # stays as it was and the FMU says why
    s.setReal([by["u_0"]], [1e6]) if md.fmiVersion == "2.0" else s.setFloat64([by["u_0"]], [1e6])
    before = s.getReal([by["v_y"]]) if md.fmiVersion == "2.0" else s.getFloat64([by["v_y"]])
    with pytest.raises(Exception):
        step(0.0, 3600.0)
    assert log.has("failed:"), log.messages
    after = s.getReal([by["v_y"]]) if md.fmiVersion == "2.0" else s.getFloat64([by["v_y"]])
    assert before == after
    # the instance still works with a step it can take
    s.setReal([by["u_0"]], [0.0]) if md.fmiVersion == "2.0" else s.setFloat64([by["u_0"]], [0.0])
    step(0.0, 1e-3)
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize("kind", ["bil3", "bil2", "nl3", "nl2"])
def test_a_negative_tunable_stiffness_is_refused_at_initialization(kind, request):
    """The lattice FMUs evaluate their coefficients at the tunables when initialization
    ends: a negative joint stiffness there is an error with the reason, not a plant (the
    triangular model's joints share one tunable stiffness per wing)."""
    log = Log()
    with pytest.raises(Exception):
        run(request.getfixturevalue(kind), log, start_values={"tunable_k": -0.001})
    assert log.has("a negative stiffness has no rest state"), log.messages
    assert log.has("the spanwise stiffness of wing 0 is -0.001"), log.messages
    log = Log()
    with pytest.raises(Exception):
        run(request.getfixturevalue(kind), log, start_values={"tunable_k": float("nan")})
    assert log.has("tunable_k = nan"), log.messages


def test_a_scheduled_lattice_fmu_keeps_the_tunables_its_schedule_was_solved_at(nl3_schedule):
    """The schedule's gaits belong to the model at its recorded tunables: another value of
    a tunable, or of stiffness_scale, would drive another plant with them."""
    for changed in ({"tunable_k": 0.02}, {"stiffness_scale": 1.5}):
        log = Log()
        with pytest.raises(Exception):
            run(nl3_schedule, log, start_values={"v0": 0.1, **changed})
        assert log.has("the speed schedule was solved"), (changed, log.messages)


@pytest.mark.parametrize("kind", KINDS)
def test_no_step_after_terminate(kind, request):
    """After Terminate only Reset and FreeInstance make sense: a step is an error that says
    so, and after Reset the instance steps again."""
    log = Log()
    md, s, step = instance(request.getfixturevalue(kind), log)
    step(0.0, 1e-3)
    s.terminate()
    with pytest.raises(Exception):
        step(1e-3, 1e-3)
    assert log.has("after fmi3Terminate" if md.fmiVersion == "3.0" else "after fmi2Terminate"), log.messages
    s.reset()
    if md.fmiVersion == "3.0":
        s.enterInitializationMode(startTime=0.0)
    else:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    s.exitInitializationMode()
    step(0.0, 1e-3)
    s.terminate()
    s.freeInstance()


def test_a_foreign_instantiation_token_is_refused(fmu3):
    md = read_model_description(str(fmu3))
    d = extract(str(fmu3))
    log = Log()
    s = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=d,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
    with pytest.raises(Exception):
        s.instantiate(loggingOn=True, logMessage=lambda env, status, cat, msg: log(msg))
    assert log.has("does not match"), log.messages


@pytest.mark.parametrize("kind", ["fmu3_schedule", "fmu2_schedule"])
def test_a_scheduled_reduced_fmu_keeps_stiffness_scale_and_starts_at_its_declared_v_cmd(kind, request):
    """The reduced plant's schedule was solved at the model's stiffness, as the lattice
    plants' was; and v_cmd reads back its declared start value before any set."""
    fmu = request.getfixturevalue(kind)
    log = Log()
    with pytest.raises(Exception):
        run(fmu, log, start_values={"stiffness_scale": 1.5})
    assert log.has("the speed schedule was solved"), log.messages
    md, s, _ = instance(fmu, Log())
    v = next(x for x in md.modelVariables if x.name == "v_cmd")
    got = s.getFloat64([v.valueReference])[0] if md.fmiVersion == "3.0" else s.getReal([v.valueReference])[0]
    assert got == float(v.start), (got, v.start)


@pytest.mark.parametrize("kind", KINDS)
def test_a_set_that_fails_part_way_changes_nothing(kind, request):
    """A Set call with a bad value after good ones returns an error and leaves every
    variable as it was (the good ones are taken back)."""
    md, s, _ = instance(request.getfixturevalue(kind), Log())
    vr = {x.name: x.valueReference for x in md.modelVariables}
    refs = [vr["u_0"], vr["u_1"]]
    get = s.getFloat64 if md.fmiVersion == "3.0" else s.getReal
    put = s.setFloat64 if md.fmiVersion == "3.0" else s.setReal
    before = list(get(refs))
    with pytest.raises(Exception):
        put(refs, [1.0, float("nan")])
    assert list(get(refs)) == before
