//! The lattice of point masses and joints (docs/model.md#frames-body-and-lattice and
//! docs/model.md#energies-joints-and-actuators).
//!
//! Which lattice points are masses, their order, neighbours, root points, and the
//! joint stencils (rows of `T_tau`); then `fields` evaluates the wing's properties at
//! every mass and joint (expressions over the tunables, position folded to numbers,
//! docs/model.md#fields-over-the-planform) and `actuators` marks the selected joints.

mod actuators;
mod fields;
mod row_scan;

use std::collections::HashMap;
use wing_dsl::model::{Model, ParamExpr, Wing};
use wing_dsl::Diagnostic;
use wing_model::geometry::JointKind;

/// One point mass of the lattice.
#[derive(Clone, Debug, PartialEq)]
pub struct LatticeMass {
    /// Wing index (declaration order).
    pub wing: usize,
    /// Row index within the wing (0 = smallest y among rows with masses).
    pub row: usize,
    /// Chordwise lattice index `k` (y = y0 + (k + 1/2) d).
    pub k: i64,
    /// Spanwise index `i >= 1`.
    pub span_index: usize,
    /// Nominal body-frame position.
    pub position: [f64; 3],
    /// Root point of the row, `(s w_b / 2, y, 0)`.
    pub root_point: [f64; 3],
    /// Neighbour `(i-1, k)`, `None` for `i == 1` (the root point).
    pub span_in: Option<usize>,
    /// Neighbour `(i+1, k)`, `None` at the tip.
    pub span_out: Option<usize>,
    /// Neighbour `(i, k-1)`.
    pub chord_prev: Option<usize>,
    /// Neighbour `(i, k+1)`.
    pub chord_next: Option<usize>,
    /// Its coefficients at its point, over the tunables.
    pub props: MassProps,
}

/// The coefficients of one mass, as expressions over the tunables (numbers when none is involved).
#[derive(Clone, Debug, PartialEq)]
pub struct MassProps {
    /// Point mass `m_i`, kg.
    pub mass: ParamExpr,
    /// Normal drag `c_n`, N s/m.
    pub c_n: ParamExpr,
    /// Tangential drag `c_t`, N s/m.
    pub c_t: ParamExpr,
}

impl MassProps {
    fn unset() -> Self {
        MassProps { mass: ParamExpr::Num(f64::NAN), c_n: ParamExpr::Num(f64::NAN), c_t: ParamExpr::Num(f64::NAN) }
    }
}

/// One joint: a row of `T_tau`.
#[derive(Clone, Debug, PartialEq)]
pub struct LatticeJoint {
    /// Root, spanwise interior, or chordwise.
    pub kind: JointKind,
    /// Wing index.
    pub wing: usize,
    /// The mass it sits at.
    pub mass: usize,
    /// `a = sum coeff * z_mass`, ascending mass index.
    pub stencil: Vec<(usize, f64)>,
    /// Whether an actuator acts here.
    pub actuated: bool,
    /// Where the wing's fields see the joint, `[sp, y]` in the wing frame, metres: the mass's
    /// point, or the root point `(0, y)` of its row for a root joint.
    pub point: [f64; 2],
    /// Its stiffness `k_j`, N m/rad, over the tunables.
    pub stiffness: ParamExpr,
    /// The largest torque of its actuator, N m, over the tunables (`None`: no limit or not actuated).
    pub torque_limit: Option<ParamExpr>,
}

/// The whole lattice of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// Masses in theta order.
    pub masses: Vec<LatticeMass>,
    /// Joints wing by wing: each row's root and spanwise joints from the root out, then the
    /// wing's chordwise joints in mass order.
    pub joints: Vec<LatticeJoint>,
    /// For each wing, `(first mass, number of masses)`.
    pub wing_ranges: Vec<(usize, usize)>,
}

impl Lattice {
    /// Number of spanwise joints (root joints included).
    pub fn n_spanwise_joints(&self) -> usize {
        self.joints.iter().filter(|j| j.kind != JointKind::Chord).count()
    }

    /// Number of chordwise joints.
    pub fn n_chordwise_joints(&self) -> usize {
        self.joints.iter().filter(|j| j.kind == JointKind::Chord).count()
    }

    /// Number of actuated joints `l`.
    pub fn n_actuators(&self) -> usize {
        self.joints.iter().filter(|j| j.actuated).count()
    }
}

/// Distance from point `p` to segment `a b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let q = [a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]];
    (q[0] * q[0] + q[1] * q[1]).sqrt()
}

