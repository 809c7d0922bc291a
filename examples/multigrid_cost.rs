//! A trial of geometric multigrid as the preconditioner of conjugate gradients (CG) on the
//! simulators' step matrix: whether its iterations stay bounded as the lattice is refined,
//! which is what an `O(n)` solve would need (docs/scale.md#a-multigrid-trial).
//!
//! The matrix is the one `solve_cost` times (the nonlinear simulator's step matrix at the
//! bench's step, `simulate::step_matrix`). The hierarchy:
//! - **Coarse points**: the masses whose lattice coordinates are both even, counted from
//!   the innermost column (the masses nearest the body, `|x|` least; a mirrored wing's
//!   coordinates are kept apart by an offset), so that the root rows, whose inner neighbour
//!   is the fixed root point, stay on every level. The body's unknowns stay on every level
//!   too. Models whose wings share lattice points this way (two wings on one side) are
//!   refused.
//! - **Interpolation**: each other mass takes the coarse masses around it, with linear
//!   weights (1/2, 1/4), or cubic ones (`-1/16, 9/16, 9/16, -1/16` along each direction,
//!   `--interpolation=cubic`) where all of them exist. Past the last coarse mass of a row or
//!   column it extrapolates linearly from the last two (`--constant-edges`: copies the last
//!   one's value).
//! - `--smooth-interpolation` applies one damped-Jacobi step to every interpolated column
//!   (smoothed aggregation's prolongator smoothing); its coarse matrices fill in.
//! - **Coarse matrices**: Galerkin's `P^T A P` (faer's sparse products), down to at most
//!   `--coarsest=N` unknowns (500 by default), which are factored (faer's Cholesky).
//! - **Smoother**: Chebyshev polynomials of the Jacobi-scaled matrix, degree 2
//!   (`--degree=N`), over `[lambda / 20, lambda]`, `lambda` 1.1 times a 20-step power
//!   estimate of the largest eigenvalue; the same before and after the coarse correction,
//!   so the cycle is symmetric and CG may use it.
//! - **Cycle**: a V-cycle, or a W-cycle with `--cycle=w` (two coarse cycles a level).
//! - `--step-scale=F` multiplies the time step by `F` (at 100 the bending stiffness
//!   dominates the mass on every lattice).
//!
//! CG runs from zero on a fixed pseudo-random right-hand side to relative residuals 1e-6 and
//! 1e-10. The solve times (the factored one and CG's) are the best of five runs, and CG's
//! are given also in factored solves (the simulators' factor, timed in the same run); the
//! factorization and the hierarchy's setup are timed once.
//!
//! `cargo run --release --example multigrid_cost [D,D,...] [FLAGS]` (defaults
//! 0.01,0.005,0.0025,0.00125; linear interpolation, V-cycle, coarsest at most 500
//! unknowns, `--coarsest=N`, smoother degree 2, `--degree=N`, the triangular model,
//! `--model=NAME`).

mod common;

use common::{dot, product, pseudo_random};
use faer::sparse::linalg::matmul::sparse_sparse_matmul;
use faer::sparse::{SparseColMat, Triplet};
use faer::Par;
use std::collections::HashMap;
use std::time::Instant;
use wing_runtime::factor::cholesky::{CholeskyUse, OrderedCholesky};
use wing_runtime::simulate::{step_matrix, Scheme};

type Csc = SparseColMat<usize, f64>;

/// Degree of the Chebyshev smoother (products with the level's matrix per smoothing)
/// unless `--degree=N` says otherwise.
const DEGREE: usize = 2;
/// The smoother damps the eigenvalues of the Jacobi-scaled matrix above `lambda / RATIO`.
const RATIO: f64 = 20.0;
/// Power iterations for `lambda`, and the margin it is raised by.
const POWER_ITERATIONS: usize = 20;
const SAFETY: f64 = 1.1;
/// CG gives up after this many iterations.
const MAX_ITERATIONS: usize = 1000;
/// The offset that keeps the mirrored wing's lattice coordinates apart from the other's
/// (a power of two, so halving keeps their parities).
const WING_OFFSET: i64 = 1 << 40;

/// The hierarchy's choices, from the command line.
#[derive(Clone, Copy)]
struct Options {
    cubic: bool,
    /// Interpolate past the last coarse point of a row or column by a constant (the
    /// neighbour's value) rather than linearly (`--constant-edges`).
    constant_edges: bool,
    smooth_interpolation: bool,
    /// Coarse cycles per level (`--cycle=v`, 1, or `--cycle=w`, 2).
    cycles: usize,
    coarsest: usize,
    degree: usize,
}

