//! Units as written, frequencies in Hz, declaration labels on unit errors,
//! did-you-mean for run-together units and qualified names, located diagnostics.

const BODY: &str = "body {\n  size = (0.06, 0.2, 0.06)\n  density = 1000\n}\n";
const WING: &str = "wing right {\n  side = right\n  spacing = 0.01\n  planform = rectangle(0.1, 0.2)\n  mass = 0.001\n  stiffness = 0.05\n  drag = (normal: 0.015, tangential: 0.0004)\n}\n";

fn model(extra: &str, gait: &str) -> Result<wing_dsl::Model, wing_dsl::Diagnostics> {
    wing_dsl::compile_source("t.wing", &format!("model m\n{extra}\n{BODY}{WING}{gait}"))
}

fn errors(extra: &str, gait: &str) -> wing_dsl::Diagnostics {
    match model(extra, gait) {
        Ok(_) => panic!("expected an error for {extra:?} {gait:?}"),
        Err(d) => d,
    }
}

#[test]
fn parameters_keep_the_unit_they_were_written_in() {
    let m = model("param d = 12.5 [mm]\nparam rho = 1 [g/cm^3]\nparam q = d * d\ntunable k = 5 [N*m/rad]", "")
        .unwrap_or_else(|e| panic!("{e}"));
    let p = |n: &str| m.params.iter().find(|p| p.name == n).cloned().unwrap_or_else(|| panic!("{n}"));
    let d = p("d");
    assert_eq!((d.unit.as_str(), d.si_unit.as_str()), ("mm", "m"));
    assert!((d.value - 0.0125).abs() < 1e-15 && (d.value_in_unit - 12.5).abs() < 1e-12, "{d:?}");
    let rho = p("rho");
    assert!((rho.value - 1000.0).abs() < 1e-9 && (rho.value_in_unit - 1.0).abs() < 1e-12, "{rho:?}");
    assert_eq!(rho.si_unit, "kg/m^3");
    // Without a written unit the unit is the SI one, so both values agree.
    let q = p("q");
    assert_eq!((q.unit.as_str(), q.si_unit.as_str()), ("m^2", "m^2"));
    assert_eq!(q.value, q.value_in_unit);
    let k = p("k");
    assert_eq!((k.unit.as_str(), k.si_unit.as_str(), k.value_in_unit), ("N*m/rad", "kg*m^2/s^2", 5.0));
}

#[test]
fn hz_on_an_angular_frequency_is_converted() {
    let tau = std::f64::consts::TAU;
    let m = model("", "gait {\n  omega = 0.5 [Hz]\n  search = 0.1 .. 6 [Hz]\n}\n").unwrap_or_else(|e| panic!("{e}"));
    assert!((m.gait.omega.unwrap() - 0.5 * tau).abs() < 1e-12, "{:?}", m.gait.omega);
    // The unit after HI applies to a LO written without one.
    let (lo, hi) = m.gait.search.unwrap();
    assert!((lo - 0.1 * tau).abs() < 1e-12 && (hi - 6.0 * tau).abs() < 1e-12, "{lo} {hi}");
    // rad/s, 1/s and plain numbers are already angular frequencies.
    let m = model("", "gait {\n  omega = 4 [1/s]\n  search = 0.2 [rad/s] .. 50\n}\n").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((m.gait.omega, m.gait.search), (Some(4.0), Some((0.2, 50.0))));
}

#[test]
fn hz_from_a_parameter_is_refused_with_a_hint() {
    let d = errors("param f = 2 [Hz]", "gait {\n  omega = 3 * f\n}\n");
    let text = d.render(false);
    assert!(text.contains("`omega` is an angular frequency in rad/s, but this value is in Hz"), "{text}");
    assert!(text.contains("1 Hz = 2 pi rad/s"), "{text}");
    assert!(text.contains("`f` is declared here as [Hz] = [1/s]"), "{text}");
    // A Hz value elsewhere is simply 1/s.
    let m = model("param f = 2 [Hz]\nparam v = 0.1 [m] * f [m/s]", "").unwrap_or_else(|e| panic!("{e}"));
    assert!(m.params.iter().any(|p| p.name == "v" && (p.value - 0.2).abs() < 1e-15));
}

#[test]
fn unit_errors_point_at_the_declaration() {
    // `v` is meant to be a drag coefficient but was declared in m/s.
    let wing = WING.replace("normal: 0.015", "normal: v");
    let src = format!("model m\nparam v = 0.4 [m/s]\n{BODY}{wing}");
    let d = wing_dsl::compile_source("t.wing", &src).expect_err("unit mismatch");
    let item = &d.items[0];
    assert!(item.message.starts_with("unit mismatch"), "{item:?}");
    assert_eq!(item.labels.len(), 2, "{item:?}");
    let (decl, label) = &item.labels[1];
    assert_eq!(&src[decl.start..decl.end], "[m/s]");
    assert_eq!(label, "`v` is declared here as [m/s]");
    let text = d.render(false);
    assert!(text.contains("2 │ param v = 0.4 [m/s]"), "{text}");
    assert!(text.contains("`v` is declared here as [m/s]"), "{text}");
    // The same for `+` and for an `EXPR [UNIT]` declaration.
    let d = errors("param l = 2 [m]\nparam t = 1 [s]\nparam x = l + t", "");
    let decls: Vec<&str> = d.items[0].labels[2..].iter().map(|(_, l)| l.as_str()).collect();
    assert_eq!(decls, ["`l` is declared here as [m]", "`t` is declared here as [s]"]);
    let d = errors("param l = 20 [cm]\nparam v = 2 * l [m/s]", "");
    assert!(d.items[0].labels.iter().any(|(_, l)| l == "`l` is declared here as [cm] = [m]"), "{:?}", d.items[0]);
}

#[test]
fn run_together_units_and_qualified_names_get_a_suggestion() {
    let text = errors("param k = 0.05 [Nm/rad]", "").render(false);
    assert!(text.contains("unknown unit `Nm`") && text.contains("did you mean `N*m`?"), "{text}");
    let text = errors("param rho = 1000 [kg/m^3]\nparam m = rho_w * 2", "").render(false);
    assert!(text.contains("unknown parameter `rho_w`") && text.contains("did you mean `rho`?"), "{text}");
}

#[test]
fn diagnostics_carry_lines_and_columns() {
    use wing_dsl::diagnostics::Location;
    let d = errors("param rho = 1\nparam x = rhoo * 2", "");
    let located = d.located();
    assert_eq!(located.len(), 1);
    let l = &located[0];
    assert_eq!((l.file.as_str(), l.line, l.column), ("t.wing", Some(3), Some(11)));
    assert_eq!(l.hint.as_deref(), Some("did you mean `rho`?"));
    assert!(l.notes.is_empty());
    assert_eq!(l.labels[0].end, Location { line: 3, column: 15 });
    assert!(l.labels[0].primary);
    assert_eq!(Location::of("ab\ncé\nx", 6), Location { line: 2, column: 3 });
    assert_eq!(Location::of("ab\ncé\nx", 5), Location { line: 2, column: 2 }, "inside a character");
    assert_eq!(Location::of("a", 99), Location { line: 1, column: 2 });
}
