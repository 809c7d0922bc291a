//! The largest eigenvalue of a bordered Hermitian matrix `[T y; y^H c]` from the
//! eigendecomposition `T = V diag(l) V^H`: the largest root of the secular equation
//! `h(x) = x - c - sum_k |b_k|^2 / (x - l_k) = 0`, `b = V^H y` (a rank-one update).
//!
//! On `x > max(l)` the function `h` is increasing and concave, and the root lies in
//! `[max(l_max, c), max(l_max, c) + |b|]` (the border's norm bounds the shift). Newton steps
//! from the left end of the bracket converge monotonically; a bisection step guards them.

/// Relative width of the final bracket.
const REL_TOL: f64 = 1e-15;
/// Iterations before the bracket is accepted as it is.
const MAX_ITER: usize = 200;

/// The largest eigenvalue of `[diag(l) b; b^H c]` given `l`, `|b_k|^2` and `c`.
pub fn top_of_bordered(l: &[f64], b2: &[f64], c: f64) -> f64 {
    let l_max = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let norm2: f64 = b2.iter().sum();
    let lo0 = if l.is_empty() { c } else { l_max.max(c) };
    if norm2 == 0.0 || !norm2.is_finite() {
        return lo0;
    }
    let h = |x: f64| -> (f64, f64) {
        let mut v = x - c;
        let mut dv = 1.0;
        for (&lk, &bk) in l.iter().zip(b2) {
            if bk == 0.0 {
                continue;
            }
            let t = x - lk;
            v -= bk / t;
            dv += bk / (t * t);
        }
        (v, dv)
    };
    let (mut lo, mut hi) = (lo0, lo0 + norm2.sqrt());
    let scale = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
    // the left end sits on a pole when it is an eigenvalue with a nonzero border component
    let mut x = lo + 0.5 * (hi - lo);
    for _ in 0..MAX_ITER {
        let (v, dv) = h(x);
        if v == 0.0 {
            return x;
        }
        if v < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= REL_TOL * scale {
            break;
        }
        let (vl, dl) = if lo > lo0 { h(lo) } else { (v, dv) };
        let newton = if lo > lo0 && vl.is_finite() && dl > 0.0 { lo - vl / dl } else { f64::NAN };
        x = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if x <= lo || x >= hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{c64, Mat};

    /// A small pseudo-random Hermitian matrix: the border's eigenvalue against a dense solve.
    #[test]
    fn matches_the_dense_eigenvalue() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for n in [1usize, 2, 5, 9] {
            let a = Mat::<c64>::from_fn(n + 1, n + 1, |_, _| c64::new(rnd(), rnd()));
            let h = Mat::<c64>::from_fn(n + 1, n + 1, |i, j| (a[(i, j)] + a[(j, i)].conj()) * 0.5);
            let t = Mat::<c64>::from_fn(n, n, |i, j| h[(i, j)]);
            let e = crate::gait::linalg::herm_eigen(&t).expect("eigen");
            let y: Vec<c64> = (0..n).map(|i| h[(i, n)]).collect();
            let b2: Vec<f64> =
                (0..n).map(|k| (0..n).map(|i| e.vectors[(i, k)].conj() * y[i]).sum::<c64>().norm_sqr()).collect();
            let top = top_of_bordered(&e.values, &b2, h[(n, n)].re);
            let full = crate::gait::linalg::herm_eigen(&h).expect("eigen");
            let want = *full.values.last().expect("n + 1 values");
            assert!((top - want).abs() <= 1e-13 * want.abs().max(1.0), "n = {n}: {top} vs {want}");
        }
    }

    #[test]
    fn a_zero_border_keeps_the_larger_diagonal() {
        assert_eq!(top_of_bordered(&[1.0, 3.0], &[0.0, 0.0], 2.0), 3.0);
        assert_eq!(top_of_bordered(&[1.0, 3.0], &[0.0, 0.0], 5.0), 5.0);
        assert_eq!(top_of_bordered(&[], &[], -2.0), -2.0);
    }
}
