//! The global search of `gamma(w)` over a frequency range: a coarse logarithmic
//! grid evaluated in parallel (rayon), every local minimum of the grid bracketed and refined
//! by Brent's method in `ln w` to `1e-6` relative in `w`; the branch crossings of a
//! mirror-symmetric model located by Brent's method to the same tolerance.
//!
//! Continuation (the default): the grid is split into a fixed number of contiguous runs, and
//! along a run each Lanczos solve starts from the optimal inputs of the previous frequency
//! (with a small pseudo-random part, so that no direction is missing from the start); the
//! refinement and the crossings start from the nearest grid point's inputs. The values are
//! the same eigenpairs to the Lanczos tolerance, reached with fewer operator applications.
//!
//! Surrogate ([`SearchStrategy::Surrogate`], opt-in): a coarse grid and adaptive samples
//! chosen by [`super::surrogate`] locate the minima; only the competitive ones are refined,
//! with exact evaluations, so the optimum equals the grid search's to the refinement
//! tolerance at a fraction of the evaluations. It does not locate the branch crossings.

use super::cost::Cost;
use super::linalg::{cnorm, pseudo_random_vector};
use super::surrogate::SurrogateOptions;
use super::system::{GaitError, GaitSystem};
use super::theorem1::{solve_factored_from, Branch, Factored, Method};
use faer::c64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

mod brent;
mod by_surrogate;
mod crossing;
#[cfg(test)]
mod tests;

pub use brent::{brent_min, refine_grid_minima, refine_minima_at};
use by_surrogate::search_surrogate;
use crossing::crossing;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// One frequency of the cost curve. `None` means no gait reaches `v_y` there (or `A(w)` is singular).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Frequency `w`, rad/s.
    pub omega: f64,
    /// `gamma(w)` over all inputs (`None`: infeasible, or not computed because the branches were).
    pub gamma: Option<f64>,
    /// `gamma_sym(w)` (mirror-symmetric models).
    pub gamma_sym: Option<f64>,
    /// `gamma_anti(w)`.
    pub gamma_anti: Option<f64>,
}

impl CurvePoint {
    /// The best cost at this frequency over what was computed.
    pub fn best(&self) -> Option<f64> {
        [self.gamma, self.gamma_sym, self.gamma_anti].into_iter().flatten().reduce(f64::min)
    }
}

/// A refined local minimum of one branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocalMinimum {
    /// The branch it belongs to.
    pub branch: Branch,
    /// Where.
    pub omega: f64,
    /// `gamma` there.
    pub gamma: f64,
    /// Whether it sits at an end of the search range.
    pub at_boundary: bool,
    /// Whether it was refined with exact evaluations (always, in the grid search). A
    /// surrogate search leaves minima far above the best unrefined: then `omega` and `gamma`
    /// are the best sample of the minimum (`gamma` an upper bound of the true minimum).
    #[serde(default = "refined_default", skip_serializing_if = "is_true")]
    pub refined: bool,
}

fn refined_default() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// How a surrogate search went (see [`SearchStrategy::Surrogate`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurrogateSummary {
    /// The settings.
    pub options: SurrogateOptions,
    /// Frequencies sampled in all (the curve's points).
    pub samples: usize,
    /// Rounds of adaptive sampling after the coarse grid.
    pub rounds: usize,
    /// Whether the sample budget stopped the sampling early.
    pub capped: bool,
    /// Minima refined with exact evaluations.
    pub refined: usize,
    /// Minima left as estimates (far above the best).
    pub estimated: usize,
}

/// The cost curve and what the search found on it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Lower end of the range.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Grid points (log spaced, ascending).
    pub points: Vec<CurvePoint>,
    /// Refined local minima, best first.
    pub local_minima: Vec<LocalMinimum>,
    /// Frequencies where `gamma_sym = gamma_anti` (mirror-symmetric models), ascending.
    pub crossings: Vec<f64>,
    /// The global optimum frequency (`None` when nothing in the range is feasible).
    pub optimum_omega: Option<f64>,
    /// `gamma` at the optimum.
    pub optimum_gamma: Option<f64>,
    /// The branch of the optimum.
    pub optimum_branch: Option<Branch>,
    /// Theorem-1 evaluations used (grid and refinement).
    pub evaluations: usize,
    /// Set when the surrogate search made the curve: its points are then the adaptive
    /// samples, not a uniform grid, and `crossings` are not located (empty).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surrogate: Option<SurrogateSummary>,
}

