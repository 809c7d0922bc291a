use super::format_source;

fn fmt(src: &str) -> String {
    match format_source("t.wing", src) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn spacing_and_statements() {
    let src = "model m;param a=1[m];param b = -a*2+a^2 [m^2]\nbody{size=(a,a,a);density=1[kg/m^3]}\n";
    assert_eq!(
        fmt(src),
        "model m\nparam a = 1 [m]\nparam b = -a * 2 + a^2 [m^2]\nbody {\n  size = (a, a, a)\n  density = 1 [kg/m^3]\n}\n"
    );
}

#[test]
fn comments_kept_and_aligned() {
    let src = "# head\nmodel m\n\n\n\nparam a = 1 [m] # one\nparam bb = 2 [m]   # two\nbody { # the body\n  # own line\n  size = (a, # x\n  a, a)\n}\n";
    let out = fmt(src);
    assert_eq!(
        out,
        "# head\nmodel m\n\nparam a = 1 [m]   # one\nparam bb = 2 [m]  # two\nbody {            # the body\n  # own line\n  size = (\n    a,  # x\n    a,\n    a,\n  )\n}\n"
    );
    assert_eq!(fmt(&out), out);
}

#[test]
fn long_lists_break_and_short_ones_join() {
    let long = format!("model m\nparam {} = 1\nbody {{ size = (", "x".repeat(30));
    let names: Vec<String> = (0..12).map(|_| "x".repeat(30)).collect();
    let src = format!("{long}{}) }}\n", names.join(", "));
    let out = fmt(&src);
    assert!(out.lines().all(|l| l.chars().count() <= super::MAX_WIDTH), "{out}");
    assert!(out.contains(&format!("    {},\n  )", "x".repeat(30))), "{out}");
    let joined = fmt("model m\nbody {\n  size = (\n    1,\n    2,\n  )\n}\n");
    assert!(joined.contains("size = (1, 2)\n"), "{joined}");
}

#[test]
fn a_call_broken_over_lines_formats_and_keeps_its_meaning() {
    // a comment breaks the call's arguments one a line, with the trailing comma every
    // broken list gets (calls accept one)
    let src = "model m\nparam t = max(1 [m],  # floor\n  2 [m])\n";
    let out = fmt(src);
    assert!(out.contains("max(\n"), "{out}");
    assert_eq!(fmt(&out), out);
    // and a call too wide for a line
    let arg = vec!["1"; 20].join(" + ");
    let wide = format!("model m\nparam t = max({arg}, {arg}) [m]\n");
    let out = fmt(&wide);
    assert!(out.lines().all(|l| l.chars().count() <= super::MAX_WIDTH), "{out}");
    assert_eq!(fmt(&out), out);
}

#[test]
fn a_comment_inside_an_expression_breaks_the_line() {
    let src = "model m\nparam a = 1 + # why\n  2 [m]\n";
    let out = fmt(src);
    assert_eq!(out, "model m\nparam a = 1 +  # why\n    2 [m]\n");
    assert_eq!(fmt(&out), out);
}

#[test]
fn syntax_errors_are_returned() {
    assert!(matches!(format_source("t.wing", "model m\nparam = 3\n"), Err(super::FormatError::Syntax(_))));
}

#[test]
fn a_byte_order_mark_is_dropped_and_a_lone_labelled_tuple_keeps_its_comma_rule() {
    assert_eq!(fmt("\u{feff}# head\nmodel m\n"), "# head\nmodel m\n");
    assert_eq!(fmt("\u{feff}model m\n"), "model m\n");
    // a one-element labelled tuple broken by a comment gets the trailing comma every
    // broken list gets, and that parses
    let out = fmt("model m\nwing w {\n  stiffness = (span: 1  # c\n  )\n}\n");
    assert_eq!(fmt(&out), out);
    let joined = fmt("model m\nwing w { stiffness = (span: 1,) }\n");
    assert!(joined.contains("stiffness = (span: 1)\n"), "{joined}");
}
