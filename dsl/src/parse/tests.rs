//! The parser on small inputs: precedence, spans, syntax errors, bounds.

use super::*;

fn parse_ok(src: &str) -> File {
    let mut d = Vec::new();
    let p = parse(src, &mut d);
    assert!(d.is_empty(), "{d:?}");
    p.file
}

fn parse_err(src: &str) -> Vec<Diagnostic> {
    let mut d = Vec::new();
    parse(src, &mut d);
    assert!(!d.is_empty(), "expected a syntax error in {src:?}");
    d
}

#[test]
fn precedence_and_associativity() {
    let f = parse_ok("param a = 1 - 2 - 3 * 4 ^ 2\n");
    let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!("not a param") };
    // ((1 - 2) - (3 * (4 ^ 2)))
    let ExprKind::Bin(BinOp::Sub, l, r) = &value.expr.kind else { panic!("{:?}", value.expr) };
    assert!(matches!(l.kind, ExprKind::Bin(BinOp::Sub, _, _)));
    let ExprKind::Bin(BinOp::Mul, _, p) = &r.kind else { panic!("{r:?}") };
    assert!(matches!(p.kind, ExprKind::Bin(BinOp::Pow, _, _)));
}

#[test]
fn unary_minus_binds_looser_than_power() {
    let f = parse_ok("param a = -2^2");
    let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!() };
    let ExprKind::Neg(inner) = &value.expr.kind else { panic!("{:?}", value.expr) };
    assert!(matches!(inner.kind, ExprKind::Bin(BinOp::Pow, _, _)));
}

#[test]
fn trailing_unit_belongs_to_the_declaration() {
    let f = parse_ok("tunable v_y = 2 [1/s] * l_b [m/s]");
    let DeclKind::Param { tunable: true, value, .. } = &f.decls[0].kind else { panic!() };
    assert_eq!(value.unit.as_ref().map(|u| u.normalized()), Some("m/s".to_string()));
    let ExprKind::Bin(BinOp::Mul, l, _) = &value.expr.kind else { panic!() };
    let ExprKind::Quantity(2.0, u) = &l.kind else { panic!("{l:?}") };
    assert_eq!(u.normalized(), "1/s");
    // A unit at the end of a declaration is the declaration's, even after a number.
    let f = parse_ok("param x = 2 * 3 [kg / m^3]");
    let DeclKind::Param { value, .. } = &f.decls[0].kind else { panic!() };
    assert_eq!(value.unit.as_ref().map(|u| u.normalized()), Some("kg/m^3".to_string()));
}

#[test]
fn blocks_values_and_separators() {
    let f = parse_ok(
        "model m\nbody { size = (1, 2, 3); rotation = free\n translation = (y) }\n\
         wing r { planform = polygon((0, -1), (0, 1), (2, 0)) stiffness = (span: k, chord: 2*k) }\n\
         wing l = mirror(r)\ngait { search = 0.2 .. 50 [rad/s] }",
    );
    assert_eq!(f.decls.len(), 5);
    let DeclKind::Body(b) = &f.decls[1].kind else { panic!() };
    assert_eq!(b.fields.len(), 3);
    assert!(matches!(b.fields[0].value.kind, ValueKind::Tuple(ref t) if t.len() == 3));
    assert!(matches!(b.fields[2].value.kind, ValueKind::Expr(ref e) if e.expr.kind == ExprKind::Ref("y".into())));
    let DeclKind::Wing { block, .. } = &f.decls[2].kind else { panic!() };
    let ValueKind::Shape(name, pts) = &block.fields[0].value.kind else { panic!() };
    assert_eq!((name.name.as_str(), pts.len()), ("polygon", 3));
    let ValueKind::Tuple(st) = &block.fields[1].value.kind else { panic!() };
    assert_eq!(st[1].label.as_ref().map(|l| l.name.as_str()), Some("chord"));
    assert!(matches!(f.decls[3].kind, DeclKind::Mirror { ref of, .. } if of.name == "r"));
    let DeclKind::Gait(g) = &f.decls[4].kind else { panic!() };
    assert!(matches!(g.fields[0].value.kind, ValueKind::Range(_, ref hi) if hi.unit.is_some()));
}