impl Curve {
    /// The curve of a finished search: the optimum is the best refined minimum (`minima`
    /// sorted best first).
    fn assemble(
        opts: &SearchOptions,
        points: Vec<CurvePoint>,
        minima: Vec<LocalMinimum>,
        crossings: Vec<f64>,
        evaluations: usize,
        surrogate: Option<SurrogateSummary>,
    ) -> Curve {
        let best = minima.iter().find(|m| m.refined).cloned();
        Curve {
            lo: opts.lo,
            hi: opts.hi,
            points,
            crossings,
            optimum_omega: best.as_ref().map(|m| m.omega),
            optimum_gamma: best.as_ref().map(|m| m.gamma),
            optimum_branch: best.as_ref().map(|m| m.branch),
            local_minima: minima,
            evaluations,
            surrogate,
        }
    }
}

/// How a search samples the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SearchStrategy {
    /// A log grid of [`SearchOptions::grid`] points, every grid minimum and crossing refined.
    Grid,
    /// A coarse grid and adaptive samples locate the minima; the competitive ones are
    /// refined exactly ([`super::surrogate`]). [`SearchOptions::grid`] is not used.
    Surrogate(SurrogateOptions),
}

/// What to search.
#[derive(Clone, Debug)]
pub struct SearchOptions {
    /// Lower end of the range, rad/s (> 0: `P(w)` is undefined at 0).
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Number of grid points.
    pub grid: usize,
    /// Relative tolerance in `w` of the refinement.
    pub rel_tol: f64,
    /// The cost criterion.
    pub cost: Cost,
    /// The branches to optimize over: `[Full]` for any model; `[Symmetric, Antisymmetric]`
    /// (or one of them) for a mirror-symmetric model.
    pub branches: Vec<Branch>,
    /// The eigenvalue method.
    pub method: Method,
    /// Set from another thread to stop the search: each frequency checks it before it is
    /// solved, and the search then fails with [`GaitError::Cancelled`] (an interactive
    /// caller's Ctrl-C).
    pub cancel: Option<Arc<AtomicBool>>,
    /// Start each Lanczos solve from the optimal inputs at a neighbouring frequency (see the
    /// module documentation); `false` starts every solve afresh (the plain grid search).
    pub continuation: bool,
    /// How the curve is sampled.
    pub strategy: SearchStrategy,
}

/// Default number of log-spaced grid points of a frequency search.
pub const DEFAULT_GRID: usize = 96;
/// Default relative tolerance of the refined minima (in frequency).
pub const DEFAULT_REL_TOL: f64 = 1e-6;
/// Two branches agree (a crossing is found) when their gammas differ by this fraction of the larger.
const BRANCHES_AGREE: f64 = 1e-12;

impl SearchOptions {
    /// Defaults: [`DEFAULT_GRID`] grid points, [`DEFAULT_REL_TOL`] relative, actuation effort, both branches for a
    /// mirror-symmetric model and the full problem otherwise.
    pub fn new(sys: &GaitSystem, lo: f64, hi: f64) -> SearchOptions {
        let branches =
            if sys.symmetry.is_some() { vec![Branch::Symmetric, Branch::Antisymmetric] } else { vec![Branch::Full] };
        SearchOptions {
            lo,
            hi,
            grid: DEFAULT_GRID,
            rel_tol: DEFAULT_REL_TOL,
            cost: Cost::effort(),
            branches,
            method: Method::Auto,
            cancel: None,
            continuation: true,
            strategy: SearchStrategy::Grid,
        }
    }

    /// [`GaitError::Cancelled`] once the cancel flag is set.
    fn check_cancel(&self) -> Result<(), GaitError> {
        match &self.cancel {
            Some(flag) if flag.load(Ordering::Relaxed) => Err(GaitError::Cancelled),
            _ => Ok(()),
        }
    }

