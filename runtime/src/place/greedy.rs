//! Greedy forward selection with exact re-evaluation, then single swaps until none improves.
//!
//! For `M = 1, 2, ...` the set of `M - 1` is extended by the group whose addition gives the
//! largest value (every candidate evaluated, by bordering the current set's
//! eigendecomposition), then every exchange of one chosen group for one unchosen group is
//! tried and the best improving one applied, until no exchange improves. The value is the
//! largest `lambda_max(Y_S, X)` over the frequencies ([`super::objective`]), which is defined
//! when no gait reaches `v_y`, so the selection makes progress there too. Adding a joint never
//! lowers `lambda_max` (Cauchy interlacing) and swaps only raise it, so `gamma(M)` is
//! non-increasing on the compared frequencies.

use super::candidates::Candidates;
use super::exhaustive::{best_groups, binomial};
use super::gram::{gamma_of, set_lambda_at};
use super::objective::Objective;
use super::result::{Placement, PlacementStep};
use crate::gait::search::{brent_min, log_grid};
use crate::gait::{GaitError, GaitSystem};

/// A swap counts as an improvement above this relative change (bordered and exact values
/// agree to rounding, far below it).
const IMPROVES: f64 = 1e-9;
/// Swap passes per count before the selection stops exchanging (a safeguard; each pass
/// strictly improves, so it is never reached in practice).
const MAX_SWAP_PASSES: usize = 10_000;
/// Largest number of pairs of groups the second step enumerates (beyond it, the second
/// step is a forward step like the others).
const PAIR_SETS: u128 = 200_000;
/// Relative tolerance in `w` of a searched frequency's refinement.
const REFINE_REL_TOL: f64 = 1e-6;

/// Where sets are compared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Frequencies {
    /// At one frequency, rad/s.
    Fixed(f64),
    /// The best over `grid` log-spaced frequencies from `lo` to `hi`; each count's set is then
    /// refined around its best grid frequency.
    Search {
        /// Lower end, rad/s (> 0).
        lo: f64,
        /// Upper end, rad/s.
        hi: f64,
        /// Grid points (at least 3).
        grid: usize,
    },
}

/// What to place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaceOptions {
    /// The largest number of actuators `M`; the curve runs from the smallest group up to it.
    pub count: usize,
    /// Where sets are compared.
    pub frequencies: Frequencies,
}

impl PlaceOptions {
    /// The frequencies sets are compared at, or why the options are unusable.
    pub fn grid(&self) -> Result<Vec<f64>, GaitError> {
        match self.frequencies {
            Frequencies::Fixed(w) if w.is_finite() && w > 0.0 => Ok(vec![w]),
            Frequencies::Fixed(w) => {
                Err(GaitError::InvalidArgument(format!("the frequency must be positive and finite, got {w} rad/s")))
            }
            Frequencies::Search { lo, hi, grid } => {
                if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                    return Err(GaitError::InvalidArgument(format!(
                        "the search range must satisfy 0 < LO < HI, got {lo}..{hi} rad/s"
                    )));
                }
                if grid < 3 {
                    return Err(GaitError::InvalidArgument(format!("the grid needs at least 3 points, got {grid}")));
                }
                Ok(log_grid(lo, hi, grid))
            }
        }
    }
}

/// Checks that `count` actuators can be made of `candidates`' groups.
pub fn check_count(candidates: &Candidates, count: usize) -> Result<(), GaitError> {
    let n = candidates.len();
    if count == 0 {
        return Err(GaitError::InvalidArgument("the count must be at least 1".into()));
    }
    if count > n {
        return Err(GaitError::InvalidArgument(format!(
            "the count {count} is above the number of candidate joints ({n}); choose at most {n} \
             or widen the candidates"
        )));
    }
    if candidates.groups.iter().all(|g| g.len() == 2) && count % 2 == 1 {
        return Err(GaitError::InvalidArgument(format!(
            "with mirror pairs the count must be even (pairs of actuators), got {count}"
        )));
    }
    Ok(())
}

