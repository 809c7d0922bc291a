//! What one solve with the simulators' factored step matrix costs, against one product with
//! the matrix, and how many conjugate-gradient iterations the same matrix needs: the
//! measured side of the argument that an iterative solve cannot beat the factor over 400 to
//! 25,600 masses (docs/scale.md#why-a-factored-step-matrix-cannot-meet-n-log-n-here).
//!
//! The matrix is the nonlinear simulator's step matrix of the triangular model at the
//! bench's step (`w = 8`, 200 steps a period; `simulate::step_matrix`), factored as the
//! simulators factor it (`factor::cholesky::OrderedCholesky`, its values stored column by
//! column, `CholeskyUse::RepeatedSolves`), and beside it as faer would store it by itself
//! (`CholeskyUse::General`: supernodes on the larger lattices). The product is a plain
//! compressed-column loop over the stored entries. CG runs from zero on a fixed
//! pseudo-random right-hand side to a relative residual of 1e-10, unpreconditioned and with
//! the diagonal (Jacobi) as preconditioner. Times are the best of several repetitions.
//!
//! `cargo run --release --example solve_cost [D,D,...]` (default 0.01,0.005,0.0025,0.00125)

mod common;

use common::{dot, product, pseudo_random};
use faer::sparse::{SparseColMat, Triplet};
use std::time::Instant;
use wing_runtime::factor::cholesky::{CholeskyUse, OrderedCholesky};
use wing_runtime::simulate::{step_matrix, Scheme};

/// CG stops at this relative residual.
const CG_TOLERANCE: f64 = 1e-10;
/// Right-hand sides solved in one call: the nonlinear simulator's new columns at a refresh
/// of its Newton matrix (one per body coordinate of the triangular model).
const BATCH: usize = 7;
/// CG gives up after this many iterations.
const CG_MAX_ITERATIONS: usize = 20_000;

/// One size's figures.
struct Cost {
    masses: usize,
    unknowns: usize,
    stored: usize,
    factor_entries: usize,
    /// Factorization and solve times, simulators' storage (simplicial) then faer's own choice.
    factor: f64,
    solve: f64,
    /// One call solving [`BATCH`] right-hand sides.
    batch: f64,
    general_factor: f64,
    general_solve: f64,
    product: f64,
    cg: Option<usize>,
    jacobi_cg: Option<usize>,
}

/// The smallest time of `reps` runs of `f`, in seconds.
fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Iterations of (preconditioned) CG on `A x = b` from zero to [`CG_TOLERANCE`], with the
/// preconditioner `x / diag` when `jacobi`; `None` when it did not get there.
fn cg_iterations(a: &SparseColMat<usize, f64>, b: &[f64], jacobi: bool) -> Option<usize> {
    let n = b.len();
    let mut inv_diag = vec![1.0; n];
    if jacobi {
        let (cols, rows, vals) = (a.col_ptr(), a.row_idx(), a.val());
        for (j, d) in inv_diag.iter_mut().enumerate() {
            let diag: f64 = (cols[j]..cols[j + 1]).filter(|&k| rows[k] == j).map(|k| vals[k]).sum();
            *d = 1.0 / diag;
        }
    }
    let precondition = |r: &[f64]| -> Vec<f64> { r.iter().zip(&inv_diag).map(|(r, d)| r * d).collect() };
    let (mut x, mut r) = (vec![0.0; n], b.to_vec());
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let b_norm = dot(b, b).sqrt();
    let mut ap = vec![0.0; n];
    for it in 1..=CG_MAX_ITERATIONS {
        product(a, &p, &mut ap);
        let alpha = rz / dot(&p, &ap);
        for ((x, r), (p, ap)) in x.iter_mut().zip(r.iter_mut()).zip(p.iter().zip(&ap)) {
            *x += alpha * p;
            *r -= alpha * ap;
        }
        if dot(&r, &r).sqrt() <= CG_TOLERANCE * b_norm {
            return Some(it);
        }
        z = precondition(&r);
        let rz_next = dot(&r, &z);
        let beta = rz_next / rz;
        rz = rz_next;
        for (p, z) in p.iter_mut().zip(&z) {
            *p = z + beta * *p;
        }
    }
    None
}

