//! The model hash (docs/generated-code.md#the-model-hash): the same model gives the same hash
//! in-process, in the generated Rust code and in the numeric model built from either; a
//! change of one coefficient or of one parameter default gives another hash.

use wing_compiler::emit::hash::hex;

fn hash_of(source: &str) -> u64 {
    let model = wing_dsl::compile_source("m.wing", source).expect("model compiles");
    wing_compiler::compile(&model).expect("model compiles").model_hash()
}

#[test]
fn the_same_model_has_the_same_hash_in_process_and_in_the_generated_code() {
    for &name in wing_models::names() {
        let source = wing_models::source(name).expect("source");
        let model = wing_dsl::compile_source(&format!("{name}.wing"), source).expect("model compiles");
        let symbolic = wing_compiler::compile(&model).expect("model compiles");
        let h = symbolic.model_hash();
        // twice in one process, and from a fresh compile: deterministic
        assert_eq!(h, symbolic.model_hash(), "{name}");
        assert_eq!(h, hash_of(source), "{name}: the file name does not enter the hash");
        let params = wing_models::default_params(name).expect("defaults");
        let generated = wing_models::bilinear_at(name, &params).expect("parameters").expect("model");
        assert_eq!(generated.model_hash, h, "{name}: generated BilinearModel");
        let in_process = symbolic.evaluate(&params).expect("model");
        assert_eq!(in_process.model_hash, h, "{name}: in-process BilinearModel");
        // the hash does not depend on the values the model is evaluated at
        let moved: Vec<f64> = params.iter().map(|x| x * 1.5).collect();
        assert_eq!(symbolic.evaluate(&moved).expect("model").model_hash, h, "{name}");
        let header = std::fs::read_to_string(format!("{}/generated/{name}.h", env!("CARGO_MANIFEST_DIR")))
            .expect("generated header");
        let line = format!("#define {}_MODEL_HASH {}ULL", name.to_uppercase(), hex(h));
        assert!(header.contains(&line), "{name}: generated/{name}.h lacks `{line}`");
    }
    assert_eq!(wing_models::triangular::MODEL_HASH, hash_of(wing_models::source("triangular").expect("source")));
}

#[test]
fn one_coefficient_or_one_default_changes_the_hash() {
    let base = wing_models::source("triangular").expect("source");
    let h = hash_of(base);
    let edits = [
        // a tunable's default
        ("tunable k = 5.692090731e-3 [N*m/rad]", "tunable k = 5.692090732e-3 [N*m/rad]"),
        // a coefficient that is folded into numbers (the normal drag factor)
        ("normal: 3 * rho", "normal: 3.0001 * rho"),
        // a plain parameter
        ("param mu = 1e-3 [Pa*s]", "param mu = 1.001e-3 [Pa*s]"),
    ];
    for (from, to) in edits {
        assert!(base.contains(from), "the triangular source changed: `{from}` not found");
        let changed = base.replace(from, to);
        assert_ne!(hash_of(&changed), h, "`{from}` -> `{to}` must change the hash");
    }
    // comments and whitespace are no part of the canonical model
    assert_eq!(hash_of(&format!("# a comment\n{base}\n\n")), h);
}
