//! The reduced plant: a fixed-step implicit-midpoint integrator of the reduced model (10)
//! on `R` coordinates with the forward speed `v` a state, the Rust reference of the C
//! `<model>_plant_step` (docs/controllers.md#reduced-plant). Both do the same arithmetic in
//! the same order, so they agree to rounding.
//!
//! One step of length `h` with the input `u_m` at the midpoint: with `c1 = h/2`, `c2 = h^2/4`
//! and a midpoint speed `v_m` (starting at `v_0`), solve
//! `(J0 + c1 D + c2 (K + v_m Lambda)) w_m = J0 w_0 + c1 (B u_m - (K + v_m Lambda) th_0)`
//! by Gaussian elimination with partial pivoting, set `th_m = th_0 + c1 w_m` and update
//! `v_m = (2 m_t v_0 / h - (Lambda th_m) . w_m) / (2 m_t / h + a_y + th_m^T Q_y th_m)`;
//! repeat until `v_m` moves by at most `tol (|v_m| + v_y)` (a fixed-point iteration on the
//! one scalar: the speed couples weakly, so two or three suffice). Then
//! `th_1 = th_0 + h w_m`, `w_1 = 2 w_m - w_0`, `v_1 = 2 v_m - v_0`.

use wing_model::ReducedPlant;

/// Most fixed-point iterations on the midpoint speed per step.
pub const PLANT_MAX_ITERATIONS: usize = 12;
/// Convergence tolerance of the midpoint speed in double precision (relative to `|v| + v_y`).
pub const PLANT_TOL_DOUBLE: f64 = 1e-12;
/// The same in single precision (a few hundred float epsilons: the rounding floor of `v_m`).
pub const PLANT_TOL_FLOAT: f64 = 1e-5;

/// Why a plant step failed (the C status codes are the same numbers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantError {
    /// A non-finite or non-positive step, or a non-finite input or state (C status 1).
    BadInput,
    /// A zero pivot: the step matrix is singular (C status 2).
    Singular,
    /// The midpoint speed did not converge within [`PLANT_MAX_ITERATIONS`] (C status 3).
    NotConverged,
    /// The new state is not finite (C status 4).
    NotFinite,
}

impl PlantError {
    /// The C status code of this failure.
    pub fn code(self) -> i32 {
        match self {
            PlantError::BadInput => 1,
            PlantError::Singular => 2,
            PlantError::NotConverged => 3,
            PlantError::NotFinite => 4,
        }
    }
}

impl std::fmt::Display for PlantError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PlantError::BadInput => "non-finite or non-positive step, or a non-finite input or state",
            PlantError::Singular => "the step matrix J0 + h/2 D + h^2/4 (K + v Lambda) is singular",
            PlantError::NotConverged => "the midpoint speed did not converge",
            PlantError::NotFinite => "the new state is not finite",
        })
    }
}

impl std::error::Error for PlantError {}

/// The plant state: reduced coordinates, their rates, and the forward speed.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantState {
    /// `th`, `R` reduced coordinates.
    pub theta: Vec<f64>,
    /// `th'`.
    pub theta_dot: Vec<f64>,
    /// Forward speed `v`, m/s.
    pub v: f64,
}

/// What one step computed besides the new state (for the energy bookkeeping of a run).
#[derive(Clone, Debug, PartialEq)]
pub struct StepMidpoint {
    /// `th_m`.
    pub theta_m: Vec<f64>,
    /// `w_m = th'_m`.
    pub theta_dot_m: Vec<f64>,
    /// `v_m`.
    pub v_m: f64,
    /// `B_R u_m`.
    pub bu: Vec<f64>,
    /// Fixed-point iterations used.
    pub iterations: usize,
}

/// A reduced plant ready to step (the checked plant file).
#[derive(Clone, Debug)]
pub struct Plant {
    p: ReducedPlant,
    tol: f64,
}

impl Plant {
    /// A plant from a checked plant file, stepping with the double-precision tolerance.
    pub fn new(p: ReducedPlant) -> Result<Self, String> {
        p.check()?;
        Ok(Plant { p, tol: PLANT_TOL_DOUBLE })
    }

    /// The plant file.
    pub fn file(&self) -> &ReducedPlant {
        &self.p
    }

    /// Number of reduced coordinates `R`.
    pub fn r(&self) -> usize {
        self.p.r
    }

    /// Number of inputs `l`.
    pub fn n_inputs(&self) -> usize {
        self.p.n_inputs
    }

