//! Cost criteria of the optimal gait: actuation effort, curvature amplitude,
//! dissipated power and weighted sums, each a Hermitian form `mean(cost) = z^H X(w) z`.

use super::system::GaitSystem;
use faer::{c64, Mat};
use serde::{Deserialize, Serialize};

/// A weighted sum of the three cost measures; `X(w) = effort X_e + curvature X_c + power X_p`.
///
/// - effort: `mean(u^T u)`, `X_e = I/2`;
/// - curvature: `mean(|T_c z(t)|^2)` (the basic gait's measure), `X_c = 1/2 P_z^H Y_c P_z`;
/// - power: the dissipated power `mean(theta'^T D theta')`, `X_p = 1/2 w^2 P^H D P`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// Weight of the actuation effort.
    pub effort: f64,
    /// Weight of the curvature amplitude.
    pub curvature: f64,
    /// Weight of the dissipated power.
    pub power: f64,
}

impl Default for Cost {
    fn default() -> Self {
        Cost::effort()
    }
}

impl Cost {
    /// Minimum actuation effort `mean(u^T u)` (the paper's criterion).
    pub fn effort() -> Cost {
        Cost { effort: 1.0, curvature: 0.0, power: 0.0 }
    }

    /// Minimum curvature amplitude.
    pub fn curvature() -> Cost {
        Cost { effort: 0.0, curvature: 1.0, power: 0.0 }
    }

    /// Minimum dissipated power.
    pub fn power() -> Cost {
        Cost { effort: 0.0, curvature: 0.0, power: 1.0 }
    }

    /// Whether this is pure actuation effort (`X = c I`), which allows the fast operator path.
    pub fn is_effort_only(&self) -> bool {
        self.effort > 0.0 && self.curvature == 0.0 && self.power == 0.0
    }

    /// Checks the weights: finite, non-negative, not all zero.
    pub fn validate(&self) -> Result<(), String> {
        let w = [self.effort, self.curvature, self.power];
        if w.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(format!("cost weights must be finite and non-negative, got {self}"));
        }
        if w.iter().all(|x| *x == 0.0) {
            return Err("all cost weights are zero".into());
        }
        Ok(())
    }

    /// `X(w)` given `P(w)` (`n_theta x l`), Hermitian.
    pub fn matrix(&self, sys: &GaitSystem, w: f64, p: &Mat<c64>) -> Result<Mat<c64>, super::GaitError> {
        let l = p.ncols();
        let mut x = Mat::<c64>::zeros(l, l);
        if self.effort != 0.0 {
            for i in 0..l {
                x[(i, i)] += c64::new(0.5 * self.effort, 0.0);
            }
        }
        if self.curvature != 0.0 {
            let nm = sys.n_masses;
            let pz = p.subrows(0, nm);
            let y_c = &sys.dense("the curvature cost")?.y_c;
            let yc = Mat::from_fn(nm, nm, |i, j| c64::new(y_c[(i, j)], 0.0));
            let m = pz.adjoint() * (&yc * pz);
            x += m * faer::Scale(c64::new(0.5 * self.curvature, 0.0));
        }
        if self.power != 0.0 {
            let d = &sys.dense("the power cost")?.d;
            let dc = Mat::from_fn(sys.n_theta, sys.n_theta, |i, j| c64::new(d[(i, j)], 0.0));
            let m = p.adjoint() * (&dc * p);
            x += m * faer::Scale(c64::new(0.5 * self.power * w * w, 0.0));
        }
        Ok(super::linalg::hermitian_part(&x))
    }
}

impl std::fmt::Display for Cost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts = Vec::new();
        for (name, v) in [("effort", self.effort), ("curvature", self.curvature), ("power", self.power)] {
            if v != 0.0 {
                parts.push(if v == 1.0 { name.to_string() } else { format!("{name}={v}") });
            }
        }
        if parts.is_empty() {
            write!(f, "none")
        } else {
            write!(f, "{}", parts.join(","))
        }
    }
}

impl std::str::FromStr for Cost {
    type Err = String;

    /// Parses `effort`, `curvature`, `power` or a weighted sum such as `effort=1,power=0.5`
    /// (a name without `=` has weight 1).
    fn from_str(s: &str) -> Result<Cost, String> {
        let mut c = Cost { effort: 0.0, curvature: 0.0, power: 0.0 };
        for item in s.split([',', '+']).map(str::trim).filter(|t| !t.is_empty()) {
            let (name, weight) = match item.split_once('=') {
                Some((n, v)) => {
                    let w: f64 = v.trim().parse().map_err(|_| format!("bad weight `{}` in cost `{s}`", v.trim()))?;
                    (n.trim(), w)
                }
                None => (item, 1.0),
            };
            match name {
                "effort" => c.effort += weight,
                "curvature" => c.curvature += weight,
                "power" => c.power += weight,
                other => {
                    return Err(format!(
                    "unknown cost `{other}` (expected effort, curvature or power, or a sum like effort=1,power=0.5)"
                ))
                }
            }
        }
        c.validate()?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_weighted_sums() {
        assert_eq!("effort".parse::<Cost>(), Ok(Cost::effort()));
        assert_eq!("power".parse::<Cost>(), Ok(Cost::power()));
        let c: Cost = "effort=2, curvature=0.5".parse().expect("parses");
        assert_eq!(c, Cost { effort: 2.0, curvature: 0.5, power: 0.0 });
        assert!("speed".parse::<Cost>().is_err());
        assert!("effort=-1".parse::<Cost>().is_err());
        assert!("".parse::<Cost>().is_err());
        assert_eq!(c.to_string().parse::<Cost>(), Ok(c));
    }
}
