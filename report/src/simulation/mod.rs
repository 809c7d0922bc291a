//! One time simulation driven by a gait: reading and checking the gait, running the
//! reduced (10), bilinear (7) or nonlinear (6) equations, and writing the result directory
//! (time series, velocity figure, summary.json; docs/simulate.md), and the periodic steady
//! state with its periodic.json. Shared by
//! `wingc simulate` and the study of `wingc reproduce`.

mod output;
pub(crate) mod periodic;

pub use output::{recorded_masses, series_table, summarize, write_run, RecordedMass, Summary};
pub use periodic::{periodic_summary, run_periodic, write_periodic, PeriodicSummary, StateParts};

use crate::error::ReportError;
use std::path::Path;
use wing_runtime::gait::GaitResult;
use wing_runtime::simulate::{simulate_observed, Drive, ModelKind, Scheme, SimOptions, SimProgress, SimResult};
use wing_runtime::BilinearModel;

/// The fewest time steps per period the implicit midpoint rule is run with.
pub const MIN_STEPS_PER_PERIOD: usize = 4;
/// The most rows a time series may keep: it is held in memory, and written as CSV and
/// NPY (a million rows of the default columns is a few hundred MB).
pub const MAX_RECORDED_ROWS: usize = 1_000_000;

/// Simulation settings of a run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Periods.
    pub periods: usize,
    /// Steps per period.
    pub steps_per_period: usize,
    /// Averaging window, periods.
    pub average_periods: usize,
    /// Amplitude scale.
    pub amplitude_scale: f64,
    /// Initial forward velocity (`None`: `S^2 v_y`).
    pub initial_velocity: Option<f64>,
    /// Keep every this many steps.
    pub record_every: usize,
    /// The time-stepping rule.
    pub scheme: Scheme,
}

impl Settings {
    /// `S^2 v_y`: the forward speed the bilinear theory predicts for `gait` at this scale.
    pub fn predicted_velocity(&self, gait: &GaitResult) -> f64 {
        self.amplitude_scale * self.amplitude_scale * gait.v_y
    }

    /// Checks the scale against `gait`: the inputs `S z` and the speed `S^2 v_y` the run
    /// starts from must be finite numbers (a scale of 1e200 overflows them).
    pub fn validate_scale_for(&self, gait: &GaitResult) -> Result<(), ReportError> {
        let largest = gait.input_amplitudes().into_iter().fold(0.0, f64::max);
        let v = self.predicted_velocity(gait);
        if v.is_finite() && (self.amplitude_scale * largest).is_finite() {
            return Ok(());
        }
        Err(ReportError::Invalid(format!(
            "--amplitude-scale {:e}: the scaled inputs (largest {:e}) or the predicted speed S^2 v_y = {v:e} m/s \
             are not finite numbers; choose a smaller scale",
            self.amplitude_scale,
            self.amplitude_scale * largest
        )))
    }

    /// Checks what a periodic-state search uses: the scale and the steps of one period (the
    /// periods, their average, the start speed and the recording do not apply to it).
    pub fn validate_periodic(&self) -> Result<(), ReportError> {
        let s = self;
        if !(s.amplitude_scale.is_finite() && s.amplitude_scale >= 0.0) {
            return Err(ReportError::Invalid(format!("--amplitude-scale must be >= 0, got {}", s.amplitude_scale)));
        }
        let limit = wing_runtime::simulate::MAX_STEPS;
        if !(MIN_STEPS_PER_PERIOD..=limit).contains(&s.steps_per_period) {
            return Err(ReportError::Invalid(format!(
                "need {MIN_STEPS_PER_PERIOD} <= --steps-per-period <= {limit} (got {})",
                s.steps_per_period
            )));
        }
        Ok(())
    }

