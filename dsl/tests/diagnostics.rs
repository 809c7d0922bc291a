//! The shape of rendered diagnostics: `file:line:column`, the source line, a caret
//! under the offending text, and the help line; several independent errors in one run.

fn render(src: &str) -> String {
    match wing_dsl::compile_source("t.wing", src) {
        Ok(_) => panic!("expected errors"),
        Err(d) => d.render(false),
    }
}

const BODY: &str = "body {\n  size = (0.06, 0.2, 0.06)\n  density = 1000\n}\n";
const WING: &str = "wing right {\n  side = right\n  spacing = 0.01\n  planform = rectangle(0.1, 0.2)\n  mass = 0.001\n  stiffness = 0.05\n  drag = (normal: 0.015, tangential: 0.0004)\n}\n";

#[test]
fn unknown_name_renders_like_rustc() {
    let src = format!("model m\nparam rho = 1000 [kg/m^3]\nparam x = rhoo * 2\n{BODY}{WING}");
    let expected = "\
error: unknown parameter `rhoo`
  ┌─ t.wing:3:11
  │
3 │ param x = rhoo * 2
  │           ^^^^ not declared
  │
  = help: did you mean `rho`?

";
    assert_eq!(render(&src), expected);
}

#[test]
fn unit_mismatch_shows_found_and_expected() {
    let src = format!("model m\nparam v = 0.4 [m/s]\n{BODY}{}", WING.replace("normal: 0.015", "normal: v"));
    let text = render(&src);
    assert!(text.starts_with("error: unit mismatch: found [m/s], expected [N*s/m]\n"), "{text}");
    assert!(text.contains("t.wing:13:19"), "{text}");
    assert!(text.contains("  │                   ^ this has dimension [m/s]\n"), "{text}");
    assert!(text.contains("= help: `drag` is in [N*s/m] = [kg/s]"), "{text}");
}

#[test]
fn syntax_error_points_at_the_token() {
    let src = format!("model m\nparam a = 2 $ 3\n{BODY}{WING}");
    let text = render(&src);
    assert!(text.starts_with("error: expected "), "{text}");
    assert!(text.contains("found `$`"), "{text}");
    assert!(text.contains("t.wing:2:13"), "{text}");
    assert!(text.contains("2 │ param a = 2 $ 3\n  │             ^ unexpected here\n"), "{text}");
}

#[test]
fn independent_errors_are_all_reported() {
    let src = "model m\nparam a = 1 +\nparam rho = 1000\nparam v = 0.4 [m/s]\nbody {\n  size = (0.06, 0.2, 0.06)\n  density = rhoo\n  drag = (0, v, 0)\n}\n"
        .to_string()
        + &WING.replace("stiffness", "stifness")
        + "wing left = mirror(rigth)\n";
    let err = wing_dsl::compile_source("t.wing", &src).unwrap_err();
    let messages: Vec<&str> = err.items.iter().map(|d| d.message.as_str()).collect();
    let wanted = [
        "expected an expression",
        "unknown parameter `rhoo`",
        "unit mismatch: found [m/s], expected [N*s/m]",
        "unknown field `stifness` in `wing`",
        "missing field `stiffness` in `wing`",
        "mirror of unknown wing `rigth`",
    ];
    for w in wanted {
        assert!(messages.iter().any(|m| m.contains(w)), "{w:?} not in {messages:#?}");
    }
    // In source order.
    let starts: Vec<usize> = err.items.iter().map(|d| d.labels[0].0.start).collect();
    assert!(starts.windows(2).all(|w| w[0] <= w[1]), "{starts:?}");
}
