//! Evaluation of small models: the unit rule, tunables, blocks, mirrors, planforms.

use crate::model::{Actuation, Model, ParamExpr};

const BODY: &str = "body { size = (0.06, 0.2, 0.06); density = 1000 }\n";
const WING: &str = "wing right { side = right; spacing = 0.01; planform = rectangle(0.1, 0.2); mass = 0.001; \
                    stiffness = (span: 0.05, chord: 0.05); drag = (normal: 0.015, tangential: 0.0004) }\n";

fn compile(extra: &str, body: &str, wing: &str) -> Result<Model, String> {
    let src = format!("model m\n{extra}\n{body}{wing}");
    crate::compile_source("t.wing", &src).map_err(|d| d.render(false))
}

fn ok(extra: &str) -> Model {
    compile(extra, BODY, WING).unwrap_or_else(|e| panic!("{e}"))
}

fn err(extra: &str, body: &str, wing: &str) -> String {
    match compile(extra, body, wing) {
        Ok(_) => panic!("expected an error for {extra:?} {body:?} {wing:?}"),
        Err(e) => e,
    }
}

fn param(m: &Model, name: &str) -> (f64, String) {
    let p = m.params.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("no {name}"));
    (p.value, p.unit.clone())
}

#[test]
fn dimensionless_expressions_are_read_in_the_unit() {
    let m = ok("param a = 5 [mm]\nparam b = 2 * 3 [g/cm^3]\nparam n = 4\nparam c = n / 2 [cm]");
    assert!((param(&m, "a").0 - 0.005).abs() < 1e-15);
    assert!((param(&m, "b").0 - 6000.0).abs() < 1e-9);
    assert_eq!(param(&m, "b").1, "g/cm^3");
    assert!((param(&m, "c").0 - 0.02).abs() < 1e-15);
    assert_eq!(param(&m, "n"), (4.0, String::new()));
}

#[test]
fn dimensioned_expressions_must_match_the_unit() {
    let m = ok("param l = 0.2 [m]\nparam y = l [mm]\nparam v = 2 [1/s] * l [m/s]\nparam q = l * l");
    // The unit states the dimension; a dimensioned value is already in SI.
    assert_eq!(param(&m, "y").0, 0.2);
    assert!((param(&m, "v").0 - 0.4).abs() < 1e-15);
    assert_eq!(param(&m, "q").1, "m^2", "an undeclared unit is derived from the dimension");
    let e = err("param l = 0.2 [m]\nparam v = 2 * l [m/s]", BODY, WING);
    assert!(e.contains("unit mismatch: found [m], expected [m/s]"), "{e}");
}

#[test]
fn dimensions_flow_through_functions_and_powers() {
    let m = ok(
        "param d = 0.01 [m]\nparam a = sqrt(d^2 * 4) [m]\nparam r = d^(1/2) * d^0.5 [m]\nparam s = sin(0.5) + abs(-1)",
    );
    assert!((param(&m, "a").0 - 0.02).abs() < 1e-15);
    assert!((param(&m, "r").0 - 0.01).abs() < 1e-15);
    assert!((param(&m, "s").0 - (0.5f64.sin() + 1.0)).abs() < 1e-15);
    let e = err("param d = 0.01 [m]\nparam s = sin(d)", BODY, WING);
    assert!(e.contains("`sin` needs a dimensionless argument, found [m]"), "{e}");
    let e = err("param d = 0.01 [m]\nparam s = d^0.123", BODY, WING);
    assert!(e.contains("has no dimension"), "{e}");
    let e = err("param s = ln(0)", BODY, WING);
    assert!(e.contains("`ln` of 0 is not a finite real number"), "{e}");
}

#[test]
fn tunables_stay_symbolic() {
    let body = "body { size = (0.06, 0.2, 0.06); density = rho; drag = (0, 3 * v, 0) }\n";
    let m =
        compile("tunable rho = 1000 [kg/m^3]\ntunable v = 0.4 [N*s/m]", body, WING).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.tunables.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(), ["rho", "v"]);
    let vol = 0.06 * 0.2 * 0.06;
    assert!((m.body.mass.value - 1000.0 * vol).abs() < 1e-12);
    assert!((m.body.mass.expr.eval(&[2000.0, 0.4]) - 2000.0 * vol).abs() < 1e-12);
    // The default inertia follows the (symbolic) mass.
    let jx = m.body.inertia[0].expr.eval(&[2000.0, 0.4]);
    assert!((jx - 2000.0 * vol * (0.2 * 0.2 + 0.06 * 0.06) / 12.0).abs() < 1e-15);
    assert_eq!(m.body.drag[1].expr, ParamExpr::Mul(Box::new(ParamExpr::Num(3.0)), Box::new(ParamExpr::Tunable(1))));
    let e = err("tunable a = 1\ntunable b = 2 * a", BODY, WING);
    assert!(e.contains("the default of tunable `b` depends on tunable `a`"), "{e}");
}

