//! Symbolic derivation of the bilinear model (MODEL.md section 5).
//!
//! The kinetic energy and the Rayleigh dissipation function are sums of
//! per-mass terms, and each mass sees only its *stencil*: its own `z`, its
//! neighbours' `z` (through the normal), the angles, and the centre-of-mass
//! coordinate `zeta = mu^T z`. So the derivation works per stencil shape
//! (spanwise position x chordwise position x wing): the body-frame velocity map
//! and the normal are built as order-2 Taylor jets with the mass position
//! `(px, py)` as symbols, the needed Taylor coefficients are extracted once, and
//! the resulting template is compiled to a tape and instantiated per mass.
//! Compile time is linear in the number of masses and every result keeps the
//! `E^T C E` structure (O(n) stored entries).

pub mod kinematics;

use crate::ir::{BodyCoefficients, SymbolicBilinear, SymbolicMatrix, WingCoefficients};
use crate::lattice::Lattice;
use crate::symbolic::jet::{self, Jet};
use crate::symbolic::tape::Tape;
use crate::symbolic::{Arena, ExprId};
use kinematics::{slot, var, JVec};
use rustc_hash::FxHashMap as HashMap;
use wing_dsl::model::{Func as DslFunc, Model, ParamExpr};
use wing_model::geometry::JointKind;

/// Converts a front-end expression into the arena (tunable `i` is symbol `i`).
pub fn param_expr(ar: &mut Arena, e: &ParamExpr) -> ExprId {
    use crate::symbolic::Func;
    match e {
        ParamExpr::Num(x) => ar.num(*x),
        ParamExpr::Tunable(i) => ExprId(*i as u32),
        ParamExpr::Add(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.add(a, b)
        }
        ParamExpr::Sub(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.sub(a, b)
        }
        ParamExpr::Mul(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.mul(a, b)
        }
        ParamExpr::Div(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.div(a, b)
        }
        ParamExpr::Pow(a, b) => {
            let (a, b) = (param_expr(ar, a), param_expr(ar, b));
            ar.pow(a, b)
        }
        ParamExpr::Neg(a) => {
            let a = param_expr(ar, a);
            ar.neg(a)
        }
        ParamExpr::Func(f, a) => {
            let a = param_expr(ar, a);
            let f = match f {
                DslFunc::Sqrt => Func::Sqrt,
                DslFunc::Sin => Func::Sin,
                DslFunc::Cos => Func::Cos,
                DslFunc::Tan => Func::Tan,
                DslFunc::Exp => Func::Exp,
                DslFunc::Ln => Func::Ln,
                DslFunc::Abs => Func::Abs,
            };
            ar.func(f, a)
        }
    }
}

/// Where a mass sits along its spanwise row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum SpanKind {
    /// Inner and outer neighbour are masses.
    Interior,
    /// `i = 1` with an outer neighbour (the inner one is the root point).
    First,
    /// The tip, with an inner mass.
    Tip,
    /// `i = 1` and also the tip.
    Single,
}

/// Where a mass sits along its chordwise line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum ChordKind {
    Both,
    NextOnly,
    PrevOnly,
    Alone,
}

/// What a template entry contributes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Target {
    /// Kinetic energy Hessian, theta slots (s, t).
    Kin(usize, usize),
    /// Kinetic, theta slot s, translation axis a.
    KinCross(usize, usize),
    /// Kinetic, translation axes (a, b).
    KinRR(usize, usize),
    /// `R_theta,theta(0)`, slots (s, t).
    D(usize, usize),
    /// `R_theta,r(0)`, slot s, axis a.
    L0(usize, usize),
    /// `d R_{theta_s, r_a} / d x`: slot s, axis a, local var x.
    L1(usize, usize, u8),
    /// `R_rr(0)`, axes (a, b).
    R0(usize, usize),
    /// `d R_ab / d x`.
    RGrad(usize, usize, u8),
    /// `d^2 R_ab / d x d y`, `x <= y`.
    RHess(usize, usize, u8, u8),
}

