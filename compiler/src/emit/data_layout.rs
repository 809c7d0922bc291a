//! What goes into the constant-data file of a large model, and in which order
//! (docs/generated-code.md#data-files). Both back ends lay the file out through these
//! functions, in the same order (the geometry tables, then every array of [`super::arrays`]),
//! so the Rust module's and the C header's data files of one model are the same bytes.

use super::{ArrayKind, Block, NamedArray};
use crate::ir::SymbolicBilinear;
use wing_model::data::{DataBuilder, Section};
use wing_model::geometry::JointKind;

/// The number of constant numbers a model's generated code holds: what
/// [`super::DataLayout::Auto`] weighs against [`super::DATA_FILE_THRESHOLD`].
pub(crate) fn constant_numbers(s: &SymbolicBilinear, all: &[NamedArray]) -> usize {
    let arrays: usize = all
        .iter()
        .map(|a| match &a.kind {
            ArrayKind::Csc { col_ptr, row_idx, .. } => a.values.len() + col_ptr.len() + row_idx.len(),
            ArrayKind::Dense => a.values.len(),
        })
        .sum();
    let stencils: usize = s.lattice.joints.iter().map(|j| 2 * j.stencil.len() + 4).sum();
    arrays + 13 * s.lattice.masses.len() + stencils
}

/// Where the geometry tables sit in the data file.
pub(crate) struct TableSections {
    /// Per mass `(wing, row, span_index)`.
    pub(crate) mass_ints: Section,
    /// Per mass `(span_in, span_out, chord_prev, chord_next)`, absent ones as `NONE`.
    pub(crate) mass_links: Section,
    /// Per mass its position, then its root point (six numbers).
    pub(crate) mass_reals: Section,
    /// Per joint `(kind 0/1/2 = root/span/chord, wing, mass, first stencil entry, stencil
    /// length, actuated)`.
    pub(crate) joint_ints: Section,
    /// The mass of every stencil entry, joint by joint.
    pub(crate) stencil_mass: Section,
    /// The coefficient of every stencil entry.
    pub(crate) stencil_coeff: Section,
    /// The joint of every actuator, in input order.
    pub(crate) actuators: Section,
}

/// Appends the geometry tables (first in every data file).
pub(crate) fn table_sections(s: &SymbolicBilinear, b: &mut DataBuilder) -> TableSections {
    let masses = &s.lattice.masses;
    let ints: Vec<usize> = masses.iter().flat_map(|m| [m.wing, m.row, m.span_index]).collect();
    let links: Vec<Option<usize>> =
        masses.iter().flat_map(|m| [m.span_in, m.span_out, m.chord_prev, m.chord_next]).collect();
    let reals: Vec<f64> = masses.iter().flat_map(|m| m.position.into_iter().chain(m.root_point)).collect();
    let mut joint_ints = Vec::new();
    let (mut st_mass, mut st_coeff) = (Vec::new(), Vec::new());
    for j in &s.lattice.joints {
        let kind = match j.kind {
            JointKind::Root => 0,
            JointKind::Span => 1,
            JointKind::Chord => 2,
        };
        joint_ints.extend([kind, j.wing, j.mass, st_mass.len(), j.stencil.len(), usize::from(j.actuated)]);
        for (m, c) in &j.stencil {
            st_mass.push(*m);
            st_coeff.push(*c);
        }
    }
    let act: Vec<usize> = s.lattice.joints.iter().enumerate().filter(|(_, j)| j.actuated).map(|(i, _)| i).collect();
    TableSections {
        mass_ints: b.usizes(&ints),
        mass_links: b.options(&links),
        mass_reals: b.f64s(&reals),
        joint_ints: b.usizes(&joint_ints),
        stencil_mass: b.usizes(&st_mass),
        stencil_coeff: b.f64s(&st_coeff),
        actuators: b.usizes(&act),
    }
}

/// Where one array's constant parts sit in the data file (empty sections where it has none).
pub(crate) struct ArraySections {
    /// CSC column pointers (empty for a dense vector).
    pub(crate) col_ptr: Section,
    /// CSC row indices (empty for a dense vector).
    pub(crate) row_idx: Section,
    /// The constant entries ([`Block::base`]).
    pub(crate) base: Section,
    /// The entries the scatter table writes (empty without one).
    pub(crate) scatter_entry: Section,
    /// The shared value each of them takes.
    pub(crate) scatter_slot: Section,
}

/// Appends one array's pattern, constant entries and scatter table (`block` is its lowering).
pub(crate) fn array_sections(a: &NamedArray, block: &Block, b: &mut DataBuilder) -> ArraySections {
    let (col_ptr, row_idx) = match &a.kind {
        ArrayKind::Csc { col_ptr, row_idx, .. } => (b.usizes(col_ptr), b.usizes(row_idx)),
        ArrayKind::Dense => (b.usizes(&[]), b.usizes(&[])),
    };
    let base = b.f64s(&block.base);
    let (scatter_entry, scatter_slot) = match super::scatter(block) {
        Some(sc) => (b.usizes(&sc.entries), b.usizes(&sc.slots)),
        None => (b.usizes(&[]), b.usizes(&[])),
    };
    ArraySections { col_ptr, row_idx, base, scatter_entry, scatter_slot }
}
