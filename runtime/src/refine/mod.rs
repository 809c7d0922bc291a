//! Nonlinear gait refinement (docs/refinement.md, docs/model.md#beyond-the-paper): the gait
//! of least effort `mean(u^T u)` whose periodic steady state of the nonlinear equations (6)
//! swims at `v_y`.
//!
//! - [`space`]: the reduced parameter space (the start input, the next generalized
//!   eigenvectors of the Theorem-1 problem, optional higher harmonics);
//! - [`orbit`]: warm-started periodic states of parameter points and the gradient of their
//!   speed by the implicit function theorem on the period map;
//! - [`sqp`]: the feasible-path SQP with a damped BFGS Hessian, and the restoration onto
//!   the constraint by scaling (which is also the amplitude-only baseline);
//! - [`fastest`]: the fastest gait when the target is out of reach.
//!
//! The constraint is on the speed `|mean velocity|`: a free body's orientation is neutral
//! (docs/model.md#choices-and-departures), so the direction of the mean velocity belongs to
//! the member of the rotated family the shooting lands on, its length does not. On a
//! mirror-symmetric model the directions are of the start gait's branch, so a symmetric
//! gait has no side velocity or yaw rate by symmetry; the mean velocity vector is reported.

pub mod fastest;
pub mod orbit;
pub mod space;
pub mod sqp;

pub use orbit::{Evaluator, Point};
pub use space::{BasisSpec, ParamSpace};
pub use sqp::SqpOptions;

use crate::bilinear::BilinearModel;
use crate::gait::{Branch, GaitError, GaitSystem};
use crate::periodic::{Harmonic, PeriodicError, PeriodicOptions, PeriodicState};
use crate::simulate::ModelKind;
use fastest::Ring;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use sqp::{Feasible, Restored, Speed};
use std::time::Instant;

/// Why a refinement could not be made at all (a target out of reach is a result, not this).
#[derive(Clone, Debug, PartialEq)]
pub enum RefineError {
    /// Bad input.
    Invalid(String),
    /// The Theorem-1 side (factorization, eigenproblem).
    Gait(GaitError),
    /// A periodic state that was needed does not exist or was not found.
    Periodic(PeriodicError),
    /// The periodic state is unstable (largest Floquet multiplier modulus above 1).
    Unstable {
        /// The largest Floquet multiplier modulus.
        floquet_max: f64,
        /// Its speed, m/s.
        speed: f64,
    },
}

impl std::fmt::Display for RefineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RefineError::Invalid(s) => write!(f, "refinement: {s}"),
            RefineError::Gait(e) => write!(f, "refinement: {e}"),
            RefineError::Periodic(e) => write!(f, "refinement: {e}"),
            RefineError::Unstable { floquet_max, speed } => write!(
                f,
                "refinement: the periodic state (speed {speed:.6} m/s) is unstable: its largest Floquet multiplier \
                 has modulus {floquet_max:.4} > 1, so a robot started from rest would not settle on it"
            ),
        }
    }
}

impl std::error::Error for RefineError {}

/// Settings of a refinement.
#[derive(Clone, Debug, PartialEq)]
pub struct RefineOptions {
    /// The parameter space.
    pub basis: BasisSpec,
    /// The shooting settings of the final periodic state (the intermediate ones use a
    /// tolerance [`INNER_LOOSENING`] times looser and one Floquet step).
    pub periodic: PeriodicOptions,
    /// The optimizer.
    pub sqp: SqpOptions,
    /// Effort levels of the fastest-gait search.
    pub rings: usize,
    /// Ascent steps per effort level.
    pub ascent_steps: usize,
}

