//! The result directory of one simulation: `timeseries.csv`/`.npy`, the velocity figure and
//! `summary.json` (docs/simulate.md).

use super::Settings;
use crate::error::ReportError;
use crate::output::{format_f64, OutputDir, Table};
use crate::plot::{line_plot, LinePlot, Series, SeriesStyle};
use serde::Serialize;
use std::f64::consts::PI;
use std::path::PathBuf;
use wing_runtime::gait::GaitResult;
use wing_runtime::geometry::Geometry;
use wing_runtime::simulate::{EnergyBalance, ModelKind, SimResult};

/// A mass whose displacement the time series records.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordedMass {
    /// Its column in timeseries.csv, `z_<wing>_<root|tip>`.
    pub column: String,
    /// Index in theta.
    pub index: usize,
    /// Name of its wing.
    pub wing: String,
    /// `root` (the recorded mass nearest the body on its wing) or `tip` (farthest).
    pub station: String,
    /// Chordwise row within the wing.
    pub row: usize,
    /// Spanwise index (1 at the root).
    pub span_index: usize,
    /// Nominal body-frame position, m.
    pub position: [f64; 3],
}

/// Names the masses `ids` (theta indices) by wing and spanwise station: per wing the one
/// nearest the body is `root`, the farthest `tip` (the simulator records the root and tip
/// masses of each wing's middle chordwise row).
pub fn recorded_masses(geometry: &Geometry, ids: &[usize]) -> Vec<RecordedMass> {
    let span = |i: usize| geometry.masses.get(i).map(|m| m.span_index).unwrap_or(0);
    ids.iter()
        .map(|&i| {
            let m = geometry.masses.get(i);
            let wing_index = m.map(|m| m.wing).unwrap_or(usize::MAX);
            let wing = geometry.wings.get(wing_index).map(|w| w.name.clone()).unwrap_or_else(|| "wing".into());
            let same_wing: Vec<usize> =
                ids.iter().copied().filter(|&j| geometry.masses.get(j).map(|m| m.wing) == Some(wing_index)).collect();
            let innermost = same_wing.iter().map(|&j| span(j)).min() == Some(span(i));
            let station = if innermost { "root".to_string() } else { "tip".to_string() };
            // two recorded masses at one station of a wing (not the simulator's choice) keep apart by index
            let clash = same_wing.iter().filter(|&&j| span(j) == span(i)).count() > 1;
            let column = if clash { format!("z_{wing}_{station}_{i}") } else { format!("z_{wing}_{station}") };
            RecordedMass {
                column,
                index: i,
                wing,
                station,
                row: m.map(|m| m.row).unwrap_or(0),
                span_index: span(i),
                position: m.map(|m| m.position).unwrap_or([f64::NAN; 3]),
            }
        })
        .collect()
}

/// `summary.json`: the result of one simulation without its time series.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Model name.
    pub model: String,
    /// The equations integrated.
    pub equations: ModelKind,
    /// The gait file.
    pub gait: String,
    /// Drive frequency, rad/s.
    pub omega: f64,
    /// Amplitude scale S.
    pub amplitude_scale: f64,
    /// Periods simulated.
    pub periods: usize,
    /// Time steps per period.
    pub steps_per_period: usize,
    /// The time-stepping rule: `midpoint` or `sdirk2`.
    pub scheme: wing_runtime::simulate::Scheme,
    /// Time step, s.
    pub step: f64,
    /// Initial forward velocity, m/s.
    pub initial_velocity: f64,
    /// Mean forward velocity over the last `average_periods` periods, m/s.
    pub mean_velocity: f64,
    /// Periods the mean is taken over.
    pub average_periods: usize,
    /// The gait's target velocity v_y, m/s.
    pub target_velocity: f64,
    /// What the bilinear theory predicts at scale S: `S^2 v_y`.
    pub predicted_velocity: f64,
    /// `mean_velocity / (S^2 v_y)`.
    pub ratio: f64,
    /// Energy balance: actuator work = dissipation + change of stored energy.
    pub energy: EnergyBalance,
    /// Newton iterations in total.
    pub newton_iterations: usize,
    /// Largest Newton iteration count of a step.
    pub max_newton_per_step: usize,
    /// Newton matrices prepared.
    pub newton_refreshes: usize,
    /// Theta indices of the masses in the time series.
    pub recorded_masses: Vec<usize>,
    /// The same masses with their timeseries.csv column, wing and station.
    pub recorded: Vec<RecordedMass>,
    /// Files written.
    pub files: Vec<String>,
}

/// The time series: time, velocity, position, orientation, then the recorded masses
/// (the columns of timeseries.csv).
pub fn series_table(r: &SimResult, recorded: &[RecordedMass]) -> Table {
    let ser = &r.series;
    let mut table = Table::new().column("t", ser.t.clone());
    let triples = [
        (["v_x", "v_y", "v_z"], &ser.velocity),
        (["x", "y", "z"], &ser.position),
        (["yaw", "roll", "pitch"], &ser.orientation),
    ];
    for (names, values) in triples {
        for (c, name) in names.iter().enumerate() {
            table.push(*name, values.iter().map(|v| v[c]).collect::<Vec<_>>());
        }
    }
    for (k, m) in recorded.iter().enumerate() {
        let col: Vec<f64> = ser.mass_z.iter().map(|row| row.get(k).copied().unwrap_or(f64::NAN)).collect();
        table.push(m.column.clone(), col);
    }
    table
}

