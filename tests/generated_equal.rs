//! The compiled-in (generated) models equal the in-process path entry by entry,
//! to 1e-14 relative, at the default parameters and at changed tunable parameters.

use serde_json::Value;
use wing_runtime::BilinearModel;

const TOL: f64 = 1e-14;

/// Walks two serialized models side by side: numbers within `TOL` relative, everything else equal.
/// Returns the number of numbers compared.
fn compare(path: &str, a: &Value, b: &Value) -> Result<usize, String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            if x == y || (x - y).abs() <= TOL * x.abs().max(y.abs()) {
                Ok(1)
            } else {
                Err(format!("{path}: generated {x:e}, in-process {y:e}"))
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                return Err(format!("{path}: length {} generated, {} in-process", x.len(), y.len()));
            }
            let mut n = 0;
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                n += compare(&format!("{path}[{i}]"), p, q)?;
            }
            Ok(n)
        }
        (Value::Object(x), Value::Object(y)) => {
            if x.keys().ne(y.keys()) {
                return Err(format!("{path}: different fields"));
            }
            let mut n = 0;
            for (k, p) in x {
                n += compare(&format!("{path}.{k}"), p, &y[k])?;
            }
            Ok(n)
        }
        _ if a == b => Ok(0),
        _ => Err(format!("{path}: generated {a}, in-process {b}")),
    }
}

fn check(name: &str, generated: &BilinearModel, in_process: &BilinearModel) -> usize {
    let a = serde_json::to_value(generated).expect("serializes");
    let b = serde_json::to_value(in_process).expect("serializes");
    match compare(name, &a, &b) {
        Ok(n) => n,
        Err(e) => panic!("generated and in-process models differ: {e}"),
    }
}

fn in_process(name: &str) -> wing_compiler::SymbolicBilinear {
    let source = wing_models::source(name).expect("registered model");
    let model = wing_dsl::compile_source(&format!("{name}.wing"), source).expect("model compiles");
    wing_compiler::compile(&model).expect("model compiles")
}

#[test]
fn generated_models_equal_in_process_at_defaults() {
    assert_eq!(wing_models::names().len(), 5, "the five paper models are compiled in");
    for name in wing_models::names() {
        let source = wing_models::source(name).expect("source");
        let model = wing_dsl::compile_source(&format!("{name}.wing"), source).expect("compiles");
        let reference = wing_compiler::build_bilinear(&model).expect("builds");
        let generated = wing_models::bilinear(name).expect("generated model builds");
        let n = check(name, &generated, &reference);
        // every stored matrix entry is a compared number
        assert!(n >= reference.stored_entries(), "{name}: compared {n} numbers");
    }
}

#[test]
fn generated_models_equal_in_process_at_changed_tunables() {
    for name in wing_models::names() {
        let symbolic = in_process(name);
        let defaults = wing_models::default_params(name).expect("params");
        assert_eq!(defaults, symbolic.default_params(), "{name}: the generated defaults");
        assert!(!defaults.is_empty(), "{name}: the paper models have tunables");
        let changed: Vec<f64> = defaults.iter().map(|x| x * 1.5 + 0.01).collect();
        let generated = wing_models::bilinear_at(name, &changed).expect("known").expect("builds");
        let reference = symbolic.evaluate(&changed).expect("builds");
        check(name, &generated, &reference);
        // the change must reach the matrices, or this test would not test the tunable code
        let at_default = wing_models::bilinear(name).expect("builds");
        assert_ne!(at_default.parts.k, generated.parts.k, "{name}: K does not depend on the stiffness tunable");
        assert_ne!(at_default.a_y, generated.a_y, "{name}: a_y does not depend on v_y");
    }
}

/// The data-file form (the layout large models get) builds the same model, bit for bit,
/// as the plain module, at the defaults and at changed tunables, with the same tables.
#[test]
fn the_data_file_form_equals_the_plain_module() {
    use wing_models::data_file_form::triangular as file_form;
    use wing_models::triangular as plain;
    file_form::check_data().expect("the embedded data file belongs to its module");
    for scale in [1.0, 1.7] {
        let p = plain::Params::from_slice(&plain::Params::default().to_array().map(|x| x * scale)).expect("params");
        let q = file_form::Params::from_slice(&p.to_array()).expect("params");
        let a = serde_json::to_string(&plain::bilinear_model(&p).expect("builds")).expect("serializes");
        let b = serde_json::to_string(&file_form::bilinear_model(&q).expect("builds")).expect("serializes");
        assert!(a == b, "the data-file form differs from the plain module at scale {scale}");
    }
    assert_eq!(file_form::MODEL_HASH, plain::MODEL_HASH);
    assert_eq!(file_form::MASSES.len(), plain::MASSES.len());
    for (x, y) in file_form::MASSES.iter().zip(plain::MASSES.iter()) {
        assert_eq!(
            (x.wing, x.row, x.span_index, x.position, x.root_point, x.span_in, x.span_out, x.chord_prev, x.chord_next),
            (y.wing, y.row, y.span_index, y.position, y.root_point, y.span_in, y.span_out, y.chord_prev, y.chord_next)
        );
    }
    for (x, y) in file_form::JOINTS.iter().zip(plain::JOINTS.iter()) {
        assert_eq!((x.wing, x.mass, x.stencil, x.actuated), (y.wing, y.mass, y.stencil, y.actuated));
        assert_eq!(format!("{:?}", x.kind), format!("{:?}", y.kind));
    }
    assert_eq!(&file_form::ACTUATORS[..], &plain::ACTUATORS[..]);
    assert_eq!(&file_form::K_ROW_IDX[..], &plain::K_ROW_IDX[..]);
}

/// The designs (fields over the planform: per-mass and per-joint coefficients) through the
/// generated Rust code against the in-process path, at the defaults and changed tunables.
#[test]
fn generated_designs_with_varying_fields_equal_in_process() {
    let names = wing_models::designs::names();
    assert!(names.contains(&"manta") && names.contains(&"graded_fin"), "{names:?}");
    for name in names {
        let source = wing_models::designs::source(name).expect("source");
        let model = wing_dsl::compile_source(&format!("{name}.wing"), source).expect("compiles");
        let symbolic = wing_compiler::compile(&model).expect("compiles");
        let defaults = wing_models::designs::default_params(name).expect("params");
        assert_eq!(defaults, symbolic.default_params(), "{name}: the generated defaults");
        let generated = wing_models::designs::bilinear(name).expect("generated design builds");
        // the torque limits are compared too (the manta sets them)
        let reference = symbolic.evaluate(&defaults).expect("builds");
        assert_eq!(!reference.torque_limits.is_empty(), *name == "manta", "{name}: which designs set torque limits");
        let n = check(name, &generated, &reference);
        assert!(n >= reference.stored_entries(), "{name}: compared {n} numbers");
        let changed: Vec<f64> = defaults.iter().map(|x| x * 1.5 + 0.01).collect();
        let generated = wing_models::designs::bilinear_at(name, &changed).expect("known").expect("builds");
        check(name, &generated, &symbolic.evaluate(&changed).expect("builds"));
        // properties vary over the planform: the test covers per-point coefficients
        let g = &generated.parts.geometry;
        let varies = |v: Vec<f64>| v.iter().any(|&x| x != v[0]);
        let masses = varies(g.masses.iter().map(|m| m.mass).collect());
        let spans: Vec<f64> = g
            .joints
            .iter()
            .filter(|j| j.kind == wing_runtime::geometry::JointKind::Span)
            .map(|j| j.stiffness)
            .collect();
        assert!(masses || varies(spans), "{name}: uniform masses and spanwise stiffness");
    }
}