/// A derived stencil: targets and the tape computing their values from
/// `(tunables..., px, py)`.
struct Template {
    targets: Vec<Target>,
    tape: Tape,
    symbolic: bool,
}

/// The columns `A_s` of the body-frame velocity (one per slot, `None` when absent)
/// and the damping matrix of a stencil, to derive a [`Template`] from.
struct StencilPhysics {
    columns: Vec<Option<JVec>>,
    /// `C`: 3x3 jets, body frame.
    damping: [[Jet; 3]; 3],
    /// Mass for the translational kinetic energy.
    mass: ExprId,
    /// Extra angular kinetic energy `1/2 w^T diag(J) w` (body only).
    rot_inertia: Option<[ExprId; 3]>,
    /// Angular velocity columns (for `rot_inertia`).
    omega_cols: Vec<JVec>,
}

fn derive_template(ar: &mut Arena, phys: &StencilPhysics, free_axes: [bool; 3], n_tunables: usize) -> Template {
    let mut out: Vec<(Target, ExprId)> = Vec::new();
    let cols = &phys.columns;
    // C A_t for every present slot
    let mut c_cols: Vec<Option<JVec>> = Vec::new();
    for c in cols {
        c_cols.push(c.as_ref().map(|a| kinematics::mat_vec(ar, &phys.damping, a)));
    }
    let vars: Vec<u8> = (0..var::COUNT as u8).collect();
    for s in 0..slot::COUNT {
        let Some(a_s) = &cols[s] else { continue };
        for t in s..slot::COUNT {
            let (Some(a_t), Some(ca_t)) = (&cols[t], &c_cols[t]) else { continue };
            let r = kinematics::dot(ar, a_s, ca_t);
            let kin = kinematics::dot(ar, a_s, a_t);
            let mut kin0 = ar.mul(phys.mass, kin.c0);
            if let Some(j) = phys.rot_inertia {
                let ang = |x: usize| x.checked_sub(slot::ANGLE0).filter(|k| *k < 3);
                if let (Some(p), Some(q)) = (ang(s), ang(t)) {
                    let (wp, wq) = (&phys.omega_cols[p], &phys.omega_cols[q]);
                    let mut acc = ar.num(0.0);
                    for axis in 0..3 {
                        let prod = jet::mul(ar, &wp[axis], &wq[axis]);
                        let term = ar.mul(j[axis], prod.c0);
                        acc = ar.add(acc, term);
                    }
                    kin0 = ar.add(kin0, acc);
                }
            }
            let theta_s = slot::is_theta(s);
            let theta_t = slot::is_theta(t);
            match (theta_s, theta_t) {
                (true, true) => {
                    out.push((Target::D(s, t), r.c0));
                    out.push((Target::Kin(s, t), kin0));
                }
                (true, false) => {
                    let axis = t - slot::R0;
                    out.push((Target::L0(s, axis), r.c0));
                    out.push((Target::KinCross(s, axis), kin0));
                    for &x in &vars {
                        let d = r.d1(ar, x);
                        out.push((Target::L1(s, axis, x), d));
                    }
                }
                (false, true) => unreachable!("slots are ordered theta first"),
                (false, false) => {
                    let (a, b) = (s - slot::R0, t - slot::R0);
                    out.push((Target::R0(a, b), r.c0));
                    out.push((Target::KinRR(a, b), kin0));
                    for &x in &vars {
                        let d = r.d1(ar, x);
                        out.push((Target::RGrad(a, b, x), d));
                        for &y in &vars[x as usize..] {
                            let h = r.d2(ar, x, y);
                            out.push((Target::RHess(a, b, x, y), h));
                        }
                    }
                }
            }
        }
    }
    let _ = free_axes;
    out.retain(|(_, e)| !ar.is_zero(*e));
    let symbolic = out.iter().any(|(_, e)| ar.free_symbols(*e).iter().any(|&k| (k as usize) < n_tunables));
    let exprs: Vec<ExprId> = out.iter().map(|p| p.1).collect();
    Template { targets: out.into_iter().map(|p| p.0).collect(), tape: Tape::compile(ar, &exprs), symbolic }
}

