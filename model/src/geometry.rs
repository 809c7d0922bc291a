//! Geometry tables of a compiled model: masses, joints, actuators, body.
//!
//! Numbers only (tunable parameters already evaluated). The compiler builds
//! them from the lattice of docs/model.md#frames-body-and-lattice; the numeric nonlinear model
//! (`wing_runtime::nonlinear`) and every report read them.

use serde::{Deserialize, Serialize};

/// One wing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WingInfo {
    /// The wing's name in the `.wing` file.
    pub name: String,
    /// `s = +1` (right) or `-1` (left).
    pub side: f64,
    /// Lattice spacing `d`, metres.
    pub spacing: f64,
    /// Index of the wing's first mass in theta.
    pub first_mass: usize,
    /// Number of masses of the wing (they are contiguous in theta).
    pub n_masses: usize,
    /// Planform polygon in (span, chord) coordinates, metres.
    pub planform: Vec<[f64; 2]>,
    /// Name of the wing it mirrors, if declared as `mirror(..)`.
    pub mirror_of: Option<String>,
}

/// One point mass (docs/model.md#frames-body-and-lattice).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassInfo {
    /// Index of its wing in [`Geometry::wings`].
    pub wing: usize,
    /// Chordwise row index `k` within the wing, 0 for the row of smallest y.
    pub row: usize,
    /// Spanwise index `i >= 1` (distance `i * d` from the root line).
    pub span_index: usize,
    /// Nominal body-frame position `p = (s (w_b/2 + i d), y, 0)`.
    pub position: [f64; 3],
    /// Root point of its row, `(s w_b/2, y, 0)`.
    pub root_point: [f64; 3],
    /// Mass `m_i`, kg.
    pub mass: f64,
    /// Normal drag coefficient `c_n`, N s/m.
    pub c_n: f64,
    /// Tangential drag coefficient `c_t`, N s/m.
    pub c_t: f64,
    /// Inner spanwise neighbour `(i-1, k)`; `None` when `i == 1` (the root point is the neighbour).
    pub span_in: Option<usize>,
    /// Outer spanwise neighbour `(i+1, k)`; `None` at the tip.
    pub span_out: Option<usize>,
    /// Chordwise neighbour `(i, k-1)` (smaller y), if a mass.
    pub chord_prev: Option<usize>,
    /// Chordwise neighbour `(i, k+1)` (larger y), if a mass.
    pub chord_next: Option<usize>,
}

/// Kind of a joint (docs/model.md#energies-joints-and-actuators).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointKind {
    /// The spanwise root joint of a row, `a = z(1,k) / d`.
    Root,
    /// An interior spanwise joint at mass (i,k), `a = (z(i+1,k) - 2 z(i,k) + z(i-1,k)) / d`.
    Span,
    /// A chordwise joint at mass (i,k), `a = (z(i,k+1) - 2 z(i,k) + z(i,k-1)) / d`.
    Chord,
}

/// One joint: a row of `T_tau` (docs/model.md#energies-joints-and-actuators).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointInfo {
    /// Kind of joint.
    pub kind: JointKind,
    /// Index of its wing.
    pub wing: usize,
    /// The mass the joint sits at (for a root joint: the row's first mass).
    pub mass: usize,
    /// The joint angle `a = sum_j coeff_j z_j` as `(mass index, coeff)`, ascending mass index.
    pub stencil: Vec<(usize, f64)>,
    /// Stiffness `k_j`, N m/rad.
    pub stiffness: f64,
    /// Whether an actuator torque acts at this joint.
    pub actuated: bool,
}

/// The rigid body (docs/model.md#frames-body-and-lattice).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyInfo {
    /// Box extent `(w_b, l_b, h_b)`, metres.
    pub size: [f64; 3],
    /// Mass `m_b`, kg.
    pub mass: f64,
    /// Principal inertia `J_b` about body x, y, z, kg m^2.
    pub inertia: [f64; 3],
    /// Body drag `(a_bx, a_by, a_bz)`, body frame, N s/m.
    pub drag: [f64; 3],
}

/// All geometry of a model, and which body coordinates are free.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Wings in declaration order.
    pub wings: Vec<WingInfo>,
    /// Masses in theta order.
    pub masses: Vec<MassInfo>,
    /// Joints in the order of docs/model.md#energies-joints-and-actuators (rows of `T_tau`).
    pub joints: Vec<JointInfo>,
    /// The body.
    pub body: BodyInfo,
    /// Whether `phi = (yaw, roll, pitch)` are coordinates.
    pub rotation_free: bool,
    /// Free translation axes (x, y, z).
    pub free_axes: [bool; 3],
}

/// Names of the orientation angles in theta order.
pub const ANGLE_NAMES: [&str; 3] = ["yaw", "roll", "pitch"];

/// One orientation angle of the body, in theta order (after the masses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Angle {
    /// Yaw `alpha`, about the body z axis.
    Yaw,
    /// Roll `beta`, about the body y (forward) axis.
    Roll,
    /// Pitch `gamma`, about the body x axis.
    Pitch,
}

