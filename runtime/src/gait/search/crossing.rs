//! The crossings of the symmetric and antisymmetric branches, located by Brent's method.

use super::*;

/// The root of `gamma_sym - gamma_anti` between `ln w = a` and `b` (values `fa`, `fb` of
/// opposite signs) by Brent's method (bisection, secant and inverse quadratic steps) to `tol`
/// in `ln w`, or until the branches agree to [`BRANCHES_AGREE`] relative. Returns the crossing frequency
/// (`None` when a branch becomes infeasible inside the bracket or the iteration does not
/// converge: there is no clean crossing to report) and the number of branch evaluations used.
#[allow(clippy::too_many_arguments)]
pub(super) fn crossing(
    sys: &GaitSystem,
    opts: &SearchOptions,
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    tol: f64,
    starts: &[Start],
) -> Result<(Option<f64>, usize), GaitError> {
    let mut used = 0;
    let mut f = |x: f64| -> Result<Option<(f64, f64)>, GaitError> {
        used += 2;
        opts.check_cancel()?;
        let g =
            gammas_from(sys, x.exp(), &opts.cost, &[Branch::Symmetric, Branch::Antisymmetric], opts.method, starts)?;
        let g: Vec<Option<f64>> = g.into_iter().map(|(v, _)| v).collect();
        Ok(match (g[0], g[1]) {
            (Some(s), Some(an)) => Some((s - an, s.max(an))),
            _ => None,
        })
    };
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut converged = false;
    for _ in 0..100 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 {
            converged = true;
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        match f(b)? {
            Some((v, scale)) => {
                fb = v;
                if v.abs() <= BRANCHES_AGREE * scale {
                    converged = true;
                    break;
                }
            }
            // a branch became infeasible inside the bracket: no clean crossing to refine
            None => break,
        }
    }
    Ok((converged.then(|| b.exp()), used))
}