/// Accumulates contributions per `(matrix, row, col)`: numbers, and the rare
/// symbolic parts apart (keeps the common numeric entry at 12 + 8 bytes).
#[derive(Default)]
struct Accumulator {
    nums: HashMap<(u32, u32, u32), f64>,
    syms: HashMap<(u32, u32, u32), Vec<ExprId>>,
}

impl Accumulator {
    fn key(key: (u32, usize, usize)) -> (u32, u32, u32) {
        (key.0, key.1 as u32, key.2 as u32)
    }
    fn add_num(&mut self, key: (u32, usize, usize), x: f64) {
        *self.nums.entry(Self::key(key)).or_default() += x;
    }
    fn add_sym(&mut self, key: (u32, usize, usize), e: ExprId) {
        self.syms.entry(Self::key(key)).or_default().push(e);
    }
}

// matrix ids in the accumulator
const M_J0: u32 = 0;
const M_D: u32 = 1;
const M_L0: u32 = 2;
const M_KCROSS: u32 = 3;
const M_KRR: u32 = 4;
const M_R0: u32 = 5;
const M_K: u32 = 6;
const M_B: u32 = 7;
const M_L1: u32 = 100; // + axis
const M_RGRAD: u32 = 200; // + pair
const M_RHESS: u32 = 300; // + pair

/// Maps a stencil's local slots and variables to extended global indices.
struct Placement {
    /// Extended index per local variable (None when absent).
    var_ext: [Option<usize>; var::COUNT],
    /// Extended index per theta slot.
    slot_ext: [Option<usize>; slot::R0],
}

fn place(acc: &mut Accumulator, t: Target, p: &Placement, free_index: &[Option<usize>; 3], n_r: usize, value: Val) {
    let mut put = |key: (u32, usize, usize)| match value {
        Val::Num(x) => acc.add_num(key, x),
        Val::Sym(e) => acc.add_sym(key, e),
    };
    match t {
        Target::Kin(s, u) | Target::D(s, u) => {
            let m = if matches!(t, Target::Kin(..)) { M_J0 } else { M_D };
            let (Some(a), Some(b)) = (p.slot_ext[s], p.slot_ext[u]) else { return };
            put((m, a, b));
            if a != b {
                put((m, b, a));
            }
        }
        Target::KinCross(s, axis) | Target::L0(s, axis) => {
            let m = if matches!(t, Target::KinCross(..)) { M_KCROSS } else { M_L0 };
            let (Some(a), Some(c)) = (p.slot_ext[s], free_index[axis]) else { return };
            put((m, a, c));
        }
        Target::L1(s, axis, x) => {
            let (Some(a), Some(c), Some(b)) = (p.slot_ext[s], free_index[axis], p.var_ext[x as usize]) else { return };
            put((M_L1 + c as u32, a, b));
        }
        Target::KinRR(a, b) | Target::R0(a, b) => {
            let m = if matches!(t, Target::KinRR(..)) { M_KRR } else { M_R0 };
            let (Some(i), Some(j)) = (free_index[a], free_index[b]) else { return };
            put((m, i, j));
            if i != j {
                put((m, j, i));
            }
        }
        Target::RGrad(a, b, x) => {
            let (Some(i), Some(j), Some(e)) = (free_index[a], free_index[b], p.var_ext[x as usize]) else { return };
            put((M_RGRAD + (i * n_r + j) as u32, e, 0));
            if i != j {
                put((M_RGRAD + (j * n_r + i) as u32, e, 0));
            }
        }
        Target::RHess(a, b, x, y) => {
            let (Some(i), Some(j), Some(ex), Some(ey)) =
                (free_index[a], free_index[b], p.var_ext[x as usize], p.var_ext[y as usize])
            else {
                return;
            };
            let pairs: &[(usize, usize)] = if i == j { &[(i, j)] } else { &[(i, j), (j, i)] };
            for &pair in pairs {
                let m = M_RHESS + (pair.0 * n_r + pair.1) as u32;
                put((m, ex, ey));
                if ex != ey {
                    put((m, ey, ex));
                }
            }
        }
    }
}

