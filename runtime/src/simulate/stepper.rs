//! The common time loop of the three models: implicit midpoint steps (or the two stages of
//! the L-stable SDIRK method, each a midpoint solve from a shifted base) solved by a
//! simplified Newton iteration with a reused matrix, the energy bookkeeping and the
//! recorded series.

use super::trajectory::{Guide, Trajectory};
use super::TimeSeries;
use super::{
    default_recorded_masses, Drive, Dynamics, EnergyBalance, ModelKind, Scheme, SimError, SimOptions, SimProgress,
    SimResult, SDIRK2_GAMMA,
};
use crate::geometry::Geometry;

/// A reused Newton matrix is refreshed after a step that needed more iterations than this
/// many beyond the fewest any step has needed with it (the simplified Newton converges
/// linearly, so the count with a fresh matrix depends on the tolerance and the predictor;
/// an aged matrix shows as extra iterations).
const AGED_EXTRA_ITERATIONS: usize = 2;
/// A correction that shrinks by less than this factor per iteration has stalled.
const STALL_RATIO: f64 = 0.5;
/// A stalled iteration counts as converged within this many times the tolerance (the
/// rounding floor of residuals where large stiffness terms cancel).
const STALL_TOLERANCE_FACTOR: f64 = 300.0;
/// Iterations before a stall may be declared.
const STALL_MIN_ITERATIONS: usize = 2;
/// A contraction rate at least this large is not trusted for the error estimate (the
/// correction itself must then be below the tolerance).
const MAX_RATE: f64 = 0.5;

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

/// The error a simplified Newton iteration leaves after its latest correction `corr`: the
/// iteration converges linearly, so once the ratios of successive corrections (`ratios`,
/// latest last) show a contraction `q`, the corrections still to come sum to about
/// `q / (1 - q) corr` (Hairer and Wanner's estimate). `q` is the larger of the last two
/// ratios, or, after one ratio, the larger of it and `prior^0.8`, the contraction the last
/// steps showed: a reused matrix contracts alike from step to step, which saves the
/// iteration that would only measure a second ratio. The power inflates a rate this step
/// has not measured, as Radau5 does with its previous step's rate; a first ratio alone
/// understates the rate (without the power, the nonlinear model's steps left up to 1.8
/// times the tolerance in the test `each_accepted_step_leaves_an_error_within_the_tolerance`).
/// Before that, or when `q` is not small, the correction itself.
fn error_left(corr: f64, ratios: &[f64], prior: Option<f64>) -> f64 {
    let q = match (ratios, prior) {
        ([.., a, b], _) => a.max(*b),
        ([a], Some(p)) => a.max(p.powf(0.8)),
        _ => return corr,
    };
    if q < MAX_RATE {
        q / (1.0 - q) * corr
    } else {
        corr
    }
}

/// `theta_m = theta + h/2 theta' + h/4 delta_theta`, `x_m = x + delta/2` (implicit midpoint).
fn midpoint(h: f64, nt: usize, delta: &[f64], theta: &[f64], x: &[f64], theta_m: &mut [f64], x_m: &mut [f64]) {
    for i in 0..nt {
        theta_m[i] = theta[i] + 0.5 * h * x[i] + 0.25 * h * delta[i];
    }
    for ((m, xi), d) in x_m.iter_mut().zip(x).zip(delta) {
        *m = xi + 0.5 * d;
    }
}

/// How one Newton iteration ended.
enum Newton {
    /// Converged after this many iterations.
    Converged(usize),
    /// Used every allowed iteration without converging.
    Exhausted(usize),
    /// The correction stopped being finite.
    Diverged,
}

