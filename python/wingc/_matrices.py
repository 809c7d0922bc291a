"""The bilinear model's matrices as scipy objects, never densified behind the user's back."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator


def _csc(parts) -> sp.csc_array:
    nrows, ncols, col_ptr, row_idx, values = parts
    return sp.csc_array(
        (np.asarray(values, dtype=np.float64), np.asarray(row_idx, dtype=np.int64),
         np.asarray(col_ptr, dtype=np.int64)),
        shape=(nrows, ncols),
    )


def _embedding(mu: np.ndarray) -> sp.csc_array:
    """``E = [I; mu^T]``, ``(n+1) x n``."""
    n = mu.shape[0]
    return sp.vstack([sp.identity(n, format="csc"), sp.csc_array(mu.reshape(1, n))], format="csc")


def _real_or_complex(x) -> np.ndarray:
    """`x` as float64, or as complex128 when it is complex (a gait's amplitudes are): a
    cast to float would drop the imaginary parts with only a warning."""
    x = np.asarray(x)
    return x.astype(np.complex128 if np.iscomplexobj(x) else np.float64, copy=False)


class ComOperator(LinearOperator):
    """A matrix over theta kept as ``E^T C E`` with ``E = [I; mu^T]`` and a sparse core ``C``.

    The centre-of-mass coupling makes the matrix itself dense; the core has O(n) entries.
    ``M @ x`` and ``matvec`` cost O(nnz + n); ``to_dense()`` multiplies it out on request.
    It is a ``scipy.sparse.linalg.LinearOperator``, so ``eigsh``, ``cg``, ``gmres``, ...
    take it as it is.
    """

    def __init__(self, name: str, core: sp.csc_array, mu: np.ndarray) -> None:
        n = mu.shape[0]
        if core.shape != (n + 1, n + 1):
            raise ValueError(f"{name}: core of shape {core.shape}, expected {(n + 1, n + 1)}")
        self.name = name
        #: The sparse core ``C``, ``(n+1) x (n+1)`` (its last row and column belong to zeta = mu^T theta).
        self.core: sp.csc_array = core
        #: ``mu = m / m_t`` on the masses, 0 on the angles.
        self.mu: np.ndarray = mu
        self._core_t = core.T.tocsc()
        super().__init__(dtype=np.float64, shape=(n, n))

    def _extend(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate([x, (self.mu @ x)[None, ...]], axis=0)

    def _restrict(self, y: np.ndarray) -> np.ndarray:
        n = self.shape[0]
        tail = y[n]
        return y[:n] + (self.mu[:, None] * tail if y.ndim == 2 else self.mu * tail)

    def _matvec(self, x):
        x = _real_or_complex(x).reshape(-1)
        return self._restrict(self.core @ self._extend(x))

    def _rmatvec(self, x):
        x = _real_or_complex(x).reshape(-1)
        return self._restrict(self._core_t @ self._extend(x))

    def _matmat(self, x):
        return self._restrict(self.core @ self._extend(_real_or_complex(x)))

    def _adjoint(self):
        return ComOperator(self.name + "^T", self._core_t, self.mu)

    @property
    def nnz(self) -> int:
        """Stored entries of the core: the storage cost."""
        return int(self.core.nnz)

    def to_sparse(self) -> sp.csc_array:
        """``E^T C E`` as a scipy sparse array (dense rows and columns where mu couples)."""
        e = _embedding(self.mu)
        return (e.T @ self.core @ e).tocsc()

    def to_dense(self) -> np.ndarray:
        """The dense ``n x n`` matrix, ``E^T C E`` multiplied out."""
        return self.to_sparse().toarray()

    toarray = to_dense

    def __repr__(self) -> str:
        n = self.shape[0]
        return f"<ComOperator {self.name}: {n}x{n} as E^T C E, core nnz {self.nnz}>"