/// Mass `i` of a fine level is `sum_k w_k` times coarse unknowns `c_k`: `rows[i]`.
type Interpolation = Vec<Vec<(usize, f64)>>;

/// One level above the coarsest.
struct Level {
    a: Csc,
    inv_diag: Vec<f64>,
    lambda: f64,
    p: Interpolation,
    n_coarse: usize,
}

struct Multigrid {
    levels: Vec<Level>,
    coarsest: OrderedCholesky,
    coarsest_n: usize,
    degree: usize,
    /// Coarse cycles per level: 1 a V-cycle, 2 a W-cycle.
    cycles: usize,
}

fn diagonal(a: &Csc) -> Vec<f64> {
    let (cols, rows, vals) = (a.col_ptr(), a.row_idx(), a.val());
    (0..a.ncols()).map(|j| (cols[j]..cols[j + 1]).filter(|&k| rows[k] == j).map(|k| vals[k]).sum()).collect()
}

/// A power estimate of the largest eigenvalue of `D^-1 A`.
fn largest_eigenvalue(a: &Csc, inv_diag: &[f64]) -> f64 {
    let n = a.nrows();
    let mut x: Vec<f64> = pseudo_random(n).iter().map(|v| v + 1.0).collect();
    let (mut y, mut lambda) = (vec![0.0; n], 0.0);
    for _ in 0..POWER_ITERATIONS {
        let norm = dot(&x, &x).sqrt();
        x.iter_mut().for_each(|v| *v /= norm);
        product(a, &x, &mut y);
        y.iter_mut().zip(inv_diag).for_each(|(v, d)| *v *= d);
        lambda = dot(&x, &y);
        std::mem::swap(&mut x, &mut y);
    }
    lambda
}

/// 1D interpolation stencils at lattice coordinate `v`, best first: an even `v` is a coarse
/// point; an odd one interpolates between its two neighbours (cubically from four when
/// `cubic`) or, past the last coarse point of a row or column, extrapolates linearly from
/// the last two. A constant extrapolation would put a kink at every free edge, whose
/// bending energy grows like `1 / d` against that of a smooth displacement.
fn stencils(v: i64, cubic: bool, extrapolate: bool) -> Vec<Vec<(i64, f64)>> {
    if v % 2 == 0 {
        return vec![vec![(v, 1.0)]];
    }
    let mut out = Vec::new();
    if cubic {
        out.push(vec![(v - 3, -1.0 / 16.0), (v - 1, 9.0 / 16.0), (v + 1, 9.0 / 16.0), (v + 3, -1.0 / 16.0)]);
    }
    out.push(vec![(v - 1, 0.5), (v + 1, 0.5)]);
    if extrapolate {
        out.push(vec![(v - 1, 1.5), (v - 3, -0.5)]);
        out.push(vec![(v + 1, 1.5), (v + 3, -0.5)]);
    }
    out.push(vec![(v - 1, 1.0)]);
    out.push(vec![(v + 1, 1.0)]);
    out
}

/// A coarse level: the interpolation to the fine one, the coarse points' lattice
/// coordinates and the coarse size.
struct Coarsened {
    p: Interpolation,
    coords: Vec<(i64, i64)>,
    n: usize,
}

/// The coarse level of the unknowns whose first ones sit at `coords` (the `n -
/// coords.len()` others are carried over).
fn coarsen(coords: &[(i64, i64)], n: usize, options: Options) -> Result<Coarsened, String> {
    let mut coarse_of: HashMap<(i64, i64), usize> = HashMap::new();
    let mut coarse_coords = Vec::new();
    for &(x, y) in coords {
        if x % 2 == 0 && y % 2 == 0 {
            coarse_of.insert((x, y), coarse_coords.len());
            coarse_coords.push((x / 2, y / 2));
        }
    }
    let mut p = vec![Vec::new(); n];
    for (i, &(x, y)) in coords.iter().enumerate() {
        // the first tensor product of stencils whose coarse points all exist
        let (cubic, extrapolate) = (options.cubic, !options.constant_edges);
        let full = stencils(x, cubic, extrapolate).into_iter().find_map(|sx| {
            stencils(y, cubic, extrapolate).into_iter().find_map(|sy| {
                let mut row = Vec::new();
                for &(cx, wx) in &sx {
                    for &(cy, wy) in &sy {
                        row.push((*coarse_of.get(&(cx, cy))?, wx * wy));
                    }
                }
                Some(row)
            })
        });
        p[i] = match full {
            Some(row) => row,
            None => {
                let near: Vec<usize> = [x - 1, x, x + 1]
                    .iter()
                    .flat_map(|&cx| [y - 1, y, y + 1].map(|cy| (cx, cy)))
                    .filter_map(|c| coarse_of.get(&c).copied())
                    .collect();
                if near.is_empty() {
                    return Err(format!("the mass at lattice point ({x}, {y}) has no coarse neighbour"));
                }
                let w = 1.0 / near.len() as f64;
                near.into_iter().map(|c| (c, w)).collect()
            }
        };
    }
    let points = coarse_coords.len();
    for (k, row) in p.iter_mut().enumerate().skip(coords.len()) {
        row.push((points + k - coords.len(), 1.0));
    }
    Ok(Coarsened { p, coords: coarse_coords, n: points + n - coords.len() })
}

