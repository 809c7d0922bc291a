//! Periodic states of the parameter points and the exact-to-rounding gradient of their
//! speed (docs/refinement.md#gradients).
//!
//! The speed of the periodic state `x*(p)` is `v(p) = |D(x*, p)| / T`, `D` the displacement
//! over one period. With `Phi(x*, p) = x*`, the implicit function theorem gives
//! `(I - Phi_x) x*_p = Phi_p` and `D_p total = D_x x*_p + D_p`; both Jacobians are applied
//! as directional differences of the discrete period map: `Phi_p` (one direction per
//! parameter) by central differences (second order), the Krylov vectors of `Phi_x` by
//! one-sided differences from the stored end of the periodic state's period (one period
//! each). All right-hand sides share one recycled Krylov basis (GCR: a vector found for one
//! parameter serves every other), and the neutral body angles are held as in the shooting.

use super::space::ParamSpace;
use super::RefineError;
use crate::bilinear::BilinearModel;
use crate::periodic::{neutral_coordinates, periodic_state, pin, PeriodicOptions, PeriodicState, Start};
use crate::simulate::{ModelKind, PeriodEnd, PeriodMap, Trajectory};

/// Relative step of the central directional differences (the input sensitivities).
const CENTRAL_STEP: f64 = 1e-5;
/// Relative step of the one-sided differences of the Krylov vectors (from the stored end of
/// the periodic state's period: one period per vector).
const FORWARD_STEP: f64 = 1e-7;
/// The perturbation scale when the state is (nearly) zero.
const MIN_SCALE: f64 = 1e-6;
/// Relative residual of the sensitivity solves.
pub(crate) const SENSITIVITY_TOL: f64 = 1e-7;
/// Most recycled Krylov vectors of one gradient. GCR's residual is never above that of the
/// plain fixed-point iteration `s <- Phi_x s + b` (its iterates lie in the same Krylov
/// space), which converges at the largest Floquet multiplier per vector after a transient
/// the non-normal map makes long. On the paper model at w = 39.88 (every lattice mode at
/// `exp(-a T / 2) = 0.31`, strongly non-normal) 60 vectors ended at a relative residual of
/// 5.7e-2 and 240 reach the tolerance (docs/refinement.md#why-the-sensitivity-solve-stalls).
/// The memory is three state vectors per recycled vector.
const MAX_RECYCLED: usize = 240;
/// A sensitivity solve that used every vector is accepted down to this relative residual:
/// such a gradient still gives descent directions (every accepted step lowers the effort),
/// the optimizer just cannot certify the KKT tolerance. The residual reached is reported
/// (`refinement.gradient_residual`).
const SENSITIVITY_ACCEPT: f64 = 5e-2;
/// Arnoldi steps of the stability check of an intermediate periodic state.
const STABILITY_DIM: usize = 6;
/// A periodic state whose largest Floquet multiplier modulus exceeds this is unstable.
pub const UNSTABLE: f64 = 1.0;

/// The periodic states met so far and the cost counters.
pub struct Evaluator<'a> {
    kind: ModelKind,
    model: &'a BilinearModel,
    space: &'a ParamSpace,
    opts: PeriodicOptions,
    map: PeriodMap,
    pinned: Vec<usize>,
    /// The last converged point and its state (the warm start of the next).
    last: Option<(Vec<f64>, PeriodicState)>,
    /// Periodic solves made.
    pub solves: usize,
    /// Periods integrated in all.
    pub periods: usize,
    /// The largest relative residual any sensitivity solve ended at.
    sensitivity_residual: f64,
}

/// A periodic state at a parameter point.
#[derive(Clone, Debug)]
pub struct Point {
    /// The parameters.
    pub p: Vec<f64>,
    /// The periodic state.
    pub state: PeriodicState,
}