/// Inside or on the polygon, with tolerance `tol` on the boundary.
pub fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]], tol: f64) -> bool {
    let n = poly.len();
    for i in 0..n {
        if segment_distance(p, poly[i], poly[(i + 1) % n]) <= tol {
            return true;
        }
    }
    // even-odd ray casting along +sp
    let mut inside = false;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x > p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

/// The extent `(y_min, y_max)` of the planform's root chord (its intersection with sp = 0).
pub(crate) fn root_chord(poly: &[[f64; 2]], tol: f64) -> Option<(f64, f64)> {
    let n = poly.len();
    let mut best: Option<(f64, f64)> = None;
    let mut consider = |y: f64| best = Some(best.map_or((y, y), |(lo, hi): (f64, f64)| (lo.min(y), hi.max(y))));
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        if a[0].abs() <= tol {
            consider(a[1]);
        }
        if (a[0] < -tol && b[0] > tol) || (a[0] > tol && b[0] < -tol) {
            let t = a[0] / (a[0] - b[0]);
            consider(a[1] + t * (b[1] - a[1]));
        }
    }
    best
}

/// Builds the lattice of every wing of a checked model.
///
/// Errors (each pointing at the wing's planform): a planform that does not reach
/// the root line, a wing without masses, and a mass not connected to the root
/// along its spanwise row (naming the first offending mass).
pub fn build(model: &Model) -> Result<Lattice, Vec<Diagnostic>> {
    let mut masses: Vec<LatticeMass> = Vec::new();
    let mut joints: Vec<LatticeJoint> = Vec::new();
    let mut wing_ranges = Vec::new();
    let mut errors = Vec::new();
    let half_width = model.body.size[0] / 2.0;
    for (w, wing) in model.wings.iter().enumerate() {
        match wing_lattice(w, wing, half_width, masses.len()) {
            Ok((wm, wj)) => {
                wing_ranges.push((masses.len(), wm.len()));
                masses.extend(wm);
                joints.extend(wj);
            }
            Err(e) => {
                wing_ranges.push((masses.len(), 0));
                errors.push(e);
            }
        }
    }
    // joints of all wings: per wing, spanwise first then chordwise (wing_lattice orders them)
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut lattice = Lattice { masses, joints, wing_ranges };
    let mut errors = actuators::select(model, &mut lattice);
    errors.extend(fields::attach(model, &mut lattice));
    if errors.is_empty() {
        Ok(lattice)
    } else {
        Err(errors)
    }
}

/// Relative tolerance (in units of the spacing) of the point-in-planform and rounding tests.
const REL_TOL: f64 = 1e-9;
/// Most lattice points scanned per wing (guards against a spacing far too small).
const MAX_LATTICE_POINTS: f64 = 5.0e7;

/// One chordwise row of masses: its chordwise index `k` and the spanwise indices present (1, 2, ...).
type Row = (i64, Vec<usize>);

fn wing_lattice(
    w: usize,
    wing: &Wing,
    half_width: f64,
    offset: usize,
) -> Result<(Vec<LatticeMass>, Vec<LatticeJoint>), Diagnostic> {
    let d = wing.spacing;
    let tol = REL_TOL * d;
    let here = |msg: String, label: &str| Diagnostic::new(msg, wing.planform_span, label);
    if !(d.is_finite() && d > 0.0) {
        return Err(here(format!("wing `{}` has spacing {d}, which is not positive", wing.name), "in this wing"));
    }
    let Some((y0, _)) = root_chord(&wing.planform, tol) else {
        return Err(here(
            format!("the planform of wing `{}` does not touch the root line sp = 0", wing.name),
            "this planform",
        )
        .with_note("help: a wing is attached to the body along sp = 0; give the polygon a vertex or edge there"));
    };
    let rows = scan_rows(wing, y0)?;
    let (masses, index_of) = place_masses(w, wing, y0, half_width, offset, &rows);
    let joints = wing_joints(w, wing, offset, &rows, &masses, &index_of);
    Ok((masses, joints))
}

