//! Natural modes in words: the mode-class names, the stiffness calibration (the one rule,
//! docs/model.md#paper-targets-and-calibration) and the table `wingc modes` prints.

use crate::error::{failed, ReportError};
use std::fmt::Write;
use wing_runtime::modes::{natural_modes, ModeClass, ModesResult};
use wing_runtime::BilinearModel;

/// The calibrated frequency must be met to this relative error (`w^2` is linear in the
/// stiffness, so only rounding separates it from the target).
pub const CALIBRATION_TOL: f64 = 1e-6;

/// A frequency at or below this fraction of the largest one counts as zero (no restoring force).
const ZERO_FREQUENCY: f64 = 1e-9;

/// `symmetric`, `antisymmetric`, or `-` for a model without mirror symmetry.
pub fn mode_class_name(class: Option<ModeClass>) -> &'static str {
    match class {
        Some(ModeClass::Symmetric) => "symmetric",
        Some(ModeClass::Antisymmetric) => "antisymmetric",
        None => "-",
    }
}

/// The result of [`calibrate`].
#[derive(Clone, Debug)]
pub struct Calibrated {
    /// The value of the stiffness in the model file.
    pub default_value: f64,
    /// The lowest elastic frequency there, rad/s.
    pub default_first_omega: f64,
    /// The calibrated value.
    pub value: f64,
    /// The lowest elastic frequency at the calibrated value, rad/s (the target to
    /// [`CALIBRATION_TOL`]).
    pub first_omega: f64,
    /// The natural modes at the calibrated value.
    pub modes: ModesResult,
    /// The model at the calibrated value.
    pub model: BilinearModel,
}

/// The lowest elastic frequency of `model` and its modes; `what` names the evaluation in errors.
pub(crate) fn first_elastic(model: &BilinearModel, what: &str) -> Result<(f64, ModesResult), ReportError> {
    let modes = natural_modes(model).map_err(failed("natural modes"))?;
    match modes.first_elastic_omega() {
        Some(w) if w > 0.0 => Ok((w, modes)),
        _ => Err(ReportError::Failed(format!("{} has no elastic mode at {what}", model.parts.name))),
    }
}

/// Finds the stiffness `k` (model-file value `k0`; `model_at(k)` builds the model at `k`)
/// that puts the lowest elastic mode at `target` rad/s. Every joint stiffness is
/// proportional to `k` and `J0` does not depend on it, so `w^2` scales with `k`: one modal
/// solve gives the value, a second one verifies it, and a stiffness that is not
/// proportional to `k` fails the check.
pub fn calibrate(
    param: &str,
    k0: f64,
    target: f64,
    model_at: impl Fn(f64) -> Result<BilinearModel, ReportError>,
) -> Result<Calibrated, ReportError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(ReportError::Invalid(format!("--omega must be a positive frequency, got {target}")));
    }
    let (w0, _) = first_elastic(&model_at(k0)?, &format!("{param} = {k0}"))?;
    let k = k0 * (target / w0).powi(2);
    let model = model_at(k)?;
    let (w1, modes) = first_elastic(&model, &format!("{param} = {k:e}"))?;
    // written so that a NaN frequency fails too
    if ((w1 - target) / target).abs().partial_cmp(&CALIBRATION_TOL) != Some(std::cmp::Ordering::Less) {
        return Err(ReportError::Failed(format!(
            "w1 does not scale with `{param}` (got {w1} rad/s instead of {target} at {param} = {k:e}): the joint \
             stiffness is not proportional to it"
        )));
    }
    Ok(Calibrated { default_value: k0, default_first_omega: w0, value: k, first_omega: w1, modes, model })
}

/// Whether nothing restrains the model: `K = 0`, or every frequency is zero.
pub fn nothing_restrained(modes: &ModesResult) -> bool {
    let top = modes.modes.iter().map(|m| m.omega_squared.abs()).fold(0.0, f64::max);
    top == 0.0 || modes.modes.iter().all(|m| m.omega_squared.abs() <= ZERO_FREQUENCY * top.max(1.0))
}

