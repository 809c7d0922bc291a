//! The optimal gait as a [`GaitResult`]: Theorem 1 at a fixed frequency or at the global
//! optimum of a search, with branches, checks and the reporting conventions of
//! docs/model.md#reporting-conventions.

use super::basic::BasicGait;
use super::cost::Cost;
use super::linalg::cdot;
use super::result::{phase_reference, BasicInfo, BranchValues, Checks, GaitKind, GaitResult, ShapeReport};
use super::search::{search_curve, Curve, SearchOptions};
use super::system::{GaitError, GaitSystem};
use super::theorem1::{solve_factored, Branch, Factored, Method, Theorem1Point};
use faer::{c64, Mat};
use serde::{Deserialize, Serialize};

/// Which inputs to optimize over (the command line's `--branch`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchChoice {
    /// Both branches of a mirror-symmetric model (the better is the gait); the full problem otherwise.
    Both,
    /// Symmetric inputs only.
    Sym,
    /// Antisymmetric inputs only.
    Anti,
    /// All inputs, no branch split.
    Full,
}

impl std::str::FromStr for BranchChoice {
    type Err = String;

    /// `both`, `sym`, `anti` or `full`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "both" => Ok(BranchChoice::Both),
            "sym" | "symmetric" => Ok(BranchChoice::Sym),
            "anti" | "antisymmetric" => Ok(BranchChoice::Anti),
            "full" => Ok(BranchChoice::Full),
            other => Err(format!("unknown branch `{other}` (expected sym, anti, both or full)")),
        }
    }
}

impl BranchChoice {
    /// The branches to optimize over for `sys` (errors for sym/anti on a model without mirror symmetry).
    pub fn branches(&self, sys: &GaitSystem) -> Result<Vec<Branch>, GaitError> {
        Ok(match self {
            BranchChoice::Both if sys.symmetry.is_some() => vec![Branch::Symmetric, Branch::Antisymmetric],
            BranchChoice::Both | BranchChoice::Full => vec![Branch::Full],
            BranchChoice::Sym => {
                sys.require_symmetry()?;
                vec![Branch::Symmetric]
            }
            BranchChoice::Anti => {
                sys.require_symmetry()?;
                vec![Branch::Antisymmetric]
            }
        })
    }
}

/// The optimal gait at frequency `w`.
pub fn optimal_gait(
    sys: &GaitSystem,
    w: f64,
    cost: &Cost,
    choice: BranchChoice,
    method: Method,
) -> Result<GaitResult, GaitError> {
    let branches = choice.branches(sys)?;
    let mut fac = Factored::new(sys, w)?;
    let mut points: Vec<Theorem1Point> = Vec::new();
    for &b in &branches {
        points.push(solve_factored(sys, &mut fac, cost, b, method)?);
    }
    let chosen = points
        .iter()
        .filter(|p| p.gamma.is_some())
        .min_by(|a, b| a.gamma.unwrap_or(f64::INFINITY).total_cmp(&b.gamma.unwrap_or(f64::INFINITY)))
        .cloned()
        .unwrap_or_else(|| points[0].clone());
    let branch_values = if let Some(_sym) = sys.symmetry.as_ref() {
        let mut get = |b: Branch| -> Result<Option<f64>, GaitError> {
            match points.iter().find(|p| p.branch == b) {
                Some(p) => Ok(p.gamma),
                None => Ok(solve_factored(sys, &mut fac, cost, b, method)?.gamma),
            }
        };
        let gamma_sym = get(Branch::Symmetric)?;
        let gamma_anti = get(Branch::Antisymmetric)?;
        let optimal = match (gamma_sym, gamma_anti) {
            (Some(s), Some(a)) => Some(if s <= a { Branch::Symmetric } else { Branch::Antisymmetric }),
            (Some(_), None) => Some(Branch::Symmetric),
            (None, Some(_)) => Some(Branch::Antisymmetric),
            (None, None) => None,
        };
        let gamma_full = solve_factored(sys, &mut fac, cost, Branch::Full, method)?.gamma;
        Some(BranchValues {
            gamma_sym,
            gamma_anti,
            gamma_full,
            optimal,
            symmetry_defect: sys.symmetry_defect().unwrap_or(0.0),
        })
    } else {
        None
    };
    Ok(report(sys, &mut fac, cost, &chosen, branch_values, None))
}