impl Point {
    /// The speed `|mean velocity|`, m/s.
    pub fn speed(&self) -> f64 {
        self.state.speed
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<'a> Evaluator<'a> {
    /// An evaluator of `kind` states for `model` on `space`, the shooting settings `opts`.
    pub fn new(
        kind: ModelKind,
        model: &'a BilinearModel,
        space: &'a ParamSpace,
        opts: PeriodicOptions,
    ) -> Result<Self, RefineError> {
        let period = 2.0 * std::f64::consts::PI / space.omega;
        let map =
            PeriodMap::with_scheme(kind, model, (period, opts.steps_per_period), opts.step_tolerance, opts.scheme)
                .map_err(|e| RefineError::Periodic(e.into()))?;
        let pinned = neutral_coordinates(kind, model);
        Ok(Evaluator {
            kind,
            model,
            space,
            opts,
            map,
            pinned,
            last: None,
            solves: 0,
            periods: 0,
            sensitivity_residual: 0.0,
        })
    }

    /// Sets the shooting tolerance of the next periodic states.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.opts.tolerance = tolerance;
    }

    /// Forgets the warm start (the next state starts from the linear prediction).
    pub fn forget(&mut self) {
        self.last = None;
    }

    /// Seeds the warm start with a known state (for example the bilinear prediction's orbit).
    pub fn seed(&mut self, point: Point) {
        self.last = Some((point.p, point.state));
    }

    /// The start of the shooting at `p`: the last state scaled by `|p| / |p_last|` (theta
    /// and its rate linearly, the speed quadratically), or the linear prediction.
    fn warm_start(&self, p: &[f64], shape: Option<&[num_complex::Complex64]>) -> Start {
        match (&self.last, shape) {
            (Some((pl, st)), _) => {
                let s = norm(p) / norm(pl).max(f64::MIN_POSITIVE);
                let nt = st.n_theta;
                let x = st.state.iter().enumerate().map(|(i, v)| if i < 2 * nt { s * v } else { s * s * v }).collect();
                Start::State(x)
            }
            (None, Some(th)) => Start::Shape(th.to_vec()),
            (None, None) => Start::Rest,
        }
    }

    /// The stable periodic state at `p` (warm-started; `shape` is the linear prediction of
    /// the first harmonic's response for a cold start). `floquet` asks for the full Floquet
    /// analysis (otherwise a few Arnoldi steps, enough to find an unstable multiplier). An
    /// unstable state is an error: a gait whose steady state is unstable cannot be deployed
    /// (a simulation from rest leaves it), so for the refinement it does not exist.
    pub fn point(
        &mut self,
        p: &[f64],
        shape: Option<&[num_complex::Complex64]>,
        floquet: bool,
    ) -> Result<Point, RefineError> {
        let forcing = self.space.forcing(p);
        let start = self.warm_start(p, shape);
        let mut opts = self.opts.clone();
        if !floquet {
            opts.floquet_dim = STABILITY_DIM;
        }
        self.solves += 1;
        let st = periodic_state(self.kind, self.model, &forcing, &start, &opts).map_err(RefineError::Periodic)?;
        self.periods += st.period_evaluations;
        if st.floquet_max > UNSTABLE {
            return Err(RefineError::Unstable { floquet_max: st.floquet_max, speed: st.speed });
        }
        self.last = Some((p.to_vec(), st.clone()));
        Ok(Point { p: p.to_vec(), state: st })
    }

    /// `(dPhi, dD)` along `(d, dp)` at `(x, p)` by central differences (both periods follow
    /// the trajectory `near` of the period from `(x, p)`).
    fn action(
        &mut self,
        (x, p): (&[f64], &[f64]),
        (d, dp): (&[f64], &[f64]),
        near: &Trajectory,
    ) -> Result<(Vec<f64>, [f64; 3]), RefineError> {
        let d = pin(d, &self.pinned);
        let nd = (norm(&d).powi(2) + norm(dp).powi(2)).sqrt();
        if nd == 0.0 {
            return Ok((vec![0.0; x.len()], [0.0; 3]));
        }
        let scale = (norm(x).powi(2) + norm(p).powi(2)).sqrt().max(MIN_SCALE);
        let eps = CENTRAL_STEP * scale / nd;
        let mut ends = Vec::with_capacity(2);
        for sign in [1.0, -1.0] {
            let xs: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + sign * eps * b).collect();
            let ps: Vec<f64> = p.iter().zip(dp).map(|(a, b)| a + sign * eps * b).collect();
            let forcing = self.space.forcing(&ps);
            let input = |t: f64| forcing.input(t);
            self.periods += 1;
            ends.push(self.map.apply_near(&xs, &input, near).map_err(|e| RefineError::Periodic(e.into()))?);
        }
        let ds = ends[0].state.iter().zip(&ends[1].state).map(|(a, b)| (a - b) / (2.0 * eps)).collect();
        let dd = [0, 1, 2].map(|i| (ends[0].displacement[i] - ends[1].displacement[i]) / (2.0 * eps));
        Ok((ds, dd))
    }