impl Angle {
    /// The three angles in theta order.
    pub const ALL: [Angle; 3] = [Angle::Yaw, Angle::Roll, Angle::Pitch];

    /// The lower-case name (as in JSON and CSV files).
    pub fn name(self) -> &'static str {
        ANGLE_NAMES[self as usize]
    }
}

impl std::fmt::Display for Angle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Geometry {
    /// The first value that has no physical meaning: a mass or body mass that is not
    /// positive, a drag coefficient or stiffness that is negative, or any of them not a
    /// finite number. The compiler checks these at the tunables' defaults; a model evaluated
    /// at other values (`--set`, Python, a sweep) is checked here.
    pub fn unphysical(&self) -> Option<String> {
        let bad = |x: f64, positive: bool| !x.is_finite() || if positive { x <= 0.0 } else { x < 0.0 };
        let wing = |w: usize| self.wings.get(w).map_or("?", |w| w.name.as_str());
        for (i, m) in self.masses.iter().enumerate() {
            for (what, x, positive) in
                [("point mass", m.mass, true), ("normal drag c_n", m.c_n, false), ("tangential drag c_t", m.c_t, false)]
            {
                if bad(x, positive) {
                    let need = if positive { "positive" } else { "zero or positive" };
                    return Some(format!(
                        "the {what} of wing `{}` is {x} at mass {i} (span index {}, row {}); it must be {need}",
                        wing(m.wing),
                        m.span_index,
                        m.row
                    ));
                }
            }
        }
        for (j, joint) in self.joints.iter().enumerate() {
            if bad(joint.stiffness, false) {
                return Some(format!(
                    "the stiffness of joint {j} of wing `{}` (at mass {}) is {}; it must be zero or positive \
                     (a negative stiffness has no rest state)",
                    wing(joint.wing),
                    joint.mass,
                    joint.stiffness
                ));
            }
        }
        if bad(self.body.mass, true) {
            return Some(format!("the body mass is {}; it must be positive", self.body.mass));
        }
        for (axis, (&j, &a)) in ["x", "y", "z"].iter().zip(self.body.inertia.iter().zip(&self.body.drag)) {
            // the inertia only enters with a free rotation
            if self.rotation_free && bad(j, true) {
                return Some(format!("the body's inertia about {axis} is {j}; it must be positive"));
            }
            if bad(a, false) {
                return Some(format!("the body's drag along {axis} is {a}; it must be zero or positive"));
            }
        }
        None
    }

    /// Number of masses `n`.
    pub fn n_masses(&self) -> usize {
        self.masses.len()
    }

    /// Number of shape/orientation coordinates: `n`, plus 3 when rotation is free.
    pub fn n_theta(&self) -> usize {
        self.masses.len() + if self.rotation_free { 3 } else { 0 }
    }

    /// The free translation axes as indices 0 (x), 1 (y), 2 (z), ascending.
    pub fn free_axis_list(&self) -> Vec<usize> {
        (0..3).filter(|&a| self.free_axes[a]).collect()
    }

    /// Index of the forward axis y among the free translation axes.
    pub fn y_index(&self) -> Option<usize> {
        self.free_axis_list().iter().position(|&a| a == 1)
    }

    /// Indices (into [`Geometry::joints`]) of the actuated joints: the entries of `u`.
    pub fn actuated_joints(&self) -> Vec<usize> {
        self.joints.iter().enumerate().filter(|(_, j)| j.actuated).map(|(i, _)| i).collect()
    }

    /// Total mass `m_t = m_b + sum m_i`.
    pub fn total_mass(&self) -> f64 {
        self.body.mass + self.masses.iter().map(|m| m.mass).sum::<f64>()
    }

    /// Index in theta of the mirror image of each mass (same row, span index and
    /// planform position on the mirrored wing), when every wing has a mirror partner
    /// with identical lattice; `None` when the model is not mirror-symmetric.
    pub fn mirror_map(&self) -> Option<Vec<usize>> {
        let mut map = vec![usize::MAX; self.masses.len()];
        for (wi, w) in self.wings.iter().enumerate() {
            let partner = self.wings.iter().enumerate().find(|(pj, p)| {
                *pj != wi
                    && (p.mirror_of.as_deref() == Some(w.name.as_str())
                        || w.mirror_of.as_deref() == Some(p.name.as_str()))
                    && p.side == -w.side
                    && p.n_masses == w.n_masses
            })?;
            let (pj, _) = partner;
            for i in 0..w.n_masses {
                let a = &self.masses[w.first_mass + i];
                let b = &self.masses[self.wings[pj].first_mass + i];
                let same =
                    a.row == b.row && a.span_index == b.span_index && (a.position[1] - b.position[1]).abs() < 1e-12;
                if !same || (a.position[0] + b.position[0]).abs() > 1e-12 {
                    return None;
                }
                map[w.first_mass + i] = self.wings[pj].first_mass + i;
            }
        }
        Some(map)
    }
}