    /// The state at rest (`th = th' = 0`) with speed `v0`.
    pub fn init(&self, v0: f64) -> PlantState {
        PlantState { theta: vec![0.0; self.p.r], theta_dot: vec![0.0; self.p.r], v: v0 }
    }

    /// Stored energy `1/2 w^T J0 w + 1/2 th^T K th + 1/2 m_t v^2`.
    pub fn stored_energy(&self, s: &PlantState) -> f64 {
        0.5 * quad(&self.p.j0, &s.theta_dot, &s.theta_dot)
            + 0.5 * quad(&self.p.k, &s.theta, &s.theta)
            + 0.5 * self.p.m_t * s.v * s.v
    }

    /// Dissipation rate at the midpoint: `w^T D w + 2 v w^T Lambda th + (a_y + th^T Q_y th) v^2`.
    pub fn dissipation(&self, m: &StepMidpoint) -> f64 {
        let (th, w, v) = (&m.theta_m, &m.theta_dot_m, m.v_m);
        quad(&self.p.d, w, w) + 2.0 * v * quad(&self.p.lambda, w, th) + (self.p.a_y + quad(&self.p.q_y, th, th)) * v * v
    }

    /// One implicit-midpoint step of length `h` with the input `u` (at the midpoint);
    /// the state is updated only on success.
    pub fn step(&self, h: f64, u: &[f64], s: &mut PlantState) -> Result<StepMidpoint, PlantError> {
        let (r, l) = (self.p.r, self.p.n_inputs);
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(h.is_finite() && h > 0.0)
            || u.len() != l
            || s.theta.len() != r
            || s.theta_dot.len() != r
            || !finite(u)
            || !finite(&s.theta)
            || !finite(&s.theta_dot)
            || !s.v.is_finite()
        {
            return Err(PlantError::BadInput);
        }
        let p = &self.p;
        let bu: Vec<f64> = (0..r).map(|i| dot_row(&p.b[i * l..(i + 1) * l], u)).collect();
        let (c1, c2) = (0.5 * h, 0.25 * h * h);
        let (mut m, mut rhs) = (vec![0.0; r * r], vec![0.0; r]);
        let mut thm = vec![0.0; r];
        let mut vm = s.v;
        let mut converged = None;
        for it in 0..PLANT_MAX_ITERATIONS {
            for i in 0..r {
                let mut acc_j = 0.0;
                let mut acc_k = 0.0;
                for j in 0..r {
                    let e = i * r + j;
                    let kv = p.k[e] + vm * p.lambda[e];
                    m[e] = p.j0[e] + c1 * p.d[e] + c2 * kv;
                    acc_j += p.j0[e] * s.theta_dot[j];
                    acc_k += kv * s.theta[j];
                }
                rhs[i] = acc_j + c1 * (bu[i] - acc_k);
            }
            solve(r, &mut m, &mut rhs)?;
            for i in 0..r {
                thm[i] = s.theta[i] + c1 * rhs[i];
            }
            let mut q = 0.0;
            let mut pw = 0.0;
            for i in 0..r {
                let mut lq = 0.0;
                let mut ll = 0.0;
                for j in 0..r {
                    lq += p.q_y[i * r + j] * thm[j];
                    ll += p.lambda[i * r + j] * thm[j];
                }
                q += thm[i] * lq;
                pw += ll * rhs[i];
            }
            let vnew = (2.0 * p.m_t * s.v / h - pw) / (2.0 * p.m_t / h + p.a_y + q);
            let done = (vnew - vm).abs() <= self.tol * (vnew.abs() + p.v_y.abs());
            vm = vnew;
            if done {
                converged = Some(it + 1);
                break;
            }
        }
        let iterations = converged.ok_or(PlantError::NotConverged)?;
        let theta: Vec<f64> = (0..r).map(|i| s.theta[i] + h * rhs[i]).collect();
        let theta_dot: Vec<f64> = (0..r).map(|i| 2.0 * rhs[i] - s.theta_dot[i]).collect();
        let v = 2.0 * vm - s.v;
        if !(finite(&theta) && finite(&theta_dot) && v.is_finite()) {
            return Err(PlantError::NotFinite);
        }
        *s = PlantState { theta, theta_dot, v };
        Ok(StepMidpoint { theta_m: thm, theta_dot_m: rhs, v_m: vm, bu, iterations })
    }
}

