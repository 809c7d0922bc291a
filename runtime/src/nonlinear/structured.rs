//! The structured form `Diag + H Pi + Pi^T H^T + Pi^T C_g Pi` of the nonlinear model's
//! inertia and damping matrices: O(n) storage and products.

/// A symmetric `n_q x n_q` matrix `X = Diag + H Pi + Pi^T H^T + Pi^T C_g Pi` (module docs).
///
/// `Pi` maps `q` to the global coordinates `g = (zeta, phi, r_t)`: its `zeta` row is
/// `mu^T` on the masses, the other rows pick `phi` and `r_t`. `H` is nonzero only on
/// the mass rows. Storage O(n k), `k = 1 + 3 + n_r` at most 7.
#[derive(Clone, Debug, PartialEq)]
pub struct StructuredMatrix {
    /// Diagonal over `q` (zero on the angle and translation rows).
    pub diag: Vec<f64>,
    /// `H`, one row of length `k` per mass, row-major `n x k`.
    pub h: Vec<f64>,
    /// `C_g`, `k x k` row-major.
    pub cg: Vec<f64>,
    /// Number of global coordinates `k`.
    pub k: usize,
}

impl StructuredMatrix {
    /// `Pi x`: the global rates `(mu^T z, phi, r_t)` of a vector over `q`.
    pub fn pi(&self, mu: &[f64], x: &[f64]) -> Vec<f64> {
        let n = mu.len();
        let mut g = Vec::with_capacity(self.k);
        g.push(mu.iter().zip(x).map(|(m, v)| m * v).sum());
        g.extend_from_slice(&x[n..n + self.k - 1]);
        g
    }

    /// `X x` in O(n k).
    pub fn mul_vec(&self, mu: &[f64], x: &[f64]) -> Vec<f64> {
        let n = mu.len();
        let k = self.k;
        let g = self.pi(mu, x);
        let mut out: Vec<f64> = self.diag.iter().zip(x).map(|(d, v)| d * v).collect();
        // t = H^T x + C_g g (k-vector), then out += Pi^T t; and out_z += H g
        let mut t = vec![0.0; k];
        for i in 0..n {
            let row = &self.h[i * k..(i + 1) * k];
            let mut s = 0.0;
            for c in 0..k {
                t[c] += row[c] * x[i];
                s += row[c] * g[c];
            }
            out[i] += s;
        }
        for (r, tr) in t.iter_mut().enumerate() {
            *tr += self.cg[r * k..(r + 1) * k].iter().zip(&g).map(|(a, b)| a * b).sum::<f64>();
        }
        for i in 0..n {
            out[i] += mu[i] * t[0];
        }
        for c in 1..k {
            out[n + c - 1] += t[c];
        }
        out
    }

    /// Dense `n_q x n_q`, row-major (tests).
    pub fn to_dense(&self, mu: &[f64]) -> Vec<f64> {
        let nq = self.diag.len();
        let mut out = vec![0.0; nq * nq];
        let mut e = vec![0.0; nq];
        for j in 0..nq {
            e[j] = 1.0;
            let col = self.mul_vec(mu, &e);
            e[j] = 0.0;
            for i in 0..nq {
                out[i * nq + j] = col[i];
            }
        }
        out
    }
}