/// The intermediate periodic states are solved this many times looser than the final one.
pub const INNER_LOOSENING: f64 = 10.0;

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            basis: BasisSpec::default(),
            // L-stable steps: with the midpoint rule the lattice modes a step does not
            // resolve stay nearly undamped and stall the sensitivity solves (docs/refinement.md)
            periodic: PeriodicOptions { scheme: crate::simulate::Scheme::Sdirk2, ..PeriodicOptions::for_gradients() },
            sqp: SqpOptions::default(),
            rings: 4,
            ascent_steps: 3,
        }
    }
}

/// Where a refinement starts: a first-harmonic input and its linear response.
#[derive(Clone, Debug, PartialEq)]
pub struct StartGait {
    /// Frequency, rad/s.
    pub omega: f64,
    /// The input `z` (one per actuator).
    pub z: Vec<Complex64>,
    /// The linear response `th = A^-1 B z` (the cold start of the shooting).
    pub theta: Vec<Complex64>,
    /// The branch of the start gait (the directions stay in it).
    pub branch: Branch,
    /// `gamma(w)` of Theorem 1 at this frequency, when known.
    pub bilinear_gamma: Option<f64>,
}

/// The amplitude-only baseline: the start input scaled by `S`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmplitudeOnly {
    /// The scale that reaches the target, if one does.
    pub scale: Option<f64>,
    /// Its effort `S^2 mean(u_s^T u_s)`.
    pub effort: Option<f64>,
    /// `(S, speed)` in the order tried.
    pub tried: Vec<(f64, f64)>,
    /// Why no scale reaches the target.
    pub why: Option<String>,
}

/// A refined gait, or the fastest gait found when the target is out of reach.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Refinement {
    /// Frequency, rad/s.
    pub omega: f64,
    /// The target speed `v_y`, m/s.
    pub target_velocity: f64,
    /// Whether the gait swims at the target (else it is the fastest found).
    pub reached: bool,
    /// `gamma(w)` of Theorem 1.
    pub bilinear_gamma: Option<f64>,
    /// The nonlinear periodic speed of the start gait at scale 1, m/s (`None` when it has no
    /// periodic state; given even when that state is unstable).
    pub start_velocity: Option<f64>,
    /// The amplitude-only baseline.
    pub amplitude_only: AmplitudeOnly,
    /// Real parameters (coefficients of the directions).
    pub parameters: Vec<f64>,
    /// Parameters per harmonic order, `(order, count)`.
    pub parameter_orders: Vec<(usize, usize)>,
    /// The input harmonics of the gait.
    pub harmonics: Vec<Harmonic>,
    /// The nonlinear periodic speed `|mean velocity|`, m/s.
    pub nonlinear_mean_velocity: f64,
    /// The mean velocity vector (x, y, z), m/s.
    pub mean_velocity: [f64; 3],
    /// The effort `mean(u^T u)`, N^2 m^2.
    pub effort: f64,
    /// The final periodic state's residual `|Phi_T(x) - x| / |x|`.
    pub periodic_residual: f64,
    /// Its largest Floquet multiplier modulus (non-neutral directions).
    pub floquet_max: f64,
    /// Whether that multiplier converged ([`crate::periodic::PeriodicState::floquet_converged`]).
    pub floquet_converged: bool,
    /// SQP iterations (gradient evaluations of the optimizer).
    pub iterations: usize,
    /// The KKT residual reached (None without an optimization).
    pub kkt: Option<f64>,
    /// Whether the optimizer reached its KKT tolerance.
    pub converged: bool,
    /// Why the optimizer or the search stopped, when it did short of its goal.
    pub stop: Option<String>,
    /// `(effort, speed, kkt)` per SQP iteration.
    pub history: Vec<(f64, f64, f64)>,
    /// The fastest-gait search's effort levels (when the amplitude-only baseline missed).
    pub fastest_rings: Vec<Ring>,
    /// The largest relative residual of the gradients' sensitivity solves.
    pub gradient_residual: f64,
    /// Periodic solves made.
    pub periodic_solves: usize,
    /// Periods integrated in all.
    pub periods_integrated: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// The final periodic state.
    pub state: PeriodicState,
}