    /// `(dPhi, dD)` along `(d, 0)` at `(x, p)` by one-sided differences from the period
    /// `base` (its end and trajectory; the perturbed period follows the trajectory).
    fn forward_action(
        &mut self,
        (x, p): (&[f64], &[f64]),
        base: &(PeriodEnd, Trajectory),
        d: &[f64],
    ) -> Result<(Vec<f64>, [f64; 3]), RefineError> {
        let d = pin(d, &self.pinned);
        let nd = norm(&d);
        if nd == 0.0 {
            return Ok((vec![0.0; x.len()], [0.0; 3]));
        }
        let eps = FORWARD_STEP * norm(x).max(MIN_SCALE) / nd;
        let xs: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + eps * b).collect();
        let forcing = self.space.forcing(p);
        let input = |t: f64| forcing.input(t);
        self.periods += 1;
        let end = self.map.apply_near(&xs, &input, &base.1).map_err(|e| RefineError::Periodic(e.into()))?;
        let ds = end.state.iter().zip(&base.0.state).map(|(a, b)| (a - b) / eps).collect();
        let dd = [0, 1, 2].map(|i| (end.displacement[i] - base.0.displacement[i]) / eps);
        Ok((ds, dd))
    }

    /// The largest relative residual any sensitivity solve ended at.
    pub fn worst_sensitivity_residual(&self) -> f64 {
        self.sensitivity_residual
    }

    /// The gradient of the speed `v(p)` at the periodic state `pt`.
    pub fn speed_gradient(&mut self, pt: &Point) -> Result<Vec<f64>, RefineError> {
        let t = pt.state.period;
        let x = pt.state.state.clone();
        let disp: Vec<f64> = pt.state.mean_velocity.iter().map(|v| v * t).collect();
        let dn = norm(&disp);
        if dn == 0.0 {
            return Err(RefineError::Invalid("the periodic state does not move: no speed gradient".into()));
        }
        let n = self.space.dim();
        let forcing = self.space.forcing(&pt.p);
        let input = |t: f64| forcing.input(t);
        self.periods += 1;
        let base = self.map.apply_recorded(&x, &input).map_err(|e| RefineError::Periodic(e.into()))?;
        let mut basis = Recycled { steps: self.map.steps(), scheme: self.map.scheme(), ..Recycled::default() };
        let mut grad = Vec::with_capacity(n);
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let (b, bd) = self.action((&x, &pt.p), (&vec![0.0; x.len()], &e), &base.1)?;
            let xd = basis.solve(&b, &mut |u: &[f64]| {
                let (ju, jd) = self.forward_action((&x, &pt.p), &base, u)?;
                Ok((u.iter().zip(&ju).map(|(a, b)| a - b).collect(), jd))
            })?;
            let dd: Vec<f64> = (0..3).map(|i| bd[i] + xd[i]).collect();
            grad.push(dot(&disp, &dd) / (dn * t));
        }
        self.sensitivity_residual = self.sensitivity_residual.max(basis.worst);
        Ok(grad)
    }
}

/// A GCR basis of `A = I - Phi_x P` recycled across right-hand sides: pairs `(u, c = A u,
/// dD(P u))` with the `c` orthonormal.
#[derive(Default)]
struct Recycled {
    /// Steps per period of the map (for the message when the solve stalls).
    steps: usize,
    /// The map's time-stepping rule (for the same message).
    scheme: crate::simulate::Scheme,
    pairs: Vec<(Vec<f64>, Vec<f64>, [f64; 3])>,
    /// The largest relative residual a solve ended at.
    worst: f64,
}

type Action<'b> = dyn FnMut(&[f64]) -> Result<(Vec<f64>, [f64; 3]), RefineError> + 'b;

