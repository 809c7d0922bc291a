//! A placement's result on disk and on screen (docs/placement.md): `place.json` with the
//! curve `gamma(M)`, the summary table, the figure of `gamma(M)` against the fully actuated
//! bound, and the layouts over the planform.

use crate::output::{format_f64, OutputDir};
use crate::plot::{
    contour_over_planform, line_plot, ColorMap, ColorScale, ContourPanel, LinePlot, Marker, PlanformLayout, Series,
    SeriesStyle,
};
use crate::ReportError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use wing_runtime::gait::result::model_hash_text;
use wing_runtime::geometry::{Geometry, JointKind};
use wing_runtime::place::Placement;

/// One count of the curve in `place.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurveEntry {
    /// Number of actuators `M`.
    pub count: usize,
    /// `gamma(M)`, N^2 m^2 (`null`: no gait of the set reaches `v_y`).
    pub gamma: Option<f64>,
    /// The actuated joints: rows of `T_tau` in the model's joint order.
    pub joints: Vec<usize>,
    /// Where `gamma` is attained, rad/s.
    pub omega: f64,
    /// `lambda_max(Y, X)` of the set (non-positive where `gamma` is `null`).
    pub lambda_max: f64,
    /// Single swaps applied at this count.
    pub swaps: usize,
}

/// Where the sets were compared.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaceFrequency {
    /// One frequency, rad/s.
    Fixed {
        /// The frequency.
        omega: f64,
    },
    /// The best over a frequency range.
    Search {
        /// Lower end, rad/s.
        lo: f64,
        /// Upper end, rad/s.
        hi: f64,
        /// Log-spaced grid points.
        grid: usize,
    },
}

/// `place.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaceFile {
    /// The model's name.
    pub model: String,
    /// The hash of the model the placement was made for, `0x` and 16 hex digits.
    pub model_hash: String,
    /// The tunable values it was made with.
    pub tunables: BTreeMap<String, f64>,
    /// Where sets were compared.
    pub frequency: PlaceFrequency,
    /// The cost minimized (always the actuation effort `mean(u^T u)`).
    pub cost: String,
    /// Whether candidates went in mirror pairs.
    pub symmetric: bool,
    /// The candidate joints, rows of `T_tau`.
    pub candidates: Vec<usize>,
    /// The largest count asked for.
    pub count: usize,
    /// The curve, one entry per count reached.
    pub curve: Vec<CurveEntry>,
    /// `gamma` with every joint of the model actuated (the lower bound), `null` if infeasible.
    pub full_gamma: Option<f64>,
    /// Where the fully actuated gamma is attained, rad/s.
    pub full_omega: f64,
    /// The smallest count from which on a gait reaches `v_y` (`null`: none up to `count`).
    pub feasible_from: Option<usize>,
    /// Set evaluations the selection used.
    pub evaluations: usize,
    /// Wall time, s.
    pub wall_s: f64,
}

impl PlaceFile {
    /// The file of `placement`, made for the model with hash `model_hash` at `params`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &str,
        placement: &Placement,
        model_hash: u64,
        params: &[(String, f64)],
        frequency: PlaceFrequency,
        count: usize,
        full: (Option<f64>, f64),
        wall_s: f64,
    ) -> PlaceFile {
        PlaceFile {
            model: model.to_string(),
            model_hash: model_hash_text(model_hash),
            tunables: params.iter().cloned().collect(),
            frequency,
            cost: "effort".into(),
            symmetric: placement.symmetric,
            candidates: placement.candidates.clone(),
            count,
            curve: placement
                .steps
                .iter()
                .map(|s| CurveEntry {
                    count: s.count,
                    gamma: s.gamma,
                    joints: s.joints.clone(),
                    omega: s.omega,
                    lambda_max: s.lambda_max,
                    swaps: s.swaps,
                })
                .collect(),
            full_gamma: full.0,
            full_omega: full.1,
            feasible_from: placement.first_feasible(),
            evaluations: placement.evaluations,
            wall_s,
        }
    }
}

/// A joint in words: kind and position in its wing's frame.
pub fn joint_label(g: &Geometry, j: usize) -> String {
    let joint = &g.joints[j];
    let wing = &g.wings[joint.wing];
    let m = &g.masses[joint.mass];
    let kind = match joint.kind {
        JointKind::Root => "root",
        JointKind::Span => "span",
        JointKind::Chord => "chord",
    };
    let sp = if joint.kind == JointKind::Root { 0.0 } else { m.span_index as f64 * wing.spacing };
    format!("{kind}@{}({:.3},{:.3})", wing.name, sp, m.position[1])
}

