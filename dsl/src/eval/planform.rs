//! Planforms: `rectangle(span, chord)` and `polygon((sp, y), ...)` evaluated to a
//! polygon in (span, chord) coordinates, and the polygon geometry that checks it
//! (docs/model.md#frames-body-and-lattice).

use super::{Evaluator, Reported, MAX_MASSES_PER_WING, MAX_POLYGON_VERTICES, R, U_M};
use crate::ast::{Element, Value, ValueKind};
use crate::diagnostics::Diagnostic;
use crate::model::Span;

/// Relative tolerance of the area and collinearity tests, against the squared size of the polygon.
const AREA_TOLERANCE: f64 = 1e-12;
/// Tolerance of "on the root line sp = 0", relative to the lattice spacing.
const ROOT_TOLERANCE: f64 = 1e-9;

impl Evaluator<'_, '_> {
    /// A planform polygon in (span, chord) coordinates, checked.
    pub(super) fn planform(&mut self, v: &Value, d: f64) -> R<Vec<[f64; 2]>> {
        let ValueKind::Shape(kind, args) = &v.kind else {
            return Err(self.err(Diagnostic::new(
                "`planform` must be `rectangle(span, chord)` or `polygon((sp, y), ...)`",
                v.span,
                "not a planform",
            )));
        };
        if let Some(l) = args.iter().find_map(|a| a.label.as_ref()) {
            return Err(self.err(Diagnostic::new(
                format!("unexpected label `{}` in `{}`", l.name, kind.name),
                l.span,
                "no labels here",
            )));
        }
        let pts = if kind.name == "rectangle" { self.rectangle(v, args)? } else { self.polygon(v, args)? };
        self.check_polygon(&pts, v.span, d)?;
        Ok(pts)
    }

    /// `rectangle(span, chord)`: the polygon `(0, -c/2), (s, -c/2), (s, c/2), (0, c/2)`.
    fn rectangle(&mut self, v: &Value, args: &[Element]) -> R<Vec<[f64; 2]>> {
        if args.len() != 2 {
            return Err(self.err(Diagnostic::new(
                format!("`rectangle` needs 2 values (span, chord), found {}", args.len()),
                v.span,
                "expected rectangle(span, chord)",
            )));
        }
        let span =
            self.constant(&args[0].value, "planform", U_M).and_then(|x| self.positive(x, &args[0].value, "span", true));
        let chord = self
            .constant(&args[1].value, "planform", U_M)
            .and_then(|x| self.positive(x, &args[1].value, "chord", true));
        let (s, c) = (span?, chord?);
        Ok(vec![[0.0, -c / 2.0], [s, -c / 2.0], [s, c / 2.0], [0.0, c / 2.0]])
    }

    /// `polygon((sp, y), ...)`: the vertices, each with `sp >= 0` (every bad vertex reports).
    fn polygon(&mut self, v: &Value, args: &[Element]) -> R<Vec<[f64; 2]>> {
        if args.len() > MAX_POLYGON_VERTICES {
            return Err(self.err(Diagnostic::new(
                format!("polygon has {} vertices (the limit is {MAX_POLYGON_VERTICES})", args.len()),
                v.span,
                "too many vertices",
            )));
        }
        let mut pts = Vec::with_capacity(args.len());
        let mut failed = false;
        for a in args {
            let Ok(xy) = self.tuple(&a.value, "polygon vertex", 2, "(sp, y)") else {
                failed = true;
                continue;
            };
            let sp = self.constant(xy[0], "planform", U_M);
            let y = self.constant(xy[1], "planform", U_M);
            let (Ok(sp), Ok(y)) = (sp, y) else {
                failed = true;
                continue;
            };
            if sp < 0.0 {
                self.diags.push(
                    Diagnostic::new(
                        format!("planform vertex has negative span {sp}"),
                        a.value.span,
                        "span must be >= 0",
                    )
                    .with_note("help: span is measured outward from the root line, so sp >= 0"),
                );
                failed = true;
            }
            pts.push([sp, y]);
        }
        if failed {
            return Err(Reported);
        }
        Ok(pts)
    }