/// `(I - omega D^-1 A) P` with `omega = 4 / (3 lambda)`, `lambda` the (raised) estimate of
/// the largest eigenvalue of `D^-1 A`: one damped-Jacobi step on every interpolated
/// column, which takes the kinks out of its coarse basis functions (smoothed
/// aggregation's prolongator smoothing).
fn smoothed(a: &Csc, inv_diag: &[f64], lambda: f64, p: &Interpolation) -> Interpolation {
    let omega = 4.0 / (3.0 * lambda);
    let (cols, rows, vals) = (a.col_ptr(), a.row_idx(), a.val());
    // A is symmetric, so its column i is its row i
    (0..a.ncols())
        .map(|i| {
            let mut row: HashMap<usize, f64> = p[i].iter().copied().collect();
            for k in cols[i]..cols[i + 1] {
                for &(c, w) in &p[rows[k]] {
                    *row.entry(c).or_insert(0.0) -= omega * inv_diag[i] * vals[k] * w;
                }
            }
            let mut row: Vec<(usize, f64)> = row.into_iter().collect();
            row.sort_unstable_by_key(|e| e.0);
            row
        })
        .collect()
}

/// `P^T A P`, by faer's sparse products (sorted: `A` is symmetric, so the transpose of
/// the product, which faer stores sorted, is the product).
fn galerkin(a: &Csc, p: &Interpolation, n_coarse: usize) -> Result<Csc, String> {
    let triplets: Vec<_> =
        p.iter().enumerate().flat_map(|(i, row)| row.iter().map(move |&(c, w)| Triplet::new(i, c, w))).collect();
    let p = SparseColMat::try_new_from_triplets(a.nrows(), n_coarse, &triplets).map_err(|e| format!("{e:?}"))?;
    let pt = p.as_ref().transpose().to_col_major().map_err(|e| format!("{e:?}"))?;
    let ap = sparse_sparse_matmul(a.as_ref(), p.as_ref(), 1.0, Par::Seq).map_err(|e| format!("{e:?}"))?;
    let coarse = sparse_sparse_matmul(pt.as_ref(), ap.as_ref(), 1.0, Par::Seq).map_err(|e| format!("{e:?}"))?;
    coarse.as_ref().transpose().to_col_major().map_err(|e| format!("coarse matrix: {e:?}"))
}

impl Multigrid {
    fn new(a: &Csc, points: &[[f64; 2]], d: f64, options: Options) -> Result<Self, String> {
        let root = points.iter().map(|p| p[0].abs()).fold(f64::INFINITY, f64::min);
        let front = points.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let mut coords: Vec<(i64, i64)> = points
            .iter()
            .map(|p| {
                let (x, y) = (((p[0].abs() - root) / d).round() as i64, ((p[1] - front) / d).round() as i64);
                (x, if p[0] < 0.0 { y + WING_OFFSET } else { y })
            })
            .collect();
        let mut distinct = coords.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() != coords.len() {
            return Err("two masses share a lattice point: the trial coarsens one wing a side".into());
        }
        let (mut a, mut levels) = (a.clone(), Vec::new());
        while a.nrows() > options.coarsest {
            let Coarsened { p, coords: coarse_coords, n: n_coarse } = coarsen(&coords, a.nrows(), options)?;
            if n_coarse == a.nrows() {
                return Err(format!(
                    "--coarsest={} is below what coarsening reaches ({n_coarse} unknowns)",
                    options.coarsest
                ));
            }
            let inv_diag: Vec<f64> = diagonal(&a).iter().map(|d| 1.0 / d).collect();
            let lambda = SAFETY * largest_eigenvalue(&a, &inv_diag);
            let p = if options.smooth_interpolation { smoothed(&a, &inv_diag, lambda, &p) } else { p };
            let coarse = galerkin(&a, &p, n_coarse)?;
            levels.push(Level { a, inv_diag, lambda, p, n_coarse });
            (a, coords) = (coarse, coarse_coords);
        }
        let coarsest =
            OrderedCholesky::for_use(&a, &[], CholeskyUse::General)?.ok_or("coarsest matrix not definite")?;
        Ok(Multigrid { levels, coarsest, coarsest_n: a.nrows(), degree: options.degree, cycles: options.cycles })
    }

