//! Matrix-free Krylov tools on a linear operator given by its action: GMRES for the Newton
//! steps and Arnoldi Ritz values for the Floquet multipliers.

use nalgebra::DMatrix;

/// A linear operator given by its action, which may fail with `E`.
pub(crate) type Operator<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<f64>, E> + 'a;

/// `sqrt(sum v_i^2)`.
pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A Krylov basis built by the Arnoldi process with modified Gram-Schmidt.
struct Arnoldi {
    /// Orthonormal basis vectors.
    v: Vec<Vec<f64>>,
    /// Hessenberg entries by column: `h[j]` has `j + 2` entries.
    h: Vec<Vec<f64>>,
}

impl Arnoldi {
    fn new(start: &[f64]) -> Option<Self> {
        let b = norm(start);
        if !(b.is_finite() && b > 0.0) {
            return None;
        }
        Some(Arnoldi { v: vec![start.iter().map(|x| x / b).collect()], h: Vec::new() })
    }

    /// Extends the basis by `op` of the last vector; returns the new subdiagonal entry.
    fn extend<E>(&mut self, op: &mut Operator<'_, E>) -> Result<f64, E> {
        let last = self.v.len() - 1;
        let mut w = op(&self.v[last])?;
        let mut col = Vec::with_capacity(last + 2);
        for vi in &self.v {
            let c = dot(&w, vi);
            for (wk, vk) in w.iter_mut().zip(vi) {
                *wk -= c * vk;
            }
            col.push(c);
        }
        let beta = norm(&w);
        col.push(beta);
        self.h.push(col);
        if beta > 0.0 && beta.is_finite() {
            self.v.push(w.iter().map(|x| x / beta).collect());
        }
        Ok(beta)
    }
}

/// The outcome of [`gmres`] (the residual it reached is below its tolerance unless the
/// dimension ran out).
pub(crate) struct GmresResult {
    /// The approximate solution.
    pub x: Vec<f64>,
    /// Operator applications.
    pub applications: usize,
}

/// Solves `A x = b` by GMRES from `x = 0` with at most `max_dim` operator applications,
/// stopping at the relative residual `tol`.
pub(crate) fn gmres<E>(op: &mut Operator<'_, E>, b: &[f64], max_dim: usize, tol: f64) -> Result<GmresResult, E> {
    let bnorm = norm(b);
    let Some(mut arn) = Arnoldi::new(b) else {
        return Ok(GmresResult { x: vec![0.0; b.len()], applications: 0 });
    };
    // Givens rotations reduce the Hessenberg matrix to R; g is the rotated right-hand side
    let (mut cs, mut sn, mut r): (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) = (Vec::new(), Vec::new(), Vec::new());
    let mut g = vec![bnorm];
    for j in 0..max_dim.max(1) {
        let beta = arn.extend(op)?;
        let mut col = arn.h[j].clone();
        for i in 0..j {
            let (a, b2) = (col[i], col[i + 1]);
            col[i] = cs[i] * a + sn[i] * b2;
            col[i + 1] = -sn[i] * a + cs[i] * b2;
        }
        let d = col[j].hypot(col[j + 1]);
        let (c, s) = if d > 0.0 { (col[j] / d, col[j + 1] / d) } else { (1.0, 0.0) };
        col[j] = d;
        col.truncate(j + 1);
        cs.push(c);
        sn.push(s);
        g.push(-s * g[j]);
        g[j] *= c;
        r.push(col);
        if g[j + 1].abs() <= tol * bnorm || !(beta > 0.0 && beta.is_finite()) {
            break;
        }
    }
    let k = r.len();
    let mut y = vec![0.0; k];
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|l| r[l][i] * y[l]).sum();
        y[i] = if r[i][i] != 0.0 { (g[i] - s) / r[i][i] } else { 0.0 };
    }
    let mut x = vec![0.0; b.len()];
    for (yi, vi) in y.iter().zip(&arn.v) {
        for (xk, vk) in x.iter_mut().zip(vi) {
            *xk += yi * vk;
        }
    }
    Ok(GmresResult { x, applications: k })
}

/// The moduli of the Ritz values of `op` from `dim` Arnoldi steps started at `start`,
/// largest first (approximations of the dominant eigenvalues).
pub(crate) fn ritz_moduli<E>(op: &mut Operator<'_, E>, start: &[f64], dim: usize) -> Result<Vec<f64>, E> {
    let Some(mut arn) = Arnoldi::new(start) else { return Ok(Vec::new()) };
    for _ in 0..dim.max(1) {
        let beta = arn.extend(op)?;
        if !(beta > 0.0 && beta.is_finite()) {
            break;
        }
    }
    let k = arn.h.len();
    let mut hm = DMatrix::<f64>::zeros(k, k);
    for (j, col) in arn.h.iter().enumerate() {
        for (i, &v) in col.iter().enumerate().take(k) {
            hm[(i, j)] = v;
        }
    }
    let mut m: Vec<f64> = hm.complex_eigenvalues().iter().map(|z| z.norm()).filter(|x| x.is_finite()).collect();
    m.sort_by(|a, b| b.total_cmp(a));
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonal operator with the given entries.
    fn diag(d: Vec<f64>) -> impl FnMut(&[f64]) -> Result<Vec<f64>, ()> {
        move |x: &[f64]| Ok(x.iter().zip(&d).map(|(a, b)| a * b).collect())
    }

    #[test]
    fn gmres_solves_a_small_system() {
        let d: Vec<f64> = (1..=6).map(|i| i as f64).collect();
        let b = vec![1.0, -2.0, 0.5, 3.0, 1.0, -1.0];
        let r = gmres(&mut diag(d.clone()), &b, 10, 1e-12).unwrap();
        for ((x, bi), di) in r.x.iter().zip(&b).zip(&d) {
            assert!((x - bi / di).abs() < 1e-10, "{x} vs {}", bi / di);
        }
        assert!(r.applications <= 6, "{} applications", r.applications);
    }

    #[test]
    fn ritz_values_find_the_dominant_eigenvalue() {
        let d = vec![0.1, -0.7, 0.05, 0.3, 0.01, 0.2];
        let m = ritz_moduli(&mut diag(d), &[1.0; 6], 6).unwrap();
        assert!((m[0] - 0.7).abs() < 1e-10, "{m:?}");
    }
}