/// Searches `[opts.lo, opts.hi]` and returns the optimal gait at the global optimum with the curve.
/// When nothing in the range is feasible, the result has `gamma = None` at `opts.lo`.
pub fn optimal_search(
    sys: &GaitSystem,
    opts: &SearchOptions,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<GaitResult, GaitError> {
    let curve = search_curve(sys, opts, progress)?;
    let w = curve.optimum_omega.unwrap_or(opts.lo);
    let choice = match curve.optimum_branch {
        Some(Branch::Symmetric) if opts.branches.len() == 1 => BranchChoice::Sym,
        Some(Branch::Antisymmetric) if opts.branches.len() == 1 => BranchChoice::Anti,
        Some(Branch::Full) => BranchChoice::Full,
        _ => BranchChoice::Both,
    };
    let mut result = optimal_gait(sys, w, &opts.cost, choice, opts.method)?;
    result.curve = Some(curve);
    result.refresh_validity(&sys.geometry);
    Ok(result)
}

/// Builds the report of a Theorem-1 point (phase-normalized, with checks).
fn report(
    sys: &GaitSystem,
    fac: &mut Factored,
    cost: &Cost,
    point: &Theorem1Point,
    branches: Option<BranchValues>,
    curve: Option<Curve>,
) -> GaitResult {
    let w = point.omega;
    let base = GaitResult {
        model: sys.name.clone(),
        kind: GaitKind::Optimal,
        omega: w,
        period: 2.0 * std::f64::consts::PI / w,
        v_y: sys.v_y,
        cost_criterion: Some(*cost),
        branch: point.branch,
        gamma: point.gamma,
        basic: None,
        inputs: Vec::new(),
        theta: ShapeReport::new(sys, &vec![c64::new(0.0, 0.0); sys.n_theta], Some(w)),
        checks: None,
        branches,
        curve,
        model_hash: None,
        tunables: None,
        validity: None,
        harmonics: None,
    };
    if point.gamma.is_none() {
        return base;
    }
    let (r, _) = phase_reference(&point.theta, sys.n_masses);
    let rc = r.conj();
    let th: Vec<c64> = point.theta.iter().map(|x| x * rc).collect();
    let z: Vec<c64> = point.z.iter().map(|x| x * rc).collect();
    let checks = checks(sys, fac, cost, &z, &th, point.eigen_residual);
    let mut result = GaitResult {
        inputs: GaitResult::input_entries(sys, &z),
        theta: ShapeReport::new(sys, &th, Some(w)),
        checks: Some(checks),
        ..base
    };
    result.refresh_validity(&sys.geometry);
    result
}

/// `z^H Y z`, `mean(u^T u)`, `z^H X z` and the steady speed of `th`, computed afresh.
fn checks(sys: &GaitSystem, fac: &mut Factored, cost: &Cost, z: &[c64], th: &[c64], eigen_residual: f64) -> Checks {
    let w = fac.omega;
    let mut yz = vec![c64::new(0.0, 0.0); z.len()];
    fac.apply_y(sys, z, &mut yz);
    let z_y_z = cdot(z, &yz).re;
    let zz = cdot(z, z).re;
    let cost_value = if cost.is_effort_only() {
        0.5 * cost.effort * zz
    } else {
        // a non-effort gait comes from the dense solve, so the dense matrices exist (checked
        // before `P` is formed); NaN, never a made-up cost, if they did not
        if sys.dense.is_none() {
            f64::NAN
        } else {
            match cost.matrix(sys, w, fac.p(sys)) {
                Ok(x) => {
                    let xz: Vec<c64> = (0..x.nrows()).map(|i| (0..x.ncols()).map(|j| x[(i, j)] * z[j]).sum()).collect();
                    cdot(z, &xz).re
                }
                Err(_) => f64::NAN,
            }
        }
    };
    let speed = steady_speed(sys, w, th);
    Checks { z_y_z, mean_u_u: 0.5 * zz, cost: cost_value, eigen_residual, speed }
}

/// The steady speed of the averaged rectifier equation (10) for the harmonic shape `th`:
/// `v = th^H S(w) th / (2 a_y + th^H Q_y th)`.
/// Both forms come from the structured thrust form (O(nnz)): `H` at speed 0 is `j w S`, and
/// `H` at frequency 0 and speed -1 is `Q_y`.
pub fn steady_speed(sys: &GaitSystem, w: f64, th: &[c64]) -> f64 {
    let n = sys.n_theta;
    let mut x = vec![c64::new(0.0, 0.0); n];
    for (a, b) in x.iter_mut().zip(th) {
        *a = *b;
    }
    let mut out = vec![c64::new(0.0, 0.0); n];
    sys.thrust.apply_at(w, 0.0, &x, &mut out);
    let thrust = cdot(&x, &out).re;
    sys.thrust.apply_at(0.0, -1.0, &x, &mut out);
    let drag = cdot(&x, &out).re;
    thrust / (2.0 * sys.a_y + drag)
}

/// A basic shape counts as produced by the actuators when the least-squares torques leave
/// this relative residual `|B z - A(w) th| / |A(w) th|` or less.
pub const REACHABLE: f64 = 1e-9;

/// The torques `z` that produce the shape `th` at `w` in the least-squares sense,
/// `min |B z - A(w) th|` (normal equations with a Cholesky factor of `B^T B`), and the
/// relative residual; `None` when `B^T B` is singular, `A(w) th` vanishes or `sys` has no
/// dense matrices.
pub fn torques_for_shape(sys: &GaitSystem, w: f64, th: &[c64]) -> Option<(Vec<c64>, f64)> {
    let n = sys.n_theta;
    let m = sys.dense.as_ref()?;
    // A(w) th = (v_y Lambda + K - w^2 J0) th + j w D th from the real matrices (no complex copy)
    let (v, w2) = (sys.v_y, w * w);
    let f = Mat::<c64>::from_fn(n, 1, |i, _| {
        let mut acc = c64::new(0.0, 0.0);
        for (j, x) in th.iter().enumerate().take(n) {
            let re = v * m.lambda[(i, j)] + m.k[(i, j)] - w2 * m.j0[(i, j)];
            acc += x * c64::new(re, w * m.d[(i, j)]);
        }
        acc
    });
    let bc = sys.b_complex().ok()?;
    let g = m.b.transpose() * &m.b;
    let llt = faer::linalg::solvers::Llt::new(g.as_ref(), faer::Side::Lower).ok()?;
    let rhs = bc.adjoint() * &f;
    let re = Mat::<f64>::from_fn(rhs.nrows(), 1, |i, _| rhs[(i, 0)].re);
    let im = Mat::<f64>::from_fn(rhs.nrows(), 1, |i, _| rhs[(i, 0)].im);
    use faer::linalg::solvers::Solve;
    let (zr, zi) = (llt.solve(&re), llt.solve(&im));
    let z: Vec<c64> = (0..rhs.nrows()).map(|i| c64::new(zr[(i, 0)], zi[(i, 0)])).collect();
    let zm = Mat::<c64>::from_fn(z.len(), 1, |i, _| z[i]);
    let r = &bc * &zm - &f;
    let norm = |m: &Mat<c64>| (0..m.nrows()).map(|i| m[(i, 0)].norm_sqr()).sum::<f64>().sqrt();
    let scale = norm(&f);
    (scale > 0.0).then(|| (z, norm(&r) / scale))
}

/// The basic gait as a [`GaitResult`]: at `w` scaled to swim at `v_y` when possible, else
/// (no `w`, or `w` at or below the shape's minimum frequency) the unit shape. When the
/// actuators produce the scaled shape (see [`torques_for_shape`]) its torques are the inputs.
pub fn basic_result(sys: &GaitSystem, basic: &BasicGait, w: Option<f64>) -> GaitResult {
    let scale = w.and_then(|w| basic.scale_at(sys, w));
    let mut th: Vec<c64> = basic.shape.iter().map(|x| x * scale.unwrap_or(1.0)).collect();
    th.resize(sys.n_theta, c64::new(0.0, 0.0));
    let omega = w.unwrap_or(0.0);
    let torques = scale.and_then(|_| torques_for_shape(sys, omega, &th));
    let info = BasicInfo {
        lambda_o: basic.lambda_o,
        ratio: basic.ratio(omega),
        min_omega: basic.min_omega,
        scale,
        speed: scale.map(|_| steady_speed(sys, omega, &th)),
        eigen_residual: basic.eigen_residual,
        torque_residual: torques.as_ref().map(|t| t.1),
    };
    let inputs = match &torques {
        Some((z, r)) if *r <= REACHABLE => GaitResult::input_entries(sys, z),
        _ => Vec::new(),
    };
    let mut result = GaitResult {
        model: sys.name.clone(),
        kind: GaitKind::Basic,
        omega,
        period: if omega > 0.0 { 2.0 * std::f64::consts::PI / omega } else { 0.0 },
        v_y: sys.v_y,
        cost_criterion: None,
        branch: Branch::Full,
        gamma: None,
        basic: Some(info),
        inputs,
        theta: ShapeReport::new(sys, &th, w),
        checks: None,
        branches: None,
        curve: None,
        model_hash: None,
        tunables: None,
        validity: None,
        harmonics: None,
    };
    result.refresh_validity(&sys.geometry);
    result
}

/// `P(w)` for callers that need it (simulation, exports).
pub fn transfer_matrix(sys: &GaitSystem, w: f64) -> Result<Mat<c64>, GaitError> {
    let mut fac = Factored::new(sys, w)?;
    Ok(fac.p(sys).clone())
}