    /// `x <- x + p(D^-1 A) D^-1 (b - A x)`, Chebyshev's polynomial of the hierarchy's degree.
    fn smooth(&self, level: &Level, b: &[f64], x: &mut [f64]) {
        let n = b.len();
        let (upper, lower) = (level.lambda, level.lambda / RATIO);
        let (theta, delta) = (0.5 * (upper + lower), 0.5 * (upper - lower));
        let sigma = theta / delta;
        let mut rho = 1.0 / sigma;
        let (mut r, mut d, mut ad) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        product(&level.a, x, &mut ad);
        for i in 0..n {
            r[i] = b[i] - ad[i];
            d[i] = level.inv_diag[i] * r[i] / theta;
        }
        for k in 0..self.degree {
            x.iter_mut().zip(&d).for_each(|(x, d)| *x += d);
            if k + 1 == self.degree {
                break;
            }
            product(&level.a, &d, &mut ad);
            let next = 1.0 / (2.0 * sigma - rho);
            for i in 0..n {
                r[i] -= ad[i];
                d[i] = next * rho * d[i] + 2.0 * next / delta * level.inv_diag[i] * r[i];
            }
            rho = next;
        }
    }

    /// `x <-` one V-cycle from zero on `A_k x = b`.
    fn v_cycle(&self, k: usize, b: &[f64], x: &mut [f64]) {
        let Some(level) = self.levels.get(k) else {
            x.copy_from_slice(b);
            self.coarsest.solve_in_place(faer::MatMut::from_column_major_slice_mut(x, self.coarsest_n, 1));
            return;
        };
        let n = b.len();
        x.fill(0.0);
        self.smooth(level, b, x);
        let mut ax = vec![0.0; n];
        product(&level.a, x, &mut ax);
        let mut coarse_b = vec![0.0; level.n_coarse];
        for i in 0..n {
            for &(c, w) in &level.p[i] {
                coarse_b[c] += w * (b[i] - ax[i]);
            }
        }
        let mut coarse_x = vec![0.0; level.n_coarse];
        self.v_cycle(k + 1, &coarse_b, &mut coarse_x);
        // a W-cycle corrects the coarse solution with further cycles on its residual (the
        // coarsest level, solved exactly, needs none)
        if let Some(coarse) = self.levels.get(k + 1) {
            let (mut residual, mut correction) = (vec![0.0; level.n_coarse], vec![0.0; level.n_coarse]);
            for _ in 1..self.cycles {
                product(&coarse.a, &coarse_x, &mut residual);
                residual.iter_mut().zip(&coarse_b).for_each(|(r, b)| *r = b - *r);
                self.v_cycle(k + 1, &residual, &mut correction);
                coarse_x.iter_mut().zip(&correction).for_each(|(x, c)| *x += c);
            }
        }
        for (xi, row) in x.iter_mut().zip(&level.p) {
            *xi += row.iter().map(|&(c, w)| w * coarse_x[c]).sum::<f64>();
        }
        self.smooth(level, b, x);
    }

    /// CG on `A x = b` from zero, preconditioned by one V-cycle, to a relative residual of
    /// `tolerance`: its iterations, or `None` when it did not get there.
    fn solve(&self, a: &Csc, b: &[f64], tolerance: f64, x: &mut [f64]) -> Option<usize> {
        let n = b.len();
        x.fill(0.0);
        let (mut r, mut z, mut ap) = (b.to_vec(), vec![0.0; n], vec![0.0; n]);
        self.v_cycle(0, &r, &mut z);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let b_norm = dot(b, b).sqrt();
        for it in 1..=MAX_ITERATIONS {
            product(a, &p, &mut ap);
            let alpha = rz / dot(&p, &ap);
            for i in 0..n {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }
            if dot(&r, &r).sqrt() <= tolerance * b_norm {
                return Some(it);
            }
            self.v_cycle(0, &r, &mut z);
            let next = dot(&r, &z);
            let beta = next / rz;
            rz = next;
            p.iter_mut().zip(&z).for_each(|(p, z)| *p = z + beta * *p);
        }
        None
    }
}

