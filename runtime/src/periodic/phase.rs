//! The phase condition of the shooting (docs/simulate.md#periodic-steady-states): the
//! neutral (or nearly neutral) body angles of a free body are held at their start values,
//! so that Newton does not drift along the family of rotated periodic states.

use super::krylov::norm;
use crate::bilinear::BilinearModel;
use crate::simulate::ModelKind;

/// The coordinates held fixed by the phase condition: the body angles of a free body. A
/// constant rotation is an exact symmetry of the nonlinear equations (no gravity, drag in
/// the body frame), so yaw, roll and pitch are held there; in (7) and (10) yaw and roll are
/// nearly neutral (multiplier about 1.01) and held, pitch is not.
pub(crate) fn neutral_coordinates(kind: ModelKind, model: &BilinearModel) -> Vec<usize> {
    let g = &model.parts.geometry;
    let n = g.n_masses();
    match (g.rotation_free, kind) {
        // theta = (masses, yaw, roll, pitch)
        (false, _) => Vec::new(),
        (true, ModelKind::Nonlinear) => vec![n, n + 1, n + 2],
        (true, _) => vec![n, n + 1],
    }
}

/// `d` with the pinned coordinates set to zero.
pub(crate) fn pin(d: &[f64], pinned: &[usize]) -> Vec<f64> {
    let mut out = d.to_vec();
    for &i in pinned {
        if let Some(v) = out.get_mut(i) {
            *v = 0.0;
        }
    }
    out
}

/// What the phase condition holds at `t = 0`: whole coordinates (the body angles of the full
/// coordinates), or directions of the state (the angles' basis rows on reduced coordinates).
pub(super) enum Held {
    /// These state coordinates.
    Coordinates(Vec<usize>),
    /// These orthonormal state directions.
    Directions(Vec<Vec<f64>>),
}

impl Held {
    /// Orthonormal directions spanning `rows` (Gram-Schmidt; dependent or zero rows dropped).
    pub(super) fn directions(rows: &[Vec<f64>]) -> Held {
        let mut out: Vec<Vec<f64>> = Vec::new();
        for row in rows {
            let mut d = row.clone();
            for q in &out {
                let c: f64 = q.iter().zip(&d).map(|(a, b)| a * b).sum();
                d.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
            }
            let (n, n0) = (norm(&d), norm(row));
            if n0 > 0.0 && n > HELD_INDEPENDENCE * n0 {
                out.push(d.into_iter().map(|x| x / n).collect());
            }
        }
        Held::Directions(out)
    }

    /// `d` without its held part.
    pub(super) fn apply(&self, d: &[f64]) -> Vec<f64> {
        match self {
            Held::Coordinates(pinned) => pin(d, pinned),
            Held::Directions(qs) => {
                let mut out = d.to_vec();
                for q in qs {
                    let c: f64 = q.iter().zip(&out).map(|(a, b)| a * b).sum();
                    out.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                }
                out
            }
        }
    }
}

/// A held row whose part independent of the earlier ones is below this fraction of its norm
/// adds no direction.
const HELD_INDEPENDENCE: f64 = 1e-8;