/// The table of `wingc modes`: the two coordinate counts, the rigid modes, then up to
/// `count` elastic modes numbered from 1. `n_translations` is the number of free body
/// translations, which the modal problem does not carry.
pub fn modes_table(modes: &ModesResult, n_translations: usize, count: usize) -> String {
    let mut s = String::new();
    let n = modes.n_theta;
    let rigid = modes.modes.iter().filter(|m| m.rigid).count();
    let _ = writeln!(s, "natural modes of {}, (K - w^2 J0) x = 0", modes.model);
    let _ = writeln!(
        s,
        "coordinates: {} in all, of which {n_translations} free body translations: no force depends on where the \
         body is, so they enter the bilinear model (7) through their velocities only and (K - w^2 J0) x = 0 is posed \
         on the {n} others (shapes and orientation angles), giving {}",
        n + n_translations,
        match modes.lowest_only {
            None => format!("{n} modes"),
            Some(c) => format!(
                "{n} modes, of which only the rigid ones and the lowest {c} elastic ones are computed (shift-invert \
                 Lanczos on a sparse factorization above 4096 coordinates)"
            ),
        }
    );
    if nothing_restrained(modes) {
        let _ = writeln!(
            s,
            "nothing is restrained: every frequency is zero (the stiffness matrix K vanishes; is a joint stiffness 0?)"
        );
        return s;
    }
    if rigid > 0 {
        let _ = writeln!(
            s,
            "rigid modes: {rigid} at w = 0 (the free rotations yaw, roll and pitch, which no joint restrains), not listed"
        );
    }
    let elastic = modes.elastic().count();
    let _ = writeln!(s, "elastic modes: {elastic}, the lowest {} below", count.min(elastic));
    let _ = writeln!(s, "{:>4}  {:>12}  {:>10}  {:<14}  {:>10}", "#", "w [rad/s]", "f [Hz]", "class", "sym. frac.");
    for (i, m) in modes.elastic().take(count).enumerate() {
        let frac = m.symmetric_fraction.map(|f| format!("{f:.4}")).unwrap_or_else(|| "-".into());
        let class = mode_class_name(m.class);
        let _ = writeln!(s, "{:>4}  {:>12.6}  {:>10.6}  {:<14}  {:>10}", i + 1, m.omega, m.hertz, class, frac);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(name: &str, k: Option<f64>) -> BilinearModel {
        let mut params = wing_models::default_params(name).expect("compiled-in model");
        if let Some(k) = k {
            let i = wing_models::tunable_names(name).and_then(|n| n.iter().position(|n| *n == "k")).expect("k");
            params[i] = k;
        }
        wing_models::bilinear_at(name, &params).expect("parameters").expect("model")
    }

    #[test]
    fn class_names() {
        assert_eq!(mode_class_name(Some(ModeClass::Symmetric)), "symmetric");
        assert_eq!(mode_class_name(Some(ModeClass::Antisymmetric)), "antisymmetric");
        assert_eq!(mode_class_name(None), "-");
    }

    #[test]
    fn calibration_reaches_the_target_and_refuses_a_bad_one() {
        let k0 = 1e-2;
        let c = calibrate("k", k0, 3.0, |k| Ok(model("high_aspect_single", Some(k)))).expect("calibrates");
        assert!((c.first_omega - 3.0).abs() < CALIBRATION_TOL * 3.0);
        // w^2 scales with k
        assert!((c.value / k0 - (3.0 / c.default_first_omega).powi(2)).abs() < 1e-9 * c.value / k0);
        assert!(matches!(calibrate("k", k0, -1.0, |_| unreachable!()), Err(ReportError::Invalid(_))));
        // a model whose frequencies do not follow k fails the check
        let fixed = model("high_aspect_single", Some(k0));
        let r = calibrate("k", k0, 3.0, |_| Ok(fixed.clone()));
        assert!(matches!(r, Err(ReportError::Failed(ref m)) if m.contains("not proportional")), "{r:?}");
    }

    #[test]
    fn the_table_numbers_elastic_modes_from_one_and_detects_no_stiffness() {
        let m = model("high_aspect_single", None);
        let modes = natural_modes(&m).expect("modes");
        let t = modes_table(&modes, 1, 3);
        let rows: Vec<&str> = t.lines().skip_while(|l| !l.trim_start().starts_with('#')).skip(1).collect();
        assert_eq!(rows.len(), 3, "{t}");
        for (i, r) in rows.iter().enumerate() {
            assert!(r.trim_start().starts_with(&format!("{} ", i + 1)), "{t}");
        }
        assert!(!nothing_restrained(&modes));
        let loose = natural_modes(&model("high_aspect_single", Some(0.0))).expect("modes");
        assert!(nothing_restrained(&loose));
        assert!(modes_table(&loose, 1, 3).contains("nothing is restrained"));
    }
}
