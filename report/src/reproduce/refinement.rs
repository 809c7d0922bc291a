//! The `--deep` refinement section (docs/refinement.md, docs/reproduce.md#the-deep-sections):
//! the Theorem-1 gaits at w = 4, w = 8 and the global optimum refined on the nonlinear
//! equations (6) (`wingc gait refine`), each row with the bilinear gamma, the nonlinear
//! speed of the Theorem-1 gait, the amplitude-only scale and effort, and the refined effort
//! and speed; a figure per frequency comparing the refined gait with the Theorem-1 gait over
//! the planform, and the effort curve over w. A refinement that fails is a row with its
//! error, not the end of the study.

use super::results::{FigureRef, RefinementRow};
use super::steps::Study;
use crate::error::ReportError;
use crate::gait_out::figures::GaitView;
use crate::output::OutputDir;
use crate::plot::{contour_grid_over_planform, ColorMap, ColorScale, ContourPanel, Series, SeriesStyle};
use crate::refine_out::{effort_plot, refined_gait, write_refined};
use wing_runtime::gait::{Curve, GaitResult, GaitSystem};
use wing_runtime::refine::{refine, RefineOptions, Refinement, StartGait};
use wing_runtime::BilinearModel;

/// Where the section writes (relative to the report's root).
pub const DIR: &str = "refinement";

/// One frequency to refine: a label for the table and the Theorem-1 gait there (with its
/// provenance).
pub struct Target<'a> {
    /// `w = 4`, `global optimum`, ...
    pub label: String,
    /// The stem of its gait directory and figure, unique among the targets (`w_4.0000`).
    pub name: String,
    /// The Theorem-1 gait to start from.
    pub base: &'a GaitResult,
}