#[test]
fn spans_point_into_the_source() {
    let src = "model m\nparam rho = 1000 [kg/m^3]";
    let f = parse_ok(src);
    let DeclKind::Param { name, value, .. } = &f.decls[1].kind else { panic!() };
    assert_eq!(&src[name.span.start..name.span.end], "rho");
    assert_eq!(&src[value.span.start..value.span.end], "1000 [kg/m^3]");
    // Trailing whitespace and comments are not part of a span.
    let src = "body {\n  spacing = d   # lattice spacing\n  # more\n  mass = 2\n}";
    let f = parse_ok(src);
    let DeclKind::Body(b) = &f.decls[0].kind else { panic!() };
    let v = b.fields[0].value.span;
    assert_eq!(&src[v.start..v.end], "d");
    assert_eq!(&src[b.fields[0].span.start..b.fields[0].span.end], "spacing = d");
}

#[test]
fn syntax_errors_say_what_was_expected() {
    let d = parse_err("model m\nparam a = 1 +\nparam b = 2");
    assert_eq!(d.len(), 1);
    assert!(d[0].message.contains("expected an expression"), "{}", d[0].message);
    let d = parse_err("model m\nbody { size = (1, 2, 3) ");
    assert!(d[0].message.contains("`}`"), "{}", d[0].message);
    assert!(d[0].message.contains("found end of file"), "{}", d[0].message);
}

#[test]
fn several_syntax_errors_are_reported() {
    let d = parse_err("model m\nparam a = = 1\nparam b = 2\nparam c = (1\nparam d = 3 +* 4\n");
    assert_eq!(d.len(), 3, "{d:?}");
}

#[test]
fn bad_numbers_are_reported_as_numbers() {
    let d = parse_err("param a = 1e");
    assert!(d[0].message.contains("invalid number `1e`"), "{}", d[0].message);
    let d = parse_err("param a = 1e999");
    assert!(d[0].message.contains("too large"), "{}", d[0].message);
}

#[test]
fn deep_nesting_is_refused_before_parsing() {
    let src = format!("param a = {}1{}", "(".repeat(100_000), ")".repeat(100_000));
    let d = parse_err(&src);
    assert!(d[0].message.contains("nested too deeply"));
    let ok = format!("param a = {}1{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
    parse_ok(&ok);
}

#[test]
fn long_expressions_are_bounded() {
    let src = format!("param a = 1{}", " + 1".repeat(MAX_EXPR_NODES));
    let d = parse_err(&src);
    assert!(d[0].message.contains("expression too long"), "{}", d[0].message);
    // just under the size limit: a chain a whole tree of which would be about 500,000
    // levels deep, and would overflow the stack when dropped; sums and products alike
    for op in ["+", "*"] {
        let src = format!("param a = 1{}", format!("{op}1").repeat((MAX_SOURCE_BYTES - 64) / 2));
        assert!(src.len() < MAX_SOURCE_BYTES);
        let d = parse_err(&src);
        assert!(d[0].message.contains("expression too long"), "{}", d[0].message);
    }
    // nested chains: the limit holds over the whole expression, not one chain
    let chain = "1+".repeat(MAX_EXPR_NODES / 2);
    let src = format!("param a = {chain}({chain}({chain}1))");
    assert!(parse_err(&src)[0].message.contains("expression too long"));
}

#[test]
fn power_does_not_chain() {
    parse_err("param a = 2^2^2");
    parse_ok("param a = 2^(2^2)");
    parse_ok("param a = 2^-1");
}

#[test]
fn a_byte_order_mark_is_skipped_and_spans_stay_in_the_text() {
    let src = "\u{feff}model m\nparam a = 1\n";
    let f = parse_ok(src);
    assert_eq!(f.decls.len(), 2);
    // spans are offsets into the text as given, the mark's three bytes included
    assert_eq!(&src[f.decls[1].span.start..f.decls[1].span.start + 5], "param");
    // a mark anywhere else is not whitespace
    parse_err("model m\n\u{feff}param a = 1\n");
}

#[test]
fn a_lone_carriage_return_is_refused_with_a_hint_and_crlf_is_not() {
    parse_ok("model m\r\nparam a = 1\r\n# note\r\n");
    let d = parse_err("model m\rparam a = 1\n");
    assert!(d[0].message.contains("carriage return"), "{}", d[0].message);
    assert_eq!(d[0].labels[0].0, Span { start: 7, end: 8 });
    assert!(d[0].notes.iter().any(|n| n.contains("LF or CRLF")), "{:?}", d[0].notes);
    // at the end of the text too
    parse_err("model m\r");
}

#[test]
fn a_labelled_tuple_may_end_with_a_comma() {
    parse_ok("wing w { stiffness = (span: 1, chord: 2,) }");
    parse_ok("wing w { stiffness = (span: 1,) }");
    parse_err("wing w { stiffness = (span: 1,,) }");
}
