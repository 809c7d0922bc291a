//! The observed order, the Richardson estimate and the verdict of a convergence study
//! (docs/convergence.md): which sequences are in their asymptotic range, and what the
//! coarsest level's moves say.

use super::{Estimate, Level, CONVERGE_MODES};

/// The lowest observed order given an estimate. Below it the differences barely shrink and
/// the extrapolation `(Q_2 - Q_1) / (2^p - 1)` grows without bound (at `p = 0.1` it is
/// fourteen times the last step): the levels are not in the asymptotic range.
pub const MIN_ORDER: f64 = 0.5;

/// Observed order and Richardson estimate of `values` (coarsest first) from the last three;
/// none where the differences do not shrink at order [`MIN_ORDER`] or more, or where the
/// estimate would have the other sign than the finest value.
pub fn richardson(values: &[Option<f64>]) -> (Option<f64>, Option<f64>) {
    let n = values.len();
    if n < 3 {
        return (None, None);
    }
    let (Some(q0), Some(q1), Some(q2)) = (values[n - 3], values[n - 2], values[n - 1]) else {
        return (None, None);
    };
    let ratio = (q1 - q0) / (q2 - q1);
    if !(ratio.is_finite() && ratio >= 2f64.powf(MIN_ORDER)) {
        // not converging monotonically at a usable order: no asymptotic estimate
        return (None, None);
    }
    let p = ratio.log2();
    let limit = q2 + (q2 - q1) / (2f64.powf(p) - 1.0);
    if q2 != 0.0 && limit.signum() != q2.signum() {
        return (None, None);
    }
    (Some(p), Some(limit))
}

/// The estimates of every quantity over `levels`.
pub(super) fn estimates(levels: &[Level]) -> Vec<Estimate> {
    let mut out = Vec::new();
    let mut push_as = |quantity: String, values: Vec<Option<f64>>, extrapolate: bool| {
        let (order, limit) = if extrapolate { richardson(&values) } else { (None, None) };
        let first = values.first().copied().flatten();
        let reference = limit.or_else(|| values.last().copied().flatten());
        let change_from_coarsest = match (first, reference) {
            (Some(a), Some(b)) if b != 0.0 => Some((b - a) / b.abs()),
            _ => None,
        };
        out.push(Estimate { quantity, values, order, limit, change_from_coarsest });
    };
    for i in 0..CONVERGE_MODES {
        push_as(format!("mode {} w [rad/s]", i + 1), levels.iter().map(|l| l.modes.get(i).copied()).collect(), true);
    }
    if let Some(first) = levels.first() {
        for (j, g) in first.gamma.iter().enumerate() {
            push_as(
                format!("gamma(w = {}) [N^2 m^2]", g.omega),
                levels.iter().map(|l| l.gamma.get(j).and_then(|x| x.gamma)).collect(),
                true,
            );
        }
        if levels.iter().any(|l| l.optimum.is_some()) {
            let w: Vec<Option<f64>> = levels.iter().map(|l| l.optimum.as_ref().map(|o| o.omega)).collect();
            let g: Vec<Option<f64>> = levels.iter().map(|l| l.optimum.as_ref().map(|o| o.gamma)).collect();
            // an optimum at a range end follows the range: its sequence is not extrapolated
            let at_end = levels.iter().any(|l| l.optimum.as_ref().is_some_and(|o| o.at_boundary));
            push_as("optimum w* [rad/s]".into(), w, !at_end);
            push_as("optimum gamma* [N^2 m^2]".into(), g, !at_end);
        }
        for (j, w) in first.basic_waves.iter().enumerate() {
            push_as(
                format!("basic gait waves, {} {}", w.wing, w.station),
                levels.iter().map(|l| l.basic_waves.get(j).map(|x| x.waves)).collect(),
                true,
            );
        }
    }
    out
}