impl Speed for Evaluator<'_> {
    type At = PeriodicState;

    fn speed(&mut self, p: &[f64]) -> Result<(f64, PeriodicState), RefineError> {
        let pt = self.point(p, None, false)?;
        Ok((pt.state.speed, pt.state))
    }

    fn gradient(&mut self, p: &[f64], at: &PeriodicState) -> Result<Vec<f64>, RefineError> {
        self.speed_gradient(&Point { p: p.to_vec(), state: at.clone() })
    }
}

/// What the search for a feasible start found.
struct Outcome {
    amplitude: AmplitudeOnly,
    feasible: Option<Feasible<PeriodicState>>,
    fastest: Option<fastest::Fastest<PeriodicState>>,
}

/// Scales of the start input tried, largest first, until one has a stable periodic state.
const START_SCALES: [f64; 5] = [1.0, 0.5, 0.25, 0.125, 0.0625];

/// The first stable periodic state on the start direction, and the start gait's own speed
/// (scale 1; `None` when it has no periodic state, its speed when that state is unstable).
fn first_point(
    eval: &mut Evaluator<'_>,
    space: &ParamSpace,
    theta: &[Complex64],
) -> Result<(Point, Option<f64>), RefineError> {
    let mut own = None;
    let mut last_err = None;
    for s in START_SCALES {
        let th: Vec<Complex64> = theta.iter().map(|t| t * s).collect();
        match eval.point(&space.start(s), Some(&th), false) {
            Ok(p) => {
                if s == 1.0 {
                    own = Some(p.speed());
                }
                return Ok((p, own));
            }
            Err(e) => {
                if let (RefineError::Unstable { speed, .. }, true) = (&e, s == 1.0) {
                    own = Some(*speed);
                }
                eval.forget();
                last_err = Some(e);
            }
        }
    }
    Err(last_err.unwrap_or_else(|| RefineError::Invalid("no start scale".into())))
}

/// The amplitude-only baseline, and when it misses, the fastest-gait search (and a feasible
/// point on its best direction, if it reaches the target).
fn feasible_start(
    eval: &mut Evaluator<'_>,
    space: &ParamSpace,
    first: Point,
    target: f64,
    opts: &RefineOptions,
) -> Result<Outcome, RefineError> {
    let p1 = space.start(1.0);
    let s0 = first.p[0];
    let tol = opts.sqp.feasibility_tol;
    match sqp::restore(eval, &p1, s0, Some((first.speed(), first.state.clone())), target, tol)? {
        Restored::Reached(f) => {
            let amplitude = AmplitudeOnly {
                scale: Some(f.p[0]),
                effort: Some(space.effort(&f.p)),
                tried: vec![(f.p[0], f.speed)],
                why: None,
            };
            Ok(Outcome { amplitude, feasible: Some(f), fastest: None })
        }
        Restored::NotReached { tried, best, why } => {
            let amplitude = AmplitudeOnly { scale: None, effort: None, tried, why: Some(why) };
            let best = best.unwrap_or(Feasible { p: first.p.clone(), speed: first.speed(), at: first.state });
            let fz = fastest::fastest(eval, space.g0, best, target, opts.rings, opts.ascent_steps)?;
            let feasible = if fz.reached {
                match sqp::restore(eval, &fz.best.p, 1.0, Some((fz.best.speed, fz.best.at.clone())), target, tol)? {
                    Restored::Reached(f) => Some(f),
                    Restored::NotReached { .. } => None,
                }
            } else {
                None
            };
            Ok(Outcome { amplitude, feasible, fastest: Some(fz) })
        }
    }
}

