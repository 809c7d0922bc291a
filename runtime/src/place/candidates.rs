//! The candidate joints of a placement, grouped for selection (one joint each, or mirror
//! pairs), and a model whose actuators are another set of joints.

use crate::gait::GaitError;
use crate::geometry::{Geometry, JointKind};
use crate::sparse::Csc;
use crate::BilinearModel;
use std::collections::HashMap;

/// The joints a placement may actuate and how they are chosen: a group is added or removed
/// as a whole (one joint, or a joint and its mirror image).
#[derive(Clone, Debug, PartialEq)]
pub struct Candidates {
    /// Joint indices (into `Geometry::joints`, the rows of `T_tau`), ascending.
    pub joints: Vec<usize>,
    /// Groups as positions into `joints`.
    pub groups: Vec<Vec<usize>>,
}

impl Candidates {
    /// The candidates `joints` of `geometry`, each its own group, or with `symmetric` grouped
    /// by mirror pairs (every candidate's mirror image must be a candidate too).
    pub fn new(geometry: &Geometry, mut joints: Vec<usize>, symmetric: bool) -> Result<Candidates, GaitError> {
        joints.sort_unstable();
        joints.dedup();
        if joints.is_empty() {
            return Err(GaitError::InvalidArgument("the candidate selection picks no joint".into()));
        }
        if let Some(&j) = joints.iter().find(|&&j| j >= geometry.joints.len()) {
            return Err(GaitError::InvalidArgument(format!(
                "joint {j} does not exist (the model has {} joints)",
                geometry.joints.len()
            )));
        }
        if !symmetric {
            let groups = (0..joints.len()).map(|i| vec![i]).collect();
            return Ok(Candidates { joints, groups });
        }
        let mirror = joint_mirror(geometry)?;
        let pos: HashMap<usize, usize> = joints.iter().enumerate().map(|(i, &j)| (j, i)).collect();
        let mut groups = Vec::new();
        for (i, &j) in joints.iter().enumerate() {
            let m = mirror[j];
            let Some(&pm) = pos.get(&m) else {
                return Err(GaitError::InvalidArgument(format!(
                    "candidate joint {j} has a mirror image, joint {m}, that is not a candidate \
                     (with mirror pairs both must be)"
                )));
            };
            if pm == i {
                groups.push(vec![i]);
            } else if i < pm {
                groups.push(vec![i, pm]);
            }
        }
        Ok(Candidates { joints, groups })
    }

    /// Number of candidate joints.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether there is no candidate (never, for a constructed set).
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The joint indices of a list of candidate positions, ascending.
    pub fn joints_of(&self, positions: &[usize]) -> Vec<usize> {
        let mut out: Vec<usize> = positions.iter().map(|&p| self.joints[p]).collect();
        out.sort_unstable();
        out
    }
}

/// The mirror image of every joint (same kind at the mirror mass), or why the model has none.
pub fn joint_mirror(geometry: &Geometry) -> Result<Vec<usize>, GaitError> {
    let masses = geometry
        .mirror_map()
        .ok_or_else(|| GaitError::NotMirrorSymmetric("no wing has a mirror partner with the same lattice".into()))?;
    let key = |kind: JointKind, mass: usize| (kind as u8, mass);
    let by_key: HashMap<(u8, usize), usize> =
        geometry.joints.iter().enumerate().map(|(j, joint)| (key(joint.kind, joint.mass), j)).collect();
    geometry
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            by_key
                .get(&key(joint.kind, masses[joint.mass]))
                .copied()
                .ok_or_else(|| GaitError::NotMirrorSymmetric(format!("joint {j} has no mirror joint")))
        })
        .collect()
}

/// The column of `B` an actuator at joint `j` adds: the joint's row of `T_tau`, over theta.
pub fn joint_column(geometry: &Geometry, j: usize) -> &[(usize, f64)] {
    &geometry.joints[j].stencil
}

/// `model` with its actuators at `joints` instead (in joint order): `B = [T_a^T; 0]` rebuilt,
/// the geometry's flags set, no torque limits (they belong to the original actuator sets).
pub fn with_actuators(model: &BilinearModel, joints: &[usize]) -> Result<BilinearModel, GaitError> {
    let mut sorted = joints.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let g = &model.parts.geometry;
    if let Some(&j) = sorted.iter().find(|&&j| j >= g.joints.len()) {
        return Err(GaitError::InvalidArgument(format!("joint {j} does not exist")));
    }
    if sorted.is_empty() {
        return Err(GaitError::NoActuators);
    }
    let mut out = model.clone();
    let triplets: Vec<(usize, usize, f64)> =
        sorted.iter().enumerate().flat_map(|(c, &j)| joint_column(g, j).iter().map(move |&(r, v)| (r, c, v))).collect();
    out.parts.b = Csc::from_triplets(g.n_theta(), sorted.len(), &triplets);
    for (j, joint) in out.parts.geometry.joints.iter_mut().enumerate() {
        joint.actuated = sorted.binary_search(&j).is_ok();
    }
    out.torque_limits = Vec::new();
    Ok(out)
}