    /// Checks the settings of a run from rest; an inconsistent set is [`ReportError::Invalid`].
    pub fn validate(&self) -> Result<(), ReportError> {
        let s = self;
        if !(s.amplitude_scale.is_finite() && s.amplitude_scale >= 0.0) {
            return Err(ReportError::Invalid(format!("--amplitude-scale must be >= 0, got {}", s.amplitude_scale)));
        }
        if let Some(v) = s.initial_velocity.filter(|v| !v.is_finite()) {
            return Err(ReportError::Invalid(format!("--initial-velocity must be finite, got {v}")));
        }
        if s.periods == 0
            || s.average_periods == 0
            || s.average_periods > s.periods
            || s.steps_per_period < MIN_STEPS_PER_PERIOD
        {
            return Err(ReportError::Invalid(format!(
                "need --periods >= 1, 1 <= --average-periods <= --periods and --steps-per-period >= \
                 {MIN_STEPS_PER_PERIOD} (got {}, {}, {})",
                s.periods, s.average_periods, s.steps_per_period
            )));
        }
        let limit = wing_runtime::simulate::MAX_STEPS;
        let Some(steps) = s.periods.checked_mul(s.steps_per_period).filter(|&n| n <= limit) else {
            return Err(ReportError::Invalid(format!(
                "--periods x --steps-per-period is more than the {limit} steps a run may take (got {} x {})",
                s.periods, s.steps_per_period
            )));
        };
        if s.record_every == 0 {
            return Err(ReportError::Invalid("--record-every must be at least 1".into()));
        }
        let rows = steps / s.record_every + 1;
        if rows > MAX_RECORDED_ROWS {
            let every = steps / MAX_RECORDED_ROWS + 1;
            return Err(ReportError::Invalid(format!(
                "the time series would keep {rows} rows, more than {MAX_RECORDED_ROWS}: keep every {every}-th \
                 step with --record-every {every}"
            )));
        }
        Ok(())
    }
}

/// Reads a gait.json and checks that it can drive `bil`.
pub fn read_gait(path: &Path, bil: &BilinearModel) -> Result<GaitResult, ReportError> {
    let text = wing_dsl::source_file::read_text(path, wing_dsl::source_file::MAX_RESULT_BYTES)
        .map_err(|e| ReportError::Failed(format!("cannot read the gait `{}`: {e}", path.display())))?;
    parse_gait(&text, &path.display().to_string(), bil)
}

/// [`read_gait`] of the text of a gait.json, called `name` in messages.
pub fn parse_gait(text: &str, name: &str, bil: &BilinearModel) -> Result<GaitResult, ReportError> {
    let gait: GaitResult =
        serde_json::from_str(text).map_err(|e| ReportError::Failed(format!("`{name}` is not a gait.json: {e}")))?;
    if gait.inputs.is_empty() {
        return Err(ReportError::Failed(format!(
            "`{}` holds a {} gait without actuator inputs; simulate needs the inputs z of an optimal gait, \
             or of a basic gait of a model with inputs (wingc gait optimal ... --out DIR)",
            name,
            crate::gait_out::kind_label(&gait)
        )));
    }
    if gait.model != bil.parts.name || gait.inputs.len() != bil.n_inputs() {
        return Err(ReportError::Failed(format!(
            "the gait is for model `{}` with {} inputs, the model is `{}` with {}",
            gait.model,
            gait.inputs.len(),
            bil.parts.name,
            bil.n_inputs()
        )));
    }
    if !(gait.omega.is_finite() && gait.omega > 0.0) {
        return Err(ReportError::Failed(format!("the gait's frequency {} is not positive", gait.omega)));
    }
    Ok(gait)
}

/// Refuses a gait solved for another model (its recorded model hash differs from the
/// model's) or at other tunable values than `params`, naming both and ending with
/// `remedy`, what the caller can do about it (`wingc simulate --allow-foreign-gait` skips
/// this check; other callers have other ways out). Gaits that recorded neither (files
/// written before the fields existed) pass.
pub fn check_gait_provenance(
    gait: &GaitResult,
    bil: &BilinearModel,
    params: &[(String, f64)],
    remedy: &str,
) -> Result<(), ReportError> {
    match gait.provenance_mismatch(bil.model_hash, params) {
        Some(problem) => Err(ReportError::Failed(format!("{problem} ({remedy})"))),
        None => Ok(()),
    }
}