/// One stored entry of a matrix: `(row, col)` and its value.
type Entry = ((usize, usize), ExprId);

#[derive(Clone, Copy)]
enum Val {
    Num(f64),
    Sym(ExprId),
}

/// Derives the symbolic bilinear model of a checked model on its lattice.
pub fn derive(model: &Model, lattice: Lattice) -> SymbolicBilinear {
    let mut ar = Arena::new();
    for t in &model.tunables {
        ar.symbol(&t.name);
    }
    let n_tun = model.tunables.len();
    let px = ar.symbol("px");
    let py = ar.symbol("py");
    let n = lattice.masses.len();
    let rot = model.body.rotation_free;
    let n_theta = n + if rot { 3 } else { 0 };
    let zeta_ext = n_theta;
    let free_axes = model.body.free_axes;
    let mut free_index = [None; 3];
    let mut n_r = 0;
    for a in 0..3 {
        if free_axes[a] {
            free_index[a] = Some(n_r);
            n_r += 1;
        }
    }

    // coefficients
    let wings: Vec<WingCoefficients> = model
        .wings
        .iter()
        .map(|w| WingCoefficients {
            mass: param_expr(&mut ar, &w.point_mass.expr),
            c_n: param_expr(&mut ar, &w.drag_normal.expr),
            c_t: param_expr(&mut ar, &w.drag_tangential.expr),
            k_span: param_expr(&mut ar, &w.stiffness_span.expr),
            k_chord: param_expr(&mut ar, &w.stiffness_chord.expr),
        })
        .collect();
    let body = BodyCoefficients {
        mass: param_expr(&mut ar, &model.body.mass.expr),
        inertia: [0, 1, 2].map(|a| param_expr(&mut ar, &model.body.inertia[a].expr)),
        drag: [0, 1, 2].map(|a| param_expr(&mut ar, &model.body.drag[a].expr)),
    };
    let mut m_t = body.mass;
    let mut sum_px = ar.num(0.0);
    let mut sum_py = ar.num(0.0);
    for (w, (_, count)) in lattice.wing_ranges.iter().enumerate() {
        let wm = ar.scale(*count as f64, wings[w].mass);
        m_t = ar.add(m_t, wm);
        let (sx, sy) = lattice
            .masses
            .iter()
            .filter(|m| m.wing == w)
            .fold((0.0, 0.0), |acc, m| (acc.0 + m.position[0], acc.1 + m.position[1]));
        let tx = ar.scale(sx, wings[w].mass);
        let ty = ar.scale(sy, wings[w].mass);
        sum_px = ar.add(sum_px, tx);
        sum_py = ar.add(sum_py, ty);
    }
    let c0x = ar.div(sum_px, m_t);
    let c0y = ar.div(sum_py, m_t);
    let mu_wing: Vec<ExprId> = wings.iter().map(|w| ar.div(w.mass, m_t)).collect();
    let mut mu: Vec<ExprId> = lattice.masses.iter().map(|m| mu_wing[m.wing]).collect();
    let zero = ar.num(0.0);
    if rot {
        mu.extend([zero; 3]);
    }

    let orient = kinematics::orientation(&mut ar, rot, free_axes);
    let zeta_jet = Jet::variable(&mut ar, zero, var::ZETA);
    let c_vec: JVec = [Jet::constant(c0x), Jet::constant(c0y), zeta_jet];
    let nil = Jet::num(&mut ar, 0.0);
    let one = Jet::num(&mut ar, 1.0);
    let e_z: JVec = [nil.clone(), nil.clone(), one.clone()];
    // columns shared by every stencil: zeta' -> -G e_z, r_a' -> R^T e_a
    let g_ez = kinematics::mat_vec(&mut ar, &orient.g, &e_z);
    let zeta_col = kinematics::neg_vec(&mut ar, &g_ez);
    // -G (E_k x c) per angle
    let com_angle_cols: Vec<JVec> = orient
        .omega_cols
        .iter()
        .map(|e| {
            let ec = kinematics::cross(&mut ar, e, &c_vec);
            let gec = kinematics::mat_vec(&mut ar, &orient.g, &ec);
            kinematics::neg_vec(&mut ar, &gec)
        })
        .collect();
    let mut base_cols: Vec<Option<JVec>> = vec![None; slot::COUNT];
    base_cols[slot::ZETA] = Some(zeta_col);
    for (k, c) in com_angle_cols.iter().enumerate() {
        base_cols[slot::ANGLE0 + k] = Some(c.clone());
    }
    for a in 0..3 {
        if free_axes[a] {
            base_cols[slot::R0 + a] = Some(orient.rt_axes[a].clone());
        }
    }

    let mut acc = Accumulator::default();
    let mut n_tunable_inputs: Vec<ExprId> = (0..n_tun).map(|k| ExprId(k as u32)).collect();
    n_tunable_inputs.extend([px, py]);

    // --- the body (one stencil) ---
    {
        let a_b = body.drag;
        let mut damping: [[Jet; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| nil.clone()));
        for k in 0..3 {
            damping[k][k] = Jet::constant(a_b[k]);
        }
        let phys = StencilPhysics {
            columns: base_cols.clone(),
            damping,
            mass: body.mass,
            rot_inertia: Some(body.inertia),
            omega_cols: orient.omega_cols.clone(),
        };
        let tpl = derive_template(&mut ar, &phys, free_axes, n_tun);
        let mut slot_ext = [None; slot::R0];
        slot_ext[slot::ZETA] = Some(zeta_ext);
        let mut var_ext = [None; var::COUNT];
        var_ext[var::ZETA as usize] = Some(zeta_ext);
        if rot {
            for k in 0..3 {
                slot_ext[slot::ANGLE0 + k] = Some(n + k);
                var_ext[var::ANGLE0 as usize + k] = Some(n + k);
            }
        }
        let placement = Placement { var_ext, slot_ext };
        // the body template has no px/py; evaluate symbolically always (one stencil)
        let vals = tpl.tape.eval_symbolic(&mut ar, &n_tunable_inputs);
        for (t, v) in tpl.targets.iter().zip(vals) {
            let val = match ar.as_num(v) {
                Some(x) => Val::Num(x),
                None => Val::Sym(v),
            };
            place(&mut acc, *t, &placement, &free_index, n_r, val);
        }
    }

    // --- the masses: one template per (wing, span kind, chord kind) ---
    let mut templates: HashMap<(usize, SpanKind, ChordKind), Template> = HashMap::default();
    let mut scratch = Vec::new();
    let mut outv = Vec::new();
    let mut inputs: Vec<f64> = model.tunables.iter().map(|t| t.default).collect();
    inputs.extend([0.0, 0.0]);
    for (i, m) in lattice.masses.iter().enumerate() {
        let span = match (m.span_in.is_some() || m.span_index > 1, m.span_out.is_some()) {
            (true, true) => SpanKind::Interior,
            (false, true) => SpanKind::First,
            (true, false) => SpanKind::Tip,
            (false, false) => SpanKind::Single,
        };
        let chord = match (m.chord_prev.is_some(), m.chord_next.is_some()) {
            (true, true) => ChordKind::Both,
            (false, true) => ChordKind::NextOnly,
            (true, false) => ChordKind::PrevOnly,
            (false, false) => ChordKind::Alone,
        };
        let key = (m.wing, span, chord);
        if let std::collections::hash_map::Entry::Vacant(slot) = templates.entry(key) {
            let wing = &model.wings[m.wing];
            let tpl = mass_template(
                &mut ar,
                MassShape { span, chord, side: wing.side.sign(), d: wing.spacing },
                &MassContext {
                    px,
                    py,
                    coeffs: &wings[m.wing],
                    base_cols: &base_cols,
                    omega_cols: &orient.omega_cols,
                    free_axes,
                    n_tunables: n_tun,
                },
            );
            slot.insert(tpl);
        }
        let tpl = &templates[&key];
        let mut var_ext = [None; var::COUNT];
        var_ext[var::Z_SELF as usize] = Some(i);
        var_ext[var::Z_IN as usize] = m.span_in;
        var_ext[var::Z_OUT as usize] = m.span_out;
        var_ext[var::Z_PREV as usize] = m.chord_prev;
        var_ext[var::Z_NEXT as usize] = m.chord_next;
        var_ext[var::ZETA as usize] = Some(zeta_ext);
        let mut slot_ext = [None; slot::R0];
        slot_ext[slot::Z] = Some(i);
        slot_ext[slot::ZETA] = Some(zeta_ext);
        if rot {
            for k in 0..3 {
                var_ext[var::ANGLE0 as usize + k] = Some(n + k);
                slot_ext[slot::ANGLE0 + k] = Some(n + k);
            }
        }
        let placement = Placement { var_ext, slot_ext };
        if tpl.symbolic {
            let mut sym_inputs = n_tunable_inputs.clone();
            sym_inputs[n_tun] = ar.num(m.position[0]);
            sym_inputs[n_tun + 1] = ar.num(m.position[1]);
            let vals = tpl.tape.eval_symbolic(&mut ar, &sym_inputs);
            for (t, v) in tpl.targets.iter().zip(vals) {
                let val = match ar.as_num(v) {
                    Some(x) => Val::Num(x),
                    None => Val::Sym(v),
                };
                place(&mut acc, *t, &placement, &free_index, n_r, val);
            }
        } else {
            inputs[n_tun] = m.position[0];
            inputs[n_tun + 1] = m.position[1];
            tpl.tape.eval_f64(&inputs, &mut scratch, &mut outv);
            for (t, &v) in tpl.targets.iter().zip(outv.iter()) {
                place(&mut acc, *t, &placement, &free_index, n_r, Val::Num(v));
            }
        }
    }

    // --- stiffness and actuators (exactly linear in z) ---
    let mut n_act = 0;
    for j in &lattice.joints {
        let k = if j.kind == JointKind::Chord { wings[j.wing].k_chord } else { wings[j.wing].k_span };
        for &(a, ca) in &j.stencil {
            for &(b, cb) in &j.stencil {
                let e = ar.scale(ca * cb, k);
                match ar.as_num(e) {
                    Some(x) => acc.add_num((M_K, a, b), x),
                    None => acc.add_sym((M_K, a, b), e),
                }
            }
        }
        if j.actuated {
            for &(a, ca) in &j.stencil {
                acc.add_num((M_B, a, n_act), ca);
            }
            n_act += 1;
        }
    }

    // --- collect ---
    let mut by_matrix: HashMap<u32, Vec<Entry>> = HashMap::default();
    // FxHashMap iterates in a deterministic order for the same insertions, so the
    // arena (and the emitted code) stays byte-identical run to run
    let Accumulator { nums, mut syms } = acc;
    let mut push = |ar: &mut Arena, (m, r, c): (u32, u32, u32), x: f64, extra: Vec<ExprId>| {
        let mut items = extra;
        items.push(ar.num(x));
        let v = ar.add_many(&items);
        by_matrix.entry(m).or_default().push(((r as usize, c as usize), v));
    };
    for (key, x) in nums {
        let extra = syms.remove(&key).unwrap_or_default();
        push(&mut ar, key, x, extra);
    }
    let mut rest: Vec<_> = syms.into_iter().collect();
    rest.sort_unstable_by_key(|(k, _)| *k);
    for (key, extra) in rest {
        push(&mut ar, key, 0.0, extra);
    }
    let mut take =
        |id: u32, nr: usize, nc: usize| SymbolicMatrix::from_entries(nr, nc, by_matrix.remove(&id).unwrap_or_default());
    let ext = n_theta + 1;
    let j0 = take(M_J0, ext, ext);
    let d = take(M_D, ext, ext);
    let l0 = take(M_L0, ext, n_r);
    let kinetic_cross = take(M_KCROSS, ext, n_r);
    let krr = take(M_KRR, n_r, n_r);
    let r0m = take(M_R0, n_r, n_r);
    let k = take(M_K, ext, ext);
    let b = take(M_B, n_theta, n_act);
    let l1: Vec<SymbolicMatrix> = (0..n_r).map(|c| take(M_L1 + c as u32, ext, ext)).collect();
    let r_grad_m: Vec<SymbolicMatrix> = (0..n_r * n_r).map(|p| take(M_RGRAD + p as u32, ext, 1)).collect();
    let r_hess: Vec<SymbolicMatrix> = (0..n_r * n_r).map(|p| take(M_RHESS + p as u32, ext, ext)).collect();
    let dense_small = |m: &SymbolicMatrix, ar: &mut Arena| -> Vec<ExprId> {
        let mut out = vec![ar.num(0.0); m.nrows * m.ncols];
        for c in 0..m.ncols {
            for k in m.col_ptr[c]..m.col_ptr[c + 1] {
                out[m.row_idx[k] * m.ncols + c] = m.values[k];
            }
        }
        out
    };
    let r0 = dense_small(&r0m, &mut ar);
    let kinetic_rr = dense_small(&krr, &mut ar);
    let r_grad = r_grad_m.iter().map(|m| dense_small(m, &mut ar)).collect();
    let v_y = velocity_expr(model, &mut ar);
    SymbolicBilinear {
        model: model.clone(),
        arena: ar,
        tunables: model.tunables.clone(),
        lattice,
        wings,
        body,
        mu,
        m_t,
        v_y,
        j0,
        k,
        d,
        b,
        l0,
        l1,
        r0,
        r_grad,
        r_hess,
        kinetic_cross,
        kinetic_rr,
    }
}

