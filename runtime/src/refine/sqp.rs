//! The constrained optimizer: minimize the effort `f(p) = g0/2 |p|^2` subject to one
//! equality `v(p) = v_t` (docs/refinement.md#the-optimizer).
//!
//! A feasible-path SQP: every iterate lies on the constraint. At a feasible `p` the tangent
//! step solves the equality-constrained QP `min 1/2 d^T W d + grad f . d`, `grad v . d = 0`,
//! with `W` a BFGS approximation (Powell-damped) of the Hessian of the Lagrangian
//! `f - lambda (v - v_t)`, started from its bilinear estimate; the trial point is brought
//! back onto the constraint by scaling it (`v` grows about as the square of the amplitude,
//! so a 1-D secant in `s^2` converges in a few periodic solves), and accepted when the
//! effort falls by an Armijo fraction of the predicted decrease, else the step is halved.
//! It stops when the projected gradient `|grad f - lambda grad v| / |grad f|` (the KKT
//! residual) is below the tolerance.

use super::RefineError;
use nalgebra::{DMatrix, DVector};

/// What the optimizer needs from the speed: its value at a point (with whatever that point
/// carries, e.g. a periodic state) and its gradient there.
pub trait Speed {
    /// What an evaluation carries besides the speed.
    type At: Clone;
    /// `v(p)` and its evaluation.
    fn speed(&mut self, p: &[f64]) -> Result<(f64, Self::At), RefineError>;
    /// `grad v` at an evaluated point.
    fn gradient(&mut self, p: &[f64], at: &Self::At) -> Result<Vec<f64>, RefineError>;
}

/// Optimizer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SqpOptions {
    /// Stop when the KKT residual is below this.
    pub kkt_tol: f64,
    /// Most SQP iterations (gradient evaluations).
    pub max_iterations: usize,
    /// Relative tolerance of the constraint `|v - v_t| / v_t`.
    pub feasibility_tol: f64,
}

impl Default for SqpOptions {
    fn default() -> Self {
        SqpOptions { kkt_tol: 1e-3, max_iterations: 12, feasibility_tol: 1e-6 }
    }
}

/// Armijo fraction of the predicted effort decrease a step must achieve.
const ARMIJO: f64 = 1e-4;
/// Step halvings before the line search gives up.
const MAX_HALVINGS: usize = 4;
/// Most periodic solves of one restoration onto the constraint.
const MAX_RESTORE: usize = 10;
/// A restoration step changes `s^2` by at most this factor.
const MAX_SCALE_STEP: f64 = 4.0;
/// Floor of the initial Hessian's diagonal, as a fraction of `g0`.
const HESSIAN_FLOOR: f64 = 0.05;
/// Powell's damping threshold.
const POWELL: f64 = 0.2;

/// A point on the constraint.
#[derive(Clone, Debug)]
pub struct Feasible<A> {
    /// The parameters.
    pub p: Vec<f64>,
    /// The speed there.
    pub speed: f64,
    /// The evaluation.
    pub at: A,
}