    /// The planform rules: at least 3 vertices, nonzero area, no repeated vertex,
    /// no crossing, an edge on the root line, and a bounded number of masses.
    fn check_polygon(&mut self, pts: &[[f64; 2]], span: Span, d: f64) -> R<()> {
        let n = pts.len();
        if n < 3 {
            return Err(self.err(Diagnostic::new(
                format!("planform needs at least 3 vertices, found {n}"),
                span,
                "not a polygon",
            )));
        }
        let scale = pts.iter().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        let area = signed_area(pts);
        // All vertices on one line: an empty planform (checked before crossings, which it would also show).
        let collinear = all_collinear(pts, AREA_TOLERANCE * scale * scale);
        if collinear || scale == 0.0 {
            return Err(self.err(Diagnostic::new("planform has zero area", span, "all vertices lie on one line")));
        }
        for i in 0..n {
            if pts[i] == pts[(i + 1) % n] {
                return Err(self.err(Diagnostic::new(
                    format!("planform repeats vertex ({}, {})", pts[i][0], pts[i][1]),
                    span,
                    "consecutive vertices are equal",
                )));
            }
        }
        if let Some((i, j)) = self_intersection(pts) {
            return Err(self.err(
                Diagnostic::new(
                    format!("planform is self-intersecting: edge {} crosses edge {}", i + 1, j + 1),
                    span,
                    "edges cross",
                )
                .with_note("help: list the vertices in order around the outline"),
            ));
        }
        if area.abs() <= AREA_TOLERANCE * scale * scale {
            return Err(self.err(Diagnostic::new("planform has zero area", span, "the outline encloses no area")));
        }
        let tol = if d.is_finite() { ROOT_TOLERANCE * d } else { AREA_TOLERANCE * scale };
        let root = (0..n).any(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a[0].abs() <= tol && b[0].abs() <= tol && (a[1] - b[1]).abs() > tol
        });
        if !root {
            return Err(self.err(
                Diagnostic::new("planform does not touch the root line sp = 0 along an edge", span, "no root chord")
                    .with_note("help: the wing joins the body along its root chord: an edge with sp = 0 at both ends"),
            ));
        }
        if d.is_finite() && area.abs() / (d * d) > MAX_MASSES_PER_WING {
            return Err(self.err(Diagnostic::new(
                format!(
                    "about {:.0} masses in this wing (the limit is {MAX_MASSES_PER_WING:.0})",
                    area.abs() / (d * d)
                ),
                span,
                "planform area / spacing^2 is too large",
            )));
        }
        Ok(())
    }
}

/// The signed area of a polygon (shoelace formula; positive when counter-clockwise).
fn signed_area(pts: &[[f64; 2]]) -> f64 {
    let n = pts.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
}

/// True when every vertex lies on the line through the first vertex and the one farthest from it.
fn all_collinear(pts: &[[f64; 2]], tol: f64) -> bool {
    let o = pts[0];
    let dist = |p: [f64; 2]| (p[0] - o[0]).hypot(p[1] - o[1]);
    let far = pts.iter().copied().fold(o, |f, p| if dist(p) > dist(f) { p } else { f });
    pts.iter().all(|p| ((far[0] - o[0]) * (p[1] - o[1]) - (far[1] - o[1]) * (p[0] - o[0])).abs() <= tol)
}

/// The first pair of non-adjacent polygon edges that touch or cross, if any.
fn self_intersection(pts: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = pts.len();
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let on_seg = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        c[0] >= a[0].min(b[0]) && c[0] <= a[0].max(b[0]) && c[1] >= a[1].min(b[1]) && c[1] <= a[1].max(b[1])
    };
    let hit = |p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]| {
        let (o1, o2, o3, o4) = (orient(p1, p2, q1), orient(p1, p2, q2), orient(q1, q2, p1), orient(q1, q2, p2));
        (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0))
            || (o1 == 0 && on_seg(p1, p2, q1))
            || (o2 == 0 && on_seg(p1, p2, q2))
            || (o3 == 0 && on_seg(q1, q2, p1))
            || (o4 == 0 && on_seg(q1, q2, p2))
    };
    for i in 0..n {
        for j in i + 1..n {
            // Adjacent edges share a vertex; they may only meet there (checked by collinear overlap below).
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (p1, p2, q1, q2) = (pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]);
            if adjacent {
                // Adjacent edges folding back onto each other overlap.
                let (shared, a, b) = if j == i + 1 { (p2, p1, q2) } else { (p1, p2, q1) };
                if orient(shared, a, b) == 0 {
                    let da = [a[0] - shared[0], a[1] - shared[1]];
                    let db = [b[0] - shared[0], b[1] - shared[1]];
                    if da[0] * db[0] + da[1] * db[1] > 0.0 {
                        return Some((i, j));
                    }
                }
                continue;
            }
            if hit(p1, p2, q1, q2) {
                return Some((i, j));
            }
        }
    }
    None
}