/// The state of the integration: the current step `(theta, x)`, the increment `delta` of
/// `x` over the step and the midpoint it implies, and the Newton matrix's age.
struct Stepper<'a> {
    dyn_: &'a mut dyn Dynamics,
    opts: &'a SimOptions,
    h: f64,
    nt: usize,
    theta: Vec<f64>,
    x: Vec<f64>,
    delta: Vec<f64>,
    theta_m: Vec<f64>,
    x_m: Vec<f64>,
    /// The increments of the two steps before the last (midpoint rule, oldest first): with
    /// the last one they extrapolate the next step's predictor.
    before: Vec<Vec<f64>>,
    /// The last three increments of each SDIRK stage (most recent last), the same predictor
    /// per stage.
    stages: [Vec<Vec<f64>>; 2],
    /// Steps since the Newton matrix was prepared.
    age: usize,
    last_iterations: usize,
    /// The fewest iterations of a step solved with the current Newton matrix.
    fewest_since_refresh: usize,
    /// Newton matrices prepared.
    refreshes: usize,
    /// The contraction rate the last steps showed: set by a step that measured two ratios
    /// or more, only raised by one that measured one (a first ratio may understate the
    /// rate). It is kept across a refresh for age (an aged matrix contracts no faster than
    /// a fresh one, so it is the cautious guess) and dropped when a step failed with the
    /// old matrix. SDIRK's two stages share it: they solve with the same matrix and step.
    prior_rate: Option<f64>,
    iterations_total: usize,
    iterations_max: usize,
    /// The trajectory this run follows, and the one it records.
    follow: Option<&'a Trajectory>,
    recorded: Option<Trajectory>,
    /// Implicit solves so far (the index into the followed trajectory).
    solves: usize,
    /// Per stage (one for the midpoint rule, two for SDIRK), the last converged increment
    /// minus the followed one: the perturbation carried into the next predictor.
    offsets: [Vec<f64>; 2],
}

impl<'a> Stepper<'a> {
    /// A stepper at the state `(theta, x)` whose Newton matrix is yet to be prepared.
    fn new(dyn_: &'a mut dyn Dynamics, opts: &'a SimOptions, h: f64, theta: Vec<f64>, x: Vec<f64>) -> Self {
        let (nt, nx) = (theta.len(), x.len());
        Stepper {
            dyn_,
            opts,
            h,
            nt,
            theta,
            x,
            delta: vec![0.0; nx],
            theta_m: vec![0.0; nt],
            x_m: vec![0.0; nx],
            before: Vec::new(),
            stages: [Vec::new(), Vec::new()],
            age: usize::MAX,
            last_iterations: 0,
            fewest_since_refresh: usize::MAX,
            refreshes: 0,
            prior_rate: None,
            iterations_total: 0,
            iterations_max: 0,
            follow: None,
            recorded: None,
            solves: 0,
            offsets: [vec![0.0; nx], vec![0.0; nx]],
        }
    }

    /// Follows and records trajectories as `guide` says (`solves` of them expected).
    fn guided(mut self, guide: Guide<'a>, solves: usize) -> Self {
        let width = self.x.len();
        self.follow = guide.follow;
        self.recorded = guide.record.then(|| Trajectory::with_capacity(width, solves));
        self
    }

    /// The stage slot of the current solve (SDIRK alternates two stages).
    fn slot(&self) -> usize {
        match self.opts.scheme {
            Scheme::Midpoint => 0,
            Scheme::Sdirk2 => self.solves % 2,
        }
    }

    /// Replaces the predictor by the followed trajectory's increment plus the perturbation
    /// of the last solve of the same stage, when there is a followed increment.
    fn follow_predictor(&mut self) {
        let (i, slot) = (self.solves, self.slot());
        if let Some(g) = self.follow.and_then(|t| t.increment(i, self.delta.len())) {
            for ((d, gi), o) in self.delta.iter_mut().zip(g).zip(&self.offsets[slot]) {
                *d = gi + o;
            }
        }
    }

    /// Records the converged increment and its perturbation from the followed one.
    fn after_solve(&mut self) {
        let (i, slot) = (self.solves, self.slot());
        if let Some(g) = self.follow.and_then(|t| t.increment(i, self.delta.len())) {
            for ((o, gi), d) in self.offsets[slot].iter_mut().zip(g).zip(&self.delta) {
                *o = d - gi;
            }
        }
        if let Some(r) = &mut self.recorded {
            r.push(&self.delta);
        }
        self.solves += 1;
    }