/// The placement curve of `candidates` on `sys`'s model up to `opts.count` actuators.
/// `progress` sees each count's step as it is found.
pub fn place(
    sys: &GaitSystem,
    candidates: &Candidates,
    opts: &PlaceOptions,
    progress: &mut dyn FnMut(&PlacementStep),
) -> Result<Placement, GaitError> {
    check_count(candidates, opts.count)?;
    let grid = opts.grid()?;
    let objective = Objective::new(sys, candidates, &grid)?;
    let groups = &candidates.groups;
    let mut chosen: Vec<usize> = Vec::new();
    let positions = |chosen: &[usize]| -> Vec<usize> {
        let mut s: Vec<usize> = chosen.iter().flat_map(|&g| groups[g].iter().copied()).collect();
        s.sort_unstable();
        s
    };
    let mut steps = Vec::new();
    while positions(&chosen).len() < opts.count && chosen.len() < groups.len() {
        let base = positions(&chosen);
        let free: Vec<usize> = (0..groups.len()).filter(|g| !chosen.contains(g)).collect();
        let refs: Vec<&[usize]> = free.iter().map(|&g| groups[g].as_slice()).collect();
        if chosen.len() == 1 && binomial(groups.len(), 2) <= PAIR_SETS {
            // the best pair exactly: a second actuator often only helps together with a
            // partner, which single swaps from the best first one cannot reach
            chosen = best_groups(&objective, candidates, 2)?.0;
        } else {
            let values = objective.with_each(&base, &refs)?;
            let (best, _) = argmax(&values).ok_or(GaitError::EigenFailed)?;
            chosen.push(free[best]);
        }
        let swaps = swap_until_stable(&objective, groups, &mut chosen, &positions)?;
        let s = positions(&chosen);
        let value = objective.value(&s)?;
        let mut step = PlacementStep {
            count: s.len(),
            joints: candidates.joints_of(&s),
            lambda_max: value.lambda,
            gamma: gamma_of(value.lambda, value.y_scale),
            omega: value.omega,
            swaps,
        };
        if grid.len() > 1 {
            refine(sys, &grid, value.index, &mut step)?;
        }
        progress(&step);
        steps.push(step);
    }
    Ok(Placement {
        candidates: candidates.joints.clone(),
        symmetric: groups.iter().any(|g| g.len() > 1),
        frequencies: objective.grams.iter().map(|g| g.omega).collect(),
        steps,
        evaluations: objective.evaluations(),
    })
}

/// The index and value of the largest entry (the first one on ties: deterministic).
fn argmax(values: &[f64]) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &v) in values.iter().enumerate() {
        if v.is_nan() {
            continue;
        }
        let better = match best {
            None => true,
            Some((_, b)) => v > b,
        };
        if better {
            best = Some((i, v));
        }
    }
    best
}

/// Best single exchanges until none improves; returns how many were applied.
fn swap_until_stable(
    objective: &Objective,
    groups: &[Vec<usize>],
    chosen: &mut [usize],
    positions: &dyn Fn(&[usize]) -> Vec<usize>,
) -> Result<usize, GaitError> {
    let mut swaps = 0;
    for _ in 0..MAX_SWAP_PASSES {
        let current = objective.value(&positions(chosen))?.lambda;
        let free: Vec<usize> = (0..groups.len()).filter(|g| !chosen.contains(g)).collect();
        if free.is_empty() {
            break;
        }
        let refs: Vec<&[usize]> = free.iter().map(|&g| groups[g].as_slice()).collect();
        let mut best: Option<(usize, usize, f64)> = None;
        for out in 0..chosen.len() {
            let rest: Vec<usize> = chosen.iter().enumerate().filter(|&(i, _)| i != out).map(|(_, &g)| g).collect();
            let values = objective.with_each(&positions(&rest), &refs)?;
            if let Some((j, v)) = argmax(&values) {
                let better = match best {
                    None => true,
                    Some((_, _, b)) => v > b,
                };
                if better {
                    best = Some((out, free[j], v));
                }
            }
        }
        match best {
            Some((out, new, v)) if v > current + IMPROVES * current.abs().max(f64::MIN_POSITIVE) => {
                chosen[out] = new;
                swaps += 1;
            }
            _ => break,
        }
    }
    Ok(swaps)
}

/// Refines a searched step's frequency around its best grid point (Brent on the set's own
/// `gamma(w)`, each evaluation `M` solves with the factors of `A(w)`).
fn refine(sys: &GaitSystem, grid: &[f64], index: usize, step: &mut PlacementStep) -> Result<(), GaitError> {
    if step.gamma.is_none() {
        return Ok(());
    }
    let a = grid[index.saturating_sub(1)];
    let c = grid[(index + 1).min(grid.len() - 1)];
    let b = step.omega;
    let joints = step.joints.clone();
    let mut failure = None;
    let mut f = |w: f64| -> f64 {
        match set_lambda_at(sys, &joints, w) {
            Ok((lambda, scale)) => gamma_of(lambda, scale).unwrap_or(f64::INFINITY),
            Err(GaitError::SingularDynamics(_)) => f64::INFINITY,
            Err(e) => {
                failure = Some(e);
                f64::INFINITY
            }
        }
    };
    let fb = step.gamma.unwrap_or(f64::INFINITY);
    let (w, g) = brent_min(&mut f, a, b, fb, c, REFINE_REL_TOL * b);
    if let Some(e) = failure {
        return Err(e);
    }
    if g.is_finite() && g < fb {
        step.omega = w;
        step.gamma = Some(g);
        step.lambda_max = 1.0 / g;
    }
    Ok(())
}
