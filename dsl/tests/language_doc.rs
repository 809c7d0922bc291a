//! docs/language.md against the real front end: every ```wing block compiles, the
//! worked example is `models/triangular.wing` verbatim with the numbers the text
//! states, and the rendered unit-error example is what the front end prints.

use std::path::Path;

fn read(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The bodies of the fenced blocks whose info string is exactly `lang`.
fn fenced(doc: &str, lang: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in doc.lines() {
        match current.as_mut() {
            None if line.trim_end() == format!("```{lang}") => current = Some(String::new()),
            None => {}
            Some(_) if line.trim_end() == "```" => blocks.extend(current.take()),
            Some(text) => {
                text.push_str(line);
                text.push('\n');
            }
        }
    }
    assert!(current.is_none(), "unclosed ```{lang} block");
    blocks
}

/// The first unlabelled fenced block after `marker`.
fn block_after(doc: &str, marker: &str) -> String {
    let at = doc.find(marker).unwrap_or_else(|| panic!("{marker:?} not in the doc"));
    fenced(&doc[at..], "").into_iter().next().unwrap_or_else(|| panic!("no block after {marker:?}"))
}

#[test]
fn every_wing_block_compiles() {
    let doc = read("docs/language.md");
    let blocks = fenced(&doc, "wing");
    assert!(!blocks.is_empty(), "no ```wing blocks in docs/language.md");
    for (i, src) in blocks.iter().enumerate() {
        if let Err(d) = wing_dsl::compile_source(&format!("language.md block {}", i + 1), src) {
            panic!("{}", d.render(false));
        }
    }
}

#[test]
fn the_worked_example_is_the_triangular_model_with_the_stated_numbers() {
    let doc = read("docs/language.md");
    let example = &fenced(&doc, "wing")[0];
    assert_eq!(*example, read("models/triangular.wing"), "the worked example must be models/triangular.wing verbatim");
    let m = wing_dsl::compile_source("triangular.wing", example).unwrap_or_else(|d| panic!("{d}"));
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs();
    assert!(close(m.body.mass.value, 0.72, 1e-12));
    assert!(close(m.body.drag[1].value, 0.072, 1e-12));
    let w = &m.wings[0];
    assert!(close(w.point_mass.value, 1e-3, 1e-12));
    assert!(close(w.drag_normal.value, 0.015, 1e-12));
    assert!(close(w.drag_tangential.value, 4.269e-4, 1e-3));
    let k = m.tunables.iter().find(|t| t.name == "k").expect("tunable k");
    assert_eq!(k.default, 5.692090731e-3);
    assert!(doc.contains("(default `5.692090731e-3` N m/rad, the calibrated value)"));
    assert_eq!(m.wings[1].mirror_of.as_deref(), Some("right"));
}

#[test]
fn the_small_example_is_in_millimetres_and_hz() {
    let doc = read("docs/language.md");
    let small = fenced(&doc, "wing").into_iter().find(|b| b.contains("model small")).expect("the small example");
    let m = wing_dsl::compile_source("small.wing", &small).unwrap_or_else(|d| panic!("{d}"));
    let d = m.params.iter().find(|p| p.name == "d").expect("d");
    assert_eq!((d.unit.as_str(), d.si_unit.as_str()), ("mm", "m"));
    assert!((d.value - 0.0125).abs() < 1e-15 && (d.value_in_unit - 12.5).abs() < 1e-12);
    let omega = m.gait.omega.expect("omega");
    assert!((omega - 0.6 * std::f64::consts::TAU).abs() < 1e-12, "{omega}");
    assert!(doc.contains(&format!("= {:.2} rad/s", omega)), "the comment states {omega:.2} rad/s");
    assert!((m.body.mass.value - 0.72).abs() < 1e-12 && (m.wings[0].point_mass.value - 1e-3).abs() < 1e-15);
}

#[test]
fn the_declaration_label_example_is_what_the_front_end_prints() {
    let doc = read("docs/language.md");
    let shown = block_after(&doc, "**Unit errors point at the declaration.**");
    let body = "body {\n  size = (0.06, 0.2, 0.06)\n  density = 1000\n}\n";
    let wing = "wing right {\n  side = right\n  spacing = 0.01\n  planform = rectangle(0.1, 0.2)\n  mass = 0.001\n  \
                stiffness = 0.05\n  drag = (normal: v, tangential: 0.0004)\n}\n";
    let src = format!("model m\nparam v = 0.4 [m/s]\n{body}{wing}");
    let rendered = wing_dsl::compile_source("t.wing", &src).expect_err("a unit error").render(false);
    assert_eq!(rendered.trim_end(), shown.trim_end());
}