    /// Simplified Newton on the midpoint equations with the prepared matrix.
    fn newton(&mut self, bu: &[f64]) -> Newton {
        let (h, nt) = (self.h, self.nt);
        let mut prev = f64::INFINITY;
        // the ratios of successive corrections: the contraction this step shows
        let mut ratios: Vec<f64> = Vec::with_capacity(self.opts.max_newton);
        for it in 1..=self.opts.max_newton {
            let mut r = self.dyn_.residual(&self.theta_m, &self.x_m, &self.delta, bu, h);
            self.dyn_.solve(&mut r);
            for (d, c) in self.delta.iter_mut().zip(&r) {
                *d -= c;
            }
            midpoint(h, nt, &self.delta, &self.theta, &self.x, &mut self.theta_m, &mut self.x_m);
            let scale = self.x.iter().zip(&self.delta).map(|(a, b)| (a + b).abs()).fold(0.0f64, f64::max);
            let corr = max_abs(&r);
            if !(corr.is_finite() && r.iter().all(|v| v.is_finite())) {
                return Newton::Diverged;
            }
            let tol = self.opts.newton_tol * scale;
            let stalled =
                it > STALL_MIN_ITERATIONS && corr > STALL_RATIO * prev && corr <= STALL_TOLERANCE_FACTOR * tol;
            if prev.is_finite() && prev > 0.0 {
                ratios.push(corr / prev);
            }
            if error_left(corr, &ratios, self.prior_rate) <= tol || corr == 0.0 || stalled {
                self.remember_rate(&ratios);
                return Newton::Converged(it);
            }
            prev = corr;
        }
        Newton::Exhausted(self.opts.max_newton)
    }

    /// When [`audit::WORST`] is on, measures the error an accepted step left by one more
    /// correction (which the state does not take), relative to the tolerance, and keeps the
    /// largest.
    #[cfg(test)]
    fn audit_error_left(&mut self, bu: &[f64]) {
        if audit::WORST.with(|w| w.get()).is_none() {
            return;
        }
        let mut r = self.dyn_.residual(&self.theta_m, &self.x_m, &self.delta, bu, self.h);
        self.dyn_.solve(&mut r);
        let scale = self.x.iter().zip(&self.delta).map(|(a, b)| (a + b).abs()).fold(0.0f64, f64::max);
        let left = max_abs(&r) / (self.opts.newton_tol * scale);
        audit::WORST.with(|w| w.set(w.get().map(|m| m.max(left))));
    }

    /// Updates the prior rate from a converged step's ratios (zero ratios, from an exact
    /// correction, say nothing about the rate).
    fn remember_rate(&mut self, ratios: &[f64]) {
        let measured: Vec<f64> = ratios.iter().copied().filter(|r| *r > 0.0).collect();
        self.prior_rate = match measured.as_slice() {
            [] => self.prior_rate,
            [a] => Some(self.prior_rate.map_or(*a, |p| p.max(*a))),
            more => more.iter().copied().reduce(f64::max),
        };
    }

    fn refresh(&mut self) -> Result<(), SimError> {
        self.dyn_.prepare(&self.theta_m, &self.x_m, self.h)?;
        self.age = 0;
        self.fewest_since_refresh = usize::MAX;
        self.refreshes += 1;
        Ok(())
    }

    /// Solves the step whose midpoint is at `t_m` for `delta` (from the previous increment
    /// as predictor); a failure with a reused matrix is retried once with a fresh one.
    fn solve_step(&mut self, kind: ModelKind, t_m: f64, bu: &[f64]) -> Result<(), SimError> {
        self.follow_predictor();
        let start = self.delta.clone();
        midpoint(self.h, self.nt, &self.delta, &self.theta, &self.x, &mut self.theta_m, &mut self.x_m);
        if self.age >= self.opts.jacobian_reuse.max(1)
            || self.last_iterations > self.fewest_since_refresh.saturating_add(AGED_EXTRA_ITERATIONS)
        {
            self.refresh()?;
        }
        let mut outcome = self.newton(bu);
        let mut used = 0;
        if let (Newton::Exhausted(it), true) = (&outcome, self.age > 0) {
            used = *it;
            self.delta.copy_from_slice(&start);
            midpoint(self.h, self.nt, &self.delta, &self.theta, &self.x, &mut self.theta_m, &mut self.x_m);
            self.refresh()?;
            // the old matrix's rate says nothing about the state that made it fail
            self.prior_rate = None;
            outcome = self.newton(bu);
        }
        #[cfg(test)]
        if matches!(outcome, Newton::Converged(_)) {
            self.audit_error_left(bu);
        }
        let it = match outcome {
            Newton::Converged(it) => {
                // the baseline counts only iterations with the current matrix (not a failed
                // attempt with the one before)
                self.fewest_since_refresh = self.fewest_since_refresh.min(it);
                used + it
            }
            Newton::Exhausted(it) => {
                return Err(SimError::NoConvergence { model: kind, t: t_m, iterations: used + it })
            }
            Newton::Diverged => return Err(SimError::Unstable { model: kind, t: t_m }),
        };
        self.after_solve();
        self.age += 1;
        self.last_iterations = it;
        self.iterations_total += it;
        self.iterations_max = self.iterations_max.max(it);
        Ok(())
    }