/// How a restoration along a ray `s q` ended.
#[derive(Clone, Debug)]
pub enum Restored<A> {
    /// `v(s q) = v_t` within the tolerance.
    Reached(Feasible<A>),
    /// Not reached: the scales tried and their speeds, and the fastest point met.
    NotReached {
        /// `(s, v(s q))` in the order tried (a failed solve is left out).
        tried: Vec<(f64, f64)>,
        /// The fastest evaluated point, if any.
        best: Option<Feasible<A>>,
        /// Why it stopped.
        why: String,
    },
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Finds `s > 0` with `v(s q) = target`, starting at `s0` (whose evaluation may be given).
pub fn restore<S: Speed>(
    model: &mut S,
    q: &[f64],
    s0: f64,
    known: Option<(f64, S::At)>,
    target: f64,
    tol: f64,
) -> Result<Restored<S::At>, RefineError> {
    let scaled = |s: f64| q.iter().map(|x| s * x).collect::<Vec<f64>>();
    let (mut s, (mut v, mut at)) = match known {
        Some(k) => (s0, k),
        None => (s0, model.speed(&scaled(s0))?),
    };
    let mut tried = vec![(s, v)];
    let mut best = Feasible { p: scaled(s), speed: v, at: at.clone() };
    let mut prev: Option<(f64, f64)> = None;
    for _ in 0..MAX_RESTORE {
        if (v - target).abs() <= tol * target {
            return Ok(Restored::Reached(Feasible { p: scaled(s), speed: v, at }));
        }
        let s2 = s * s;
        // secant in s^2 (v is nearly linear in s^2); the pure s^2 law from one point
        let mut s2_new = match prev {
            Some((s2p, vp)) if (v - vp).abs() > 0.0 => s2 + (target - v) * (s2 - s2p) / (v - vp),
            _ if v > 0.0 => s2 * target / v,
            _ => s2 * MAX_SCALE_STEP,
        };
        if let Some((s2p, vp)) = prev {
            // the speed fell as the amplitude grew (or the reverse) below the target: turned over
            if (v - vp) * (s2 - s2p) < 0.0 && v < target && vp < target {
                return Ok(Restored::NotReached {
                    tried,
                    best: Some(best),
                    why: "the speed falls as the amplitude grows below the target (it turned over)".into(),
                });
            }
        }
        if !(s2_new.is_finite() && s2_new > 0.0) {
            s2_new = s2 * if v < target { MAX_SCALE_STEP } else { 1.0 / MAX_SCALE_STEP };
        }
        s2_new = s2_new.clamp(s2 / MAX_SCALE_STEP, s2 * MAX_SCALE_STEP);
        let s_new = s2_new.sqrt();
        match model.speed(&scaled(s_new)) {
            Ok((vn, an)) => {
                prev = Some((s2, v));
                (s, v, at) = (s_new, vn, an);
                tried.push((s, v));
                if v > best.speed {
                    best = Feasible { p: scaled(s), speed: v, at: at.clone() };
                }
            }
            Err(e) => {
                return Ok(Restored::NotReached {
                    tried,
                    best: Some(best),
                    why: format!("no periodic state at the scale {s_new:.4}: {e}"),
                })
            }
        }
    }
    // the loop's last solve is tested here (the loop tests each solve on its next pass)
    if (v - target).abs() <= tol * target {
        return Ok(Restored::Reached(Feasible { p: scaled(s), speed: v, at }));
    }
    Ok(Restored::NotReached { tried, best: Some(best), why: format!("{MAX_RESTORE} scales did not reach it") })
}

/// How the optimizer ended.
#[derive(Clone, Debug)]
pub struct SqpOutcome<A> {
    /// The last accepted (feasible) point.
    pub point: Feasible<A>,
    /// Its effort `g0/2 |p|^2`.
    pub effort: f64,
    /// Its KKT residual.
    pub kkt: f64,
    /// SQP iterations made (gradient evaluations).
    pub iterations: usize,
    /// Whether the KKT residual reached the tolerance.
    pub converged: bool,
    /// Why it stopped, when it did not converge.
    pub stop: Option<String>,
    /// `(effort, speed, kkt)` per iteration.
    pub history: Vec<(f64, f64, f64)>,
}

/// The initial Hessian of the Lagrangian from the bilinear estimate: `f` has `g0 I`, the
/// speed about `2 v_t thrust_k / thrust_0` per parameter (thrust = bilinear speed per unit
/// coefficient squared), and `lambda = g0 / (2 v_t)` at the bilinear optimum, so
/// `W_kk = g0 (1 - thrust_k / thrust_0)`, floored to keep `W` positive definite.
pub fn initial_hessian(g0: f64, thrust: &[f64]) -> DMatrix<f64> {
    let t0 = thrust.first().copied().filter(|t| *t > 0.0).unwrap_or(1.0);
    let d: Vec<f64> = thrust.iter().map(|t| (g0 * (1.0 - t / t0)).max(HESSIAN_FLOOR * g0)).collect();
    DMatrix::from_diagonal(&DVector::from_vec(d))
}

/// Minimizes `g0/2 |p|^2` subject to `v(p) = target` from the feasible `start`.
pub fn minimize<S: Speed>(
    model: &mut S,
    g0: f64,
    start: Feasible<S::At>,
    w0: DMatrix<f64>,
    target: f64,
    opts: &SqpOptions,
) -> Result<SqpOutcome<S::At>, RefineError> {
    let effort = |p: &[f64]| 0.5 * g0 * dot(p, p);
    let mut cur = start;
    let mut w = w0.clone();
    let mut history = Vec::new();
    let mut last: Option<(Vec<f64>, Vec<f64>)> = None; // previous (p, grad v)
    let mut iterations = 0;
    loop {
        let g = match model.gradient(&cur.p, &cur.at) {
            Ok(g) => g,
            // without a gradient the last feasible point is the answer, not converged
            Err(e) => {
                let why = format!("no speed gradient at iteration {}: {e}", iterations + 1);
                return Ok(SqpOutcome {
                    effort: effort(&cur.p),
                    point: cur,
                    kkt: f64::NAN,
                    iterations,
                    converged: false,
                    stop: Some(why),
                    history,
                });
            }
        };
        iterations += 1;
        let gf: Vec<f64> = cur.p.iter().map(|x| g0 * x).collect();
        let gg = dot(&g, &g);
        if !(gg.is_finite() && gg > 0.0) {
            return Err(RefineError::Invalid("the speed gradient vanished".into()));
        }
        let lambda = dot(&gf, &g) / gg;
        let proj: Vec<f64> = gf.iter().zip(&g).map(|(a, b)| a - lambda * b).collect();
        let kkt = norm(&proj) / norm(&gf).max(f64::MIN_POSITIVE);
        history.push((effort(&cur.p), cur.speed, kkt));
        let done = |converged, stop: Option<String>, cur: Feasible<S::At>, history| SqpOutcome {
            effort: effort(&cur.p),
            point: cur,
            kkt,
            iterations,
            converged,
            stop,
            history,
        };
        if kkt <= opts.kkt_tol {
            return Ok(done(true, None, cur, history));
        }
        if iterations >= opts.max_iterations {
            let why = format!("{iterations} iterations without reaching the KKT tolerance {:.0e}", opts.kkt_tol);
            return Ok(done(false, Some(why), cur, history));
        }
        if let Some((pp, gp)) = &last {
            bfgs_update(&mut w, &w0, &cur.p, pp, &g, gp, g0, lambda);
        }
        let d = tangent_step(&w, &gf, &g);
        let slope = dot(&gf, &d);
        let mut alpha = 1.0;
        let mut accepted = None;
        let mut failure = String::from("no trial lowered the effort");
        for _ in 0..=MAX_HALVINGS {
            let q: Vec<f64> = cur.p.iter().zip(&d).map(|(a, b)| a + alpha * b).collect();
            // a trial without a (stable) periodic state or off the reachable set is a failed step
            match restore(model, &q, 1.0, None, target, opts.feasibility_tol) {
                Ok(Restored::Reached(f)) if effort(&f.p) <= effort(&cur.p) + ARMIJO * alpha * slope => {
                    accepted = Some(f);
                    break;
                }
                Ok(Restored::Reached(_)) => failure = "the shortest trial step did not lower the effort".into(),
                Ok(Restored::NotReached { why, .. }) => failure = why,
                Err(e) => failure = e.to_string(),
            }
            alpha *= 0.5;
        }
        match accepted {
            Some(f) => {
                last = Some((cur.p.clone(), g));
                cur = f;
            }
            None => {
                let why = format!(
                    "the line search found no lower effort on the constraint (KKT residual {kkt:.2e}; last trial: \
                     {failure})"
                );
                return Ok(done(false, Some(why), cur, history));
            }
        }
    }
}

/// The tangent QP step `d = -W^-1 (gf - mu g)` with `g . d = 0`.
fn tangent_step(w: &DMatrix<f64>, gf: &[f64], g: &[f64]) -> Vec<f64> {
    let n = gf.len();
    let chol = nalgebra::Cholesky::new(w.clone())
        .or_else(|| nalgebra::Cholesky::new(DMatrix::identity(n, n)))
        .expect("the identity has a Cholesky factor");
    let wf = chol.solve(&DVector::from_column_slice(gf));
    let wg = chol.solve(&DVector::from_column_slice(g));
    let gv = DVector::from_column_slice(g);
    let mu = gv.dot(&wf) / gv.dot(&wg);
    (0..n).map(|i| -(wf[i] - mu * wg[i])).collect()
}

/// Powell-damped BFGS update of the Lagrangian Hessian with the step `p - pp` and the change
/// of `grad L = g0 p - lambda grad v`; falls back to `w0` if `W` loses definiteness.
#[allow(clippy::too_many_arguments)]
fn bfgs_update(
    w: &mut DMatrix<f64>,
    w0: &DMatrix<f64>,
    p: &[f64],
    pp: &[f64],
    g: &[f64],
    gp: &[f64],
    g0: f64,
    lambda: f64,
) {
    let n = p.len();
    let s = DVector::from_iterator(n, p.iter().zip(pp).map(|(a, b)| a - b));
    let mut y = DVector::from_iterator(n, (0..n).map(|i| g0 * s[i] - lambda * (g[i] - gp[i])));
    let ws = &*w * &s;
    let sws = s.dot(&ws);
    if !(sws.is_finite() && sws > 0.0) {
        return;
    }
    let sy = s.dot(&y);
    if sy < POWELL * sws {
        let theta = (1.0 - POWELL) * sws / (sws - sy);
        y = &y * theta + &ws * (1.0 - theta);
    }
    let sy = s.dot(&y);
    if !(sy.is_finite() && sy > 0.0) {
        return;
    }
    *w += &y * y.transpose() / sy - &ws * ws.transpose() / sws;
    if nalgebra::Cholesky::new(w.clone()).is_none() {
        *w = w0.clone();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `v(p) = p^T Y p - c (p^T p)^2` (a speed that turns over), exact gradient.
    struct Quartic {
        y: Vec<f64>,
        c: f64,
        evals: usize,
    }

    impl Speed for Quartic {
        type At = ();
        fn speed(&mut self, p: &[f64]) -> Result<(f64, ()), RefineError> {
            self.evals += 1;
            let q: f64 = p.iter().zip(&self.y).map(|(x, y)| y * x * x).sum();
            Ok((q - self.c * dot(p, p).powi(2), ()))
        }
        fn gradient(&mut self, p: &[f64], _: &()) -> Result<Vec<f64>, RefineError> {
            let pp = dot(p, p);
            Ok(p.iter().zip(&self.y).map(|(x, y)| 2.0 * y * x - 4.0 * self.c * pp * x).collect())
        }
    }

    fn feasible(m: &mut Quartic, q: &[f64], target: f64) -> Feasible<()> {
        match restore(m, q, 1.0, None, target, 1e-10).unwrap() {
            Restored::Reached(f) => f,
            other => panic!("not reached: {other:?}"),
        }
    }

    #[test]
    fn finds_the_quadratic_optimum_from_another_direction() {
        // v = p^T Y p: the optimum is the direction of the largest y, effort g0/2 t / y_max
        let mut m = Quartic { y: vec![1.0, 3.0, 0.5, 2.0], c: 0.0, evals: 0 };
        let (g0, target) = (2.0, 0.7);
        let start = feasible(&mut m, &[1.0, 0.2, 0.4, 0.3], target);
        let w0 = initial_hessian(g0, &[1.0, 1.0, 1.0, 1.0]);
        let opts = SqpOptions { kkt_tol: 1e-8, max_iterations: 60, feasibility_tol: 1e-10 };
        let out = minimize(&mut m, g0, start, w0, target, &opts).unwrap();
        assert!(out.converged, "{:?}", out.stop);
        let expected = 0.5 * g0 * target / 3.0;
        assert!((out.effort - expected).abs() < 1e-7 * expected, "{} vs {expected}", out.effort);
        assert!((out.point.speed - target).abs() < 1e-9);
        // the history's effort never rises (every accepted step lowers it)
        assert!(out.history.windows(2).all(|h| h[1].0 <= h[0].0 + 1e-15), "{:?}", out.history);
    }

    #[test]
    fn satisfies_kkt_on_a_nonquadratic_speed() {
        let mut m = Quartic { y: vec![2.0, 1.5, 0.3], c: 0.05, evals: 0 };
        let (g0, target) = (1.0, 0.5);
        let start = feasible(&mut m, &[0.3, 1.0, 0.2], target);
        let e0 = 0.5 * g0 * dot(&start.p, &start.p);
        let opts = SqpOptions { kkt_tol: 1e-7, max_iterations: 60, feasibility_tol: 1e-10 };
        let out = minimize(&mut m, g0, start, initial_hessian(g0, &[1.0; 3]), target, &opts).unwrap();
        assert!(out.converged, "{:?}", out.stop);
        assert!(out.effort < e0);
        // KKT by hand: g0 p parallel to grad v
        let g = m.gradient(&out.point.p, &()).unwrap();
        let lam = g0 * dot(&out.point.p, &g) / dot(&g, &g);
        for (p, gi) in out.point.p.iter().zip(&g) {
            assert!((g0 * p - lam * gi).abs() < 1e-6, "{p} {gi}");
        }
    }

    #[test]
    fn restoration_reports_a_turnover() {
        // along e_0 the speed s^2 - 0.5 s^4 peaks at 0.5 (s = 1): a target of 0.8 is out of reach
        let mut m = Quartic { y: vec![1.0, 0.1], c: 0.5, evals: 0 };
        match restore(&mut m, &[1.0, 0.0], 0.5, None, 0.8, 1e-8).unwrap() {
            Restored::NotReached { tried, best, .. } => {
                let best = best.expect("a best point");
                assert!(best.speed <= 0.5 + 1e-12 && best.speed > 0.3, "{tried:?}");
            }
            Restored::Reached(f) => panic!("reached {f:?} beyond the peak"),
        }
    }
}