/// The target speed: the gait block's velocity, else a parameter named `v_y`,
/// else two body lengths per second (the paper's choice).
fn velocity_expr(model: &Model, ar: &mut Arena) -> ExprId {
    if let Some(v) = &model.gait.velocity {
        return param_expr(ar, &v.expr);
    }
    if let Some(i) = model.tunables.iter().position(|t| t.name == "v_y") {
        return ExprId(i as u32);
    }
    if let Some(p) = model.params.iter().find(|p| p.name == "v_y") {
        return ar.num(p.value);
    }
    ar.num(2.0 * model.body.size[1])
}

struct MassShape {
    span: SpanKind,
    chord: ChordKind,
    side: f64,
    d: f64,
}

struct MassContext<'a> {
    px: ExprId,
    py: ExprId,
    coeffs: &'a WingCoefficients,
    base_cols: &'a [Option<JVec>],
    omega_cols: &'a [JVec],
    free_axes: [bool; 3],
    n_tunables: usize,
}

/// The template of one mass stencil shape (MODEL.md sections 2-4).
fn mass_template(ar: &mut Arena, shape: MassShape, cx: &MassContext) -> Template {
    let zero = ar.num(0.0);
    let zv = |ar: &mut Arena, v: u8| Jet::variable(ar, zero, v);
    let num = |ar: &mut Arena, x: f64| Jet::num(ar, x);
    let (s, d) = (shape.side, shape.d);
    let z_self = zv(ar, var::Z_SELF);
    // spanwise tangent t_s = P(i+1) - P(i-1) (root point z = 0; one-sided at the tip)
    let ts_x = match shape.span {
        SpanKind::Interior | SpanKind::First => 2.0 * s * d,
        SpanKind::Tip | SpanKind::Single => s * d,
    };
    let ts_z = match shape.span {
        SpanKind::Interior => {
            let (o, i) = (zv(ar, var::Z_OUT), zv(ar, var::Z_IN));
            jet::sub(ar, &o, &i)
        }
        SpanKind::First => zv(ar, var::Z_OUT),
        SpanKind::Tip => {
            let i = zv(ar, var::Z_IN);
            jet::sub(ar, &z_self, &i)
        }
        SpanKind::Single => z_self.clone(),
    };
    let t_s: JVec = [num(ar, ts_x), num(ar, 0.0), ts_z];
    let t_c: JVec = match shape.chord {
        ChordKind::Both => {
            let (nx, pv) = (zv(ar, var::Z_NEXT), zv(ar, var::Z_PREV));
            [num(ar, 0.0), num(ar, 2.0 * d), jet::sub(ar, &nx, &pv)]
        }
        ChordKind::NextOnly => {
            let nx = zv(ar, var::Z_NEXT);
            [num(ar, 0.0), num(ar, d), jet::sub(ar, &nx, &z_self)]
        }
        ChordKind::PrevOnly => {
            let pv = zv(ar, var::Z_PREV);
            [num(ar, 0.0), num(ar, d), jet::sub(ar, &z_self, &pv)]
        }
        ChordKind::Alone => [num(ar, 0.0), num(ar, 1.0), num(ar, 0.0)],
    };
    let cr = kinematics::cross(ar, &t_s, &t_c);
    let norm2 = kinematics::dot(ar, &cr, &cr);
    let inv = jet::rsqrt(ar, &norm2);
    let sign = ar.num(s);
    let cr = kinematics::scale_vec(ar, sign, &cr);
    let normal: JVec = [jet::mul(ar, &cr[0], &inv), jet::mul(ar, &cr[1], &inv), jet::mul(ar, &cr[2], &inv)];
    // C = c_t I + (c_n - c_t) n n^T
    let dc = ar.sub(cx.coeffs.c_n, cx.coeffs.c_t);
    let damping: [[Jet; 3]; 3] = std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let nn = jet::mul(ar, &normal[r], &normal[c]);
            let mut e = jet::scale(ar, dc, &nn);
            if r == c {
                let ct = Jet::constant(cx.coeffs.c_t);
                e = jet::add(ar, &e, &ct);
            }
            e
        })
    });
    // velocity columns: z' -> e_z; angles -> E_k x (p + z e_z) - G (E_k x c); the rest shared
    let mut columns = cx.base_cols.to_vec();
    let e_z: JVec = [num(ar, 0.0), num(ar, 0.0), num(ar, 1.0)];
    columns[slot::Z] = Some(e_z);
    let pos: JVec = [Jet::constant(cx.px), Jet::constant(cx.py), z_self];
    for (k, e) in cx.omega_cols.iter().enumerate() {
        let own = kinematics::cross(ar, e, &pos);
        let com = columns[slot::ANGLE0 + k].clone().expect("angle column present when rotation is free");
        columns[slot::ANGLE0 + k] = Some(kinematics::add_vec(ar, &own, &com));
    }
    let phys = StencilPhysics { columns, damping, mass: cx.coeffs.mass, rot_inertia: None, omega_cols: Vec::new() };
    derive_template(ar, &phys, cx.free_axes, cx.n_tunables)
}
