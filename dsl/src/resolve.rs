//! Name resolution: the table of `param`/`tunable` declarations, their dependency
//! order (references to later parameters are allowed), cycles, duplicates, and
//! "did you mean" hints by edit distance.

use crate::ast::{DeclKind, Expr, ExprKind, File, Ident};
use crate::diagnostics::Diagnostic;
use crate::model::Span;
use std::collections::HashMap;

/// Edit distance between two names: insertions, deletions, substitutions and
/// swaps of adjacent characters (`rigth` -> `right`) each count 1. Bounded work: names are cut at 64 characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().take(64).collect();
    let b: Vec<char> = b.chars().take(64).collect();
    let w = b.len() + 1;
    let mut t = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            t[i * w + j] = if i == 0 {
                j
            } else if j == 0 {
                i
            } else {
                let mut v = (t[(i - 1) * w + j - 1] + usize::from(a[i - 1] != b[j - 1]))
                    .min(t[(i - 1) * w + j] + 1)
                    .min(t[i * w + j - 1] + 1);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    v = v.min(t[(i - 2) * w + j - 2] + 1);
                }
                v
            };
        }
    }
    t[a.len() * w + b.len()]
}

/// The candidate closest to `name`, if it is close enough to be a plausible typo.
///
/// First by edit distance (at most a third of the name's length); failing that,
/// by underscore-separated parts: `rho_w` finds `rho` and `w_b` finds `w`
/// (a qualifier added or dropped), preferring the longest such candidate.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    let candidates: Vec<&'a str> = candidates.into_iter().take(10_000).filter(|&c| c != name).collect();
    // (of the names as edit_distance reads them, cut at 64 characters)
    let length = name.chars().count().min(64);
    let by_distance = candidates
        .iter()
        // the distance is at least the difference in length: most candidates need no table
        .filter(|c| c.chars().count().min(64).abs_diff(length) <= limit)
        .map(|&c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c);
    by_distance.or_else(|| candidates.iter().copied().filter(|c| qualified_variant(name, c)).max_by_key(|c| c.len()))
}

/// True when one name is the other with underscore-separated parts added at
/// either end: `rho_w` and `rho`, `l_b` and `l`, `wing_span` and `span`.
fn qualified_variant(a: &str, b: &str) -> bool {
    let (long, short) = if a.len() >= b.len() { (a, b) } else { (b, a) };
    if short.is_empty() || short.trim_matches('_').is_empty() || long == short {
        return false;
    }
    let prefix = long.strip_prefix(short).is_some_and(|rest| rest.starts_with('_'));
    let suffix = long.strip_suffix(short).is_some_and(|rest| rest.ends_with('_'));
    prefix || suffix
}

/// A "did you mean" note, if some candidate is close.
pub fn hint<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    did_you_mean(name, candidates).map(|c| format!("help: did you mean `{c}`?"))
}

/// One declared parameter, as found by [`resolve`].
#[derive(Clone, Debug)]
pub struct ParamDecl<'a> {
    /// Its name.
    pub name: &'a Ident,
    /// True for `tunable`.
    pub tunable: bool,
    /// The declaration.
    pub value: &'a crate::ast::ExprUnit,
    /// Indices (in [`Resolved::params`]) of the parameters its expression refers to.
    pub deps: Vec<usize>,
    /// False when the parameter is part of a cycle or depends on one (already reported).
    pub ok: bool,
}

/// The parameters of a file, in declaration order, and an evaluation order.
#[derive(Clone, Debug, Default)]
pub struct Resolved<'a> {
    /// Every (non-duplicate) parameter in declaration order.
    pub params: Vec<ParamDecl<'a>>,
    /// Name -> index in `params`.
    pub index: HashMap<&'a str, usize>,
    /// The indices of `params` in an order where every parameter comes after those it refers to.
    pub order: Vec<usize>,
}

