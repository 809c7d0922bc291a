//! Periodic steady states of the reduced model (10), the bilinear model (7) and the
//! nonlinear equations (6) (docs/model.md#the-nonlinear-equations,
//! docs/model.md#the-reduced-model) under a T-periodic input
//! `u(t) = S sum_h Re[z_h e^{j h w t}]`.
//!
//! The state is `x = (theta, theta', v)` (the positions `r_t` drift and nothing depends on
//! them). A periodic steady state is a fixed point `x* = Phi_T(x*)` of the simulator's own
//! period map ([`crate::simulate::PeriodMap`]: the same implicit steps), found by
//! shooting: Newton on `Phi_T(x) - x = 0`, each Newton step solved by GMRES with the
//! Jacobian action `dPhi_T d` from directional differences (Newton-Krylov). The damped
//! lattice contracts strongly over one period, so `I - dPhi_T` is the identity up to a few
//! slow directions (forward speed, the neutral body angles) and GMRES needs few vectors. The
//! start is the linear prediction `theta = S Re[th e^{jwt}]` at `t = 0`, its derivative, and
//! the speed `S^2 v_y`.
//!
//! A free body's orientation is neutral in the nonlinear equations (a periodic state
//! rotated by a constant yaw, roll or pitch is another one: Floquet multiplier 1; in (7)
//! and (10) yaw and roll are nearly neutral, multiplier about 1.01), so `I - dPhi_T` is
//! (nearly) singular there and an unconstrained Newton step drifts along that family. The
//! shooting holds those angles at `t = 0` at their start values (a phase condition) and
//! works on the other directions.
//!
//! The result carries the residual `|Phi_T(x) - x| / |x|` (over every direction), the
//! largest Floquet multiplier modulus over the non-neutral directions (Ritz values of
//! `dPhi_T` from Arnoldi steps until the leading ones converge), the mean velocity
//! `(r_t(T) - r_t(0)) / T`, the effort `mean(u^T u)` and the mean dissipated power.

mod floquet;
mod jacobian;
mod krylov;
mod phase;

use crate::bilinear::BilinearModel;
use crate::simulate::{Drive, ModelKind, PeriodEnd, PeriodMap, SimError, Trajectory};
use floquet::{analyse, floquet_start, Analysis, FLOQUET_REPORTED, FLOQUET_START};
use jacobian::{Anchor, Jacobian};
pub use krylov::eigenvalues;
use krylov::{gmres, norm, Ritz};
use num_complex::Complex64;
use phase::Held;
pub(crate) use phase::{neutral_coordinates, pin};
use serde::{Deserialize, Serialize};
use wing_model::ReducedPlant;

/// One harmonic of the input: `Re[z e^{j order w t}]` per actuator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// The harmonic order `h >= 1`.
    pub order: usize,
    /// Complex amplitude per actuator (N m), in the usual input order.
    pub z: Vec<Complex64>,
}

/// A T-periodic input `u(t) = S sum_h Re[z_h e^{j h w t}]`, switched on for all time (no ramp).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Forcing {
    /// The fundamental angular frequency `w`, rad/s.
    pub omega: f64,
    /// The scale `S` applied to every harmonic.
    pub amplitude_scale: f64,
    /// The harmonics.
    pub harmonics: Vec<Harmonic>,
}

impl Forcing {
    /// The input of a simulation drive, every harmonic (its ramp is dropped: a periodic
    /// state needs the input on for all time).
    pub fn from_drive(drive: &Drive) -> Self {
        let mut harmonics = vec![Harmonic { order: 1, z: drive.z.clone() }];
        harmonics.extend(drive.higher_harmonics.iter().map(|(h, z)| Harmonic { order: *h, z: z.clone() }));
        Forcing { omega: drive.omega, amplitude_scale: drive.amplitude_scale, harmonics }
    }

    /// The period `2 pi / w`.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }

