//! How a convergence study's coefficients follow the spacing: the paper scaling, and the
//! continuum scaling that carries the coarsest level's root spring per length and
//! tangential drag per area to the finer levels (docs/convergence.md#scaling).

use serde::Serialize;
use wing_dsl::model::{ParamExpr, Quantity};

/// How a model's coefficients follow the spacing from level to level.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scaling {
    /// Every coefficient as the model file defines it at each spacing.
    #[default]
    Paper,
    /// The root stiffness and the tangential drag of each wing are the coarsest level's
    /// times `d_k / d_0` and `(d_k / d_0)^2`: the root spring per length and the tangential
    /// drag per area of the coarsest lattice, kept as the lattice refines. Everything else
    /// as the file defines it at each spacing (the paper's masses, `c_n` and interior
    /// stiffness already refine consistently).
    Continuum,
}

impl Scaling {
    /// The name used on the command line and in converge.json.
    pub fn name(self) -> &'static str {
        match self {
            Scaling::Paper => "paper",
            Scaling::Continuum => "continuum",
        }
    }
}

/// The coarsest level's root stiffness and tangential drag of each wing (by name), which
/// the continuum scaling carries to the finer levels.
#[derive(Clone, Debug)]
pub(super) struct CoarsestCoefficients {
    d0: f64,
    wings: Vec<(String, Quantity, Quantity)>,
}

impl CoarsestCoefficients {
    pub(super) fn of(model: &wing_dsl::model::Model, d0: f64) -> Self {
        let wings =
            model.wings.iter().map(|w| (w.name.clone(), w.stiffness_root.clone(), w.drag_tangential.clone())).collect();
        CoarsestCoefficients { d0, wings }
    }

    /// Sets each wing's root stiffness and `c_t` of `model` (at spacing `d`) from the coarsest level's.
    pub(super) fn apply(&self, model: &mut wing_dsl::model::Model, d: f64) {
        let ratio = d / self.d0;
        for wing in &mut model.wings {
            // every level compiles the same declarations, so every wing has its coarsest self
            if let Some((_, root, c_t)) = self.wings.iter().find(|(name, _, _)| *name == wing.name) {
                wing.stiffness_root = scaled(root, ratio);
                wing.drag_tangential = scaled(c_t, ratio * ratio);
            }
        }
    }
}

/// `factor q` (a field stays a field: the factor multiplies its expression).
fn scaled(q: &Quantity, factor: f64) -> Quantity {
    let expr = match &q.expr {
        ParamExpr::Num(v) => ParamExpr::Num(v * factor),
        e => ParamExpr::Mul(Box::new(e.clone()), Box::new(ParamExpr::Num(factor))),
    };
    Quantity { value: q.value * factor, expr }
}
