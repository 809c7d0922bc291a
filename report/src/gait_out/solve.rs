//! The optimal gait of Theorem 1 at one frequency or searched over a range, with the branch
//! choice and the infeasibility message shared by `wingc gait optimal` and `wingc reproduce`
//! (docs/solver.md, docs/model.md#the-optimal-gait-theorem-1).

use crate::error::ReportError;
use crate::output::format_f64;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use wing_runtime::gait::{
    basic_gait, basic_result, optimal_gait, optimal_search, BasicGait, BranchChoice, Cost, GaitResult, GaitSystem,
    Method, SearchOptions, SearchStrategy, SurrogateOptions,
};
use wing_runtime::schedule::solve::SPEED_CHECK_TOL;

/// Log-spaced grid points of a frequency search unless the caller asks for another number
/// (the solver's own default, see `wing_runtime::gait::search::DEFAULT_GRID`).
pub const DEFAULT_SEARCH_GRID: usize = wing_runtime::gait::search::DEFAULT_GRID;

/// The fewest grid points a search accepts (a local minimum needs two neighbours).
pub const MIN_SEARCH_GRID: usize = 3;
/// The most grid points a search accepts: each is a Theorem-1 evaluation, so a million is
/// already hours on the paper's model; far larger counts would not fit in memory.
pub const MAX_SEARCH_GRID: usize = 1_000_000;

/// Where to solve Theorem 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// One frequency, rad/s.
    At(f64),
    /// The global optimum over `[lo, hi]`, rad/s.
    Search((f64, f64)),
}

/// How the optimal gait is solved: the cost, the inputs optimized over, the search grid.
#[derive(Clone, Copy, Debug)]
pub struct SolveOptions {
    /// The cost criterion.
    pub cost: Cost,
    /// The inputs optimized over.
    pub choice: BranchChoice,
    /// Grid points of a search (at least [`MIN_SEARCH_GRID`]).
    pub grid: usize,
    /// Search with the surrogate instead of the grid (`grid` is then unused): the same
    /// optimum from far fewer evaluations, the curve sampled adaptively (docs/scale.md).
    pub surrogate: Option<SurrogateOptions>,
    /// Draw a progress bar on stderr during a search.
    pub show_bar: bool,
}

impl SolveOptions {
    /// Actuation effort, both branches, the default grid, no progress bar.
    pub fn effort() -> Self {
        SolveOptions {
            cost: Cost::effort(),
            choice: BranchChoice::Both,
            grid: DEFAULT_SEARCH_GRID,
            surrogate: None,
            show_bar: false,
        }
    }
}

/// A progress bar over the grid of a search, drawn on stderr or hidden.
fn search_bar(grid: usize, (lo, hi): (f64, f64), show: bool) -> ProgressBar {
    let target = if show { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() };
    let bar = ProgressBar::with_draw_target(Some(grid as u64), target);
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} frequencies ({elapsed})") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(format!("gamma(w) on [{lo}, {hi}] rad/s"));
    bar
}

/// Solves Theorem 1 at `target`. No feasible gait (nothing reaches v_y) is an error naming
/// the frequency or the range.
pub fn solve_optimal(sys: &GaitSystem, target: Target, opts: &SolveOptions) -> Result<GaitResult, ReportError> {
    solve_optimal_cancellable(sys, target, opts, None)
}