    /// `u(t)`, one torque per actuator.
    pub fn input(&self, t: f64) -> Vec<f64> {
        let n = self.harmonics.first().map_or(0, |h| h.z.len());
        let mut u = vec![0.0; n];
        for h in &self.harmonics {
            let e = Complex64::from_polar(self.amplitude_scale, h.order as f64 * self.omega * t);
            for (uj, zj) in u.iter_mut().zip(&h.z) {
                *uj += (zj * e).re;
            }
        }
        u
    }

    /// The effort `mean(u^T u) = S^2 / 2 sum_h |z_h|^2` (distinct orders are orthogonal).
    pub fn effort(&self) -> f64 {
        let s2 = self.amplitude_scale * self.amplitude_scale;
        0.5 * s2 * self.harmonics.iter().flat_map(|h| &h.z).map(|z| z.norm_sqr()).sum::<f64>()
    }

    fn validate(&self, n_inputs: usize) -> Result<(), PeriodicError> {
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return Err(PeriodicError::Invalid(format!("omega must be positive, got {}", self.omega)));
        }
        if !self.amplitude_scale.is_finite() {
            return Err(PeriodicError::Invalid("the amplitude scale must be finite".into()));
        }
        let mut orders: Vec<usize> = self.harmonics.iter().map(|h| h.order).collect();
        orders.sort_unstable();
        orders.dedup();
        if orders.len() != self.harmonics.len() || orders.first() == Some(&0) {
            return Err(PeriodicError::Invalid("harmonic orders must be distinct and >= 1".into()));
        }
        for h in &self.harmonics {
            if h.z.len() != n_inputs {
                return Err(PeriodicError::Invalid(format!(
                    "harmonic {} has {} amplitudes for {n_inputs} actuators",
                    h.order,
                    h.z.len()
                )));
            }
            if h.z.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(PeriodicError::Invalid(format!("harmonic {} has a non-finite amplitude", h.order)));
            }
        }
        Ok(())
    }
}

/// Where the shooting starts.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// The linear prediction from the shape amplitudes `th` of the first harmonic (theta
    /// order, before the scale `S`): `theta = S Re[th]`, `theta' = -S w Im[th]` at `t = 0`,
    /// and the forward speed `S^2 v_y`.
    Shape(Vec<Complex64>),
    /// A given state `(theta, theta', v)` in the period map's layout.
    State(Vec<f64>),
    /// Rest at the speed `S^2 v_y`.
    Rest,
}

/// Settings of the shooting method.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeriodicOptions {
    /// Time steps per period (the simulator's default is 200).
    pub steps_per_period: usize,
    /// Target of the relative residual `|Phi_T(x) - x| / |x|`.
    pub tolerance: f64,
    /// Maximum Newton iterations.
    pub max_newton: usize,
    /// Maximum GMRES vectors (period integrations) per Newton step.
    pub krylov_dim: usize,
    /// Relative tolerance of the implicit steps of the residual periods (tighter than a
    /// plain simulation's), and the tightest the directional differences are solved to (a
    /// Newton step's differences are solved only as far as its linear solve needs, see
    /// docs/simulate.md#periodic-steady-states).
    pub step_tolerance: f64,
    /// Relative size of the directional-difference perturbation.
    pub difference_step: f64,
    /// Most Arnoldi steps for the Floquet multipliers (they stop sooner once the leading
    /// ones have converged to `floquet_tolerance`).
    pub floquet_dim: usize,
    /// Relative Ritz residual at which a leading Floquet multiplier counts as converged.
    #[serde(default = "default_floquet_tolerance")]
    pub floquet_tolerance: f64,
    /// The time-stepping rule of the period map (docs/simulate.md#time-stepping). The
    /// default is the midpoint rule, whose energy balance is exact for the quadratic energy
    /// of (7) and (10); for the nonlinear equations take [`Scheme::Sdirk2`] as the CLI does:
    /// at the paper's step counts the midpoint rule's largest Floquet multipliers belong to
    /// the lattice modes it leaves undamped (docs/simulate.md#which-rule-for-a-periodic-state).
    ///
    /// [`Scheme::Sdirk2`]: crate::simulate::Scheme::Sdirk2
    #[serde(default)]
    pub scheme: crate::simulate::Scheme,
    /// Threads: with two, the Floquet analysis runs beside the last Newton steps. 0 takes
    /// the machine's cores (at most two). The results do not depend on it.
    #[serde(default)]
    pub threads: usize,
}