    /// Moves to the end of the solved step.
    fn advance(&mut self) {
        for i in 0..self.nt {
            self.theta[i] += self.h * self.x_m[i];
        }
        for (xi, d) in self.x.iter_mut().zip(&self.delta) {
            *xi += d;
        }
    }

    /// The predictor of SDIRK stage `s`: its last three increments extrapolated
    /// quadratically, or as many as it has (before that, the previous stage's).
    fn predict_stage(&mut self, s: usize) {
        if let Some((last, before)) = self.stages[s].split_last() {
            self.delta.copy_from_slice(last);
            extrapolate(&mut self.delta, before);
        }
    }

    /// Keeps the converged increment of SDIRK stage `s` for its next predictor.
    fn remember_stage(&mut self, s: usize) {
        let history = &mut self.stages[s];
        if history.len() == 3 {
            history.remove(0);
        }
        history.push(self.delta.clone());
    }

    /// One step of length `h` of the two-stage SDIRK method from `t0` (the stepper's own
    /// `h` is the stage step `2 gamma h`): stage `i` solves
    /// `X_i' = f(Theta_i, X_i)` with `X_i = xb_i + gamma h X_i'`, `Theta_i = thb_i + gamma h X_i`,
    /// which is a midpoint solve of length `2 gamma h` from the base `(thb_i, xb_i)`: the
    /// state for stage 1, `(theta + (1 - gamma) h X_1, x + (1 - gamma) h X_1')` for stage 2.
    /// The method is stiffly accurate: the step ends at stage 2. Returns the stages
    /// `(Theta_i, X_i, B u(t_i))` with the weights `1 - gamma`, `gamma` of the quadratures.
    fn sdirk_step(
        &mut self,
        kind: ModelKind,
        t0: f64,
        h: f64,
        input: &dyn Fn(f64) -> Vec<f64>,
    ) -> Result<[Stage; 2], SimError> {
        let g = SDIRK2_GAMMA;
        let (theta0, x0) = (self.theta.clone(), self.x.clone());
        let bu1 = self.dyn_.input_force(&input(t0 + g * h));
        self.predict_stage(0);
        self.solve_step(kind, t0 + g * h, &bu1)?;
        self.remember_stage(0);
        let first = Stage { weight: 1.0 - g, theta: self.theta_m.clone(), x: self.x_m.clone(), bu: bu1 };
        let hs = self.h;
        for ((t, t0i), w) in self.theta.iter_mut().zip(&theta0).zip(&first.x) {
            *t = t0i + (1.0 - g) * h * w;
        }
        for ((xi, x0i), d) in self.x.iter_mut().zip(&x0).zip(&self.delta) {
            *xi = x0i + (1.0 - g) * h * d / hs;
        }
        let bu2 = self.dyn_.input_force(&input(t0 + h));
        self.predict_stage(1);
        self.solve_step(kind, t0 + h, &bu2)?;
        self.remember_stage(1);
        let second = Stage { weight: g, theta: self.theta_m.clone(), x: self.x_m.clone(), bu: bu2 };
        self.theta.copy_from_slice(&second.theta);
        self.x.copy_from_slice(&second.x);
        Ok([first, second])
    }
}