/// The smallest time of five runs of `f`, in seconds, and its last result.
fn best_of_five<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = (f64::INFINITY, None);
    for _ in 0..5 {
        let start = Instant::now();
        let out = f();
        best = (best.0.min(start.elapsed().as_secs_f64()), Some(out));
    }
    (best.0, best.1.expect("five runs"))
}

fn row(name: &str, d: f64, options: Options) -> Result<String, String> {
    let model = common::model_at(name, d)?;
    let scale = common::flag("step-scale").and_then(|v| v.parse().ok()).unwrap_or(1.0);
    let h = scale * Scheme::Midpoint.stage_step(2.0 * std::f64::consts::PI / 8.0 / 200.0);
    let step = step_matrix(&model.parts.geometry, h);
    let triplets: Vec<_> = step.triplets.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
    let a = Csc::try_new_from_triplets(step.size, step.size, &triplets).map_err(|e| format!("{e:?}"))?;
    let b = pseudo_random(step.size);
    let start = Instant::now();
    let factor = OrderedCholesky::for_use(&a, &step.points, CholeskyUse::RepeatedSolves)?.ok_or("not definite")?;
    let factor_time = start.elapsed().as_secs_f64();
    let mut direct = faer::Mat::<f64>::zeros(step.size, 1);
    let (solve, ()) = best_of_five(|| {
        direct.col_mut(0).iter_mut().zip(&b).for_each(|(x, b)| *x = *b);
        factor.solve_in_place(direct.as_mut());
    });
    let start = Instant::now();
    let mg = Multigrid::new(&a, &step.points, d, options)?;
    let setup = start.elapsed().as_secs_f64();
    let mut out = format!(
        "| {} | {} | {} | {:.1} | {:.1} | {:.3} |",
        model.n_masses(),
        mg.levels.len() + 1,
        mg.coarsest_n,
        1e3 * factor_time,
        1e3 * setup,
        1e3 * solve
    );
    let mut x = vec![0.0; step.size];
    for tolerance in [1e-6, 1e-10] {
        let (time, iterations) = best_of_five(|| mg.solve(&a, &b, tolerance, &mut x));
        let error = (x.iter().zip(direct.col(0).iter()).map(|(x, y)| (x - y).powi(2)).sum::<f64>()
            / direct.col(0).iter().map(|y| y * y).sum::<f64>())
        .sqrt();
        let iterations = iterations.map_or(format!("> {MAX_ITERATIONS}"), |k| k.to_string());
        out.push_str(&format!(" {iterations} | {:.3} | {:.1} | {error:.1e} |", 1e3 * time, time / solve));
    }
    Ok(out)
}

fn main() {
    let spacings = common::spacings(&[0.01, 0.005, 0.0025, 0.00125]);
    let cubic = common::flag("interpolation").is_some_and(|v| v == "cubic");
    let coarsest = common::flag("coarsest").and_then(|v| v.parse().ok()).unwrap_or(500);
    let name = common::flag("model").unwrap_or_else(|| "triangular".into());
    let degree = common::flag("degree").and_then(|v| v.parse().ok()).filter(|&k| k > 0).unwrap_or(DEGREE);
    let smooth_interpolation = std::env::args().any(|a| a == "--smooth-interpolation");
    let constant_edges = std::env::args().any(|a| a == "--constant-edges");
    let cycles = if common::flag("cycle").is_some_and(|c| c == "w") { 2 } else { 1 };
    let options = Options { cubic, constant_edges, smooth_interpolation, cycles, coarsest, degree };
    let interpolation = match (cubic, smooth_interpolation) {
        (false, false) => "linear",
        (true, false) => "cubic",
        (false, true) => "smoothed linear",
        (true, true) => "smoothed cubic",
    };
    let cycle = if cycles == 2 { "W" } else { "V" };
    let edges = if constant_edges { "constant" } else { "linear" };
    let step_scale = common::flag("step-scale").unwrap_or_else(|| "1".into());
    println!(
        "{name}, {cycle}-cycle, {interpolation} interpolation, {edges} extrapolation at edges, coarsest level at most {coarsest} unknowns, smoother degree {degree}, step x {step_scale}"
    );
    println!(
        "| masses | levels | coarsest | factor (ms) | multigrid setup (ms) | solve (ms) | to 1e-6: iterations | ms | in solves | error | to 1e-10: iterations | ms | in solves | error |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for d in spacings {
        match row(&name, d, options) {
            Ok(line) => println!("{line}"),
            Err(e) => println!("d = {d}: {e}"),
        }
    }
}
