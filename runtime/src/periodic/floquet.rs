//! The Floquet analysis of a periodic state (docs/simulate.md#periodic-steady-states): Arnoldi
//! steps on the period map's Jacobian at a Newton iterate near the state until the leading
//! Ritz values converge, started from the transient the start would show.

use super::jacobian::{Anchor, Jacobian};
use super::krylov::{norm, ritz_values, Ritz};
use super::phase::Held;
use super::{PeriodicError, PeriodicOptions};
use crate::simulate::PeriodMap;

/// The Floquet analysis runs at the first Newton iterate after the start whose relative
/// residual is at most this, or at the state. Early enough for the analysis to end beside
/// the last Newton steps, close enough that its multipliers move little: on the triangular
/// model they moved by 2e-4 (w = 4) and 3e-5 (w = 39.88) from those at a `1e-4` iterate,
/// below the default `floquet_tolerance` (`1e-3`, a bound on the Ritz residuals). Not at
/// the start itself: its Arnoldi steps begin from the way the start has moved (the
/// transient, rich in the slow directions), which is nothing there.
pub(super) const FLOQUET_START: f64 = 3e-3;

/// The Floquet analysis (its Ritz values and the periods it integrated): its result, or
/// the thread computing it.
pub(super) enum Analysis<'scope> {
    /// Computed on this thread.
    Done(Result<(Ritz, usize), PeriodicError>),
    /// Being computed on another.
    Running(std::thread::ScopedJoinHandle<'scope, Result<(Ritz, usize), PeriodicError>>),
}

/// The start of the Floquet Arnoldi steps: the start's error `x_start - x*` (the transient a
/// plain simulation from there would see) plus a tenth of a generic vector (every direction).
fn floquet_probe(x_start: &[f64], x: &[f64], generic: &[f64]) -> Vec<f64> {
    let err: Vec<f64> = x_start.iter().zip(x).map(|(a, b)| a - b).collect();
    let (en, gn) = (norm(&err), norm(generic));
    let we = if en > 0.0 { 1.0 / en } else { 0.0 };
    let wg = if gn > 0.0 { GENERIC_SHARE / gn } else { 0.0 };
    err.iter().zip(generic).map(|(e, g)| we * e + wg * g).collect()
}

/// Weight of the generic part of the Floquet start vector.
const GENERIC_SHARE: f64 = 0.1;

/// A fixed, generic vector: every direction present,
/// the few global coordinates (body angles and their rates, translation velocities: the
/// slow directions) weighted as much as all the lattice coordinates together, so that a
/// few steps find their multipliers.
pub(super) fn floquet_start(n_masses: usize, n_theta: usize, len: usize) -> Vec<f64> {
    // a simple linear congruential sequence: deterministic, no structure shared with the model
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    let mut v: Vec<f64> = (0..len)
        .map(|_| {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
        .collect();
    let global = |i: usize| i >= 2 * n_theta || i % n_theta.max(1) >= n_masses;
    let norm_of = |v: &[f64], g: bool| {
        v.iter().enumerate().filter(|(i, _)| global(*i) == g).map(|(_, x)| x * x).sum::<f64>().sqrt()
    };
    let (lattice, globals) = (norm_of(&v, false), norm_of(&v, true));
    if globals > 0.0 && lattice > 0.0 {
        for (i, x) in v.iter_mut().enumerate() {
            if global(i) {
                *x *= lattice / globals;
            }
        }
    }
    v
}

/// Fewest Arnoldi steps of the Floquet analysis.
const FLOQUET_MIN_STEPS: usize = 6;

/// How many leading Floquet multipliers the result keeps.
pub(super) const FLOQUET_REPORTED: usize = 4;

/// The leading Ritz values of `dPhi_T` (the held directions left out) at `at`, and the
/// periods integrated; the Arnoldi steps start from [`floquet_probe`] of `x_start`.
pub(super) fn analyse(
    map: &mut PeriodMap,
    input: &(dyn Fn(f64) -> Vec<f64> + Sync),
    at: &Anchor,
    (x_start, generic): (&[f64], &[f64]),
    held: &Held,
    opts: &PeriodicOptions,
) -> Result<(Ritz, usize), PeriodicError> {
    let probe = held.apply(&floquet_probe(x_start, at.x, generic));
    let mut jac = Jacobian {
        map,
        input,
        anchor: at,
        step: opts.difference_step,
        held,
        // the Ritz values are wanted to the Floquet tolerance, no closer
        step_tolerance: super::difference_tolerance(opts.floquet_tolerance, opts),
        evals: 0,
    };
    let steps = (FLOQUET_MIN_STEPS, opts.floquet_dim.max(1));
    let ritz = ritz_values(&mut |d: &[f64]| jac.apply(d), &probe, steps, opts.floquet_tolerance)?;
    Ok((ritz, jac.evals))
}