    fn validate(&self) -> Result<(), GaitError> {
        if !(self.lo > 0.0 && self.hi > self.lo && self.hi.is_finite()) {
            return Err(GaitError::InvalidArgument(format!(
                "the search range must satisfy 0 < lo < hi, got {}..{}",
                self.lo, self.hi
            )));
        }
        if self.grid < 3 && self.strategy == SearchStrategy::Grid {
            return Err(GaitError::InvalidArgument(format!("the grid needs at least 3 points, got {}", self.grid)));
        }
        if !(self.rel_tol > 0.0 && self.rel_tol < 0.1) {
            return Err(GaitError::InvalidArgument(format!("bad tolerance {}", self.rel_tol)));
        }
        if self.branches.is_empty() {
            return Err(GaitError::InvalidArgument("no branch to search".into()));
        }
        if let SearchStrategy::Surrogate(o) = &self.strategy {
            o.validate().map_err(GaitError::InvalidArgument)?;
        }
        self.cost.validate().map_err(GaitError::InvalidArgument)
    }
}

/// `gamma` of each branch at `w` from one factorization of `A(w)`; `None` = infeasible.
/// A singular `A(w)` counts as infeasible for every branch.
pub fn gammas_at(
    sys: &GaitSystem,
    w: f64,
    cost: &Cost,
    branches: &[Branch],
    method: Method,
) -> Result<Vec<Option<f64>>, GaitError> {
    Ok(gammas_from(sys, w, cost, branches, method, &[])?.into_iter().map(|(g, _)| g).collect())
}

/// Optimal inputs of one branch at one frequency, the start of the next solve (empty when
/// infeasible).
type Start = Vec<c64>;

/// `(gamma, optimal inputs)` of each branch at one frequency.
type PointSolves = Vec<(Option<f64>, Start)>;

/// Contiguous runs the grid is cut into for the continuation (each starts afresh; runs go
/// to threads in parallel).
const CONTINUATION_RUNS: usize = 8;

/// Weight of the pseudo-random part of a continuation start, relative to the previous inputs.
const START_MIX: f64 = 1e-2;

/// The start of a Lanczos solve from the inputs `z` of a neighbouring frequency: `z/|z|`
/// plus [`START_MIX`] of a fixed pseudo-random unit vector, so that the start has a part in
/// every direction (the top eigenvector may change between frequencies). Empty when `z` is.
fn continuation_start(z: &[c64]) -> Start {
    let nz = cnorm(z);
    if !(nz > 0.0 && nz.is_finite()) {
        return Vec::new();
    }
    let r = pseudo_random_vector(z.len(), 0xc0_47_1e);
    let nr = cnorm(&r);
    z.iter().zip(&r).map(|(a, b)| a / nz + b * (START_MIX / nr)).collect()
}

/// `gamma` of each branch at `w` and the optimal inputs (empty when infeasible), each
/// Lanczos solve started from `starts[k]` when given (see [`continuation_start`]).
pub fn gammas_from(
    sys: &GaitSystem,
    w: f64,
    cost: &Cost,
    branches: &[Branch],
    method: Method,
    starts: &[Start],
) -> Result<PointSolves, GaitError> {
    let mut fac = match Factored::new(sys, w) {
        Ok(f) => f,
        Err(GaitError::SingularDynamics(_)) => return Ok(vec![(None, Vec::new()); branches.len()]),
        Err(e) => return Err(e),
    };
    branches
        .iter()
        .enumerate()
        .map(|(k, &b)| {
            let start = starts.get(k).filter(|s| !s.is_empty()).map(|s| continuation_start(s));
            let p = solve_factored_from(sys, &mut fac, cost, b, method, start.as_deref())?;
            Ok((p.gamma, p.z))
        })
        .collect()
}

/// `n` log-spaced frequencies from `lo` to `hi`, both ends exactly as given (`exp(ln lo)`
/// can miss `lo` by an ulp, which put a search's first point below its range).
pub fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (lo.ln(), hi.ln());
    let at = |i: usize| match i {
        0 => lo,
        _ if i + 1 == n => hi,
        _ => (a + (b - a) * i as f64 / (n - 1) as f64).exp(),
    };
    (0..n).map(at).collect()
}

fn put(point: &mut CurvePoint, branch: Branch, g: Option<f64>) {
    match branch {
        Branch::Full => point.gamma = g,
        Branch::Symmetric => point.gamma_sym = g,
        Branch::Antisymmetric => point.gamma_anti = g,
    }
}

fn get(point: &CurvePoint, branch: Branch) -> Option<f64> {
    match branch {
        Branch::Full => point.gamma,
        Branch::Symmetric => point.gamma_sym,
        Branch::Antisymmetric => point.gamma_anti,
    }
}