impl Default for PeriodicOptions {
    fn default() -> Self {
        PeriodicOptions {
            steps_per_period: 200,
            tolerance: 1e-10,
            max_newton: 10,
            krylov_dim: 40,
            step_tolerance: 1e-12,
            difference_step: 1e-6,
            floquet_dim: 60,
            floquet_tolerance: default_floquet_tolerance(),
            scheme: crate::simulate::Scheme::Midpoint,
            threads: 0,
        }
    }
}

fn default_floquet_tolerance() -> f64 {
    1e-3
}

impl PeriodicOptions {
    /// The defaults with the residual periods solved to `1e-14`: for the refinement, whose
    /// one-sided sensitivity differences (a relative step of `1e-7`, on the refinement's own
    /// periods at this tolerance) must resolve `1e-7` residuals. The shooting alone does
    /// with `1e-12`. Its Newton steps' differences (a relative step of `1e-6`) are solved to
    /// between `1e-12` and `1e-9` whichever the map's tolerance, and the Floquet analysis's
    /// to `1e-10` (see `difference_tolerance`).
    pub fn for_gradients() -> Self {
        PeriodicOptions { step_tolerance: 1e-14, ..PeriodicOptions::default() }
    }
}

/// A periodic steady state and its figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeriodicState {
    /// The equations.
    pub model: ModelKind,
    /// Fundamental frequency `w`, rad/s.
    pub omega: f64,
    /// Period, s.
    pub period: f64,
    /// Time steps per period.
    pub steps_per_period: usize,
    /// Number of theta coordinates (the state is `theta`, `theta'`, then the velocities).
    pub n_theta: usize,
    /// Inertial axis (0 = x, 1 = y, 2 = z) of each velocity in the state.
    pub velocity_axes: Vec<usize>,
    /// The periodic state `x*` at `t = 0`.
    pub state: Vec<f64>,
    /// `|Phi_T(x*) - x*| / |x*|` (absolute when `x* = 0`).
    pub residual: f64,
    /// The largest Floquet multiplier modulus over the non-neutral directions (the held body
    /// angles of a free body have multiplier about 1).
    pub floquet_max: f64,
    /// The leading Floquet multiplier moduli found, largest first.
    pub floquet_leading: Vec<f64>,
    /// Whether the leading multipliers converged (their Arnoldi residuals fell below
    /// [`PeriodicOptions::floquet_tolerance`]); when not, `floquet_max` is the estimate after
    /// [`PeriodicOptions::floquet_dim`] steps, and the largest may be larger.
    #[serde(default)]
    pub floquet_converged: bool,
    /// The Newton iterate the Floquet analysis ran at (`iterations`: the state itself).
    #[serde(default)]
    pub floquet_iterate: usize,
    /// Mean velocity of the centre of mass `(r_t(T) - r_t(0)) / T` (x, y, z), m/s. A free
    /// body's heading is neutral: a gait that also drives side motion has a family of
    /// periodic states rotated about the vertical, and this vector belongs to the one the
    /// start led to; its length [`PeriodicState::speed`] is the same on all of them.
    pub mean_velocity: [f64; 3],
    /// `|mean_velocity|`, m/s.
    pub speed: f64,
    /// The effort `mean(u^T u)`, N^2 m^2.
    pub effort: f64,
    /// Mean dissipated power over the period, W.
    pub dissipated_power: f64,
    /// Mean actuator power over the period, W (equals the dissipated power up to the
    /// change of stored energy, which vanishes on a periodic state).
    pub actuator_power: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Periods integrated in all (residuals, Krylov vectors, Floquet analysis).
    pub period_evaluations: usize,
}