/// The summary `wingc place` prints.
pub fn summary_table(f: &PlaceFile, g: &Geometry) -> String {
    let mut out = String::new();
    let at = match &f.frequency {
        PlaceFrequency::Fixed { omega } => format!("w = {omega} rad/s"),
        PlaceFrequency::Search { lo, hi, grid } => format!("best w in {lo}..{hi} rad/s ({grid} grid points)"),
    };
    let _ = writeln!(
        out,
        "placement of up to {} actuators among {} candidate joints of {} ({at}, effort{})",
        f.count,
        f.candidates.len(),
        f.model,
        if f.symmetric { ", mirror pairs" } else { "" }
    );
    let _ = writeln!(out, "  {:>3} {:>13} {:>10} {:>10} {:>5}  joints", "M", "gamma", "w rad/s", "/ full", "swaps");
    for e in &f.curve {
        let (gamma, ratio) = match (e.gamma, f.full_gamma) {
            (Some(g), Some(full)) => (format!("{g:.6e}"), format!("{:.4}", g / full)),
            (Some(g), None) => (format!("{g:.6e}"), "-".into()),
            (None, _) => ("infeasible".into(), "-".into()),
        };
        let names: Vec<String> = e.joints.iter().map(|&j| joint_label(g, j)).collect();
        let _ = writeln!(
            out,
            "  {:>3} {:>13} {:>10.5} {:>10} {:>5}  {}",
            e.count,
            gamma,
            e.omega,
            ratio,
            e.swaps,
            names.join(" ")
        );
    }
    match f.full_gamma {
        Some(full) => {
            let _ = writeln!(
                out,
                "  fully actuated ({} joints): gamma = {full:.6e} at w = {:.5} rad/s",
                g.joints.len(),
                f.full_omega
            );
        }
        None => {
            let _ = writeln!(out, "  fully actuated ({} joints): no gait reaches v_y", g.joints.len());
        }
    }
    match f.feasible_from {
        Some(m) => {
            let _ = writeln!(out, "  a gait reaches v_y from M = {m} on");
        }
        None => {
            let _ = writeln!(out, "  warning: no set of up to {} actuators reaches v_y", f.count);
        }
    }
    out
}

/// For each mass, how many of `joints` sit at it (NaN, drawn grey, where none does).
fn per_mass(g: &Geometry, joints: &[usize]) -> Vec<f64> {
    let mut v = vec![f64::NAN; g.n_masses()];
    for &j in joints {
        let m = g.joints[j].mass;
        v[m] = if v[m].is_nan() { 1.0 } else { v[m] + 1.0 };
    }
    v
}

/// Writes DIR/gamma_of_m.{svg,png} (when some count is feasible), DIR/layout.{svg,png},
/// DIR/curve.csv and, last, DIR/place.json; each file atomically.
pub fn write_place_dir(dir: &Path, f: &PlaceFile, g: &Geometry) -> Result<Vec<PathBuf>, ReportError> {
    let json = crate::output::json_string(f)?;
    let counts: Vec<f64> = f.curve.iter().map(|e| e.count as f64).collect();
    let gammas: Vec<f64> = f.curve.iter().map(|e| e.gamma.unwrap_or(f64::NAN)).collect();
    let mut csv = String::from("count,gamma,omega,lambda_max,joints\n");
    for e in &f.curve {
        let joints: Vec<String> = e.joints.iter().map(|j| j.to_string()).collect();
        let _ = writeln!(
            csv,
            "{},{},{},{},{}",
            e.count,
            e.gamma.map_or_else(|| "nan".into(), format_f64),
            format_f64(e.omega),
            format_f64(e.lambda_max),
            joints.join(" ")
        );
    }
    let mut out = OutputDir::create(dir)?;
    let full_x: Vec<f64> = counts.clone();
    let full_y: Vec<f64> = vec![f.full_gamma.unwrap_or(f64::NAN); counts.len()];
    let series = [
        Series { name: "γ(M), chosen joints", x: &counts, y: &gammas, style: SeriesStyle::LinePoints },
        Series { name: "fully actuated", x: &full_x, y: &full_y, style: SeriesStyle::Dashed },
    ];
    let first = f.feasible_from.and_then(|m| f.curve.iter().find(|e| e.count == m));
    let label = first.map(|e| format!("a gait exists from M = {}", e.count)).unwrap_or_default();
    let markers: Vec<Marker<'_>> =
        first.and_then(|e| e.gamma.map(|y| Marker { label: &label, x: e.count as f64, y })).into_iter().collect();
    if gammas.iter().any(|v| v.is_finite()) {
        let title = format!("{}: γ(M) of the placement", f.model);
        let plot = LinePlot {
            title: &title,
            x_label: "actuators M",
            y_label: "γ [N² m²]",
            series: &series,
            markers: &markers,
            log_y: true,
            ..Default::default()
        };
        let files = line_plot(&out.path("gamma_of_m"), &plot)?;
        out.record_all(files);
    }
    let layout = PlanformLayout::body_frame(g);
    let last = f.curve.last();
    let mut panels_data: Vec<(String, Vec<f64>)> = Vec::new();
    if let Some(e) = first.filter(|e| Some(e.count) != last.map(|l| l.count)) {
        panels_data.push((format!("M = {} (first feasible)", e.count), per_mass(g, &e.joints)));
    }
    if let Some(e) = last {
        panels_data.push((format!("M = {}", e.count), per_mass(g, &e.joints)));
    }
    if !panels_data.is_empty() {
        let scale = ColorScale::new(0.0, 3.0, ColorMap::Viridis);
        let panels: Vec<ContourPanel<'_>> = panels_data
            .iter()
            .map(|(t, v)| ContourPanel { title: t, label: "actuators at the mass", values: v, scale })
            .collect();
        let title = format!("{}: actuator layout (grey: no actuator)", f.model);
        let files = contour_over_planform(&out.path("layout"), &title, &layout.planform(), &panels)?;
        out.record_all(files);
    }
    // place.json last: a directory without it is visibly incomplete
    out.write_text("curve.csv", &csv)?;
    out.write_text("place.json", &json)?;
    Ok(out.files().to_vec())
}
