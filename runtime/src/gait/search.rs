//! The global search of `gamma(w)` over a frequency range: a coarse logarithmic
//! grid evaluated in parallel (rayon), every local minimum of the grid bracketed and refined
//! by Brent's method in `ln w` to `1e-6` relative in `w`; the branch crossings of a
//! mirror-symmetric model located by bisection to the same tolerance.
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
use super::surrogate::{locate, SurrogateOptions};
use super::system::{GaitError, GaitSystem};
use super::theorem1::{solve_factored_from, Branch, Factored, Method};
use faer::c64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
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

/// `n` log-spaced frequencies from `lo` to `hi` (both ends included, `hi` exactly).
pub fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (lo.ln(), hi.ln());
    (0..n).map(|i| if i + 1 == n { hi } else { (a + (b - a) * i as f64 / (n - 1) as f64).exp() }).collect()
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
/// `tick(done)` is called as points complete, `done` counting from `done`'s value.
fn evaluate_runs(
    sys: &GaitSystem,
    opts: &SearchOptions,
    ws: &[f64],
    done: &std::sync::atomic::AtomicUsize,
    tick: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PointSolves>, GaitError> {
    let run = if opts.continuation { ws.len().div_ceil(CONTINUATION_RUNS) } else { 1 };
    Ok(ws
        .par_chunks(run)
        .map(|ws| -> Result<Vec<PointSolves>, GaitError> {
            let mut starts: Vec<Start> = Vec::new();
            let mut out = Vec::with_capacity(ws.len());
            for &w in ws {
                opts.check_cancel()?;
                let r = gammas_from(sys, w, &opts.cost, &opts.branches, opts.method, &starts)?;
                if opts.continuation {
                    starts = r.iter().map(|(_, z)| z.clone()).collect();
                }
                out.push(r);
                tick(done.fetch_add(1, Ordering::Relaxed) + 1);
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect())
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

/// The surrogate search: [`locate`] samples the curve (the coarse grid in continuation runs,
/// each later sample started from its nearest sample's inputs), then the competitive minima
/// are refined by Brent's method with exact evaluations, bracketed by their neighbouring samples.
fn search_surrogate(
    sys: &GaitSystem,
    opts: &SearchOptions,
    o: &SurrogateOptions,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Curve, GaitError> {
    let (a, b) = (opts.lo.ln(), opts.hi.ln());
    let mut store: Vec<(f64, PointSolves)> = Vec::new();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let located = {
        let mut eval = |xs: &[f64]| -> Result<Vec<Vec<f64>>, GaitError> {
            // the range's ends exactly
            let ws: Vec<f64> = xs
                .iter()
                .map(|&x| {
                    if x == b {
                        opts.hi
                    } else if x == a {
                        opts.lo
                    } else {
                        x.exp()
                    }
                })
                .collect();
            let total = store.len() + ws.len();
            let tick = |k: usize| {
                if let Some(p) = progress {
                    p(k, total)
                }
            };
            let solved = if store.is_empty() || !opts.continuation {
                evaluate_runs(sys, opts, &ws, &done, &tick)?
            } else {
                let known: Vec<f64> = store.iter().map(|s| s.0).collect();
                ws.par_iter()
                    .map(|&w| {
                        opts.check_cancel()?;
                        let starts: Vec<Start> = store[nearest(&known, w)].1.iter().map(|(_, z)| z.clone()).collect();
                        let r = gammas_from(sys, w, &opts.cost, &opts.branches, opts.method, &starts)?;
                        tick(done.fetch_add(1, Ordering::Relaxed) + 1);
                        Ok(r)
                    })
                    .collect::<Result<Vec<_>, GaitError>>()?
            };
            let values = solved.iter().map(|r| r.iter().map(|(g, _)| g.unwrap_or(f64::INFINITY)).collect()).collect();
            store.extend(ws.into_iter().zip(solved));
            Ok(values)
        };
        locate(a, b, opts.branches.len(), o, &mut eval)?
    };
    store.sort_by(|p, q| p.0.total_cmp(&q.0));
    let ws: Vec<f64> = store.iter().map(|s| s.0).collect();
    let mut points: Vec<CurvePoint> =
        ws.iter().map(|&omega| CurvePoint { omega, gamma: None, gamma_sym: None, gamma_anti: None }).collect();
    for (p, (_, solves)) in points.iter_mut().zip(&store) {
        for (&br, (g, _)) in opts.branches.iter().zip(solves) {
            put(p, br, *g);
        }
    }
    let mut evaluations = ws.len() * opts.branches.len();
    let mut minima: Vec<LocalMinimum> = Vec::new();
    for (k, &br) in opts.branches.iter().enumerate() {
        // the exact values (the locator's are exp(ln gamma), off by an ulp)
        let f: Vec<f64> = store.iter().map(|(_, solves)| solves[k].0.unwrap_or(f64::INFINITY)).collect();
        let mine = located.candidates.iter().filter(|c| c.branch == k);
        let refine: Vec<usize> = mine.clone().filter(|c| c.competitive).map(|c| c.index).collect();
        for c in mine.filter(|c| !c.competitive) {
            minima.push(minimum(opts, br, ws[c.index], f[c.index], false));
        }
        let objective = |w: f64| -> Result<f64, GaitError> {
            opts.check_cancel()?;
            let start = if opts.continuation { vec![store[nearest(&ws, w)].1[k].1.clone()] } else { Vec::new() };
            let r = gammas_from(sys, w, &opts.cost, &[br], opts.method, &start)?;
            Ok(r[0].0.unwrap_or(f64::INFINITY))
        };
        let (found, used) = refine_minima_at(&ws, &f, &refine, opts.rel_tol, &objective)?;
        evaluations += used;
        for (omega, gamma) in found {
            minima.push(minimum(opts, br, omega, gamma, true));
        }
    }
    minima.sort_by(|p, q| p.gamma.total_cmp(&q.gamma));
    // crossings are not located: between sparse samples across a cusp an interpolated
    // crossing can be off by a tenth of its frequency, and refining them would cost more
    // than the search
    let crossings = Vec::new();
    let summary = SurrogateSummary {
        options: *o,
        samples: ws.len(),
        rounds: located.rounds,
        capped: located.capped,
        refined: minima.iter().filter(|m| m.refined).count(),
        estimated: minima.iter().filter(|m| !m.refined).count(),
    };
    Ok(Curve::assemble(opts, points, minima, crossings, evaluations, Some(summary)))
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
    let evaluated = evaluate_runs(sys, opts, &grid, &done, &tick)?;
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
        let found: Vec<Result<(f64, usize), GaitError>> = brackets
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
        for r in found {
            let (c, used) = r?;
            evaluations += used;
            crossings.push(c);
        }
        crossings.sort_by(f64::total_cmp);
    }
    Ok(Curve::assemble(opts, points, minima, crossings, evaluations, None))
}

/// The root of `gamma_sym - gamma_anti` between `ln w = a` and `b` (values `fa`, `fb` of
/// opposite signs) by Brent's method (bisection, secant and inverse quadratic steps) to `tol`
/// in `ln w`, or until the branches agree to [`BRANCHES_AGREE`] relative. Returns the crossing frequency
/// and the number of branch evaluations used.
#[allow(clippy::too_many_arguments)]
fn crossing(
    sys: &GaitSystem,
    opts: &SearchOptions,
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    tol: f64,
    starts: &[Start],
) -> Result<(f64, usize), GaitError> {
    let mut used = 0;
    let mut f = |x: f64| -> Result<Option<(f64, f64)>, GaitError> {
        used += 2;
        opts.check_cancel()?;
        let g =
            gammas_from(sys, x.exp(), &opts.cost, &[Branch::Symmetric, Branch::Antisymmetric], opts.method, starts)?;
        let g: Vec<Option<f64>> = g.into_iter().map(|(v, _)| v).collect();
        Ok(match (g[0], g[1]) {
            (Some(s), Some(an)) => Some((s - an, s.max(an))),
            _ => None,
        })
    };
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..100 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        match f(b)? {
            Some((v, scale)) => {
                fb = v;
                if v.abs() <= BRANCHES_AGREE * scale {
                    break;
                }
            }
            // a branch became infeasible inside the bracket: no clean crossing to refine
            None => break,
        }
    }
    Ok((b.exp(), used))
}

/// Every local minimum of a curve sampled at the ascending `grid` with values `f_grid`
/// (`+inf` where infeasible), bracketed by its grid neighbours and refined by Brent's method
/// in `ln w` to `rel_tol` relative in `w`, the brackets in parallel. `f` evaluates the curve.
/// Returns the `(w, f(w))` of the refined minima (grid order) and the evaluations used.
pub fn refine_grid_minima(
    grid: &[f64],
    f_grid: &[f64],
    rel_tol: f64,
    f: &(dyn Fn(f64) -> Result<f64, GaitError> + Sync),
) -> Result<(Vec<(f64, f64)>, usize), GaitError> {
    let n = f_grid.len();
    // a grid minimum: not above either neighbour; of a flat run only its first point
    let brackets: Vec<usize> = (0..n)
        .filter(|&i| {
            f_grid[i].is_finite() && (i == 0 || f_grid[i] < f_grid[i - 1]) && (i + 1 == n || f_grid[i] <= f_grid[i + 1])
        })
        .collect();
    refine_minima_at(grid, f_grid, &brackets, rel_tol, f)
}

/// The minima at the grid points `brackets` (each not above its neighbours), bracketed by
/// their neighbours and refined as in [`refine_grid_minima`].
pub fn refine_minima_at(
    grid: &[f64],
    f_grid: &[f64],
    brackets: &[usize],
    rel_tol: f64,
    f: &(dyn Fn(f64) -> Result<f64, GaitError> + Sync),
) -> Result<(Vec<(f64, f64)>, usize), GaitError> {
    let n = f_grid.len();
    let tol_ln = rel_tol.ln_1p();
    let refined: Vec<Result<(f64, f64, usize), GaitError>> = brackets
        .par_iter()
        .map(|&i| {
            let a = grid[i.saturating_sub(1)].ln();
            let c = grid[(i + 1).min(n - 1)].ln();
            let mut count = 0usize;
            let mut err = None;
            let mut obj = |x: f64| -> f64 {
                count += 1;
                match f(x.exp()) {
                    Ok(v) => v,
                    Err(e) => {
                        err = Some(e);
                        f64::INFINITY
                    }
                }
            };
            let (x, fx) = brent_min(&mut obj, a, grid[i].ln(), f_grid[i], c, tol_ln);
            match err {
                Some(e) => Err(e),
                None => Ok((x.exp(), fx, count)),
            }
        })
        .collect();
    let mut out = Vec::with_capacity(refined.len());
    let mut used = 0;
    for r in refined {
        let (w, v, c) = r?;
        used += c;
        out.push((w, v));
    }
    Ok((out, used))
}

/// Brent's minimization (golden section with parabolic steps) of `f` on `[a, c]` starting
/// from `b` with `f(b) = fb`; stops when the bracket is within `tol` (absolute, in the
/// variable). Infinite values (infeasible points) force golden-section steps.
pub fn brent_min(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, fb: f64, c: f64, tol: f64) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105;
    let (mut lo, mut hi) = if a < c { (a, c) } else { (c, a) };
    let (mut x, mut w, mut v) = (b, b, b);
    let (mut fx, mut fw, mut fv) = (fb, fb, fb);
    let mut d: f64 = 0.0;
    let mut e: f64 = 0.0;
    for _ in 0..200 {
        let xm = 0.5 * (lo + hi);
        let tol1 = 0.5 * tol;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 && fx.is_finite() && fw.is_finite() && fv.is_finite() {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            e = d;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (lo - x) && p < q * (hi - x) {
                d = p / q;
                let u = x + d;
                if u - lo < tol2 || hi - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { lo - x } else { hi - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                lo = x;
            } else {
                hi = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    (x, fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_refinement_finds_every_minimum_of_a_known_curve() {
        // two dips (at w = 0.7 and w = 13), an infeasible band between 2 and 3, and a
        // decreasing end at the upper boundary 50
        let curve = |w: f64| -> f64 {
            if (2.0..3.0).contains(&w) {
                return f64::INFINITY;
            }
            let x = w.ln();
            let dip = |c: f64, depth: f64, width: f64| depth * (-((x - c.ln()) / width).powi(2)).exp();
            1.0 - dip(0.7, 0.5, 0.3) - dip(13.0, 0.8, 0.2) - 0.3 * (w / 50.0).powi(4)
        };
        let grid = log_grid(0.2, 50.0, 40);
        let values: Vec<f64> = grid.iter().map(|&w| curve(w)).collect();
        let (found, used) = refine_grid_minima(&grid, &values, 1e-6, &|w| Ok(curve(w))).expect("refines");
        assert!(used > 0);
        let ws: Vec<f64> = found.iter().map(|m| m.0).collect();
        assert_eq!(ws.len(), 3, "{ws:?}");
        // the dips are shifted a little by the other terms: compare with a fine scan
        for &w in &ws[..2] {
            let fine = (0..20001)
                .map(|k| w * (1.0 + 0.05 * (k as f64 / 10000.0 - 1.0)))
                .min_by(|a, b| curve(*a).total_cmp(&curve(*b)))
                .expect("scan");
            assert!((w / fine - 1.0).abs() < 1e-5, "{w} vs scan {fine}");
        }
        assert!((ws[0] / 0.7 - 1.0).abs() < 0.02 && (ws[1] / 13.0 - 1.0).abs() < 0.02);
        assert!((ws[2] / 50.0 - 1.0).abs() < 1e-6, "boundary minimum at {}", ws[2]);
        let best = found.iter().min_by(|a, b| a.1.total_cmp(&b.1)).expect("some");
        assert!((best.0 / 13.0 - 1.0).abs() < 0.02, "global minimum is the deeper dip");
    }

    #[test]
    fn brent_finds_known_minima() {
        // smooth, asymmetric: minimum of (x - 0.3)^2 + 0.1 (x - 0.3)^3 near 0.3
        let mut f = |x: f64| (x - 0.3).powi(2) + 0.1 * (x - 0.3).powi(3);
        let f0 = f(0.0);
        let (x, _) = brent_min(&mut f, -1.0, 0.0, f0, 1.0, 1e-9);
        assert!((x - 0.3).abs() < 1e-7, "{x}");
        // minimum at the boundary of the bracket
        let mut g = |x: f64| x;
        let (x, _) = brent_min(&mut g, 0.0, 0.1, 0.1, 1.0, 1e-9);
        assert!(x < 1e-8, "{x}");
        // infeasible (infinite) region inside the bracket
        let mut h = |x: f64| if x > 0.6 { f64::INFINITY } else { (x - 0.5).abs().powf(1.5) };
        let h0 = h(0.2);
        let (x, _) = brent_min(&mut h, 0.0, 0.2, h0, 1.0, 1e-9);
        assert!((x - 0.5).abs() < 1e-6, "{x}");
    }
}