impl PeriodicState {
    /// The mean forward (world y) velocity, m/s.
    pub fn forward_velocity(&self) -> f64 {
        self.mean_velocity[1]
    }
}

/// Why no periodic state was found.
#[derive(Clone, Debug, PartialEq)]
pub enum PeriodicError {
    /// Bad input or options.
    Invalid(String),
    /// Integrating one period failed.
    Simulation(SimError),
    /// A numerical step of the shooting failed on valid input (every damped Newton step
    /// failed to integrate, the Floquet analysis's eigenvalue iteration did not converge, or
    /// its thread panicked).
    Numerical(String),
    /// Newton stopped above the tolerance.
    NoConvergence {
        /// The equations.
        model: ModelKind,
        /// Newton iterations made.
        iterations: usize,
        /// The relative residual reached.
        residual: f64,
        /// The target.
        tolerance: f64,
        /// Whether it stopped because no step along the Newton direction lowered the
        /// residual (rather than at the iteration limit).
        stalled: bool,
    },
}

impl std::fmt::Display for PeriodicError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PeriodicError::Invalid(s) => write!(f, "invalid periodic-state input: {s}"),
            PeriodicError::Simulation(e) => write!(f, "integrating one period failed: {e}"),
            PeriodicError::Numerical(s) => write!(f, "the periodic-state search failed: {s}"),
            PeriodicError::NoConvergence { model, iterations, residual, tolerance, stalled } => write!(
                f,
                "no periodic {model} state: the shooting Newton iteration reached the relative residual \
                 |Phi_T(x) - x| / |x| = {residual:.3e} after {iterations} iterations (target {tolerance:.1e}), \
                 {}; try a smaller amplitude or more steps per period",
                if *stalled { "where no step along its direction lowered the residual" } else { "its limit" }
            ),
        }
    }
}

impl std::error::Error for PeriodicError {}

impl From<krylov::EigenvaluesFailed> for PeriodicError {
    fn from(_: krylov::EigenvaluesFailed) -> Self {
        PeriodicError::Numerical(
            "the Floquet analysis's eigenvalue iteration did not converge on its Hessenberg matrices".into(),
        )
    }
}

impl From<SimError> for PeriodicError {
    fn from(e: SimError) -> Self {
        PeriodicError::Simulation(e)
    }
}

/// `|end - x| / |x|` (absolute when `x = 0`).
fn relative_residual(end: &[f64], x: &[f64]) -> f64 {
    let f: Vec<f64> = end.iter().zip(x).map(|(a, b)| a - b).collect();
    let (fr, xn) = (norm(&f), norm(x));
    if xn > 0.0 {
        fr / xn
    } else {
        fr
    }
}

/// The start state in the layout of `map`.
fn start_state(map: &PeriodMap, v_y: f64, forcing: &Forcing, start: &Start) -> Result<Vec<f64>, PeriodicError> {
    let (nt, len) = (map.n_theta(), map.state_len());
    let s = forcing.amplitude_scale;
    let mut x = vec![0.0; len];
    match start {
        Start::State(v) if v.len() == len => return Ok(v.clone()),
        Start::State(v) => {
            return Err(PeriodicError::Invalid(format!("a start state of length {} for {len} unknowns", v.len())))
        }
        Start::Shape(th) if th.len() != nt => {
            return Err(PeriodicError::Invalid(format!("{} shape amplitudes for {nt} coordinates", th.len())))
        }
        Start::Shape(th) => {
            for (i, t) in th.iter().enumerate() {
                x[i] = s * t.re;
                x[nt + i] = -s * forcing.omega * t.im;
            }
        }
        Start::Rest => {}
    }
    if let Some(iy) = map.velocity_axes().iter().position(|&a| a == 1) {
        x[2 * nt + iy] = s * s * v_y;
    }
    Ok(x)
}