/// Calls `f` on every name referenced by an expression (iterative along the left spine; the rest is bounded).
pub fn for_each_ref<'e>(e: &'e Expr, f: &mut impl FnMut(&'e str, Span)) {
    let mut cur = e;
    loop {
        match &cur.kind {
            ExprKind::Ref(n) => return f(n, cur.span),
            ExprKind::Bin(_, a, b) | ExprKind::Cmp(_, a, b) => {
                for_each_ref(b, f);
                cur = a;
            }
            ExprKind::Call(_, args) => {
                let Some((first, rest)) = args.split_first() else { return };
                for a in rest {
                    for_each_ref(a, f);
                }
                cur = first;
            }
            ExprKind::Neg(a) => cur = a,
            _ => return,
        }
    }
}

/// Builds the parameter table: duplicates, unknown names in parameter
/// expressions (with hints), and cycles (with the cycle path) go to `diags`.
/// `broken` names came from declarations with syntax errors: their uses are not reported.
pub fn resolve<'a>(file: &'a File, broken: &[String], diags: &mut Vec<Diagnostic>) -> Resolved<'a> {
    let mut r = Resolved::default();
    for decl in &file.decls {
        if let DeclKind::Param { tunable, name, value } = &decl.kind {
            if let Some(&first) = r.index.get(name.name.as_str()) {
                let first_span = r.params[first].name.span;
                diags.push(Diagnostic {
                    message: format!("parameter `{}` is declared twice", name.name),
                    labels: vec![(name.span, "declared again here".into()), (first_span, "first declared here".into())],
                    notes: vec!["help: rename one of them".into()],
                });
                continue;
            }
            r.index.insert(name.name.as_str(), r.params.len());
            r.params.push(ParamDecl { name, tunable: *tunable, value, deps: Vec::new(), ok: true });
        }
    }
    let names: Vec<&str> = r.params.iter().map(|p| p.name.name.as_str()).collect();
    for i in 0..r.params.len() {
        let mut deps = Vec::new();
        let mut ok = true;
        for_each_ref(&r.params[i].value.expr, &mut |n, sp| match r.index.get(n) {
            Some(&j) => deps.push(j),
            None => {
                ok = false;
                if let Some(c) = crate::model::Coord::from_name(n) {
                    diags.push(crate::eval::position_misuse(c, sp, "a parameter"));
                } else if !broken.iter().any(|b| b == n) {
                    let mut d = Diagnostic::new(format!("unknown parameter `{n}`"), sp, "not declared");
                    // only the first diagnostics are shown: hints past them would cost
                    // minutes on a file of many thousand unknown names, for nothing
                    let shown = diags.len() < crate::diagnostics::Diagnostics::MAX_ITEMS;
                    if let Some(h) = shown.then(|| hint(n, names.iter().copied())).flatten() {
                        d = d.with_note(h);
                    }
                    diags.push(d);
                }
            }
        });
        deps.sort_unstable();
        deps.dedup();
        r.params[i].deps = deps;
        r.params[i].ok = ok;
    }
    order(&mut r, diags);
    r
}

