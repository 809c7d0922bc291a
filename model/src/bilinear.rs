//! The bilinear model (7) (docs/model.md#the-bilinear-model), the one type every solver reads.
//!
//! Built either by generated code (`wing-models`, `generated/`) or in-process by
//! `wing-compiler`; a test holds the two equal.

use crate::geometry::Geometry;
use crate::sparse::{expand_vector, ComMatrix, ComRows, Csc};
use serde::{Deserialize, Serialize};

/// Every matrix of the bilinear model (7), as the compiler derives them.
///
/// Indices: theta = `(z_1..z_n, [yaw, roll, pitch])` (docs/model.md#generalized-coordinates); the
/// free translation axes `r` in the order x, y, z (only the free ones). Matrices
/// over theta are in the structured form `E^T C E` of [`crate::sparse`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BilinearParts {
    /// Model name.
    pub name: String,
    /// Geometry tables (at the parameter values the matrices were evaluated at).
    pub geometry: Geometry,
    /// `mu_a = m_a / m_t` on masses, 0 on angles (length n_theta): the row `zeta = mu^T theta`.
    pub mu: Vec<f64>,
    /// Total mass `m_t`.
    pub m_t: f64,
    /// The target forward speed `v_y` the model was built for (m/s).
    pub v_y: f64,
    /// `J0 = J(0)`, the inertia of theta at theta = 0.
    pub j0: ComMatrix,
    /// The stiffness `K` (calligraphic K of the paper; zero on angles).
    pub k: ComMatrix,
    /// `D = R_theta,theta(0)`.
    pub d: ComMatrix,
    /// `B = [T_a^T ; 0]`, n_theta x l.
    pub b: Csc,
    /// `R_theta,r(0)`, n_theta x n_r (the constant part of `L(theta)`).
    pub l0: ComRows,
    /// For each free axis c: `[a][b] = d R_{theta_a, r_c} / d theta_b (0)` (the linear part of `L`).
    pub l1: Vec<ComMatrix>,
    /// `R_rr(0)`, n_r x n_r row-major (the constant part of `Q(theta)`).
    pub r0: Vec<f64>,
    /// For each entry `(p, q)` of `R_rr` (index `p * n_r + q`), its gradient in theta at 0.
    pub r_grad: Vec<Vec<f64>>,
    /// For each entry `(p, q)` of `R_rr`, its Hessian in theta at 0.
    pub r_hess: Vec<ComMatrix>,
}

/// The bilinear model with the paper's named quantities (docs/model.md#the-bilinear-model).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BilinearModel {
    /// Everything the compiler derives.
    pub parts: BilinearParts,
    /// `Lambda = d(L(theta) e_y)/d theta` (`l1` of the y axis).
    pub lambda: ComMatrix,
    /// `Q_y = 1/2 Hessian of R_yy at 0`.
    pub q_y: ComMatrix,
    /// `a_y = R_yy(0)`.
    pub a_y: f64,
    /// `g`: gradient of `R_yy` at 0 (vanishes for mirror-symmetric models).
    pub g: Vec<f64>,
    /// `L(0) e_y = R_theta,y(0)` (vanishes for mirror-symmetric models).
    pub l0_ey: Vec<f64>,
    /// The compiler's model hash (FNV-1a 64 over the canonical symbolic model and its
    /// parameter defaults, docs/generated-code.md#the-model-hash); 0 when unknown (a model
    /// not made by the compiler, or read from a file written before the hash existed).
    #[serde(default)]
    pub model_hash: u64,
    /// The torque limit of each actuator (entries of `u`, in input order), N m, `None` where
    /// its wing sets no `torque_limit`; empty when the model sets no limit at all (or was
    /// written before limits existed), so that such models compare and serialize as before.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub torque_limits: Vec<Option<f64>>,
}

/// Why a [`BilinearParts`] cannot serve as a locomotion model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// The forward axis y is fixed, so there is no rectifier equation.
    ForwardAxisFixed,
    /// The constant-data file a generated module embeds does not belong to it.
    Data(String),
    /// A value of the geometry has no physical meaning (a mass that is not positive, a
    /// negative stiffness or drag), usually from a tunable set out of its range.
    Unphysical(String),
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::ForwardAxisFixed => {
                write!(f, "the forward axis y is fixed (`translation` must include y to swim)")
            }
            ModelError::Data(why) | ModelError::Unphysical(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for ModelError {}

impl BilinearModel {
    /// Picks the paper's named quantities out of the derived parts.
    pub fn new(parts: BilinearParts) -> Result<Self, ModelError> {
        if let Some(why) = parts.geometry.unphysical() {
            return Err(ModelError::Unphysical(why));
        }
        let n_r = parts.geometry.free_axis_list().len();
        let iy = parts.geometry.y_index().ok_or(ModelError::ForwardAxisFixed)?;
        let lambda = parts.l1[iy].clone();
        let yy = iy * n_r + iy;
        let mut q_y = parts.r_hess[yy].clone();
        for v in &mut q_y.core.values {
            *v *= 0.5;
        }
        let a_y = parts.r0[yy];
        let g = parts.r_grad[yy].clone();
        let l0_dense = parts.l0.to_dense(&parts.mu);
        let l0_ey = (0..parts.mu.len()).map(|a| l0_dense[a * n_r + iy]).collect();
        Ok(BilinearModel { parts, lambda, q_y, a_y, g, l0_ey, model_hash: 0, torque_limits: Vec::new() })
    }

    /// The model with its compiler hash set (the generated code and the in-process path
    /// both call this with the same hash).
    pub fn with_model_hash(mut self, hash: u64) -> Self {
        self.model_hash = hash;
        self
    }

    /// The model with its per-actuator torque limits set (see
    /// [`BilinearModel::torque_limits`]); a list without any limit is stored as empty.
    pub fn with_torque_limits(mut self, limits: Vec<Option<f64>>) -> Self {
        self.torque_limits = if limits.iter().any(Option::is_some) { limits } else { Vec::new() };
        self
    }

    /// Number of theta coordinates.
    pub fn n_theta(&self) -> usize {
        self.parts.mu.len()
    }

    /// Number of actuators `l`.
    pub fn n_inputs(&self) -> usize {
        self.parts.b.ncols
    }

    /// Number of masses `n`.
    pub fn n_masses(&self) -> usize {
        self.parts.geometry.n_masses()
    }

    /// The dense `n_theta x n_theta` form of a structured matrix of this model, row-major.
    pub fn dense(&self, m: &ComMatrix) -> Vec<f64> {
        m.to_dense(&self.parts.mu)
    }

    /// Expands a vector over `(theta, zeta)` to theta (see [`crate::sparse::expand_vector`]).
    pub fn expand(&self, v_ext: &[f64]) -> Vec<f64> {
        expand_vector(&self.parts.mu, v_ext)
    }

    /// Total stored entries over all matrices (the O(n) storage claim).
    pub fn stored_entries(&self) -> usize {
        let p = &self.parts;
        p.j0.nnz()
            + p.k.nnz()
            + p.d.nnz()
            + p.b.nnz()
            + p.l0.core.nnz()
            + p.l1.iter().map(|m| m.nnz()).sum::<usize>()
            + p.r_hess.iter().map(|m| m.nnz()).sum::<usize>()
            + p.r_grad.iter().map(|g| g.len()).sum::<usize>()
            + p.mu.len()
    }
}
