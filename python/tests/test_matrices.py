"""The matrices and tables equal `wingc export`'s files."""

import json

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

import wingc
from conftest import run_cli


def exported(tmp_path, path):
    out = tmp_path / "export"
    run_cli("export", path, "--out", out)
    return out


def test_every_matrix_equals_the_export_to_1e_15(tmp_path, models):
    for key in ("pair", "single"):
        out = exported(tmp_path / key, models[key])
        m = wingc.load(models[key])
        for name in wingc.MATRICES:
            ref = np.load(out / f"{name}.npy")
            mat = m.matrix(name)
            if name in wingc.STRUCTURED:
                assert isinstance(mat, wingc.ComOperator) and isinstance(mat, sla.LinearOperator)
                assert mat.core.shape == (m.n_theta + 1, m.n_theta + 1)
                dense = mat.to_dense()
            else:
                assert sp.issparse(mat), name
                dense = mat.toarray()
            assert dense.shape == ref.shape, name
            scale = max(1.0, np.abs(ref).max())
            assert np.abs(dense - ref).max() <= 1e-15 * scale, (key, name, np.abs(dense - ref).max())


def test_the_structured_operators_multiply_without_densifying(models):
    m = wingc.load(models["pair"])
    rng = np.random.default_rng(7)
    x = rng.standard_normal(m.n_theta)
    X = rng.standard_normal((m.n_theta, 3))
    for name in wingc.STRUCTURED:
        op = m.matrix(name)
        dense = op.to_dense()
        scale = np.abs(dense).max() * np.abs(x).sum()
        assert np.abs(op @ x - dense @ x).max() <= 1e-13 * scale
        assert np.abs(op.matvec(x) - dense @ x).max() <= 1e-13 * scale
        assert np.abs(op.rmatvec(x) - dense.T @ x).max() <= 1e-13 * scale
        assert np.abs(op @ X - dense @ X).max() <= 1e-13 * np.abs(dense).max() * np.abs(X).sum()
        # complex vectors (a gait's amplitudes) keep their imaginary parts
        z = x + 1j * rng.standard_normal(m.n_theta)
        assert np.iscomplexobj(op @ z)
        assert np.abs(op @ z - dense @ z).max() <= 1e-13 * np.abs(dense).max() * np.abs(z).sum()
    # J0's core is O(n); the matrix it stands for is dense through the centre of mass
    assert m.J0.nnz < 10 * m.n_theta < np.count_nonzero(m.J0.to_dense())
    # scipy's solvers take the operators as they are: the lowest eigenvalues of J0 (SPD)
    j0 = m.J0
    top = sla.eigsh(j0, k=1, which="LA", return_eigenvectors=False)[0]
    assert abs(top - np.linalg.eigvalsh(j0.to_dense())[-1]) <= 1e-8 * top


def test_sizes_and_tables_equal_model_json(tmp_path, models):
    out = exported(tmp_path, models["pair"])
    meta = json.loads((out / "model.json").read_text())
    m = wingc.load(models["pair"])
    assert m.sizes == {k: meta[k] for k in ("n_theta", "n_masses", "n_inputs")}
    assert m.info.data == meta
    masses = m.masses
    assert len(masses) == meta["n_masses"]
    assert np.array_equal(masses["mass"], [r["mass"] for r in meta["masses"]])
    assert np.array_equal(np.c_[masses["x"], masses["y"], masses["z"]], [r["position"] for r in meta["masses"]])
    joints = m.joints
    assert list(joints["kind"]) == [j["kind"] for j in meta["joints"]]
    acts = m.actuators
    assert len(acts) == meta["n_inputs"] == m.B.shape[1]
    assert list(acts["input"]) == list(range(meta["n_inputs"]))
    # mu = m / m_t on the masses (the body's mass is in m_t too), 0 on the angles
    assert np.allclose(m.mu[: m.n_masses], masses["mass"] / meta["m_t"], rtol=1e-14, atol=0)
    assert not m.mu[m.n_masses:].any()
    assert m.theta_order == meta["theta_order"]


def test_tunables_change_the_matrices_as_the_command_line_set_does(tmp_path, models):
    m = wingc.load(models["pair"], k=7e-3)
    assert m.tunables["k"] == 7e-3
    base = wingc.load(models["pair"])
    ratio = m.K.toarray()[m.K.toarray() != 0] / base.K.toarray()[base.K.toarray() != 0]
    assert np.allclose(ratio, 7e-3 / base.tunables["k"], rtol=1e-12)