impl Recycled {
    /// Solves `A s = b` to [`SENSITIVITY_TOL`] and returns `D_x P s` (the displacement
    /// change the state sensitivity causes).
    fn solve(&mut self, b: &[f64], op: &mut Action<'_>) -> Result<[f64; 3], RefineError> {
        let bn = norm(b);
        let mut r = b.to_vec();
        let mut xd = [0.0; 3];
        if bn == 0.0 {
            return Ok(xd);
        }
        let project = |pair: &(Vec<f64>, Vec<f64>, [f64; 3]), r: &mut Vec<f64>, xd: &mut [f64; 3]| {
            let a = dot(&pair.1, r);
            for (ri, ci) in r.iter_mut().zip(&pair.1) {
                *ri -= a * ci;
            }
            for (x, p) in xd.iter_mut().zip(&pair.2) {
                *x += a * p;
            }
        };
        for pair in &self.pairs {
            project(pair, &mut r, &mut xd);
        }
        while norm(&r) > SENSITIVITY_TOL * bn {
            if self.pairs.len() >= MAX_RECYCLED && norm(&r) <= SENSITIVITY_ACCEPT * bn {
                break;
            }
            if self.pairs.len() >= MAX_RECYCLED {
                let hint = match self.scheme {
                    crate::simulate::Scheme::Midpoint => format!(
                        "with {} steps per period the midpoint rule leaves the lattice modes it does not \
                         resolve nearly undamped: try --scheme sdirk2 (L-stable) or a larger --steps-per-period",
                        self.steps
                    ),
                    crate::simulate::Scheme::Sdirk2 => format!(
                        "the period map at {} steps per period has more slow directions than the basis holds: \
                         try a larger --steps-per-period",
                        self.steps
                    ),
                };
                return Err(RefineError::Invalid(format!(
                    "the sensitivity solve reached the relative residual {:.2e} with {MAX_RECYCLED} Krylov \
                     vectors (target {SENSITIVITY_TOL:.0e}); {hint} (docs/refinement.md#why-the-sensitivity-solve-stalls)",
                    norm(&r) / bn
                )));
            }
            let mut u = r.clone();
            let (mut c, mut du) = op(&u)?;
            for (pu, pc, pd) in &self.pairs {
                let beta = dot(&c, pc);
                for (ci, x) in c.iter_mut().zip(pc) {
                    *ci -= beta * x;
                }
                for (ui, x) in u.iter_mut().zip(pu) {
                    *ui -= beta * x;
                }
                for i in 0..3 {
                    du[i] -= beta * pd[i];
                }
            }
            let cn = norm(&c);
            if !(cn.is_finite() && cn > 0.0) {
                return Err(RefineError::Invalid("the sensitivity solve broke down (I - dPhi singular)".into()));
            }
            let pair = (u.iter().map(|x| x / cn).collect(), c.iter().map(|x| x / cn).collect(), du.map(|x| x / cn));
            project(&pair, &mut r, &mut xd);
            self.pairs.push(pair);
        }
        self.worst = self.worst.max(norm(&r) / bn);
        Ok(xd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slow, non-normal period map in the manner of the paper model's at w = 39.88: most
    /// modes at one multiplier (0.31, `exp(-a T / 2)`), a few slower ones, and each
    /// coordinate driving the next (as the stiff joints turn positions into speeds). Its
    /// Krylov spaces need the full dimension.
    fn phi(n: usize) -> Vec<Vec<f64>> {
        let mut p = vec![vec![0.0; n]; n];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = if i < 4 { 0.75 - 0.05 * i as f64 } else { 0.31 };
            if i + 1 < n {
                row[i + 1] = 0.6;
            }
        }
        p
    }

    #[test]
    fn recycled_gcr_solves_a_slow_non_normal_map_and_reuses_its_basis() {
        let n = 120;
        let p = phi(n);
        let apply =
            |x: &[f64]| -> Vec<f64> { (0..n).map(|i| x[i] - (0..n).map(|j| p[i][j] * x[j]).sum::<f64>()).collect() };
        // the displacement read-out: the first three coordinates
        let mut op = |u: &[f64]| -> Result<(Vec<f64>, [f64; 3]), RefineError> { Ok((apply(u), [u[0], u[1], u[2]])) };
        let mut basis = Recycled::default();
        let mut sizes = Vec::new();
        for seed in 0..3 {
            let b: Vec<f64> = (0..n).map(|i| ((i * 7 + seed * 13) % 11) as f64 - 5.0).collect();
            let xd = basis.solve(&b, &mut op).expect("converges within the recycled budget");
            // the exact solution of (I - Phi) s = b by back substitution (upper triangular)
            let mut s = vec![0.0; n];
            for i in (0..n).rev() {
                let rest: f64 = (i + 1..n).map(|j| p[i][j] * s[j]).sum();
                s[i] = (b[i] + rest) / (1.0 - p[i][i]);
            }
            sizes.push(basis.pairs.len());
            let scale = s[..3].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..3 {
                assert!((xd[k] - s[k]).abs() <= 1e-5 * scale, "seed {seed}: {} vs {}", xd[k], s[k]);
            }
        }
        assert!(basis.worst <= SENSITIVITY_TOL, "residual {}", basis.worst);
        // the non-normal transient needs more vectors than the 60 the solver once kept
        // the first solve needs more vectors than the 60 the solver once kept; the later
        // right-hand sides are solved in the recycled basis
        assert!(sizes[0] > 60 && sizes[0] <= MAX_RECYCLED, "{sizes:?}");
        assert!(sizes[2] - sizes[0] < sizes[0], "the basis was not reused: {sizes:?}");
    }
}
