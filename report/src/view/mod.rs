//! 3D views of a model and its motion (docs/view.md): the body and the wing surfaces as
//! meshes, a gait or a natural mode as an animation over one period.
//!
//! - [`scene`]: the meshes and the motion sampled at keyed instants (no files);
//! - [`glb`]: the scene as a glTF 2.0 binary;
//! - [`html`]: `view.html`, a self-contained WebGL player with the binary inside;
//! - [`animation`]: an animated GIF of the scene for reports.

pub mod animation;
pub mod glb;
pub mod html;
pub mod scene;

pub use scene::{HarmonicShape, Motion, ViewMesh, ViewOptions, ViewScene};

use crate::error::ReportError;
use crate::output::OutputDir;
use std::path::PathBuf;

/// Writes `stem.glb` and `stem.html` (the player of the same binary) into `dir`; returns
/// their paths. `provenance` goes into the binary's asset extras.
pub fn write_view(
    dir: &mut OutputDir,
    stem: &str,
    scene: &ViewScene,
    provenance: &serde_json::Value,
) -> Result<Vec<PathBuf>, ReportError> {
    let glb = glb::glb_bytes(scene, provenance)?;
    let page = html::player_html(&scene.title, &scene.exaggeration_note(), &glb);
    // the pair belongs together: an earlier pair goes first, and a binary written beside a
    // player that failed (a full disk) goes too, so no view is half of one and half of another
    let (glb_name, html_name) = (format!("{stem}.glb"), format!("{stem}.html"));
    dir.remove_earlier(&html_name)?;
    dir.remove_earlier(&glb_name)?;
    let glb_path = dir.write_bytes(&glb_name, &glb)?;
    let html_path = match dir.write_text(&html_name, &page) {
        Ok(p) => p,
        Err(e) => {
            let _ = std::fs::remove_file(&glb_path);
            return Err(e.into());
        }
    };
    Ok(vec![glb_path, html_path])
}

/// Reads a gait.json for a view of `bil`: any gait with a shape (basic, optimal or
/// refined), refused when it was made for another model or other tunable values.
pub fn read_view_gait(
    path: &std::path::Path,
    bil: &wing_runtime::BilinearModel,
    params: &[(String, f64)],
) -> Result<wing_runtime::gait::GaitResult, ReportError> {
    let text = wing_dsl::source_file::read_text(path, wing_dsl::source_file::MAX_RESULT_BYTES)
        .map_err(|e| ReportError::Failed(format!("cannot read the gait `{}`: {e}", path.display())))?;
    let gait: wing_runtime::gait::GaitResult = serde_json::from_str(&text)
        .map_err(|e| ReportError::Failed(format!("`{}` is not a gait.json: {e}", path.display())))?;
    if gait.model != bil.parts.name {
        return Err(ReportError::Failed(format!(
            "the gait `{}` is for model `{}`, the model is `{}`",
            path.display(),
            gait.model,
            bil.parts.name
        )));
    }
    if let Some(problem) = gait.provenance_mismatch(bil.model_hash, params) {
        return Err(ReportError::Failed(format!("{problem}\n  hint: solve the gait again for this model")));
    }
    if !(gait.omega.is_finite() && gait.omega > 0.0) {
        return Err(ReportError::Failed(format!(
            "the gait `{}` has no positive frequency ({} rad/s), so no period to animate",
            path.display(),
            gait.omega
        )));
    }
    Ok(gait)
}

/// The shape of every harmonic of order 2 or more of the gait's input (refined gaits):
/// `th_h = A(h w)^-1 B z_h`, the linear response at `h w` as the refinement computes it
/// (docs/refinement.md). Empty for a single-harmonic gait, without building the gait system.
pub fn harmonic_shapes(
    bil: &wing_runtime::BilinearModel,
    gait: &wing_runtime::gait::GaitResult,
) -> Result<Vec<HarmonicShape>, ReportError> {
    let higher: Vec<(usize, Vec<num_complex::Complex64>)> =
        gait.input_harmonics().into_iter().filter(|h| h.0 != 1).collect();
    if higher.is_empty() {
        return Ok(Vec::new());
    }
    let sys = wing_runtime::gait::GaitSystem::new(bil).map_err(|e| ReportError::Failed(e.to_string()))?;
    let mut out = Vec::with_capacity(higher.len());
    for (h, z) in higher {
        if h > scene::MAX_VIEW_HARMONIC {
            return Err(ReportError::Failed(format!(
                "the gait has a harmonic of order {h}; a view samples at most order {}",
                scene::MAX_VIEW_HARMONIC
            )));
        }
        if h == 0 || z.len() != sys.n_inputs {
            return Err(ReportError::Failed(format!(
                "the gait's harmonic of order {h} has {} inputs; the model `{}` has {} actuators and \
                 harmonics are numbered from 1",
                z.len(),
                bil.parts.name,
                sys.n_inputs
            )));
        }
        let fac = wing_runtime::gait::Factored::new(&sys, h as f64 * gait.omega)
            .map_err(|e| ReportError::Failed(format!("the shape of harmonic {h}: {e}")))?;
        out.push(HarmonicShape { order: h, theta: fac.response(&sys, &z) });
    }
    Ok(out)
}