#[test]
fn tunables_cannot_shape_the_lattice() {
    let e = err("param q = 2 * d\ntunable d = 0.01 [m]", BODY, &WING.replace("spacing = 0.01", "spacing = q"));
    assert!(e.contains("`spacing` depends on tunable `d`"), "{e}");
    assert!(e.contains("known at compile time") || e.contains("fixed when the model is compiled"), "{e}");
    let e = err("tunable c = 0.2 [m]", BODY, &WING.replace("rectangle(0.1, 0.2)", "rectangle(0.1, c)"));
    assert!(e.contains("`planform` depends on tunable `c`"), "{e}");
}

#[test]
fn wing_variants() {
    let wing = WING
        .replace("mass = 0.001", "density = 1000; thickness = 10 [mm]")
        .replace("stiffness = (span: 0.05, chord: 0.05)", "stiffness = 0.05; actuate = root");
    let m = compile("", BODY, &wing).unwrap_or_else(|e| panic!("{e}"));
    let w = &m.wings[0];
    assert!((w.point_mass.value - 1000.0 * 0.01 * 0.01 * 0.01).abs() < 1e-15);
    assert_eq!((w.stiffness_span.value, w.stiffness_chord.value, w.actuate.clone()), (0.05, 0.05, Actuation::Root));
    let e = err("", BODY, &WING.replace("mass = 0.001", "density = 1000"));
    assert!(e.contains("`density` and `thickness` go together"), "{e}");
}

#[test]
fn body_variants() {
    let body =
        "body { size = (0.06, 0.2, 0.06); mass = 2; inertia = (1, 2, 3); rotation = fixed; translation = none }\n";
    let m = compile("", body, WING).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.body.mass.value, 2.0);
    assert_eq!(m.body.inertia.iter().map(|q| q.value).collect::<Vec<_>>(), [1.0, 2.0, 3.0]);
    assert!(!m.body.rotation_free);
    assert_eq!(m.body.free_axes, [false; 3]);
    // Defaults: rotation free, all axes free, no drag.
    let m = ok("");
    assert!(m.body.rotation_free);
    assert_eq!(m.body.free_axes, [true; 3]);
    assert!(m.body.drag.iter().all(|q| q.value == 0.0));
    let e = err("", &BODY.replace("density = 1000", "density = 1000; translation = (y, y)"), WING);
    assert!(e.contains("axis `y` is listed twice"), "{e}");
}

#[test]
fn gait_costs() {
    let m = ok("gait { velocity = 0.4; omega = 4; cost = 1.0*effort + 0.1*power + curvature * 2 }");
    let c = m.gait.cost.clone().expect("cost");
    assert_eq!((c.effort, c.curvature, c.power), (1.0, 2.0, 0.1));
    assert_eq!(m.gait.omega, Some(4.0));
    assert_eq!(m.gait.velocity.map(|q| q.value), Some(0.4));
    let e = err("gait { cost = effort - 2*power }", BODY, WING);
    assert!(e.contains("cost weight -2 is negative"), "{e}");
}

#[test]
fn mirrors() {
    let m = compile("", BODY, &format!("wing left = mirror(right)\n{WING}")).unwrap_or_else(|e| panic!("{e}"));
    // Declaration order is kept; the mirror may name a later wing.
    assert_eq!(m.wings.iter().map(|w| w.name.as_str()).collect::<Vec<_>>(), ["left", "right"]);
    assert_eq!(m.wings[0].side, crate::model::Side::Left);
    let e = err("", BODY, &format!("{WING}wing a = mirror(right)\nwing b = mirror(a)\n"));
    assert!(e.contains("`a` is itself a mirror"), "{e}");
}

#[test]
fn planform_checks() {
    let tri = |pts: &str| WING.replace("rectangle(0.1, 0.2)", &format!("polygon({pts})"));
    let m = compile("", BODY, &tri("(0, -0.1), (0, 0.1), (0.2, 0)")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.wings[0].planform.len(), 3);
    for (pts, msg) in [
        ("(0, -0.1), (0, 0.1)", "at least 3 vertices"),
        ("(0, 0), (0.1, 0), (0.2, 0)", "zero area"),
        ("(0, -0.1), (0.1, 0.1), (0.1, -0.1), (0, 0.1)", "self-intersecting"),
        ("(0, -0.1), (0, 0.1), (0.1, 0.1), (0.1, 0.1)", "repeats vertex"),
        ("(0, 0), (0.1, -0.1), (0.1, 0.1)", "does not touch the root line"),
    ] {
        let e = err("", BODY, &tri(pts));
        assert!(e.contains(msg), "{pts}: {e}");
    }
    let e = err("", BODY, &WING.replace("spacing = 0.01", "spacing = 1e-6"));
    assert!(e.contains("masses in this wing"), "{e}");
}