impl Stepper<'_> {
    /// One step of length `h` from `t0 + step h` by the options' scheme; the integrands at
    /// its quadrature points go into `sums` (the forward velocity only where `forward` is
    /// given: the averaging window).
    fn step(
        &mut self,
        kind: ModelKind,
        (t0, step, h): (f64, usize, f64),
        input: &dyn Fn(f64) -> Vec<f64>,
        (axes, forward): (&[usize], Option<usize>),
        sums: &mut Sums,
    ) -> Result<(), SimError> {
        match self.opts.scheme {
            Scheme::Midpoint => {
                let t_m = t0 + (step as f64 + 0.5) * h;
                let bu = self.dyn_.input_force(&input(t_m));
                // predictor: the last three increments extrapolated quadratically (third
                // order in h; the last increment alone is first order), which saves Newton
                // iterations (before the first solved step `delta` is a zero guess, not an
                // increment)
                let last = (self.iterations_total > 0).then(|| self.delta.clone());
                extrapolate(&mut self.delta, &self.before);
                self.solve_step(kind, t_m, &bu)?;
                if let Some(last) = last {
                    if self.before.len() == 2 {
                        self.before.remove(0);
                    }
                    self.before.push(last);
                }
                sums.add(h, &*self.dyn_, (&self.theta_m, &self.x_m, &bu), (axes, forward));
                self.advance();
            }
            Scheme::Sdirk2 => {
                for s in &self.sdirk_step(kind, t0 + step as f64 * h, h, input)? {
                    sums.add(h * s.weight, &*self.dyn_, (&s.theta, &s.x, &s.bu), (axes, forward));
                }
            }
        }
        Ok(())
    }
}

/// Extrapolates the increment sequence `before..., last` (oldest first, `last` in `delta`)
/// one step ahead: the polynomial through the last three (quadratic), two (linear) or one
/// (constant) of them, evaluated at the next step.
fn extrapolate(delta: &mut [f64], before: &[Vec<f64>]) {
    match before {
        [.., b2, b1] => {
            for ((d, p1), p2) in delta.iter_mut().zip(b1).zip(b2) {
                *d = 3.0 * *d - 3.0 * p1 + p2;
            }
        }
        [b1] => {
            for (d, p1) in delta.iter_mut().zip(b1) {
                *d = 2.0 * *d - p1;
            }
        }
        [] => {}
    }
}

/// What a run integrates over time, by the scheme's quadrature: actuator work, dissipated
/// energy, the centre of mass's displacement and the forward velocity's integral.
#[derive(Default)]
struct Sums {
    work: f64,
    diss: f64,
    pos: [f64; 3],
    sum_v: f64,
}

impl Sums {
    /// Adds `w` times the integrands at the point `(theta, x)` with the input force `bu`
    /// (`axes`: the inertial axis of each velocity in `x` after theta'; `forward`: the
    /// forward velocity's index in `x`, when it is being averaged).
    fn add(
        &mut self,
        w: f64,
        dyn_: &dyn Dynamics,
        (theta, x, bu): (&[f64], &[f64], &[f64]),
        (axes, forward): (&[usize], Option<usize>),
    ) {
        let nt = theta.len();
        self.work += w * x[..nt].iter().zip(bu).map(|(a, b)| a * b).sum::<f64>();
        self.diss += w * dyn_.dissipation(theta, x);
        for (c, &a) in axes.iter().enumerate() {
            self.pos[a] += w * x[nt + c];
        }
        if let Some(iy) = forward {
            self.sum_v += w * x[iy];
        }
    }
}

/// One stage of an SDIRK step: its point `(Theta_i, X_i)`, its input force and its weight.
struct Stage {
    weight: f64,
    theta: Vec<f64>,
    x: Vec<f64>,
    bu: Vec<f64>,
}

/// The recorded series: time, centre-of-mass velocity and position, orientation, and the
/// displacement of a few masses.
struct Recorder {
    series: TimeSeries,
    nt: usize,
    n_masses: usize,
    axes: Vec<usize>,
}

impl Recorder {
    fn record(&mut self, t: f64, theta: &[f64], x: &[f64], pos: &[f64; 3]) {
        let mut vel = [0.0; 3];
        for (c, &a) in self.axes.iter().enumerate() {
            vel[a] = x[self.nt + c];
        }
        let n = self.n_masses;
        let s = &mut self.series;
        s.t.push(t);
        s.forward_velocity.push(vel[1]);
        s.velocity.push(vel);
        s.position.push(*pos);
        s.orientation.push(if self.nt > n { [theta[n], theta[n + 1], theta[n + 2]] } else { [0.0; 3] });
        s.mass_z.push(s.mass_ids.iter().map(|&i| theta[i]).collect());
    }
}

