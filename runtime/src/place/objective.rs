//! The value of an actuator set over the frequencies of a placement: the largest
//! `lambda_max(Y_S(w_k), X)` over the frequencies `w_k` (one, or a search grid), so that
//! `gamma = 1 / value` when positive. It is defined whether or not a gait reaches `v_y`
//! (`lambda_max <= 0`), which lets the selection make progress where `gamma` is infinite.

use super::bordered::top_of_bordered;
use super::candidates::Candidates;
use super::gram::{scale_of, ThrustGram};
use crate::gait::linalg::herm_eigen;
use crate::gait::{GaitError, GaitSystem};
use faer::{c64, Mat};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `Y_c(w_k)` at each frequency of a placement.
#[derive(Debug)]
pub struct Objective {
    /// One thrust form per frequency where `A(w)` is regular, ascending in `w`.
    pub grams: Vec<ThrustGram>,
    /// Frequencies skipped because `A(w)` is singular there.
    pub singular: Vec<f64>,
    evaluations: AtomicUsize,
}

/// A set's value and where it is attained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetValue {
    /// The largest `lambda_max(Y_S(w_k), X)` over the frequencies.
    pub lambda: f64,
    /// The frequency of that largest value.
    pub omega: f64,
    /// Index of that frequency in [`Objective::grams`].
    pub index: usize,
    /// The scale of `Y_S` there (for the no-thrust test).
    pub y_scale: f64,
}

/// The eigendecomposition of a base set at one frequency and the base rows of `V^H Y_c`.
struct Base {
    values: Vec<f64>,
    /// `V^H Y_c[base, :]`, `m x C`.
    w: Mat<c64>,
}

impl Objective {
    /// `Y_c(w)` of `candidates` at each of `frequencies` (in parallel); errors when `A(w)` is
    /// singular at every one.
    pub fn new(sys: &GaitSystem, candidates: &Candidates, frequencies: &[f64]) -> Result<Objective, GaitError> {
        let results: Vec<(f64, Result<ThrustGram, GaitError>)> =
            frequencies.par_iter().map(|&w| (w, ThrustGram::new(sys, &candidates.joints, w))).collect();
        let mut grams = Vec::new();
        let mut singular = Vec::new();
        for (w, r) in results {
            match r {
                Ok(g) => grams.push(g),
                Err(GaitError::SingularDynamics(_)) => singular.push(w),
                Err(e) => return Err(e),
            }
        }
        if grams.is_empty() {
            return Err(GaitError::SingularDynamics(frequencies.first().copied().unwrap_or(0.0)));
        }
        Ok(Objective { grams, singular, evaluations: AtomicUsize::new(0) })
    }

    /// Number of set evaluations so far (exact or by bordering).
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// The exact value of the set at candidate positions `s` (full eigendecompositions).
    pub fn value(&self, s: &[usize]) -> Result<SetValue, GaitError> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let mut best: Option<SetValue> = None;
        for (k, g) in self.grams.iter().enumerate() {
            let lambda = g.lambda_of(s)?;
            let better = match best {
                None => true,
                Some(b) => lambda > b.lambda,
            };
            if better {
                best = Some(SetValue { lambda, omega: g.omega, index: k, y_scale: scale_of(&g.y, s) });
            }
        }
        best.ok_or(GaitError::EigenFailed)
    }

    /// The value of `base ∪ group` for each of `groups` (candidate positions, none in `base`):
    /// one-joint groups by bordering the eigendecomposition of `base`, larger groups exactly.
    pub fn with_each(&self, base: &[usize], groups: &[&[usize]]) -> Result<Vec<f64>, GaitError> {
        self.evaluations.fetch_add(groups.len(), Ordering::Relaxed);
        let bases: Vec<Base> = self
            .grams
            .par_iter()
            .map(|g| {
                let m = base.len();
                if m == 0 {
                    return Ok(Base { values: Vec::new(), w: Mat::zeros(0, g.y.ncols()) });
                }
                let e = herm_eigen(&g.sub(base)).map_err(|_| GaitError::EigenFailed)?;
                let rows = Mat::from_fn(m, g.y.ncols(), |a, j| g.y[(base[a], j)]);
                Ok(Base { values: e.values, w: e.vectors.adjoint() * rows })
            })
            .collect::<Result<_, GaitError>>()?;
        groups
            .par_iter()
            .map(|group| {
                let mut best = f64::NEG_INFINITY;
                for (g, b) in self.grams.iter().zip(&bases) {
                    let v = match group {
                        [j] => {
                            let b2: Vec<f64> = (0..b.values.len()).map(|k| b.w[(k, *j)].norm_sqr()).collect();
                            2.0 * top_of_bordered(&b.values, &b2, g.y[(*j, *j)].re)
                        }
                        _ => {
                            let mut s = base.to_vec();
                            s.extend_from_slice(group);
                            g.lambda_of(&s)?
                        }
                    };
                    best = best.max(v);
                }
                Ok(best)
            })
            .collect()
    }
}