/// Every branch at every frequency of `ws` (ascending), in a fixed number of contiguous runs
/// evaluated in parallel (not one per thread, so that the values do not depend on the
/// machine); with continuation each solve starts from the previous frequency's inputs.
/// `tick(done)` is called as points complete, `done` counting from `done`'s value. A point
/// keeps its inputs (the start of a later solve) only where a later solve may start
/// (see [`start_needed`]), unless `keep_all_starts`.
fn evaluate_runs(
    sys: &GaitSystem,
    opts: &SearchOptions,
    ws: &[f64],
    (done, tick): (&std::sync::atomic::AtomicUsize, &(dyn Fn(usize) + Sync)),
    keep_all_starts: bool,
) -> Result<Vec<PointSolves>, GaitError> {
    let run = if opts.continuation { ws.len().div_ceil(CONTINUATION_RUNS) } else { 1 };
    Ok(ws
        .par_chunks(run)
        .map(|ws| -> Result<Vec<PointSolves>, GaitError> {
            let mut starts: Vec<Start> = Vec::new();
            let mut out: Vec<PointSolves> = Vec::with_capacity(ws.len());
            for &w in ws {
                opts.check_cancel()?;
                let mut r = gammas_from(sys, w, &opts.cost, &opts.branches, opts.method, &starts)?;
                if opts.continuation {
                    starts = r.iter().map(|(_, z)| z.clone()).collect();
                } else {
                    // nothing starts from a grid point's inputs: keep only gamma
                    r.iter_mut().for_each(|(_, z)| *z = Vec::new());
                }
                out.push(r);
                // the inputs of a point two back are dropped unless a refinement or a
                // crossing may start there (a grid of 10^6 points would hold gigabytes)
                if opts.continuation && !keep_all_starts && out.len() >= 5 {
                    let j = out.len() - 3;
                    if !start_needed(&out, j, &opts.branches) {
                        out[j].iter_mut().for_each(|(_, z)| *z = Vec::new());
                    }
                }
                tick(done.fetch_add(1, Ordering::Relaxed) + 1);
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect())
}

/// Whether the inputs of point `j` of a run (with two evaluated points on each side) may
/// start a later solve: a refinement of a grid minimum at `j - 1`, `j` or `j + 1` (its
/// nearest grid point is one of the three), or a crossing bracketed by `j` and `j + 1`. The
/// minimum test is [`refine_grid_minima`]'s; points at a run's ends keep their inputs.
fn start_needed(run: &[PointSolves], j: usize, branches: &[Branch]) -> bool {
    let f = |i: usize, k: usize| run[i][k].0.unwrap_or(f64::INFINITY);
    let is_min = |i: usize, k: usize| f(i, k).is_finite() && f(i, k) < f(i - 1, k) && f(i, k) <= f(i + 1, k);
    let minimum_near = (0..branches.len()).any(|k| is_min(j - 1, k) || is_min(j, k) || is_min(j + 1, k));
    let (sym, anti) = (
        branches.iter().position(|b| *b == Branch::Symmetric),
        branches.iter().position(|b| *b == Branch::Antisymmetric),
    );
    let crossing = match (sym, anti) {
        (Some(s), Some(a)) => match (run[j][s].0, run[j][a].0, run[j + 1][s].0, run[j + 1][a].0) {
            (Some(s0), Some(a0), Some(s1), Some(a1)) => (s0 - a0) * (s1 - a1) < 0.0,
            _ => false,
        },
        _ => false,
    };
    minimum_near || crossing
}

/// A local minimum at `omega` (`refined`: by exact evaluations, else a surrogate's best
/// sample), marked when it sits at an end of the range.
fn minimum(opts: &SearchOptions, branch: Branch, omega: f64, gamma: f64, refined: bool) -> LocalMinimum {
    let at_boundary =
        (omega / opts.lo - 1.0).abs() <= 2.0 * opts.rel_tol || (omega / opts.hi - 1.0).abs() <= 2.0 * opts.rel_tol;
    LocalMinimum { branch, omega, gamma, at_boundary, refined }
}

/// The index of the frequency of `ws` nearest to `w` in `ln w`.
fn nearest(ws: &[f64], w: f64) -> usize {
    ws.iter()
        .enumerate()
        .min_by(|a, b| (a.1.ln() - w.ln()).abs().total_cmp(&(b.1.ln() - w.ln()).abs()))
        .map_or(0, |(i, _)| i)
}

/// Evaluates the curve on the log grid and refines its minima. `progress(done, total)` is
/// called as grid points complete (from worker threads).
pub fn search_curve(
    sys: &GaitSystem,
    opts: &SearchOptions,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Curve, GaitError> {
    opts.validate()?;
    for &b in &opts.branches {
        if b != Branch::Full {
            sys.require_symmetry()?;
        }
    }
    if let SearchStrategy::Surrogate(o) = opts.strategy {
        return search_surrogate(sys, opts, &o, progress);
    }
    let grid = log_grid(opts.lo, opts.hi, opts.grid);
    let total = grid.len();
    let tick = |k: usize| {
        if let Some(p) = progress {
            p(k, total)
        }
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let evaluated = evaluate_runs(sys, opts, &grid, (&done, &tick), false)?;
    let values: Vec<Vec<Option<f64>>> = evaluated.iter().map(|r| r.iter().map(|(g, _)| *g).collect()).collect();
    // the grid inputs of branch k nearest to w, the start of a refinement solve there
    let nearest_start = |k: usize, w: f64| -> Vec<Start> {
        if !opts.continuation {
            return Vec::new();
        }
        vec![evaluated[nearest(&grid, w)][k].1.clone()]
    };
    let mut points: Vec<CurvePoint> =
        grid.iter().map(|&omega| CurvePoint { omega, gamma: None, gamma_sym: None, gamma_anti: None }).collect();
    for (p, vals) in points.iter_mut().zip(&values) {
        for (&b, &g) in opts.branches.iter().zip(vals) {
            put(p, b, g);
        }
    }
    let mut evaluations = grid.len() * opts.branches.len();
    let tol_ln = opts.rel_tol.ln_1p();
    // refine every grid minimum of every branch
    let mut minima: Vec<LocalMinimum> = Vec::new();
    for (k, &b) in opts.branches.iter().enumerate() {
        let f: Vec<f64> = points.iter().map(|p| get(p, b).unwrap_or(f64::INFINITY)).collect();
        let objective = |w: f64| -> Result<f64, GaitError> {
            opts.check_cancel()?;
            let r = gammas_from(sys, w, &opts.cost, &[b], opts.method, &nearest_start(k, w))?;
            Ok(r[0].0.unwrap_or(f64::INFINITY))
        };
        let (found, used) = refine_grid_minima(&grid, &f, opts.rel_tol, &objective)?;
        evaluations += used;
        for (omega, gamma) in found {
            minima.push(minimum(opts, b, omega, gamma, true));
        }
    }
    minima.sort_by(|a, b| a.gamma.total_cmp(&b.gamma));
    // crossings of the two branches: every sign change of gamma_sym - gamma_anti on the grid,
    // refined in parallel
    let mut crossings = Vec::new();
    if opts.branches.contains(&Branch::Symmetric) && opts.branches.contains(&Branch::Antisymmetric) {
        let d = |p: &CurvePoint| match (p.gamma_sym, p.gamma_anti) {
            (Some(s), Some(a)) => Some(s - a),
            _ => None,
        };
        let mut brackets = Vec::new();
        for k in 0..points.len() - 1 {
            if let (Some(d0), Some(d1)) = (d(&points[k]), d(&points[k + 1])) {
                if d0 == 0.0 {
                    crossings.push(points[k].omega);
                } else if d0 * d1 < 0.0 {
                    brackets.push((k, points[k].omega.ln(), d0, points[k + 1].omega.ln(), d1));
                }
            }
        }
        let found: Vec<Result<(Option<f64>, usize), GaitError>> = brackets
            .par_iter()
            .map(|&(k, a, da, b, db)| {
                // the inputs of both branches at the bracket's left grid point
                let starts: Vec<Start> = if opts.continuation {
                    [Branch::Symmetric, Branch::Antisymmetric]
                        .iter()
                        .map(|b| {
                            let i = opts.branches.iter().position(|x| x == b);
                            i.map_or_else(Vec::new, |i| evaluated[k][i].1.clone())
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                crossing(sys, opts, a, da, b, db, tol_ln, &starts)
            })
            .collect();
        // a zero difference at the last grid point (the loop above tests the others)
        if points.last().and_then(d) == Some(0.0) {
            crossings.push(points[points.len() - 1].omega);
        }
        for r in found {
            let (c, used) = r?;
            evaluations += used;
            crossings.extend(c);
        }
        crossings.sort_by(f64::total_cmp);
    }
    Ok(Curve::assemble(opts, points, minima, crossings, evaluations, None))
}