/// The periodic steady state of `kind` for `model` under `forcing`, by Newton-Krylov
/// shooting from `start`; an error says what residual was reached when Newton stops short.
pub fn periodic_state(
    kind: ModelKind,
    model: &BilinearModel,
    forcing: &Forcing,
    start: &Start,
    opts: &PeriodicOptions,
) -> Result<PeriodicState, PeriodicError> {
    forcing.validate(model.n_inputs())?;
    check_options(opts)?;
    let make = || {
        PeriodMap::with_scheme(kind, model, (forcing.period(), opts.steps_per_period), opts.step_tolerance, opts.scheme)
    };
    let map = make()?;
    let held = Held::Coordinates(neutral_coordinates(kind, model));
    let x = start_state(&map, model.parts.v_y, forcing, start)?;
    shoot((map, &make), forcing, x, &held, model.n_masses(), opts)
}

/// The periodic steady state of the reduced equations (10) on a reduced plant's `R`
/// coordinates under `forcing` (the state is `(th_R, th_R', v)`; a [`Start::Shape`] is over
/// the reduced coordinates). `held` are linear functionals of `th_R` held at their start
/// values by the phase condition, as the full coordinates hold yaw and roll: the basis rows
/// of those angles (their lift `V_a th_R`), so that the nearly neutral body rotations of a
/// basis that keeps the rigid modes do not make the shooting drift.
pub fn periodic_plant_state(
    plant: &ReducedPlant,
    held: &[Vec<f64>],
    forcing: &Forcing,
    start: &Start,
    opts: &PeriodicOptions,
) -> Result<PeriodicState, PeriodicError> {
    forcing.validate(plant.n_inputs)?;
    check_options(opts)?;
    let make =
        || PeriodMap::for_plant(plant, (forcing.period(), opts.steps_per_period), opts.step_tolerance, opts.scheme);
    let map = make()?;
    if let Some(bad) = held.iter().find(|h| h.len() != plant.r) {
        return Err(PeriodicError::Invalid(format!("a held functional of length {} for R = {}", bad.len(), plant.r)));
    }
    let len = map.state_len();
    let rows: Vec<Vec<f64>> = held
        .iter()
        .map(|h| {
            let mut d = vec![0.0; len];
            d[..h.len()].copy_from_slice(h);
            d
        })
        .collect();
    let held = Held::directions(&rows);
    let x = start_state(&map, plant.v_y, forcing, start)?;
    shoot((map, &make), forcing, x, &held, plant.r, opts)
}

/// Threads the shooting uses for `threads` (0: the machine's cores), at most [`MAX_THREADS`].
fn thread_count(threads: usize) -> usize {
    let n = match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    };
    n.clamp(1, MAX_THREADS)
}

/// Threads the shooting can use: the Newton steps, and the Floquet analysis beside them.
pub const MAX_THREADS: usize = 2;

fn check_options(opts: &PeriodicOptions) -> Result<(), PeriodicError> {
    if !(opts.tolerance > 0.0 && opts.difference_step > 0.0 && opts.floquet_tolerance > 0.0) || opts.krylov_dim == 0 {
        return Err(PeriodicError::Invalid(
            "tolerance, difference step, Floquet tolerance and Krylov dimension must be positive".into(),
        ));
    }
    Ok(())
}