/// Depth-first topological order with an explicit stack (a chain of 100000
/// parameters must not overflow the call stack); each cycle is reported once with its path.
fn order(r: &mut Resolved<'_>, diags: &mut Vec<Diagnostic>) {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Active,
        Done,
    }
    let n = r.params.len();
    let mut mark = vec![Mark::New; n];
    let mut in_cycle = vec![false; n];
    for root in 0..n {
        if mark[root] != Mark::New {
            continue;
        }
        // (node, next dependency to visit)
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        mark[root] = Mark::Active;
        while let Some(&mut (v, ref mut next)) = stack.last_mut() {
            if *next < r.params[v].deps.len() {
                let w = r.params[v].deps[*next];
                *next += 1;
                match mark[w] {
                    Mark::New => {
                        mark[w] = Mark::Active;
                        stack.push((w, 0));
                    }
                    Mark::Active => {
                        // The stack from w to v is the cycle.
                        let pos = stack.iter().position(|&(u, _)| u == w).unwrap_or(0);
                        let cycle: Vec<usize> = stack[pos..].iter().map(|&(u, _)| u).collect();
                        for &u in &cycle {
                            in_cycle[u] = true;
                        }
                        let mut path: Vec<&str> = cycle.iter().map(|&u| r.params[u].name.name.as_str()).collect();
                        path.push(r.params[w].name.name.as_str());
                        let shown: Vec<String> = path.iter().take(20).map(|s| format!("`{s}`")).collect();
                        let mut labels = vec![(r.params[w].name.span, "this parameter depends on itself".to_string())];
                        for &u in cycle.iter().skip(1).take(5) {
                            labels.push((r.params[u].name.span, "part of the cycle".to_string()));
                        }
                        diags.push(Diagnostic {
                            message: format!("parameter cycle: {}", shown.join(" -> ")),
                            labels,
                            notes: vec!["help: a parameter cannot depend on itself, directly or through others".into()],
                        });
                    }
                    Mark::Done => {}
                }
            } else {
                mark[v] = Mark::Done;
                stack.pop();
                r.order.push(v);
            }
        }
    }
    // Parameters in or after a cycle cannot be evaluated; mark them (in dependency order).
    for k in 0..r.order.len() {
        let v = r.order[k];
        if in_cycle[v] || r.params[v].deps.iter().any(|&d| !r.params[d].ok) {
            r.params[v].ok = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(src: &str) -> (Vec<String>, Vec<String>) {
        let mut d = Vec::new();
        let parsed = crate::parse::parse(src, &mut d);
        assert!(d.is_empty(), "{d:?}");
        let r = resolve(&parsed.file, &[], &mut d);
        let order = r.order.iter().filter(|&&i| r.params[i].ok).map(|&i| r.params[i].name.name.clone()).collect();
        (order, d.into_iter().map(|d| d.message + &d.notes.join(" ")).collect())
    }

    #[test]
    fn edit_distances() {
        assert_eq!(edit_distance("rho", "rhoo"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("rigth", "right"), 1);
        assert_eq!(did_you_mean("rhoo", ["rho", "d", "mu"]), Some("rho"));
        assert_eq!(did_you_mean("zzz", ["rho", "d"]), None);
    }

    #[test]
    fn qualified_names_find_their_stem() {
        assert_eq!(did_you_mean("rho_w", ["d", "rho", "mu", "v_o"]), Some("rho"));
        assert_eq!(did_you_mean("rho", ["rho_w", "mu"]), Some("rho_w"));
        assert_eq!(did_you_mean("wing_span", ["span", "d"]), Some("span"));
        // The longest stem wins; an edit-distance match comes first.
        assert_eq!(did_you_mean("l_b_x", ["l", "l_b"]), Some("l_b"));
        assert_eq!(did_you_mean("rho_w", ["rho_b", "rho"]), Some("rho_b"));
        // A shared prefix without an underscore boundary is not a match.
        assert_eq!(did_you_mean("rhox", ["rh"]), None);
        assert_eq!(did_you_mean("rho_w", ["_"]), None);
    }

    #[test]
    fn later_parameters_come_first_in_the_order() {
        let (order, errs) = run("param a = b * 2\nparam b = c + 1\nparam c = 3");
        assert!(errs.is_empty(), "{errs:?}");
        assert_eq!(order, ["c", "b", "a"]);
    }

    #[test]
    fn cycles_are_reported_with_their_path() {
        let (order, errs) = run("param a = b\nparam b = c\nparam c = a\nparam e = a + 1\nparam f = 2");
        assert_eq!(errs.len(), 1, "{errs:?}");
        assert!(errs[0].contains("parameter cycle: `a` -> `b` -> `c` -> `a`"), "{}", errs[0]);
        assert_eq!(order, ["f"]);
        let (_, errs) = run("param a = a + 1");
        assert!(errs[0].contains("`a` -> `a`"), "{errs:?}");
    }

    #[test]
    fn unknown_names_and_duplicates() {
        let (_, errs) = run("param rho = 1\nparam x = rhoo * 2\nparam rho = 3");
        assert_eq!(errs.len(), 2, "{errs:?}");
        assert!(errs.iter().any(|e| e.contains("declared twice")));
        assert!(errs.iter().any(|e| e.contains("unknown parameter `rhoo`") && e.contains("did you mean `rho`?")));
    }

    #[test]
    fn long_chains_do_not_recurse() {
        let mut src = String::from("param p0 = 1\n");
        for i in 1..20_000 {
            src.push_str(&format!("param p{i} = p{} + 1\n", i - 1));
        }
        let (order, errs) = run(&src);
        assert!(errs.is_empty());
        assert_eq!(order.len(), 20_000);
        assert_eq!(order[0], "p0");
    }
}