/// `velocity.svg`/`.png`: the forward velocity, the prediction `S^2 v_y` and the mean.
fn velocity_figure(out: &mut OutputDir, r: &SimResult, gait: &GaitResult, s: &Settings) -> Result<(), ReportError> {
    let ser = &r.series;
    let predicted = s.predicted_velocity(gait);
    let title = format!(
        "{} model, {}: forward velocity (w = {} rad/s, S = {})",
        r.model,
        gait.model,
        format_f64(gait.omega),
        format_f64(s.amplitude_scale)
    );
    let flat_line = vec![predicted; ser.t.len()];
    let t_end = ser.t.last().copied().unwrap_or(0.0);
    let t_avg = t_end - r.average_periods as f64 * 2.0 * PI / gait.omega;
    let (avg_t, avg_v) = (vec![t_avg, t_end], vec![r.mean_velocity; 2]);
    let series = [
        Series { name: "forward velocity v_y(t)", x: &ser.t, y: &ser.forward_velocity, style: SeriesStyle::Line },
        Series { name: "predicted S² v_y", x: &ser.t, y: &flat_line, style: SeriesStyle::Dashed },
        Series { name: "mean over the last periods", x: &avg_t, y: &avg_v, style: SeriesStyle::Line },
    ];
    let plot = LinePlot {
        title: &title,
        x_label: "t [s]",
        y_label: "forward velocity [m/s]",
        series: &series,
        ..Default::default()
    };
    let files = line_plot(&out.path("velocity"), &plot)?;
    out.record_all(files);
    Ok(())
}

/// `summary.json` of run `r` of `gait` (named `gait_name`) with settings `s`, the recorded
/// masses named in `recorded` and the result files `files`.
pub fn summarize(
    r: &SimResult,
    gait: &GaitResult,
    gait_name: &str,
    s: &Settings,
    recorded: Vec<RecordedMass>,
    files: Vec<String>,
) -> Summary {
    let predicted = s.predicted_velocity(gait);
    Summary {
        model: gait.model.clone(),
        equations: r.model,
        gait: gait_name.to_string(),
        omega: r.omega,
        amplitude_scale: r.amplitude_scale,
        periods: r.periods,
        steps_per_period: s.steps_per_period,
        scheme: s.scheme,
        step: r.step,
        initial_velocity: s.initial_velocity.unwrap_or(predicted),
        mean_velocity: r.mean_velocity,
        average_periods: r.average_periods,
        target_velocity: gait.v_y,
        predicted_velocity: predicted,
        ratio: if predicted > 0.0 { r.mean_velocity / predicted } else { f64::NAN },
        energy: r.energy.clone(),
        newton_iterations: r.newton_iterations,
        max_newton_per_step: r.max_newton_per_step,
        newton_refreshes: r.newton_refreshes,
        recorded_masses: r.series.mass_ids.clone(),
        recorded,
        files,
    }
}

/// The manifest of a time run.
pub(crate) const TIME_MANIFEST: &str = "summary.json";

/// The manifest of a periodic run (see [`crate::simulation::write_periodic`]).
pub(crate) const PERIODIC_MANIFEST: &str = "periodic.json";

/// The files of a time run besides its manifest.
pub(crate) const TIME_FILES: [&str; 4] = ["timeseries.csv", "timeseries.npy", "velocity.svg", "velocity.png"];

/// Writes the time series (CSV, NPY), the velocity figure and summary.json into `dir`; the
/// recorded masses are named from `geometry`. Returns the summary and the files written.
pub fn write_run(
    dir: &std::path::Path,
    r: &SimResult,
    gait: &GaitResult,
    gait_name: &str,
    s: &Settings,
    geometry: &Geometry,
) -> Result<(Summary, Vec<PathBuf>), ReportError> {
    let mut out = OutputDir::create(dir)?;
    // summary.json is the manifest: an earlier run's goes first, this run's comes last
    out.remove_earlier(TIME_MANIFEST)?;
    let recorded = recorded_masses(geometry, &r.series.mass_ids);
    let table = series_table(r, &recorded);
    out.write_csv("timeseries.csv", &table)?;
    let cols = table.columns();
    let flat: Vec<f64> = (0..table.n_rows()).flat_map(|i| cols.iter().map(move |c| c.1[i])).collect();
    out.write_npy("timeseries.npy", &[table.n_rows(), cols.len()], &flat)?;
    velocity_figure(&mut out, r, gait, s)?;
    // one result a directory: a periodic state an earlier run found here is not this run's
    out.remove_unwritten(&[PERIODIC_MANIFEST])?;
    let mut files: Vec<String> = out.relative_files().iter().map(|p| p.display().to_string()).collect();
    files.push(TIME_MANIFEST.to_string());
    let summary = summarize(r, gait, gait_name, s, recorded, files);
    out.write_json(TIME_MANIFEST, &summary)?;
    Ok((summary, out.files().to_vec()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use wing_runtime::simulate::default_recorded_masses;

    #[test]
    fn the_default_masses_are_named_root_and_tip_per_wing() {
        let params = wing_models::default_params("triangular").expect("compiled-in model");
        let model = wing_models::bilinear_at("triangular", &params).expect("parameters").expect("model");
        let g = &model.parts.geometry;
        let named = recorded_masses(g, &default_recorded_masses(g));
        let cols: Vec<&str> = named.iter().map(|m| m.column.as_str()).collect();
        assert_eq!(cols, ["z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]);
        for pair in named.chunks(2) {
            assert!(pair[0].span_index < pair[1].span_index && pair[0].row == pair[1].row, "{pair:?}");
        }
        // two masses at one station (other rows, same span index) stay apart by their index
        let root = &g.masses[named[0].index];
        let other = (0..g.n_masses())
            .find(|&i| {
                g.masses[i].wing == root.wing && g.masses[i].span_index == root.span_index && i != named[0].index
            })
            .expect("another row at the root station");
        let both = recorded_masses(g, &[named[0].index, other]);
        assert_ne!(both[0].column, both[1].column);
        assert!(both.iter().all(|m| m.station == "root"));
    }
}