/// Refines `start` on the nonlinear equations (6) of `model` (see the module docs).
pub fn refine(
    model: &BilinearModel,
    sys: &GaitSystem,
    start: &StartGait,
    opts: &RefineOptions,
) -> Result<Refinement, RefineError> {
    let t0 = Instant::now();
    let space = ParamSpace::new(sys, start.omega, &start.z, start.branch, &opts.basis)?;
    let target = sys.v_y;
    let mut inner = opts.periodic.clone();
    inner.tolerance *= INNER_LOOSENING;
    let mut eval = Evaluator::new(ModelKind::Nonlinear, model, &space, inner)?;
    let (first, start_velocity) = first_point(&mut eval, &space, &start.theta)?;
    let found = feasible_start(&mut eval, &space, first, target, opts)?;
    let (candidates, sqp_out) = match found.feasible {
        Some(f) => {
            let w0 = sqp::initial_hessian(space.g0, &space.thrust_per_parameter());
            let out = sqp::minimize(&mut eval, space.g0, f, w0, target, &opts.sqp)?;
            (vec![out.point.clone()], Some(out))
        }
        None => {
            let fz = found.fastest.as_ref().expect("a missed baseline runs the fastest-gait search");
            // the fastest point, then the levels' fastest points from the fastest down: the
            // search judged stability with a few Arnoldi steps, the final analysis may not
            // agree (past a turnover the last level is slower than the one before `best`)
            let mut c = vec![fz.best.clone()];
            let mut rest: Vec<_> = fz.levels.iter().filter(|l| l.p != fz.best.p).cloned().collect();
            rest.sort_by(|a, b| b.speed.total_cmp(&a.speed));
            c.extend(rest);
            (c, None)
        }
    };
    // the final state at the full tolerance with the Floquet analysis
    eval.set_tolerance(opts.periodic.tolerance);
    let (last, rejected) = first_stable(&candidates, sqp_out.is_none(), |point| {
        eval.seed(Point { p: point.p.clone(), state: point.at.clone() });
        eval.point(&point.p, None, true)
    })?;
    let reached = sqp_out.is_some() && (last.speed() - target).abs() <= REACHED_TOL * target;
    // the KKT test is a certificate only on gradients solved to their tolerance; a stalled
    // sensitivity solve is accepted (it still gives descent directions) but certifies nothing
    let gradient_residual = eval.worst_sensitivity_residual();
    let certified = gradient_residual <= orbit::SENSITIVITY_TOL;
    let uncertified = |o: &sqp::SqpOutcome<_>| {
        (o.converged && !certified).then(|| {
            format!(
                "the KKT tolerance was met on gradients solved only to a relative residual of \
                 {gradient_residual:.1e} (their tolerance is {:.0e}), so the optimum is not certified",
                orbit::SENSITIVITY_TOL
            )
        })
    };
    let stop = match (&sqp_out, &found.fastest) {
        (Some(o), _) => o.stop.clone().or_else(|| uncertified(o)),
        (None, Some(fz)) if rejected.is_empty() => Some(fz.stop.clone()),
        (None, Some(fz)) => Some(format!(
            "{}; the full Floquet analysis found the faster points unstable ({}), so the result is the fastest \
             stable one",
            fz.stop,
            rejected.iter().map(|(v, m)| format!("{v:.4} m/s with multiplier {m:.3}")).collect::<Vec<_>>().join(", ")
        )),
        (None, None) => None,
    };
    Ok(Refinement {
        omega: start.omega,
        target_velocity: target,
        reached,
        bilinear_gamma: start.bilinear_gamma,
        start_velocity,
        amplitude_only: found.amplitude,
        parameter_orders: orders(&space),
        harmonics: space.harmonics(&last.p),
        parameters: last.p.clone(),
        nonlinear_mean_velocity: last.speed(),
        mean_velocity: last.state.mean_velocity,
        effort: space.effort(&last.p),
        periodic_residual: last.state.residual,
        floquet_max: last.state.floquet_max,
        floquet_converged: last.state.floquet_converged,
        iterations: sqp_out.as_ref().map_or(0, |o| o.iterations),
        kkt: sqp_out.as_ref().map(|o| o.kkt),
        converged: certified && sqp_out.as_ref().is_some_and(|o| o.converged),
        stop,
        history: sqp_out.map(|o| o.history).unwrap_or_default(),
        fastest_rings: found.fastest.map(|f| f.rings).unwrap_or_default(),
        gradient_residual,
        periodic_solves: eval.solves,
        periods_integrated: eval.periods,
        wall_s: t0.elapsed().as_secs_f64(),
        state: last.state,
    })
}

