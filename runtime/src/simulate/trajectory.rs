//! A period's recorded implicit solves, and how a nearby period follows them
//! (docs/simulate.md#periodic-steady-states).

/// The increments of every implicit solve of one period, in solve order (one per midpoint
/// step, two per SDIRK step): recorded on one period, they predict the solves of a nearby
/// one (a directional difference of the period map starts only a small relative step away:
/// `1e-6` in the shooting, `1e-7` and `1e-5` in the refinement's sensitivities), whose
/// Newton iterations then start far closer than any extrapolation in time gets them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Length of one increment.
    width: usize,
    /// The increments, one after another.
    increments: Vec<f64>,
}

impl Trajectory {
    /// Solves recorded.
    pub fn len(&self) -> usize {
        self.increments.len().checked_div(self.width).unwrap_or(0)
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// An empty recording of `solves` increments of length `width`.
    pub(super) fn with_capacity(width: usize, solves: usize) -> Self {
        Trajectory { width, increments: Vec::with_capacity(solves.saturating_mul(width)) }
    }

    /// Appends the next solve's increment (of the recording's width).
    pub(super) fn push(&mut self, increment: &[f64]) {
        debug_assert_eq!(increment.len(), self.width);
        self.increments.extend_from_slice(increment);
    }

    /// The increment of solve `i`, when recorded with this width.
    pub(super) fn increment(&self, i: usize, width: usize) -> Option<&[f64]> {
        (width == self.width).then(|| self.increments.get(i * width..(i + 1) * width)).flatten()
    }
}

/// How a period's solves are predicted and whether they are kept.
#[derive(Clone, Copy, Default)]
pub(super) struct Guide<'g> {
    /// A nearby period's increments, the predictor of this one's solves.
    pub follow: Option<&'g Trajectory>,
    /// Keep this period's increments.
    pub record: bool,
}