/// The common time loop: implicit midpoint (or SDIRK) with simplified Newton.
pub(super) fn run(
    kind: ModelKind,
    dyn_: &mut dyn Dynamics,
    geometry: &Geometry,
    drive: &Drive,
    opts: &SimOptions,
    target: Option<f64>,
    observe: &mut dyn FnMut(SimProgress),
) -> Result<SimResult, SimError> {
    let nt = dyn_.n_theta();
    let axes = dyn_.v_axes().to_vec();
    let nx = nt + axes.len();
    let h = drive.period() / opts.steps_per_period as f64;
    let total = opts.periods * opts.steps_per_period;
    let input = |t: f64| drive.input(t);
    let avg_from = (opts.periods - opts.average_periods) * opts.steps_per_period;
    let forward = axes.iter().position(|&a| a == 1).map(|iy| nt + iy);
    let ids = opts.recorded_masses.clone().unwrap_or_else(|| default_recorded_masses(geometry));
    let series = TimeSeries { mass_ids: ids, ..Default::default() };
    let mut rec = Recorder { series, nt, n_masses: geometry.n_masses(), axes: axes.clone() };
    let mut x = vec![0.0; nx];
    if let Some(iy) = forward {
        x[iy] = opts.initial_forward_velocity;
    }
    let theta = vec![0.0; nt];
    rec.record(0.0, &theta, &x, &[0.0; 3]);
    let stored_initial = dyn_.stored_energy(&theta, &x);
    let mut st = Stepper::new(dyn_, opts, opts.scheme.stage_step(h), theta, x);
    let mut sums = Sums::default();
    observe(SimProgress::SetUp);
    for step in 0..total {
        let averaged = forward.filter(|_| step >= avg_from);
        st.step(kind, (0.0, step, h), &input, (&axes, averaged), &mut sums)?;
        if (step + 1) % opts.record_every == 0 || step + 1 == total {
            rec.record((step + 1) as f64 * h, &st.theta, &st.x, &sums.pos);
        }
        if (step + 1) % opts.steps_per_period == 0 {
            observe(SimProgress::Period { done: (step + 1) / opts.steps_per_period, of: opts.periods });
        }
    }
    let stored_final = st.dyn_.stored_energy(&st.theta, &st.x);
    Ok(SimResult {
        model: kind,
        omega: drive.omega,
        amplitude_scale: drive.amplitude_scale,
        periods: opts.periods,
        step: h,
        mean_velocity: sums.sum_v / ((total - avg_from) as f64 * h),
        average_periods: opts.average_periods,
        target_velocity: opts.target_velocity.or(target),
        energy: EnergyBalance::new(sums.work, sums.diss, stored_initial, stored_final),
        newton_iterations: st.iterations_total,
        max_newton_per_step: st.iterations_max,
        newton_refreshes: st.refreshes,
        series: rec.series,
    })
}

impl EnergyBalance {
    /// The balance of a run from its actuator work, dissipation and stored energies.
    pub fn new(actuator_work: f64, dissipated: f64, stored_initial: f64, stored_final: f64) -> Self {
        let residual = actuator_work - dissipated - (stored_final - stored_initial);
        let denom = actuator_work.abs().max(dissipated.abs());
        EnergyBalance {
            actuator_work,
            dissipated,
            stored_initial,
            stored_final,
            residual,
            relative_residual: if denom > 0.0 { residual.abs() / denom } else { 0.0 },
        }
    }
}

/// What one period of midpoint steps from a given state produced.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodEnd {
    /// The state `(theta, theta', v)` at the end of the period.
    pub state: Vec<f64>,
    /// Change of the centre-of-mass position `r_t` over the period (x, y, z; 0 on fixed axes).
    pub displacement: [f64; 3],
    /// Actuator work `int u^T (T_a theta') dt` over the period, J.
    pub actuator_work: f64,
    /// Dissipated energy over the period, J.
    pub dissipated: f64,
    /// Newton iterations of the implicit steps.
    pub iterations: usize,
}

/// A period's end and, when asked for, its recorded trajectory.
pub(super) type RecordedPeriod = (PeriodEnd, Option<Trajectory>);