/// `a . b` in index order (the C loop's order).
fn dot_row(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = 0.0;
    for (x, y) in a.iter().zip(b) {
        acc += x * y;
    }
    acc
}

/// `x^T M y` for a row-major square `M`.
fn quad(m: &[f64], x: &[f64], y: &[f64]) -> f64 {
    let r = x.len();
    (0..r).map(|i| x[i] * dot_row(&m[i * r..(i + 1) * r], y)).sum()
}

/// Solves `m x = rhs` in place (`rhs` becomes `x`) by Gaussian elimination with partial
/// pivoting and row swaps, exactly as the C header does.
fn solve(r: usize, m: &mut [f64], rhs: &mut [f64]) -> Result<(), PlantError> {
    for c in 0..r {
        let mut piv = c;
        let mut best = m[c * r + c].abs();
        for i in c + 1..r {
            let a = m[i * r + c].abs();
            if a > best {
                best = a;
                piv = i;
            }
        }
        // a zero, infinite or NaN pivot
        if !(best.is_finite() && best > 0.0) {
            return Err(PlantError::Singular);
        }
        if piv != c {
            for j in 0..r {
                m.swap(c * r + j, piv * r + j);
            }
            rhs.swap(c, piv);
        }
        let inv = 1.0 / m[c * r + c];
        for i in c + 1..r {
            let f = m[i * r + c] * inv;
            for j in c + 1..r {
                m[i * r + j] -= f * m[c * r + j];
            }
            rhs[i] -= f * rhs[c];
        }
    }
    for c in (0..r).rev() {
        let mut acc = rhs[c];
        for j in c + 1..r {
            acc -= m[c * r + j] * rhs[j];
        }
        rhs[c] = acc / m[c * r + c];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plant of two uncoupled unit oscillators with no thrust coupling.
    fn toy() -> ReducedPlant {
        ReducedPlant {
            format: wing_model::plant::PLANT_FORMAT,
            model: "toy".into(),
            model_hash: "0x0000000000000001".into(),
            tunables: Default::default(),
            basis: "given".into(),
            classes: vec![None, None],
            frequencies: vec![],
            n_theta_full: 2,
            r: 2,
            n_inputs: 1,
            m_t: 2.0,
            a_y: 0.5,
            v_y: 0.1,
            j0: vec![1.0, 0.0, 0.0, 1.0],
            d: vec![0.0; 4],
            k: vec![4.0, 0.0, 0.0, 9.0],
            lambda: vec![0.0; 4],
            q_y: vec![0.0; 4],
            b: vec![1.0, 0.0],
        }
    }

    #[test]
    fn uncoupled_speed_decays_as_the_midpoint_rule_of_the_drag_equation() {
        let plant = Plant::new(toy()).expect("valid");
        let mut s = plant.init(1.0);
        let h = 0.01;
        plant.step(h, &[0.0], &mut s).expect("steps");
        // m v' = -a v by the midpoint rule: v1 = v0 (2m/h - a) / (2m/h + a)
        let want = (2.0 * 2.0 / h - 0.5) / (2.0 * 2.0 / h + 0.5);
        assert!((s.v - want).abs() < 1e-15, "{} vs {want}", s.v);
        assert_eq!(s.theta, vec![0.0, 0.0]);
    }

    #[test]
    fn an_undamped_oscillator_keeps_its_energy_and_bad_input_is_refused() {
        let mut p = toy();
        p.a_y = 0.0;
        let plant = Plant::new(p).expect("valid");
        let mut s = plant.init(0.0);
        s.theta = vec![1.0, 0.5];
        let e0 = plant.stored_energy(&s);
        for _ in 0..1000 {
            plant.step(0.01, &[0.0], &mut s).expect("steps");
        }
        assert!((plant.stored_energy(&s) - e0).abs() < 1e-12 * e0);
        let before = s.clone();
        assert_eq!(plant.step(0.01, &[f64::NAN], &mut s), Err(PlantError::BadInput));
        assert_eq!(plant.step(0.0, &[0.0], &mut s), Err(PlantError::BadInput));
        assert_eq!(s, before, "a failed step leaves the state alone");
        let mut singular = toy();
        singular.j0 = vec![0.0; 4];
        singular.k = vec![0.0; 4];
        let plant = Plant::new(singular).expect("sizes are fine");
        assert_eq!(plant.step(0.01, &[0.0], &mut plant.init(0.0)), Err(PlantError::Singular));
    }
}
