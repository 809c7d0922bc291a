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

/// Checks that the plant read from `path` was made for the model `name` with hash
/// `model_hash` and these tunables (names).
pub fn check_plant_for(
    path: &Path,
    plant: &ReducedPlant,
    name: &str,
    model_hash: u64,
    tunables: &[String],
) -> Result<(), BuildError> {
    let bad = |why: String| BuildError::Plant { path: path.to_path_buf(), why };
    if plant.model != name {
        return Err(bad(format!("it is a plant of model `{}`, not of `{name}`", plant.model)));
    }
    let ours = hash::hex(model_hash);
    if plant.model_hash != ours {
        return Err(bad(format!(
            "it was reduced from model hash {}, but model `{name}` has hash {ours} (another model, or other \
             parameter defaults): run `wingc reduce` again on this model",
            plant.model_hash
        )));
    }
    let mut names: Vec<&String> = plant.tunables.keys().collect();
    let mut want: Vec<&String> = tunables.iter().collect();
    names.sort();
    want.sort();
    if names != want {
        return Err(bad(format!("its tunables {names:?} are not the model's {want:?}")));
    }
    Ok(())
}

/// The header of the plant at `path` for one of the `emitted` models: its file name and text.
pub(super) fn plant_output(path: &Path, emitted: &[Emitted], real: Real) -> Result<(PathBuf, String), BuildError> {
    let plant = read_plant(path)?;
    let Some(model) = emitted.iter().find(|e| e.name == plant.model) else {
        let names: Vec<&str> = emitted.iter().map(|e| e.name.as_str()).collect();
        return Err(BuildError::Plant {
            path: path.to_path_buf(),
            why: format!(
                "it is a plant of model `{}`, which this build does not compile (models: {}); add its .wing file",
                plant.model,
                names.join(", ")
            ),
        });
    };
    check_plant_for(path, &plant, &model.name, model.model_hash, &model.tunables)?;
    let text = c::plant_header(&plant, real, env!("CARGO_PKG_VERSION"));
    Ok((PathBuf::from(c::plant_file_name(&plant.model)), text))
}
