//! The contributions: the body stencil, one template per mass stencil shape
//! instantiated at every mass, and the joints (stiffness and actuators, exactly
//! linear in `z`).

use super::assemble::{place, Accumulator, Dims, Placement, Val, M_B, M_K};
use super::frame::Frame;
use super::template::Template;
use super::template::{derive_template, mass_template, ChordKind, MassContext, MassShape, SpanKind, StencilPhysics};
use crate::ir::WingCoefficients;
use crate::lattice::Lattice;
use crate::symbolic::jet::Jet;
use crate::symbolic::{Arena, ExprId};
use rustc_hash::FxHashMap as HashMap;
use wing_dsl::model::Model;

/// What the stencil sections read.
pub(super) struct Stencils<'a> {
    /// The checked model.
    pub(super) model: &'a Model,
    /// Its lattice.
    pub(super) lattice: &'a Lattice,
    /// The shared part of the derivation.
    pub(super) frame: &'a Frame,
    /// Sizes and index maps.
    pub(super) dims: &'a Dims,
    /// The position symbols of a mass template.
    pub(super) px: ExprId,
    /// See `px`.
    pub(super) py: ExprId,
}

impl Stencils<'_> {
    /// The symbolic inputs of a tape: every tunable, then `px`, `py`.
    fn symbolic_inputs(&self) -> Vec<ExprId> {
        let mut inputs: Vec<ExprId> = (0..self.dims.n_tun).map(|k| ExprId(k as u32)).collect();
        inputs.extend([self.px, self.py]);
        inputs
    }

    /// The body: one stencil with diagonal drag and rotational inertia.
    pub(super) fn body(&self, ar: &mut Arena, acc: &mut Accumulator) {
        let body = &self.frame.body;
        let nil = Jet::num(ar, 0.0);
        let mut damping: [[Jet; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| nil.clone()));
        for (k, &drag) in body.drag.iter().enumerate() {
            damping[k][k] = Jet::constant(drag);
        }
        let phys = StencilPhysics {
            columns: self.frame.base_cols.clone(),
            damping,
            mass: body.mass,
            rot_inertia: Some(body.inertia),
            omega_cols: self.frame.omega_cols.clone(),
        };
        let tpl = derive_template(ar, &phys, self.dims.n_tun);
        // the body template has no px/py; evaluate symbolically always (one stencil)
        place_symbolic(ar, acc, &tpl, &self.symbolic_inputs(), &Placement::body(self.dims), self.dims);
    }

    /// The masses: one template per (wing, span kind, chord kind), evaluated per mass
    /// (numerically when it does not depend on a tunable). A uniform wing's template has its
    /// coefficients built in; a wing whose properties vary takes them as three more inputs.
    pub(super) fn masses(&self, ar: &mut Arena, acc: &mut Accumulator) {
        let n_tun = self.dims.n_tun;
        let mut sym_inputs = self.symbolic_inputs();
        let coeff_symbols = self.coefficient_symbols(ar);
        if let Some(c) = &coeff_symbols {
            sym_inputs.extend([c.mass, c.c_n, c.c_t]);
        }
        let mut templates: HashMap<(usize, SpanKind, ChordKind), Template> = HashMap::default();
        let mut scratch = Vec::new();
        let mut outv = Vec::new();
        let mut inputs: Vec<f64> = self.model.tunables.iter().map(|t| t.default).collect();
        inputs.resize(sym_inputs.len(), 0.0);
        for (i, m) in self.lattice.masses.iter().enumerate() {
            let (span, chord) = (SpanKind::of(m), ChordKind::of(m));
            let key = (m.wing, span, chord);
            let own = (!self.frame.uniform[m.wing]).then(|| self.frame.points.masses[i]);
            if let std::collections::hash_map::Entry::Vacant(entry) = templates.entry(key) {
                let coeffs = match &coeff_symbols {
                    Some(c) if own.is_some() => c,
                    _ => &self.frame.wings[m.wing],
                };
                entry.insert(self.mass_template(ar, m.wing, span, chord, coeffs));
            }
            let tpl = &templates[&key];
            let placement = Placement::mass(self.dims, i, m);
            let own_nums = own.map(|c| c.map(|e| ar.as_num(e)));
            let numeric = !tpl.symbolic && own_nums.is_none_or(|c| c.iter().all(Option::is_some));
            if numeric {
                inputs[n_tun] = m.position[0];
                inputs[n_tun + 1] = m.position[1];
                if let Some(c) = own_nums {
                    for (k, x) in c.into_iter().enumerate() {
                        inputs[n_tun + 2 + k] = x.unwrap_or(f64::NAN);
                    }
                }
                tpl.tape.eval_f64(&inputs, &mut scratch, &mut outv);
                for (t, &v) in tpl.targets.iter().zip(outv.iter()) {
                    place(acc, *t, &placement, self.dims, Val::Num(v));
                }
            } else {
                let mut here = sym_inputs.clone();
                here[n_tun] = ar.num(m.position[0]);
                here[n_tun + 1] = ar.num(m.position[1]);
                if let Some(c) = own {
                    here[n_tun + 2..n_tun + 5].copy_from_slice(&c);
                }
                place_symbolic(ar, acc, tpl, &here, &placement, self.dims);
            }
        }
    }

    /// Symbols standing for a mass's own `m, c_n, c_t` in the templates of wings whose
    /// properties vary (created only then, so uniform models derive exactly as before).
    fn coefficient_symbols(&self, ar: &mut Arena) -> Option<WingCoefficients> {
        if self.frame.uniform.iter().all(|&u| u) {
            return None;
        }
        let (mass, c_n, c_t) = (ar.symbol("m_i"), ar.symbol("c_n"), ar.symbol("c_t"));
        let nan = ar.num(f64::NAN);
        Some(WingCoefficients { mass, c_n, c_t, k_span: nan, k_chord: nan })
    }

    fn mass_template(
        &self,
        ar: &mut Arena,
        wing: usize,
        span: SpanKind,
        chord: ChordKind,
        coeffs: &WingCoefficients,
    ) -> Template {
        let w = &self.model.wings[wing];
        mass_template(
            ar,
            MassShape { span, chord, side: w.side.sign(), d: w.spacing },
            &MassContext {
                px: self.px,
                py: self.py,
                coeffs,
                base_cols: &self.frame.base_cols,
                omega_cols: &self.frame.omega_cols,
                n_tunables: self.dims.n_tun,
            },
        )
    }
}

/// Evaluates a template symbolically and places every value.
fn place_symbolic(
    ar: &mut Arena,
    acc: &mut Accumulator,
    tpl: &Template,
    inputs: &[ExprId],
    placement: &Placement,
    dims: &Dims,
) {
    let vals = tpl.tape.eval_symbolic(ar, inputs);
    for (t, v) in tpl.targets.iter().zip(vals) {
        place(acc, *t, placement, dims, Val::of(ar, v));
    }
}

/// Stiffness `K` (`k_j a^T a` per joint) and the actuator map `B` (one column per
/// actuated joint, in joint order); returns the number of actuators.
pub(super) fn joints(ar: &mut Arena, acc: &mut Accumulator, lattice: &Lattice, stiffness: &[ExprId]) -> usize {
    let mut n_act = 0;
    for (j, &k) in lattice.joints.iter().zip(stiffness) {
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
    n_act
}