/// [`solve_optimal`] that a search stops early, with [`wing_runtime::gait::GaitError::Cancelled`]
/// as a failure, once `cancel` is set (from another thread: the Python package's Ctrl-C).
pub fn solve_optimal_cancellable(
    sys: &GaitSystem,
    target: Target,
    opts: &SolveOptions,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<GaitResult, ReportError> {
    // only a search uses the grid: at one frequency it is not looked at
    let searching = matches!(target, Target::Search(_));
    if searching && !(MIN_SEARCH_GRID..=MAX_SEARCH_GRID).contains(&opts.grid) {
        return Err(ReportError::Invalid(format!(
            "--grid needs {MIN_SEARCH_GRID} to {MAX_SEARCH_GRID} points, got {}",
            opts.grid
        )));
    }
    let result = match target {
        Target::At(w) => optimal_gait(sys, w, &opts.cost, opts.choice, Method::Auto)?,
        Target::Search(range) => {
            let mut search = SearchOptions::new(sys, range.0, range.1);
            search.grid = opts.grid;
            search.cost = opts.cost;
            search.branches = opts.choice.branches(sys)?;
            search.cancel = cancel;
            if let Some(o) = opts.surrogate {
                search.strategy = SearchStrategy::Surrogate(o);
            }
            let bar = search_bar(opts.grid, range, opts.show_bar);
            // a surrogate search learns its total as it samples
            let tick = |done: usize, total: usize| {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            };
            let r = optimal_search(sys, &search, Some(&tick));
            bar.finish_and_clear();
            r?
        }
    };
    if result.gamma.is_none() {
        let where_ = match target {
            Target::At(w) => format!("at w = {w} rad/s"),
            Target::Search((lo, hi)) => format!("at any frequency of [{lo}, {hi}] rad/s"),
        };
        return Err(ReportError::Failed(format!(
            "infeasible: no gait of {} reaches v_y = {} m/s {where_} (lambda_max(Y, X) <= 0 for the {} inputs)",
            sys.name,
            format_f64(sys.v_y),
            result.branch
        )));
    }
    // the solver's own check on the model it solved: a gait that does not swim at v_y comes
    // from a numerically singular A(w) (w near 0, where K + v_y Lambda is singular)
    let off = |speed: f64| {
        let e = (speed / sys.v_y - 1.0).abs();
        e.is_nan() || e > SPEED_CHECK_TOL
    };
    if let Some(c) = result.checks.as_ref().filter(|c| off(c.speed)) {
        return Err(ReportError::Failed(format!(
            "no usable gait of {} at w = {} rad/s: the solved gait swims at {:.6e} m/s in the averaged \
             equation (10), not at v_y = {} m/s, because A(w) is numerically singular there; choose another \
             frequency",
            sys.name,
            format_f64(result.omega),
            c.speed,
            format_f64(sys.v_y)
        )));
    }
    Ok(result)
}

/// The basic gait (8), scaled to swim at v_y at `omega` when one is given (the unit shape,
/// largest entry 1, otherwise). A frequency at which no amplitude reaches v_y is an error
/// naming the lowest frequency that works.
pub fn solve_basic(sys: &GaitSystem, omega: Option<f64>) -> Result<GaitResult, ReportError> {
    scaled_basic(sys, &basic_gait(sys)?, omega)
}

/// The result of a basic gait (of the full model, or lifted from a reduced one) scaled to
/// swim at v_y at `omega` when one is given; the error of [`solve_basic`] where no
/// amplitude reaches v_y.
pub fn scaled_basic(sys: &GaitSystem, basic: &BasicGait, omega: Option<f64>) -> Result<GaitResult, ReportError> {
    if let Some(w) = omega.filter(|&w| basic.scale_at(sys, w).is_none()) {
        return Err(ReportError::Failed(format!(
            "no amplitude of the basic gait of {} reaches v_y = {} m/s at w = {w} rad/s: \
             th_o^H (S(w) - v_y Q_y) th_o <= 0 at and below w = {:.6} rad/s",
            sys.name,
            format_f64(sys.v_y),
            basic.min_omega
        )));
    }
    let result = basic_result(sys, basic, omega);
    // the solver's own checks, as for the optimal gait: a shape whose eigen-residual is not
    // a number, or a scaled gait that does not swim at v_y, comes from numbers past what
    // double precision resolves (a frequency of 1e308, a drag of 1e290)
    if let Some(c) = result.basic.as_ref() {
        let speed = c.speed.unwrap_or(f64::NAN);
        let e = (speed / sys.v_y - 1.0).abs();
        let off = omega.is_some() && (e.is_nan() || e > SPEED_CHECK_TOL);
        if off || !c.eigen_residual.is_finite() {
            return Err(ReportError::Failed(format!(
                "no usable basic gait of {}{}: {}; the model's numbers or the frequency are past what double \
                 precision resolves",
                sys.name,
                omega.map(|w| format!(" at w = {} rad/s", format_f64(w))).unwrap_or_default(),
                if off {
                    format!("the scaled gait swims at {speed:.6e} m/s, not at v_y = {} m/s", format_f64(sys.v_y))
                } else {
                    format!("the shape's eigen-residual is {}", c.eigen_residual)
                }
            )));
        }
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system() -> GaitSystem {
        let name = "high_aspect_single";
        let params = wing_models::default_params(name).expect("compiled-in model");
        let model = wing_models::bilinear_at(name, &params).expect("parameters").expect("model");
        GaitSystem::new(&model).expect("gait system")
    }

    #[test]
    fn a_basic_gait_that_fails_its_own_speed_check_is_refused() {
        let sys = system();
        assert!(solve_basic(&sys, Some(20.0)).is_ok());
        // S(w) overflows: the scale comes out 0 and the speed NaN, which used to pass
        let r = solve_basic(&sys, Some(1e308));
        assert!(matches!(&r, Err(ReportError::Failed(m)) if m.contains("not at v_y")), "{r:?}");
    }

    #[test]
    fn a_grid_too_small_is_an_invalid_request() {
        let opts = SolveOptions { grid: MIN_SEARCH_GRID - 1, ..SolveOptions::effort() };
        let r = solve_optimal(&system(), Target::Search((1.0, 2.0)), &opts);
        assert!(matches!(r, Err(ReportError::Invalid(_))), "{r:?}");
    }
}