/// The verdict on the coarsest level: the largest relative change among the quantities. A
/// quantity that exists on some levels only (a frequency infeasible on some lattices) makes
/// the coarsest level not converged; one level measures nothing.
pub(super) fn statement(estimates: &[Estimate], levels: &[Level]) -> String {
    if levels.len() < 2 {
        return "A single level measures no convergence: give --levels 2 or more (3 or more for observed \
                orders)."
            .into();
    }
    let (first, last) = (levels.first().map_or(0, |l| l.masses), levels.last().map_or(0, |l| l.masses));
    let partial: Vec<&str> = estimates
        .iter()
        .filter(|e| e.values.iter().any(Option::is_some) && e.values.iter().any(Option::is_none))
        .map(|e| e.quantity.as_str())
        .collect();
    if !partial.is_empty() {
        return format!(
            "The coarsest level ({first} masses) is not converged: {} exist(s) on some levels only \
             (levels of {first} to {last} masses).",
            partial.join(", ")
        );
    }
    let worst = estimates
        .iter()
        .filter_map(|e| e.change_from_coarsest.map(|c| (c.abs(), e)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let Some((change, e)) = worst else {
        return "no quantity exists on every level".into();
    };
    let against = if e.limit.is_some() { "its Richardson estimate" } else { "the finest level" };
    let verdict = if change <= 0.01 { "converged to within 1 %" } else { "not converged to within 1 %" };
    format!(
        "The coarsest level ({first} masses) is {verdict}: its largest move is {:.2} % ({}, to {against}; \
         levels of {first} to {last} masses).",
        100.0 * change,
        e.quantity
    )
}

#[cfg(test)]
mod tests {
    use super::super::Optimum;
    use super::*;

    #[test]
    fn richardson_recovers_a_second_order_sequence() {
        // Q(d) = 3 + 0.5 d^2 at d = 1, 1/2, 1/4
        let q: Vec<Option<f64>> = [1.0, 0.5, 0.25].iter().map(|d: &f64| Some(3.0 + 0.5 * d * d)).collect();
        let (p, lim) = richardson(&q);
        assert!((p.expect("order") - 2.0).abs() < 1e-12);
        assert!((lim.expect("limit") - 3.0).abs() < 1e-12);
        // oscillating differences: no estimate
        assert_eq!(richardson(&[Some(1.0), Some(2.0), Some(1.5)]), (None, None));
        assert_eq!(richardson(&[Some(1.0), Some(2.0)]), (None, None));
        assert_eq!(richardson(&[Some(1.0), None, Some(2.0)]), (None, None));
        // differences that barely shrink (p = 0.1): the extrapolation would be fourteen
        // last steps away, so there is none
        let slow: Vec<Option<f64>> = [0.0, 1.0, 1.0 + 2f64.powf(-0.1)].iter().map(|&x| Some(x)).collect();
        assert_eq!(richardson(&slow), (None, None));
        // at the lowest order accepted, an estimate
        let half: Vec<Option<f64>> = [0.0, 1.0, 1.0 + 2f64.powf(-0.5)].iter().map(|&x| Some(x)).collect();
        assert!((richardson(&half).0.expect("order") - 0.5).abs() < 1e-12);
        // p = 1 would put the limit at -2, of the other sign than every level: no estimate
        assert_eq!(richardson(&[Some(10.0), Some(4.0), Some(1.0)]), (None, None));
    }

    fn level(masses: usize, mode: Option<f64>, optimum: Option<Optimum>) -> Level {
        Level {
            k: 0,
            d: 0.01,
            masses,
            modes: mode.into_iter().collect(),
            gamma: Vec::new(),
            optimum,
            basic_waves: Vec::new(),
            wall_s: 0.0,
        }
    }

    #[test]
    fn the_verdict_needs_two_levels_and_every_quantity_on_every_level() {
        let one = [level(9, Some(4.0), None)];
        assert!(statement(&estimates(&one), &one).contains("single level measures no convergence"));
        let gap = [level(9, Some(4.0), None), level(36, None, None), level(144, Some(4.0), None)];
        let said = statement(&estimates(&gap), &gap);
        assert!(said.contains("not converged") && said.contains("mode 1"), "{said}");
        let same = [level(9, Some(4.0), None), level(36, Some(4.0), None)];
        assert!(statement(&estimates(&same), &same).contains("converged to within 1 %"));
    }

    #[test]
    fn an_optimum_at_the_range_end_is_not_extrapolated() {
        let at = |omega: f64, at_boundary: bool| Some(Optimum { omega, gamma: 1.0 / omega, at_boundary });
        let ws = [40.0, 44.0, 46.0];
        let interior: Vec<Level> = ws.iter().map(|&w| level(9, Some(4.0), at(w, false))).collect();
        let e = estimates(&interior);
        let w = e.iter().find(|e| e.quantity.starts_with("optimum w*")).expect("w*");
        assert!(w.limit.is_some(), "{w:?}");
        let mut ended = interior.clone();
        ended[0].optimum = at(50.0, true);
        let e = estimates(&ended);
        let w = e.iter().find(|e| e.quantity.starts_with("optimum w*")).expect("w*");
        assert_eq!((w.order, w.limit), (None, None), "{w:?}");
    }
}
