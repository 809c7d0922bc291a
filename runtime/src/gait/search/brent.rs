//! Brent's minimization in `ln w` and the refinement of sampled minima it serves.

use super::GaitError;
use rayon::prelude::*;

/// Every local minimum of a curve sampled at the ascending `grid` with values `f_grid`
/// (`+inf` where infeasible), bracketed by its grid neighbours and refined by Brent's method
/// in `ln w` to `rel_tol` relative in `w`, the brackets in parallel. `f` evaluates the curve.
/// Returns the `(w, f(w))` of the refined minima (grid order) and the evaluations used.
pub fn refine_grid_minima(
    grid: &[f64],
    f_grid: &[f64],
    rel_tol: f64,
    f: &(dyn Fn(f64) -> Result<f64, GaitError> + Sync),
) -> Result<(Vec<(f64, f64)>, usize), GaitError> {
    let n = f_grid.len();
    // a grid minimum: not above either neighbour; of a flat run only its first point
    let brackets: Vec<usize> = (0..n)
        .filter(|&i| {
            f_grid[i].is_finite() && (i == 0 || f_grid[i] < f_grid[i - 1]) && (i + 1 == n || f_grid[i] <= f_grid[i + 1])
        })
        .collect();
    refine_minima_at(grid, f_grid, &brackets, rel_tol, f)
}

/// The minima at the grid points `brackets` (each not above its neighbours), bracketed by
/// their neighbours and refined as in [`refine_grid_minima`].
pub fn refine_minima_at(
    grid: &[f64],
    f_grid: &[f64],
    brackets: &[usize],
    rel_tol: f64,
    f: &(dyn Fn(f64) -> Result<f64, GaitError> + Sync),
) -> Result<(Vec<(f64, f64)>, usize), GaitError> {
    let n = f_grid.len();
    let tol_ln = rel_tol.ln_1p();
    let refined: Vec<Result<(f64, f64, usize), GaitError>> = brackets
        .par_iter()
        .map(|&i| {
            let (w_a, w_b, w_c) = (grid[i.saturating_sub(1)], grid[i], grid[(i + 1).min(n - 1)]);
            let (a, b, c) = (w_a.ln(), w_b.ln(), w_c.ln());
            // `exp(ln w)` can miss w by an ulp: the bracket's own points map back to their
            // grid values exactly, every other point is clamped into the bracket, so an
            // optimum never lies past the search range and its value is the one at it
            let to_w = |x: f64| match x {
                _ if x == a => w_a,
                _ if x == b => w_b,
                _ if x == c => w_c,
                _ => x.exp().clamp(w_a, w_c),
            };
            let mut count = 0usize;
            let mut err = None;
            let mut obj = |x: f64| -> f64 {
                count += 1;
                match f(to_w(x)) {
                    Ok(v) => v,
                    Err(e) => {
                        err = Some(e);
                        f64::INFINITY
                    }
                }
            };
            let (x, fx) = brent_min(&mut obj, a, b, f_grid[i], c, tol_ln);
            match err {
                Some(e) => Err(e),
                None => Ok((to_w(x), fx, count)),
            }
        })
        .collect();
    let mut out = Vec::with_capacity(refined.len());
    let mut used = 0;
    for r in refined {
        let (w, v, c) = r?;
        used += c;
        out.push((w, v));
    }
    Ok((out, used))
}

/// Brent's minimization (golden section with parabolic steps) of `f` on `[a, c]` starting
/// from `b` with `f(b) = fb`; stops when the bracket is within `tol` (absolute, in the
/// variable). Infinite values (infeasible points) force golden-section steps.
pub fn brent_min(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, fb: f64, c: f64, tol: f64) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105;
    let (mut lo, mut hi) = if a < c { (a, c) } else { (c, a) };
    let (mut x, mut w, mut v) = (b, b, b);
    let (mut fx, mut fw, mut fv) = (fb, fb, fb);
    let mut d: f64 = 0.0;
    let mut e: f64 = 0.0;
    for _ in 0..200 {
        let xm = 0.5 * (lo + hi);
        let tol1 = 0.5 * tol;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 && fx.is_finite() && fw.is_finite() && fv.is_finite() {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            e = d;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (lo - x) && p < q * (hi - x) {
                d = p / q;
                let u = x + d;
                if u - lo < tol2 || hi - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { lo - x } else { hi - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                lo = x;
            } else {
                hi = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    (x, fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_minimum_at_the_end_of_the_range_stays_inside_it() {
        // exp(ln 0.01) is 0.010000000000000004: without the clamp the refined optimum of a
        // curve falling to the range's end lay past it
        let grid: Vec<f64> = (0..8).map(|k| 1e-3 * 10f64.powf(k as f64 / 7.0)).collect();
        let (lo, hi) = (grid[0], grid[7]);
        for sign in [-1.0, 1.0] {
            let f = move |w: f64| -> Result<f64, GaitError> { Ok(sign * w) };
            let values: Vec<f64> = grid.iter().map(|&w| sign * w).collect();
            let (minima, used) = refine_grid_minima(&grid, &values, 1e-12, &f).expect("refined");
            assert_eq!(minima.len(), 1);
            let (w, v) = minima[0];
            assert!((lo..=hi).contains(&w), "{w} outside [{lo}, {hi}]");
            assert_eq!(v, sign * w, "the value returned is the value at the point returned");
            let end = if sign < 0.0 { hi } else { lo };
            assert!((w / end - 1.0).abs() < 1e-11, "{w} against {end}");
            assert!(used > 0);
        }
    }
}
