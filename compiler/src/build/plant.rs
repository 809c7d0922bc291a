//! Reduced plants in a build: `Config::reduced_plant("plant.json")` emits the plant's C
//! header (`<model>_plant.h`) from a plant file written by `wingc reduce --out DIR`. The
//! basis needs eigen-solvers the build must not depend on, so it is computed once by
//! `wingc reduce` and only read here; a file for another model (hash) or made at other
//! tunable values than the model's defaults is refused.

use super::{BuildError, Emitted};
use crate::emit::{c, hash, Real};
use std::path::{Path, PathBuf};
use wing_model::provenance::tunables_mismatch;
use wing_model::ReducedPlant;

/// Reads a plant file (JSON) and checks it.
pub fn read_plant(path: &Path) -> Result<ReducedPlant, BuildError> {
    let bad = |why: String| BuildError::Plant { path: path.to_path_buf(), why };
    let text = wing_dsl::source_file::read_text(path, wing_dsl::source_file::MAX_RESULT_BYTES)
        .map_err(|e| BuildError::Io { path: path.to_path_buf(), error: e.into() })?;
    let plant: ReducedPlant =
        serde_json::from_str(&text).map_err(|e| bad(format!("not a plant file written by `wingc reduce`: {e}")))?;
    plant.check().map_err(bad)?;
    Ok(plant)
}

/// Checks that the plant read from `path` was made for the model `name` with hash
/// `model_hash` at these tunable values (name and value of each): the plant's matrices are
/// numbers evaluated at the values it records, so a plant made at other values (or for
/// other tunables) is refused.
pub fn check_plant_for(
    path: &Path,
    plant: &ReducedPlant,
    name: &str,
    model_hash: u64,
    tunables: &[(String, f64)],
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
    if let Some(problem) = tunables_mismatch(&plant.tunables, tunables) {
        return Err(bad(format!(
            "{problem}: its matrices are numbers at the values it records; run `wingc reduce` again with \
             these values (`--set NAME=VALUE`)"
        )));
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

#[cfg(test)]
mod tests {
    use super::super::{emit_file, Config};
    use super::*;

    fn plant_for(hash: u64, model: &str) -> ReducedPlant {
        ReducedPlant {
            format: wing_model::plant::PLANT_FORMAT,
            model: model.into(),
            model_hash: hash::hex(hash),
            tunables: Default::default(),
            basis: "modal".into(),
            classes: vec![None],
            frequencies: vec![],
            n_theta_full: 403,
            r: 1,
            n_inputs: 1,
            m_t: 1.0,
            a_y: 0.1,
            v_y: 0.4,
            j0: vec![1.0],
            d: vec![0.1],
            k: vec![4.0],
            lambda: vec![0.01],
            q_y: vec![0.0],
            b: vec![1.0],
        }
    }

    #[test]
    fn a_plant_of_the_compiled_model_is_emitted_and_a_foreign_one_refused_before_writing() {
        let tmp = std::env::temp_dir().join(format!("wingc-plant-build-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir_all(&tmp).expect("tmp");
        let wing = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/triangular.wing");
        let emitted = emit_file(&wing, false).expect("compiles");
        let mut plant = plant_for(emitted.model_hash, "triangular");
        plant.tunables = emitted.tunables.iter().cloned().collect();
        let file = tmp.join("plant.json");
        std::fs::write(&file, serde_json::to_string(&plant).expect("json")).expect("write");
        let out = tmp.join("ok");
        let written = Config::new().out_dir(&out).quiet(true).file(&wing).reduced_plant(&file).compile_and_list();
        let written = written.expect("a plant of this model");
        assert!(written.contains(&out.join("triangular_plant.h")), "{written:?}");
        let text = std::fs::read_to_string(out.join("triangular_plant.h")).expect("header");
        assert!(text.contains(&format!("#define TRIANGULAR_MODEL_HASH {}ULL", hash::hex(emitted.model_hash))));
        // the same model at another value of one tunable, and with no tunables recorded
        let (name, value) = emitted.tunables.first().cloned().expect("the triangular model has tunables");
        let mut other_value = plant.clone();
        other_value.tunables.insert(name.clone(), value * 1.01);
        let mut no_tunables = plant.clone();
        no_tunables.tunables.clear();
        for (bad, why) in [
            (plant_for(emitted.model_hash ^ 1, "triangular"), "model hash".to_string()),
            (plant_for(emitted.model_hash, "other"), "does not compile".to_string()),
            (other_value, format!("{name}={}", value * 1.01)),
            (no_tunables, "made with tunables (none)".to_string()),
        ] {
            std::fs::write(&file, serde_json::to_string(&bad).expect("json")).expect("write");
            let out = tmp.join("bad");
            let err = Config::new().out_dir(&out).quiet(true).file(&wing).reduced_plant(&file).compile();
            let err = err.expect_err("refused");
            assert!(matches!(err, BuildError::Plant { .. }) && err.to_string().contains(&why), "{err}");
            assert!(!out.exists(), "nothing written");
        }
        std::fs::write(&file, "{\"format\": 1}").expect("write");
        let err = Config::new().out_dir(tmp.join("bad")).quiet(true).file(&wing).reduced_plant(&file).compile();
        assert!(err.expect_err("refused").to_string().contains("not a plant file"));
        let _ = std::fs::remove_dir_all(&tmp);
    }
}
