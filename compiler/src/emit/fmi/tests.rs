use super::*;
use std::collections::BTreeMap;
use wing_model::plant::PLANT_FORMAT;

/// A plant of R = 2 coordinates and one input.
fn plant() -> ReducedPlant {
    ReducedPlant {
        format: PLANT_FORMAT,
        model: "toy".into(),
        model_hash: "0x0123456789abcdef".into(),
        tunables: BTreeMap::from([("k".to_string(), 2.0)]),
        basis: "modal".into(),
        classes: vec![None, None],
        frequencies: vec![],
        n_theta_full: 5,
        r: 2,
        n_inputs: 1,
        m_t: 1.5,
        a_y: 0.2,
        v_y: 0.1,
        j0: vec![1.0, 0.0, 0.0, 1.0],
        d: vec![0.1, 0.0, 0.0, 0.2],
        k: vec![4.0, 0.0, 0.0, 9.0],
        lambda: vec![0.0, 0.5, -0.5, 0.0],
        q_y: vec![0.1, 0.0, 0.0, 0.1],
        b: vec![1.0, 0.5],
    }
}

fn spec(p: &ReducedPlant) -> FmuSpec<'_> {
    FmuSpec {
        plant: p,
        rows: vec![OutputRow { name: "z_tip".into(), description: "tip".into(), unit: "m", row: vec![0.3, 0.7] }],
        input_descriptions: vec!["the <only> actuator & more".into()],
        schedule: None,
        default_experiment: (10.0, 0.01),
        wingc_version: "test",
    }
}

#[test]
fn value_references_are_unique_and_fmi2_has_no_states() {
    let p = plant();
    let s = spec(&p);
    let v3 = s.variables(FmiVersion::Fmi3);
    let mut vrs: Vec<u32> = v3.iter().map(|v| v.vr).collect();
    vrs.sort_unstable();
    vrs.dedup();
    assert_eq!(vrs.len(), v3.len());
    // time, u_0, v0, stiffness_scale, v_y, y, z_tip, 2 th, 2 thd, 6 derivatives, 1 tunable
    assert_eq!(v3.len(), 1 + 1 + 2 + 3 + 4 + 6 + 1);
    let v2 = s.variables(FmiVersion::Fmi2);
    assert!(v2.iter().all(|v| v.kind != VarKind::State && v.kind != VarKind::Derivative && v.kind != VarKind::Time));
    assert_eq!(v2.len(), 1 + 2 + 3 + 1);
    // every derivative points at a state of the same list
    for d in v3.iter().filter(|v| v.kind == VarKind::Derivative) {
        let of = d.derivative_of.expect("derivative_of");
        assert!(v3.iter().any(|v| v.vr == of && v.kind != VarKind::Derivative), "{}", d.name);
    }
}

#[test]
fn text_is_escaped_in_the_xml() {
    let p = plant();
    let xml3 = spec(&p).model_description(FmiVersion::Fmi3);
    assert!(xml3.contains("the &lt;only&gt; actuator &amp; more"), "{xml3}");
    assert!(!xml3.contains("<only>"));
}

#[test]
fn the_token_changes_with_the_matrices() {
    let p = plant();
    let mut q = plant();
    q.k[0] = 4.5;
    let (a, b) = (spec(&p).token(), spec(&q).token());
    assert_ne!(a, b);
    assert_eq!(a.len(), 38);
    assert!(spec(&p).config_header().contains(&a));
}
