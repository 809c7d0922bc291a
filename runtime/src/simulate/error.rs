//! Why a simulation failed, with a cause that fits the model that failed.

use super::ModelKind;

/// Why a simulation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// Bad drive or options.
    Invalid(String),
    /// The forward axis y is fixed (the reduced model needs it).
    ForwardAxisFixed,
    /// A factorization failed.
    Linear(String),
    /// The solution left the range of finite numbers at time `t`.
    Unstable {
        /// The equations that diverged.
        model: ModelKind,
        /// Simulation time of the failing step.
        t: f64,
    },
    /// The Newton iteration did not converge at time `t`.
    NoConvergence {
        /// The equations being integrated.
        model: ModelKind,
        /// Simulation time of the failing step.
        t: f64,
        /// Iterations made.
        iterations: usize,
    },
}

impl SimError {
    /// The model the failure belongs to, when it happened while integrating.
    pub fn model(&self) -> Option<ModelKind> {
        match self {
            SimError::Unstable { model, .. } | SimError::NoConvergence { model, .. } => Some(*model),
            _ => None,
        }
    }
}

/// The likely cause of a divergence of `model`, and what to try.
fn divergence_cause(model: ModelKind) -> &'static str {
    match model {
        ModelKind::Reduced => {
            "the reduced model's forward drag a_y + theta^T Q_y theta is a second-order expansion and \
             can turn negative at large amplitudes; try a smaller amplitude"
        }
        ModelKind::Bilinear => {
            "the bilinear model's Q(theta) is a truncated Taylor polynomial and can lose positivity \
             at large amplitudes; try a smaller amplitude"
        }
        ModelKind::Nonlinear => {
            "the amplitude is too large for the time step, or the motion left the range where the \
             lattice model is valid (deflections comparable to the spacing, large body rotations); \
             try a smaller amplitude or more steps per period"
        }
    }
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Invalid(s) => write!(f, "invalid simulation input: {s}"),
            SimError::ForwardAxisFixed => {
                write!(f, "the forward axis y is fixed; the reduced model (10) needs it free")
            }
            SimError::Linear(s) => write!(f, "linear algebra failure: {s}"),
            SimError::Unstable { model, t } => {
                write!(f, "the {model} simulation grew without bound at t = {t:.6} s ({})", divergence_cause(*model))
            }
            SimError::NoConvergence { model, t, iterations } => write!(
                f,
                "the implicit step of the {model} simulation did not converge at t = {t:.6} s after \
                 {iterations} iterations (try more steps per period or a smaller amplitude)"
            ),
        }
    }
}

impl std::error::Error for SimError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_model_gets_its_own_cause() {
        let msg = |model| SimError::Unstable { model, t: 0.5 }.to_string();
        let nonlinear = msg(ModelKind::Nonlinear);
        assert!(!nonlinear.contains("Q(theta)"), "{nonlinear}");
        assert!(nonlinear.contains("nonlinear") && nonlinear.contains("amplitude"), "{nonlinear}");
        assert!(msg(ModelKind::Bilinear).contains("Q(theta)"));
        let reduced = msg(ModelKind::Reduced);
        assert!(reduced.contains("Q_y") && !reduced.contains("Q(theta)"), "{reduced}");
        let stalled = SimError::NoConvergence { model: ModelKind::Nonlinear, t: 1.0, iterations: 30 };
        assert_eq!(stalled.model(), Some(ModelKind::Nonlinear));
        assert!(stalled.to_string().contains("nonlinear"));
    }
}