/// [`Cost`] of the triangular model's step matrix at spacing `d`.
fn cost(d: f64) -> Cost {
    let model = common::triangular_at(d).expect("the triangular model");
    let h = Scheme::Midpoint.stage_step(2.0 * std::f64::consts::PI / 8.0 / 200.0);
    let step = step_matrix(&model.parts.geometry, h);
    let triplets: Vec<_> = step.triplets.iter().map(|&(r, c, v)| Triplet::new(r, c, v)).collect();
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(step.size, step.size, &triplets).expect("pattern");
    let b = pseudo_random(step.size);
    let reps = (2_000_000 / step.size).clamp(5, 200);
    // factors as `storage` says; the factorization's and the best solve's seconds
    let timed = |storage: CholeskyUse| {
        let start = Instant::now();
        let factor = OrderedCholesky::for_use(&a, &step.points, storage).expect("analysis").expect("positive definite");
        let factor_time = start.elapsed().as_secs_f64();
        let mut x = faer::Mat::<f64>::zeros(step.size, 1);
        let solve = best_of(reps, || {
            for (i, bi) in b.iter().enumerate() {
                x[(i, 0)] = *bi;
            }
            factor.solve_in_place(x.as_mut());
        });
        (factor, factor_time, solve)
    };
    let (factor, factor_time, solve) = timed(CholeskyUse::RepeatedSolves);
    // the nonlinear simulator's new columns at a refresh, one per body coordinate, solved
    // in one call (faer's sweeps carry four columns at a time)
    let mut block = faer::Mat::<f64>::zeros(step.size, BATCH);
    let batch = best_of(reps, || {
        for c in 0..BATCH {
            for (i, bi) in b.iter().enumerate() {
                block[(i, c)] = bi * (1.0 + c as f64);
            }
        }
        factor.solve_in_place(block.as_mut());
    });
    let (_, general_factor, general_solve) = timed(CholeskyUse::General);
    let mut y = vec![0.0; step.size];
    let product_time = best_of(10 * reps, || product(&a, &b, &mut y));
    Cost {
        masses: model.n_masses(),
        unknowns: step.size,
        stored: a.val().len(),
        factor_entries: factor.entries(),
        factor: factor_time,
        solve,
        batch,
        general_factor,
        general_solve,
        product: product_time,
        cg: cg_iterations(&a, &b, false),
        jacobi_cg: cg_iterations(&a, &b, true),
    }
}

fn main() {
    let spacings = common::spacings(&[0.01, 0.005, 0.0025, 0.00125]);
    println!(
        "| masses | unknowns | stored / row | factor entries / row | factor (ms) | solve (ms) | {BATCH} at once, in solves | faer's storage: factor (ms) | solve (ms) | product (ms) | solve / product | CG iterations | Jacobi-CG iterations | Jacobi-CG products, in solves |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let count = |c: Option<usize>| c.map_or(format!("> {CG_MAX_ITERATIONS}"), |c| c.to_string());
    for d in spacings {
        let c = cost(d);
        let ratio = c.solve / c.product;
        let jacobi_over_solve = c.jacobi_cg.map_or("-".to_string(), |k| format!("{:.1}", k as f64 / ratio));
        println!(
            "| {} | {} | {:.1} | {:.1} | {:.1} | {:.3} | {:.2} | {:.1} | {:.3} | {:.4} | {ratio:.1} | {} | {} | {jacobi_over_solve} |",
            c.masses,
            c.unknowns,
            c.stored as f64 / c.unknowns as f64,
            c.factor_entries as f64 / c.unknowns as f64,
            1e3 * c.factor,
            1e3 * c.solve,
            c.batch / c.solve,
            1e3 * c.general_factor,
            1e3 * c.general_solve,
            1e3 * c.product,
            count(c.cg),
            count(c.jacobi_cg),
        );
    }
}
