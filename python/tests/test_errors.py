"""Bad input raises Python exceptions with the command line's message, and never crashes."""

import json

import pytest

import wingc
from conftest import ROOT, run_cli

CORPUS = sorted((ROOT / "tests" / "invalid").rglob("*.wing"))


def test_the_corpus_is_there():
    assert len(CORPUS) >= 50, CORPUS


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: str(p.relative_to(ROOT / "tests" / "invalid")))
def test_every_invalid_file_raises_model_error_with_the_cli_diagnostic(path):
    with pytest.raises(wingc.ModelError) as info:
        wingc.load(path)
    err = info.value
    cli = run_cli("check", path, check=False)
    assert cli.returncode == 1
    # the rendered diagnostics are exactly what `wingc check` prints
    assert err.rendered == cli.stderr
    assert str(err) == cli.stderr.rstrip("\n")
    located = json.loads(run_cli("check", path, "--json", check=False).stdout)["diagnostics"]
    assert err.diagnostics == located
    assert err.message == located[0]["message"]
    size = len(path.read_bytes())
    assert all(0 <= a <= b <= size for a, b in err.spans)
    if any(d["labels"] for d in located):
        assert err.spans


def test_a_model_error_survives_pickling(models):
    # a process pool sends a worker's exception back pickled
    import pickle

    with pytest.raises(wingc.ModelError) as info:
        wingc.load(CORPUS[0])
    back = pickle.loads(pickle.dumps(info.value))
    assert type(back) is wingc.ModelError
    for field in ("message", "rendered", "diagnostics", "spans", "source_name"):
        assert getattr(back, field) == getattr(info.value, field), field
    assert str(back) == str(info.value)


def test_other_bad_requests_are_python_exceptions(models):
    with pytest.raises(wingc.ModelError, match="no such file or built-in model"):
        wingc.load("no/such/model.wing")
    with pytest.raises(wingc.ModelError, match="built-in models are"):
        wingc.load("triangle")
    with pytest.raises(ValueError, match="not a tunable parameter"):
        wingc.load(models["pair"], stiffness=1.0)
    with pytest.raises(ValueError, match="not a parameter"):
        wingc.load(models["pair"], params={"span": 0.1})
    # a tunable where the model has no physical meaning (the compiler checks the defaults)
    with pytest.raises(ValueError, match=r"stiffness .* must be zero or positive .*\(with k = -0\.005\)"):
        wingc.load("triangular", k=-5e-3)
    m = wingc.load(models["pair"])
    with pytest.raises(ValueError, match="positive frequency"):
        m.gait_optimal(omega=-1.0)
    with pytest.raises(ValueError, match="0 < lo < hi"):
        m.gait_optimal(search=(5.0, 1.0))
    with pytest.raises(ValueError, match="branch"):
        m.gait_optimal(omega=4.0, branch="left")
    with pytest.raises(ValueError, match="unknown cost"):
        m.gait_optimal(omega=4.0, cost="speed")
    with pytest.raises(KeyError):
        m.matrix("M")
    # a negative count is a ValueError naming the keyword (the native layer's OverflowError)
    with pytest.raises(ValueError, match="grid must be a whole number of at least 0"):
        m.gait_optimal(search=(1.0, 10.0), grid=-1)
    with pytest.raises(ValueError, match="periods must be a whole number of at least 0"):
        m.simulate(m.gait_optimal(omega=4.0), periods=-1)
    with pytest.raises(ValueError, match="periods") as info:
        m.simulate(m.gait_optimal(omega=4.0), periods=0)
    # the checks the command line shares name this package's keywords, not its flags
    assert "--" not in str(info.value) and "steps_per_period" in str(info.value), str(info.value)
    with pytest.raises(ValueError, match=r"record_every=\d") as info:
        m.simulate(m.gait_optimal(omega=4.0), periods=2, steps_per_period=600_000)
    assert "--" not in str(info.value), str(info.value)
    with pytest.raises(ValueError, match="grid needs") as info:
        m.gait_optimal(search=(1.0, 5.0), grid=2)
    assert "--" not in str(info.value), str(info.value)
    with pytest.raises(wingc.SolveError, match="without actuator inputs") as info:
        m.simulate(m.gait_basic(omega=20.0), model="bilinear", periods=2, average_periods=1)
    # a quoted command keeps its flags
    assert "--out DIR" in str(info.value), str(info.value)