/// Refines every target on `model` with `opts`, writes a gait directory and a comparison
/// figure per refined gait and the effort curve against `curve` (the bilinear search), and
/// records the figures in `study`. `progress(label)` is called before each refinement.
#[allow(clippy::too_many_arguments)] // the section's inputs, each used once
pub fn refinements(
    dir: &mut OutputDir,
    study: &mut Study,
    model: &BilinearModel,
    sys: &GaitSystem,
    targets: &[Target<'_>],
    curve: Option<&Curve>,
    opts: &RefineOptions,
    params: &[(String, f64)],
    progress: &dyn Fn(&str),
) -> Result<Vec<RefinementRow>, ReportError> {
    let mut rows = Vec::new();
    for t in targets {
        progress(&t.label);
        let base = t.base;
        let start = StartGait {
            omega: base.omega,
            z: base.z(),
            theta: base.theta.theta(),
            branch: base.branch,
            bilinear_gamma: base.gamma,
        };
        let sub = format!("{DIR}/{}", t.name);
        match refine(model, sys, &start, opts) {
            Ok(r) => {
                let gait = refined_gait(sys, base, &r)?;
                dir.record_all(write_refined(&dir.path(&sub), &gait, sys, params, &r)?);
                let stem = format!("{DIR}/compare_{}", t.name);
                dir.record_all(compare_figure(&dir.path(&stem), &t.label, sys, base, &gait, &r)?);
                study.figures.push(FigureRef {
                    png: format!("{stem}.png"),
                    caption: format!(
                        "{}: the Theorem-1 gait and the {} gait over the planform (amplitude on one scale, phase), the \
                         linear response to each first harmonic.",
                        t.label,
                        if r.reached { "refined" } else { "fastest" }
                    ),
                });
                rows.push(row(&t.label, &r, sub));
            }
            Err(e) => rows.push(RefinementRow {
                label: t.label.clone(),
                omega: base.omega,
                bilinear_gamma: base.gamma,
                target_velocity: sys.v_y,
                error: Some(e.to_string()),
                ..RefinementRow::default()
            }),
        }
    }
    if let Some(curve) = curve {
        let stem = format!("{DIR}/effort_curve");
        dir.record_all(effort_figure(&dir.path(&stem), curve, &rows)?);
        study.figures.push(FigureRef {
            png: format!("{stem}.png"),
            caption: "Effort to swim at v_y: the bilinear optimum gamma(w) of Theorem 1, the amplitude-only \
                      correction and the refined gait on the nonlinear equations, at the refined frequencies (the two \
                      differ by about a percent and share a marker at this scale; the table has the numbers), and \
                      the fastest stable gait where v_y is out of reach."
                .into(),
        });
    }
    Ok(rows)
}

/// The table row of a finished refinement.
fn row(label: &str, r: &Refinement, dir: String) -> RefinementRow {
    RefinementRow {
        label: label.into(),
        omega: r.omega,
        bilinear_gamma: r.bilinear_gamma,
        theorem1_speed: r.start_velocity,
        amplitude_only_scale: r.amplitude_only.scale,
        amplitude_only_effort: r.amplitude_only.effort,
        refined_effort: Some(r.effort),
        refined_speed: Some(r.nonlinear_mean_velocity),
        target_velocity: r.target_velocity,
        reached: r.reached,
        converged: r.converged,
        periodic_residual: Some(r.periodic_residual),
        floquet_max: Some(r.floquet_max),
        iterations: r.iterations,
        harmonics: r.harmonics.iter().map(|h| h.order).collect(),
        stop: r.stop.clone(),
        wall_s: r.wall_s,
        dir: Some(dir),
        error: None,
    }
}

/// Amplitude and phase of the Theorem-1 gait and of the refined one side by side (a row
/// per quantity), the amplitudes on one colour scale.
fn compare_figure(
    stem: &std::path::Path,
    label: &str,
    sys: &GaitSystem,
    base: &GaitResult,
    refined: &GaitResult,
    r: &Refinement,
) -> Result<Vec<std::path::PathBuf>, ReportError> {
    let view = GaitView::of(sys);
    let pick = |g: &GaitResult| -> (Vec<f64>, Vec<f64>) {
        let m = &g.theta.masses[view.masses.clone()];
        (m.iter().map(|x| x.value.amplitude).collect(), m.iter().map(|x| x.value.phase).collect())
    };
    let (a0, p0) = pick(base);
    let (a1, p1) = pick(refined);
    let top = a0.iter().chain(&a1).copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    let amp = ColorScale::new(0.0, top.max(f64::MIN_POSITIVE), ColorMap::Viridis);
    let name = if r.reached { "refined" } else { "fastest" };
    let (t_amp, t_phase) = (format!("{name}: amplitude |z|"), format!("{name}: phase arg(z)/2π"));
    // row-major: the amplitudes above the phases, Theorem 1 on the left
    let panels = [
        ContourPanel { title: "Theorem 1: amplitude |z|", label: "amplitude [m]", values: &a0, scale: amp },
        ContourPanel { title: &t_amp, label: "amplitude [m]", values: &a1, scale: amp },
        ContourPanel {
            title: "Theorem 1: phase arg(z)/2π",
            label: "phase [2π]",
            values: &p0,
            scale: ColorScale::phase(),
        },
        ContourPanel { title: &t_phase, label: "phase [2π]", values: &p1, scale: ColorScale::phase() },
    ];
    let title = format!(
        "{label} (w = {:.4} rad/s): Theorem 1 at {:.4} m/s nonlinear, {name} at {:.4} m/s",
        r.omega,
        r.start_velocity.unwrap_or(f64::NAN),
        r.nonlinear_mean_velocity
    );
    Ok(contour_grid_over_planform(stem, &title, &view.layout.planform(), &panels, 2)?)
}

/// gamma(w) of the search with the amplitude-only and refined efforts at the refined frequencies.
fn effort_figure(
    stem: &std::path::Path,
    curve: &Curve,
    rows: &[RefinementRow],
) -> Result<Vec<std::path::PathBuf>, ReportError> {
    let gw: Vec<f64> = curve.points.iter().map(|p| p.omega).collect();
    let gg: Vec<f64> = curve.points.iter().map(|p| p.best().unwrap_or(f64::NAN)).collect();
    let mut sorted: Vec<&RefinementRow> = rows.iter().collect();
    sorted.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let w: Vec<f64> = sorted.iter().map(|r| r.omega).collect();
    let amp: Vec<f64> = sorted.iter().map(|r| r.amplitude_only_effort.unwrap_or(f64::NAN)).collect();
    // only gaits that reach v_y have an effort to compare
    let effort = |reached: bool| -> Vec<f64> {
        sorted
            .iter()
            .map(|r| {
                if r.reached == reached && r.error.is_none() {
                    r.refined_effort.unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let (refined, fastest) = (effort(true), effort(false));
    let series = [
        Series { name: "bilinear γ(ω), Theorem 1", x: &gw, y: &gg, style: SeriesStyle::Line },
        Series { name: "amplitude-only, nonlinear", x: &w, y: &amp, style: SeriesStyle::Points },
        Series { name: "refined, nonlinear", x: &w, y: &refined, style: SeriesStyle::Points },
        Series { name: "fastest stable gait (v_y out of reach)", x: &w, y: &fastest, style: SeriesStyle::Points },
    ];
    effort_plot(stem, "Effort to swim at v_y on the nonlinear equations", &series)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::{compile_text, override_params, prepare, read_source};
    use wing_runtime::gait::{optimal_gait, search_curve, BranchChoice, Cost, Method, SearchOptions};

    /// The paper's triangular model at a coarse spacing (about 15 masses a wing): refinements
    /// in seconds.
    fn small_model() -> BilinearModel {
        let (_, text) = read_source("triangular").expect("built-in model");
        let text = override_params(&text, &[("d".into(), 0.04)]).expect("spacing");
        let loaded = compile_text("small.wing".into(), &text).expect("compiles");
        prepare(loaded, &[]).expect("evaluates").bilinear
    }

    #[test]
    fn the_section_refines_writes_its_figures_and_judges_what_it_reached() {
        let model = small_model();
        let sys = GaitSystem::new(&model).expect("system");
        let base = optimal_gait(&sys, 4.0, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("Theorem 1");
        let curve = search_curve(&sys, &SearchOptions::new(&sys, 1.0, 50.0), None).expect("search");
        let tmp = tempfile::tempdir().expect("temporary directory");
        let mut dir = OutputDir::create(tmp.path()).expect("output directory");
        let mut study = Study::default();
        let targets = [Target { label: "w = 4".into(), name: "w_4.0000".into(), base: &base }];
        let said = std::cell::RefCell::new(Vec::new());
        let rows = refinements(
            &mut dir,
            &mut study,
            &model,
            &sys,
            &targets,
            Some(&curve),
            &RefineOptions::default(),
            &[],
            &|l| said.borrow_mut().push(l.to_string()),
        )
        .expect("the section runs");
        assert_eq!(said.borrow().as_slice(), ["w = 4"]);
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert!(r.error.is_none(), "{:?}", r.error);
        assert!(r.reached, "the coarse model reaches v_y at w = 4 (tests/refine.rs)");
        let v = r.refined_speed.expect("speed");
        assert!((v / r.target_velocity - 1.0).abs() <= 5e-3, "{v}");
        assert!(r.periodic_residual.expect("residual") < 1e-9);
        if let Some(a) = r.amplitude_only_effort {
            assert!(r.refined_effort.expect("effort") <= a * (1.0 + 1e-9));
        }
        assert_eq!(r.bilinear_gamma, base.gamma);
        assert!(r.theorem1_speed.is_some());
        let sub = r.dir.as_deref().expect("a gait directory");
        assert!(dir.path(sub).join("gait.json").exists());
        for stem in ["refinement/compare_w_4.0000", "refinement/effort_curve"] {
            assert!(dir.path(&format!("{stem}.png")).exists(), "{stem}.png");
            assert!(dir.path(&format!("{stem}.svg")).exists(), "{stem}.svg");
            assert!(study.figures.iter().any(|f| f.png == format!("{stem}.png")), "{stem} is not in the report");
        }
        // the claims row: holds when every refined gait reaches v_y, differs with a failure
        let claims = super::super::claims::refinement_claim(&rows);
        assert_eq!(claims.verdict, "holds", "{claims:?}");
        let mut failed = rows.clone();
        failed.push(RefinementRow {
            label: "w = 8".into(),
            omega: 8.0,
            error: Some("stalled".into()),
            ..Default::default()
        });
        let claims = super::super::claims::refinement_claim(&failed);
        assert_eq!(claims.verdict, "differs");
        assert!(claims.measured.contains("w = 8: failed: stalled"), "{}", claims.measured);
        // the report's section: the table and the figures, or how to get them
        let md = super::super::report::refinement_markdown(Some(&failed), &study.figures);
        assert!(md.contains("reached v_y") && md.contains("failed: stalled"), "{md}");
        assert!(md.contains("compare_w_4.0000.png") && md.contains("effort_curve.png"), "{md}");
        let none = super::super::report::refinement_markdown(None, &[]);
        assert!(none.contains("--deep"), "{none}");
    }
}