/// Newton-Krylov shooting on `map` from `x`, with the phase condition `held`; `n_masses`
/// lattice coordinates lead `theta` (the rest are body angles, weighted in the Floquet start).
/// `make` builds another period map like `map`, for the Floquet analysis's thread.
fn shoot(
    (mut map, make): (PeriodMap, &dyn Fn() -> Result<PeriodMap, SimError>),
    forcing: &Forcing,
    mut x: Vec<f64>,
    held: &Held,
    n_masses: usize,
    opts: &PeriodicOptions,
) -> Result<PeriodicState, PeriodicError> {
    let kind = map.kind();
    let (n_theta, len) = (map.n_theta(), map.state_len());
    let input = |t: f64| forcing.input(t);
    let generic = floquet_start(n_masses, n_theta, len);
    let x_start = x.clone();
    let mut evals = 1;
    let (mut end, mut path) = map.apply_recorded(&x, &input)?;
    let mut res = relative_residual(&end.state, &x);
    let mut iterations = 0;
    let mut previous_res = None;
    let threads = thread_count(opts.threads);
    let floquet = |map: &mut PeriodMap, at: &Anchor| analyse(map, &input, at, (&x_start, &generic), held, opts);
    let (ritz, floquet_iterate) = std::thread::scope(|scope| -> Result<((Ritz, usize), usize), PeriodicError> {
        // the Floquet analysis runs at the first iterate close to the state (always the same
        // one, so the multipliers do not depend on the machine), on a second thread beside
        // the Newton steps when there is one
        let mut analysis: Option<(Analysis<'_>, usize)> = None;
        let mut newton = || -> Result<(), PeriodicError> {
            while res > opts.tolerance {
                if iterations == opts.max_newton {
                    return Err(PeriodicError::NoConvergence {
                        model: kind,
                        iterations,
                        residual: res,
                        tolerance: opts.tolerance,
                        stalled: false,
                    });
                }
                if analysis.is_none() && iterations > 0 && res <= FLOQUET_START {
                    let beside = (threads > 1).then(make).and_then(Result::ok).and_then(|mut helper| {
                        let (ax, afx, anear) = (x.clone(), end.state.clone(), path.clone());
                        let floquet = &floquet;
                        std::thread::Builder::new()
                            .spawn_scoped(scope, move || {
                                floquet(&mut helper, &Anchor { x: &ax, fx: &afx, near: &anear })
                            })
                            .ok()
                    });
                    let a = match beside {
                        Some(handle) => Analysis::Running(handle),
                        None => Analysis::Done(floquet(&mut map, &Anchor { x: &x, fx: &end.state, near: &path })),
                    };
                    analysis = Some((a, iterations));
                }
                iterations += 1;
                let f: Vec<f64> = end.state.iter().zip(&x).map(|(a, b)| a - b).collect();
                let anchor = Anchor { x: &x, fx: &end.state, near: &path };
                let eta = forcing_term(res, previous_res, opts.tolerance);
                let step_tolerance = difference_tolerance(eta, opts);
                let mut jac = Jacobian {
                    map: &mut map,
                    input: &input,
                    anchor: &anchor,
                    step: opts.difference_step,
                    held,
                    step_tolerance,
                    evals: 0,
                };
                previous_res = Some(res);
                let step = gmres(&mut |d: &[f64]| jac.one_minus(d), &f, opts.krylov_dim, eta)?;
                evals += step.applications;
                let dx = held.apply(&step.x);
                let (trial, used) = line_search(&mut map, &input, (&x, &path), &dx, res)?;
                evals += used;
                if trial.res.is_nan() || trial.res >= res {
                    return Err(PeriodicError::NoConvergence {
                        model: kind,
                        iterations,
                        residual: res,
                        tolerance: opts.tolerance,
                        stalled: true,
                    });
                }
                (x, end, path, res) = (trial.x, trial.end, trial.path, trial.res);
            }
            Ok(())
        };
        let newton = newton();
        // settle the analysis the same way whichever thread ran it
        let settled = analysis.map(|(a, at)| {
            let r = match a {
                Analysis::Done(r) => r,
                Analysis::Running(h) => h
                    .join()
                    .unwrap_or_else(|_| Err(PeriodicError::Numerical("the Floquet analysis thread panicked".into()))),
            };
            (r, at)
        });
        newton?;
        match settled {
            Some((Ok(r), at)) => Ok((r, at)),
            // an analysis that failed at the iterate is made again at the state
            _ => Ok((floquet(&mut map, &Anchor { x: &x, fx: &end.state, near: &path })?, iterations)),
        }
    })?;
    let (ritz, used) = ritz;
    evals += used;
    Ok(finish(kind, forcing, &map, x, &end, res, (ritz, floquet_iterate), (iterations, evals)))
}

/// The relative accuracy asked of the linear solve of a Newton step at the residual `res`
/// (Eisenstat and Walker's second choice): `0.9 (res / res_before)^2`, the accuracy the
/// Newton step's own convergence can use (far from the solution the nonlinearity, not the
/// linear solve, limits the step, and solving tighter only costs periods), but no tighter
/// than what takes the residual to the tolerance in this step, and within the floor the
/// directional differences' noise allows and the ceiling.
fn forcing_term(res: f64, before: Option<f64>, tolerance: f64) -> f64 {
    let to_tolerance = 0.5 * tolerance / res;
    let superlinear = before.map_or(GMRES_CEILING, |b| FORCING_GAMMA * (res / b).powi(2));
    superlinear.max(to_tolerance).clamp(GMRES_FLOOR, GMRES_CEILING)
}

/// The tolerance of the implicit steps in the directional differences of a Newton step
/// whose linear solve is asked for the relative accuracy `eta`: a difference of relative
/// step `opts.difference_step` carries about the step tolerance over that step as error
/// (relative to the direction), so a tenth of `eta` times the difference step keeps that
/// error a tenth of what GMRES must resolve. This is a rule of thumb, not a bound: the
/// error in the Newton step also grows with `1 / (1 - |mu|)` for multipliers `mu` near 1.
/// It is never looser than [`LOOSEST_DIFFERENCE`] unless the map's own tolerance is, and
/// never tighter than the map's. The residuals always take the map's tolerance, so the
/// state and its residual are the map's (only the path there changes, and Newton checks
/// every step on a residual).
fn difference_tolerance(eta: f64, opts: &PeriodicOptions) -> f64 {
    let wanted = DIFFERENCE_ACCURACY * eta * opts.difference_step;
    wanted.min(LOOSEST_DIFFERENCE).max(opts.step_tolerance)
}

/// The share of a linear solve's accuracy the directional differences' error may take.
const DIFFERENCE_ACCURACY: f64 = 0.1;
/// The loosest implicit-step tolerance of a directional difference (a plain simulation
/// solves to `1e-10`).
const LOOSEST_DIFFERENCE: f64 = 1e-9;

/// The factor of [`forcing_term`].
const FORCING_GAMMA: f64 = 0.9;

/// GMRES is never asked for more than this relative accuracy (the directional differences
/// carry about the step tolerance over the difference step).
const GMRES_FLOOR: f64 = 1e-5;
/// ... nor for less than this.
const GMRES_CEILING: f64 = 1e-1;
/// A Newton step at most this long relative to the state starts its trial period's solves
/// from the iterate's recorded ones (closer than the extrapolation in time).
const FOLLOWED_TRIAL: f64 = 1e-2;
/// Step fractions tried along a Newton direction.
const LINE_SEARCH: [f64; 4] = [1.0, 0.5, 0.25, 0.125];

/// A state tried by the line search: its period's end and trajectory, and its residual.
struct Trial {
    x: Vec<f64>,
    end: PeriodEnd,
    path: Trajectory,
    res: f64,
}

/// Tries the damped Newton steps `x + lambda dx` until the residual falls; returns the best
/// state tried and the periods integrated. A trial close to `x` follows `x`'s trajectory.
fn line_search(
    map: &mut PeriodMap,
    input: &dyn Fn(f64) -> Vec<f64>,
    (x, path): (&[f64], &Trajectory),
    dx: &[f64],
    res: f64,
) -> Result<(Trial, usize), PeriodicError> {
    let mut best: Option<Trial> = None;
    let mut used = 0;
    let close = norm(dx) <= FOLLOWED_TRIAL * norm(x);
    for lambda in LINE_SEARCH {
        let xt: Vec<f64> = x.iter().zip(dx).map(|(a, b)| a + lambda * b).collect();
        used += 1;
        let Ok((end, path)) = map.apply_recorded_near(&xt, input, close.then_some(path)) else { continue };
        let r = relative_residual(&end.state, &xt);
        if best.as_ref().is_none_or(|b| r < b.res) {
            best = Some(Trial { x: xt, end, path, res: r });
        }
        if r < res {
            break;
        }
    }
    match best {
        Some(t) => Ok((t, used)),
        None => Err(PeriodicError::Numerical("every damped Newton step failed to integrate".into())),
    }
}

/// Assembles the result from the converged state and its period end.
#[allow(clippy::too_many_arguments)]
fn finish(
    kind: ModelKind,
    forcing: &Forcing,
    map: &PeriodMap,
    x: Vec<f64>,
    end: &PeriodEnd,
    residual: f64,
    (ritz, floquet_iterate): (Ritz, usize),
    (iterations, period_evaluations): (usize, usize),
) -> PeriodicState {
    let t = map.period();
    PeriodicState {
        model: kind,
        omega: forcing.omega,
        period: t,
        steps_per_period: map.steps(),
        n_theta: map.n_theta(),
        velocity_axes: map.velocity_axes().to_vec(),
        state: x,
        residual,
        floquet_max: ritz.moduli.first().copied().unwrap_or(0.0),
        floquet_leading: ritz.moduli.into_iter().take(FLOQUET_REPORTED).collect(),
        floquet_converged: ritz.converged,
        floquet_iterate,
        mean_velocity: end.displacement.map(|d| d / t),
        speed: end.displacement.iter().map(|d| (d / t).powi(2)).sum::<f64>().sqrt(),
        effort: forcing.effort(),
        dissipated_power: end.dissipated / t,
        actuator_power: end.actuator_work / t,
        iterations,
        period_evaluations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The differences' tolerance: the loosest for the first step, a tenth of `eta` times
    /// the difference step after, down to the map's own tolerance and never below it.
    #[test]
    fn directional_differences_are_as_accurate_as_the_linear_solve_needs() {
        let opts = PeriodicOptions::default();
        // the first step asks for 1e-1: 1e-8 wanted, 1e-9 at most
        assert_eq!(difference_tolerance(GMRES_CEILING, &opts), LOOSEST_DIFFERENCE);
        let mid = difference_tolerance(5e-3, &opts);
        assert!((mid - 0.1 * 5e-3 * opts.difference_step).abs() < 1e-24, "{mid}");
        // the last steps come down to the map's own tolerance, and never below it
        assert!((difference_tolerance(GMRES_FLOOR, &opts) / opts.step_tolerance - 1.0).abs() < 1e-12);
        assert_eq!(difference_tolerance(1e-9, &opts), opts.step_tolerance);
        // a map solved tighter for gradients: its Newton steps' differences need no more
        let tight = PeriodicOptions::for_gradients();
        assert!(difference_tolerance(GMRES_FLOOR, &tight) > tight.step_tolerance);
        assert_eq!(difference_tolerance(1e-9, &tight), tight.step_tolerance);
    }

    /// The forcing term: the ceiling for the first step, Eisenstat and Walker's choice after,
    /// never tighter than the tolerance needs, never below the floor.
    #[test]
    fn forcing_terms_follow_the_newton_convergence() {
        assert_eq!(forcing_term(0.64, None, 1e-10), GMRES_CEILING);
        let second = forcing_term(0.05, Some(0.64), 1e-10);
        assert!((second - 0.9 * (0.05f64 / 0.64).powi(2)).abs() < 1e-15, "{second}");
        // quadratic convergence asks for little; the tolerance sets the need, above the floor
        assert_eq!(forcing_term(7e-6, Some(3e-3), 1e-10), GMRES_FLOOR);
        // a step that just reached the tolerance's neighbourhood needs only what is left
        let last = forcing_term(1e-9, Some(1e-4), 1e-10);
        assert!((last - 0.05f64.min(GMRES_CEILING)).abs() < 1e-15, "{last}");
    }
}