/// The final analysis of the first of `candidates` that is stable. With `step_down` an
/// unstable candidate is recorded as `(speed, multiplier)` and the next one is tried (the
/// fastest-gait fallback, whose search judged stability with a few Arnoldi steps only);
/// without it, or when every candidate is unstable, the first instability is the error.
fn first_stable<A, T>(
    candidates: &[Feasible<A>],
    step_down: bool,
    mut analyse: impl FnMut(&Feasible<A>) -> Result<T, RefineError>,
) -> Result<(T, Vec<(f64, f64)>), RefineError> {
    let mut rejected: Vec<(f64, f64)> = Vec::new();
    for point in candidates {
        match analyse(point) {
            Ok(t) => return Ok((t, rejected)),
            Err(RefineError::Unstable { floquet_max, speed }) if step_down => rejected.push((speed, floquet_max)),
            Err(e) => return Err(e),
        }
    }
    match rejected.first() {
        Some(&(speed, floquet_max)) => Err(RefineError::Unstable { floquet_max, speed }),
        None => Err(RefineError::Invalid("no candidate gait to analyse".into())),
    }
}

/// A reached gait's speed is within this of the target (the optimizer holds it to its
/// feasibility tolerance; this only absorbs the final re-solve at the tighter tolerance).
pub const REACHED_TOL: f64 = 1e-4;

/// `(order, parameter count)` of the space.
fn orders(space: &ParamSpace) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (k, d) in space.directions.iter().enumerate() {
        let n = if k == 0 { 1 } else { 2 };
        match out.iter_mut().find(|o| o.0 == d.order) {
            Some(o) => o.1 += n,
            None => out.push((d.order, n)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn candidate(speed: f64) -> Feasible<()> {
        Feasible { p: vec![speed], speed, at: () }
    }

    /// The fastest-gait fallback steps down past candidates the full analysis finds
    /// unstable and reports them; a refined optimum does not step down; other errors stop.
    #[test]
    fn the_final_analysis_steps_down_to_the_fastest_stable_candidate() {
        let candidates = [candidate(0.39), candidate(0.36), candidate(0.30)];
        let analyse = |c: &Feasible<()>| -> Result<f64, RefineError> {
            if c.speed > 0.37 {
                Err(RefineError::Unstable { floquet_max: 1.3, speed: c.speed })
            } else {
                Ok(c.speed)
            }
        };
        let (speed, rejected) = first_stable(&candidates, true, analyse).expect("a stable one");
        assert_eq!((speed, rejected), (0.36, vec![(0.39, 1.3)]));
        assert!(matches!(first_stable(&candidates, false, analyse), Err(RefineError::Unstable { .. })));
        let all_unstable = |c: &Feasible<()>| -> Result<f64, RefineError> {
            Err(RefineError::Unstable { floquet_max: 2.0, speed: c.speed })
        };
        match first_stable(&candidates, true, all_unstable) {
            Err(RefineError::Unstable { speed, .. }) => assert_eq!(speed, 0.39),
            other => panic!("{other:?}"),
        }
        let failing = |_: &Feasible<()>| -> Result<f64, RefineError> { Err(RefineError::Invalid("no".into())) };
        assert!(matches!(first_stable(&candidates, true, failing), Err(RefineError::Invalid(_))));
        assert!(first_stable(&[] as &[Feasible<()>], true, analyse).is_err());
    }
}