/// The rows of lattice points inside the planform, each connected to the root.
fn scan_rows(wing: &Wing, y0: f64) -> Result<Vec<Row>, Diagnostic> {
    let d = wing.spacing;
    let tol = REL_TOL * d;
    let poly = &wing.planform;
    let here = |msg: String, label: &str| Diagnostic::new(msg, wing.planform_span, label);
    let sp_max = poly.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let y_min = poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let y_max = poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let i_max = (sp_max / d + REL_TOL).floor() as i64;
    let k_lo = ((y_min - y0) / d - 0.5 - REL_TOL).floor() as i64;
    let k_hi = ((y_max - y0) / d - 0.5 + REL_TOL).ceil() as i64;
    let cells = (i_max.max(0) as f64) * ((k_hi - k_lo + 1).max(0) as f64);
    if cells > MAX_LATTICE_POINTS {
        return Err(here(
            format!(
                "wing `{}` would have up to {cells:.0} lattice points; the limit is {MAX_LATTICE_POINTS:e}",
                wing.name
            ),
            "this planform",
        )
        .with_note("help: increase the spacing or shrink the planform"));
    }
    // rows: (k, list of i present)
    let mut rows: Vec<(i64, Vec<usize>)> = Vec::new();
    row_scan::scan(
        poly,
        (y0, d, tol),
        (k_lo, k_hi, i_max.max(0) as usize),
        |k, y, present| {
            // connectivity: i must be 1, 2, 3, ... without gaps
            for (expected, &i) in (1..).zip(&present) {
                if i != expected {
                    return Err(here(
                    format!(
                        "mass (i = {i}, y = {y:.6}) of wing `{}` is not connected to the root: mass (i = {}) of its row is missing",
                        wing.name,
                        i - 1
                    ),
                    "this planform",
                )
                .with_note("help: every mass needs its inner spanwise neighbour; the planform must be convex along each row from sp = 0"));
                }
            }
            rows.push((k, present));
            Ok(())
        },
        || {
            here(
                format!(
                    "the planform of wing `{}` is too complex for this spacing: its {} edges cross the lattice's \
                     rows too often (more than {} tests)",
                    wing.name,
                    poly.len(),
                    row_scan::MAX_SCAN_WORK
                ),
                "this planform",
            )
            .with_note("help: give the planform fewer vertices, or increase the spacing")
        },
    )?;
    if rows.is_empty() {
        return Err(here(format!("wing `{}` has no masses: no lattice point lies in its planform", wing.name), "this planform")
            .with_note(format!("help: the lattice points sit at sp = i*d (i >= 1) with d = {d}; make the planform larger or the spacing smaller")));
    }
    Ok(rows)
}

/// The masses of the rows in theta order (row by row, root outwards) with their
/// neighbours, and the map `(k, i) -> global mass index`.
fn place_masses(
    w: usize,
    wing: &Wing,
    y0: f64,
    half_width: f64,
    offset: usize,
    rows: &[Row],
) -> (Vec<LatticeMass>, HashMap<(i64, usize), usize>) {
    let d = wing.spacing;
    let s = wing.side.sign();
    let mut masses = Vec::new();
    // index lookup (row index, i) -> global mass index
    let mut index_of = HashMap::new();
    for (r, (k, present)) in rows.iter().enumerate() {
        let y = y0 + (*k as f64 + 0.5) * d;
        for &i in present {
            index_of.insert((*k, i), offset + masses.len());
            masses.push(LatticeMass {
                wing: w,
                row: r,
                k: *k,
                span_index: i,
                position: [s * (half_width + i as f64 * d), y, 0.0],
                root_point: [s * half_width, y, 0.0],
                span_in: None,
                span_out: None,
                chord_prev: None,
                chord_next: None,
                props: MassProps::unset(),
            });
        }
    }
    for m in masses.iter_mut() {
        let (k, i) = (m.k, m.span_index);
        m.span_in = if i > 1 { index_of.get(&(k, i - 1)).copied() } else { None };
        m.span_out = index_of.get(&(k, i + 1)).copied();
        m.chord_prev = index_of.get(&(k - 1, i)).copied();
        m.chord_next = index_of.get(&(k + 1, i)).copied();
    }
    (masses, index_of)
}

/// The joints of a wing: per row the root joint and the spanwise joints from the root
/// out, then the chordwise joints in mass order (none actuated yet; see `actuators`).
fn wing_joints(
    w: usize,
    wing: &Wing,
    offset: usize,
    rows: &[Row],
    masses: &[LatticeMass],
    index_of: &HashMap<(i64, usize), usize>,
) -> Vec<LatticeJoint> {
    let d = wing.spacing;
    let inv_d = 1.0 / d;
    let point = |m: usize| {
        let lm = &masses[m - offset];
        [lm.span_index as f64 * d, lm.position[1]]
    };
    let joint = |kind: JointKind, mass: usize, stencil: Vec<(usize, f64)>, point: [f64; 2]| LatticeJoint {
        kind,
        wing: w,
        mass,
        stencil,
        actuated: false,
        point,
        stiffness: ParamExpr::Num(f64::NAN),
        torque_limit: None,
    };
    let mut joints = Vec::new();
    for (k, present) in rows {
        let row_len = present.len();
        let at = |i: usize| index_of[&(*k, i)];
        let root_point = [0.0, point(at(1))[1]];
        joints.push(joint(JointKind::Root, at(1), vec![(at(1), inv_d)], root_point));
        for i in 1..row_len {
            let mut stencil = vec![(at(i), -2.0 * inv_d), (at(i + 1), inv_d)];
            if i > 1 {
                stencil.insert(0, (at(i - 1), inv_d));
            }
            joints.push(joint(JointKind::Span, at(i), stencil, point(at(i))));
        }
    }
    for (local, m) in masses.iter().enumerate() {
        if let (Some(p), Some(n)) = (m.chord_prev, m.chord_next) {
            let c = offset + local;
            joints.push(joint(JointKind::Chord, c, vec![(p, inv_d), (c, -2.0 * inv_d), (n, inv_d)], point(c)));
        }
    }
    joints
}