/// The drive (every harmonic of the gait: a refined gait has several) and the simulator
/// options of `s` for a run of `gait`, the same for every simulator.
pub(crate) fn drive_and_options(gait: &GaitResult, s: &Settings) -> (Drive, SimOptions) {
    let drive = Drive::with_harmonics(gait.omega, &gait.input_harmonics(), s.amplitude_scale);
    let opts = SimOptions {
        periods: s.periods,
        steps_per_period: s.steps_per_period,
        average_periods: s.average_periods,
        record_every: s.record_every.max(1),
        initial_forward_velocity: s.initial_velocity.unwrap_or(s.predicted_velocity(gait)),
        target_velocity: Some(gait.v_y),
        scheme: s.scheme,
        ..SimOptions::default()
    };
    (drive, opts)
}

/// Runs one simulation of `kind` driven by `gait`.
pub fn run_one(
    kind: ModelKind,
    bil: &BilinearModel,
    gait: &GaitResult,
    s: &Settings,
) -> Result<SimResult, ReportError> {
    run_one_observed(kind, bil, gait, s, &mut |_| {})
}

/// [`run_one`], telling `observe` when the setup is done and after every period (for a
/// progress display; the result is the same).
pub fn run_one_observed(
    kind: ModelKind,
    bil: &BilinearModel,
    gait: &GaitResult,
    s: &Settings,
    observe: &mut dyn FnMut(SimProgress),
) -> Result<SimResult, ReportError> {
    s.validate()?;
    s.validate_scale_for(gait)?;
    let (drive, opts) = drive_and_options(gait, s);
    simulate_observed(kind, bil, &drive, &opts, observe).map_err(|e| ReportError::Failed(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inconsistent_settings_are_invalid_requests() {
        let ok = Settings {
            periods: 2,
            steps_per_period: 10,
            average_periods: 1,
            amplitude_scale: 1.0,
            initial_velocity: None,
            record_every: 1,
            scheme: Scheme::Midpoint,
        };
        assert!(ok.validate().is_ok());
        for bad in [
            Settings { periods: 0, ..ok },
            Settings { average_periods: 3, ..ok },
            Settings { steps_per_period: 3, ..ok },
            Settings { amplitude_scale: -1.0, ..ok },
            Settings { initial_velocity: Some(f64::NAN), ..ok },
            // more steps than a run may take, and a product that would wrap
            Settings {
                periods: 2,
                steps_per_period: wing_runtime::simulate::MAX_STEPS / 2 + 1,
                record_every: 1000,
                ..ok
            },
            Settings { periods: usize::MAX / 2, steps_per_period: 4, ..ok },
            // a series longer than memory should hold, and no series at all
            Settings { periods: 2, steps_per_period: MAX_RECORDED_ROWS / 2, ..ok },
            Settings { record_every: 0, ..ok },
        ] {
            assert!(matches!(bad.validate(), Err(ReportError::Invalid(_))), "{bad:?}");
        }
        let most =
            Settings { periods: 2, steps_per_period: wing_runtime::simulate::MAX_STEPS / 2, record_every: 1000, ..ok };
        assert!(most.validate().is_ok(), "exactly the step limit is allowed");
        let longest = Settings { periods: 2, steps_per_period: (MAX_RECORDED_ROWS - 1) / 2, ..ok };
        assert!(longest.validate().is_ok(), "exactly the row limit is allowed");
        let hint = Settings { periods: 2, steps_per_period: MAX_RECORDED_ROWS, ..ok }.validate();
        assert!(hint.is_err_and(|e| e.to_string().contains("--record-every 3")));
    }
}