/// `steps` steps of length `h` (of `opts.scheme`) from `state = (theta, theta', v)` at `t0`
/// with the input `u(t)`: the same steps as [`run`], started from a given state instead of rest.
pub(super) fn one_period(
    kind: ModelKind,
    dyn_: &mut dyn Dynamics,
    input: &dyn Fn(f64) -> Vec<f64>,
    (t0, h, steps): (f64, f64, usize),
    opts: &SimOptions,
    state: &[f64],
    guide: Guide<'_>,
) -> Result<RecordedPeriod, SimError> {
    let nt = dyn_.n_theta();
    let axes = dyn_.v_axes().to_vec();
    let nx = nt + axes.len();
    if state.len() != nt + nx {
        return Err(SimError::Invalid(format!("a state of length {} for {} unknowns", state.len(), nt + nx)));
    }
    let mut st = Stepper::new(dyn_, opts, opts.scheme.stage_step(h), state[..nt].to_vec(), state[nt..].to_vec())
        .guided(guide, steps * opts.scheme.stages());
    let mut sums = Sums::default();
    for step in 0..steps {
        st.step(kind, (t0, step, h), input, (&axes, None), &mut sums)?;
    }
    let mut end = st.theta;
    end.extend_from_slice(&st.x);
    let period = PeriodEnd {
        state: end,
        displacement: sums.pos,
        actuator_work: sums.work,
        dissipated: sums.diss,
        iterations: st.iterations_total,
    };
    Ok((period, st.recorded))
}

/// A check for tests: the error each accepted step leaves, measured independently of the
/// stopping rule.
#[cfg(test)]
pub(super) mod audit {
    use std::cell::Cell;

    thread_local! {
        /// `Some(worst)` turns the check on: every accepted step is followed by one more
        /// Newton correction, and the largest, over `newton_tol x scale`, is kept.
        pub(in crate::simulate) static WORST: Cell<Option<f64>> = const { Cell::new(None) };
    }
}

#[cfg(test)]
mod tests {
    use super::{error_left, extrapolate};

    /// The error estimate needs two ratios, or one and the previous step's, and a clear
    /// contraction; then it is the geometric tail of the corrections at the larger ratio.
    #[test]
    fn the_error_left_is_the_tail_of_the_corrections_once_they_contract() {
        assert_eq!(error_left(1.0, &[], None), 1.0);
        assert_eq!(error_left(1.0, &[], Some(0.01)), 1.0);
        assert_eq!(error_left(1.0, &[0.1], None), 1.0);
        let q: f64 = 0.01f64.powf(0.8);
        assert!((error_left(1.0, &[0.001], Some(0.01)) - q / (1.0 - q)).abs() < 1e-15);
        assert!((error_left(1.0, &[0.1], Some(0.01)) - 0.1 / 0.9).abs() < 1e-15);
        assert_eq!(error_left(1.0, &[0.01], Some(0.7)), 1.0);
        assert!((error_left(1.0, &[0.05, 0.1], None) - 0.1 / 0.9).abs() < 1e-15);
        assert!((error_left(1.0, &[0.05, 0.1], Some(0.4)) - 0.1 / 0.9).abs() < 1e-15);
        assert!((error_left(2.0, &[0.9, 0.1, 0.05], None) - 2.0 * 0.1 / 0.9).abs() < 1e-15);
        assert_eq!(error_left(1.0, &[0.6, 0.1], None), 1.0);
    }

    /// The predictor is exact on sequences of the degree its history allows: quadratic with
    /// three increments, linear with two, constant with one.
    #[test]
    fn the_predictor_continues_polynomial_sequences() {
        let seq = |k: f64| vec![1.0 + 2.0 * k - 0.5 * k * k, -3.0 + 0.25 * k * k];
        let mut d = seq(2.0);
        extrapolate(&mut d, &[seq(0.0), seq(1.0)]);
        for (a, b) in d.iter().zip(seq(3.0)) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let line = |k: f64| vec![4.0 - k, 0.5 * k];
        let mut d = line(1.0);
        extrapolate(&mut d, &[line(0.0)]);
        assert_eq!(d, line(2.0));
        let mut d = vec![7.0, 8.0];
        extrapolate(&mut d, &[]);
        assert_eq!(d, vec![7.0, 8.0]);
    }
}
