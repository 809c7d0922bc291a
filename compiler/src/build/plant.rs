//! Reduced plants in a build: `Config::reduced_plant("plant.json")` emits the plant's C
//! header (`<model>_plant.h`) from a plant file written by `wingc reduce --out DIR`. The
//! basis needs eigen-solvers the build must not depend on, so it is computed once by
//! `wingc reduce` and only read here; a file for another model (hash) is refused.

use super::{BuildError, Emitted};
use crate::emit::{c, hash, Real};
use std::path::{Path, PathBuf};
use wing_model::ReducedPlant;

/// Reads a plant file (JSON) and checks it.
pub fn read_plant(path: &Path) -> Result<ReducedPlant, BuildError> {
    let bad = |why: String| BuildError::Plant { path: path.to_path_buf(), why };
    let text = std::fs::read_to_string(path).map_err(|error| BuildError::Io { path: path.to_path_buf(), error })?;
    let plant: ReducedPlant =
        serde_json::from_str(&text).map_err(|e| bad(format!("not a plant file written by `wingc reduce`: {e}")))?;
    plant.check().map_err(bad)?;
    Ok(plant)
}

/// The header of the plant at `path` for one of the `emitted` models: its file name and text.
pub(super) fn plant_output(path: &Path, emitted: &[Emitted], real: Real) -> Result<(PathBuf, String), BuildError> {
    let bad = |why: String| BuildError::Plant { path: path.to_path_buf(), why };
    let plant = read_plant(path)?;
    let Some(model) = emitted.iter().find(|e| e.name == plant.model) else {
        let names: Vec<&str> = emitted.iter().map(|e| e.name.as_str()).collect();
        return Err(bad(format!(
            "it is a plant of model `{}`, which this build does not compile (models: {}); add its .wing file",
            plant.model,
            names.join(", ")
        )));
    };
    let ours = hash::hex(model.model_hash);
    if plant.model_hash != ours {
        return Err(bad(format!(
            "it was reduced from model hash {}, but {} compiles to {ours}: run `wingc reduce` again on this model",
            plant.model_hash,
            model.source.display()
        )));
    }
    let mut names: Vec<&String> = plant.tunables.keys().collect();
    let mut want: Vec<&String> = model.tunables.iter().collect();
    names.sort();
    want.sort();
    if names != want {
        return Err(bad(format!("its tunables {names:?} are not the model's {want:?}")));
    }
    let text = c::plant_header(&plant, real, env!("CARGO_PKG_VERSION"));
    Ok((PathBuf::from(c::plant_file_name(&plant.model)), text))
}
