//! The surrogate that locates the minima of `gamma(w)` for the fast search
//! ([`super::search::SearchStrategy::Surrogate`]): a coarse log grid, then adaptive sampling
//! guided by local cubic interpolants of `ln gamma` in `ln w`, until every interval that could
//! hold a competitive minimum is resolved. The surrogate only says *where* to look: every
//! minimum the search reports as refined, and so the optimum, comes from exact Theorem-1
//! evaluations (docs/scale.md#the-surrogate-search).
//!
//! The error of the cubic through the four samples nearest an interval is estimated from
//! the fourth divided difference of the five nearest samples (the leading term of the
//! interpolation error), and bounded by the spread of those samples, so that a kink (a
//! branch's top eigenvalue changing, which makes a cusp maximum of `gamma`) does not draw
//! samples without end. An interval is sampled (bisected) when its estimated error exceeds
//! the tolerance and its lower bound (the cubic's minimum less the error) could come within
//! the margin of the best sampled cost; intervals far above it are never resolved.
//!
//! An interval between a feasible and an infeasible sample is split down to a 96-point
//! grid's spacing, so the edges of infeasible bands are found as finely as the grid search
//! finds them. Blind spot, shared with any sampled search: a dip narrower than the sample
//! spacing and deeper than the variation of its five nearest samples is not seen.

use serde::{Deserialize, Serialize};

/// Settings of the surrogate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurrogateOptions {
    /// Points of the first, coarse log grid.
    pub coarse: usize,
    /// Tolerance of the surrogate in `ln gamma` (so a relative error of the cost).
    pub tol: f64,
    /// Minima whose lower bound is within this fraction of the best sampled cost are
    /// refined with exact evaluations; the others are reported as estimates.
    pub margin: f64,
    /// At most this many frequencies are sampled in all (the coarse grid included).
    pub max_samples: usize,
}

/// Coarse grid points of the surrogate search by default.
pub const DEFAULT_COARSE: usize = 24;

impl Default for SurrogateOptions {
    /// 24 coarse points, a tolerance of 1e-3, a margin of 25 %, at most 192 samples.
    fn default() -> Self {
        SurrogateOptions { coarse: DEFAULT_COARSE, tol: 1e-3, margin: 0.25, max_samples: 192 }
    }
}

impl SurrogateOptions {
    /// A message for settings the surrogate cannot work with.
    pub fn validate(&self) -> Result<(), String> {
        if self.coarse < 5 {
            return Err(format!("the surrogate's coarse grid needs at least 5 points, got {}", self.coarse));
        }
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return Err(format!("the surrogate's tolerance must lie in (0, 1), got {}", self.tol));
        }
        if !(self.margin >= 0.0 && self.margin.is_finite()) {
            return Err(format!("the surrogate's margin must be finite and >= 0, got {}", self.margin));
        }
        if self.max_samples < self.coarse {
            return Err(format!(
                "the surrogate's sample budget ({}) is below its coarse grid ({})",
                self.max_samples, self.coarse
            ));
        }
        Ok(())
    }
}

/// A sampled local minimum of one branch: sample `index` is not above its neighbours.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// The branch (index into the evaluated branches).
    pub branch: usize,
    /// The sample (index into [`Located::x`]).
    pub index: usize,
    /// Lower bound of `ln gamma` on the bracket around the sample (its neighbours).
    pub lower: f64,
    /// Whether the minimum may come within the margin of the best: refine it exactly.
    pub competitive: bool,
}

/// What the surrogate found.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// Sampled `ln w`, ascending.
    pub x: Vec<f64>,
    /// Per branch, `gamma` at each sample (`+inf` where infeasible).
    pub gamma: Vec<Vec<f64>>,
    /// Sampled minima of every branch.
    pub candidates: Vec<Candidate>,
    /// Rounds of adaptive sampling after the coarse grid.
    pub rounds: usize,
    /// Whether the sample budget stopped the sampling before every interval was resolved.
    pub capped: bool,
}

/// Evaluates a batch of `ln w`: per point, the cost of every branch (`+inf` infeasible).
pub type BatchEval<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<Vec<f64>>, E> + 'a;

/// Samples `ln w` in `[a, b]` until the minima are located. `eval` returns, for a batch of
/// `ln w`, the cost of every branch at each (`+inf` where infeasible); it is called once per
/// round. `branches` is the number of values per point.
pub fn locate<E>(
    a: f64,
    b: f64,
    branches: usize,
    o: &SurrogateOptions,
    eval: &mut BatchEval<'_, E>,
) -> Result<Located, E> {
    let mut x: Vec<f64> = (0..o.coarse)
        .map(|i| if i + 1 == o.coarse { b } else { a + (b - a) * i as f64 / (o.coarse - 1) as f64 })
        .collect();
    let first = eval(&x)?;
    // ln gamma per branch per sample
    let mut y: Vec<Vec<f64>> = (0..branches).map(|k| first.iter().map(|v| ln(v[k])).collect()).collect();
    // intervals narrower than this are not split (far below any frequency resolution asked for)
    let min_width = (b - a) * 1e-6;
    // an interval between a feasible and an infeasible sample is split down to this width (a
    // 96-point grid's spacing), so that the edges of infeasible bands are resolved as finely
    // as the grid search resolves them
    let edge_width = (b - a) / 95.0;
    let threshold_of = |y: &[Vec<f64>]| best(y) + o.margin.ln_1p();
    let mut rounds = 0;
    let mut capped = false;
    loop {
        let threshold = threshold_of(&y);
        // (lower bound, midpoint) of every interval to split
        let mut split: Vec<(f64, f64)> = Vec::new();
        for i in 0..x.len() - 1 {
            if x[i + 1] - x[i] <= min_width {
                continue;
            }
            let worst = (0..branches)
                .filter_map(|k| interval_bound(&x, &y[k], i))
                .filter(|&(err, lower)| err > o.tol && lower <= threshold)
                .map(|(_, lower)| lower)
                .reduce(f64::min);
            let edge =
                x[i + 1] - x[i] > edge_width && (0..branches).any(|k| y[k][i].is_finite() != y[k][i + 1].is_finite());
            if let Some(lower) = worst {
                split.push((lower, 0.5 * (x[i] + x[i + 1])));
            } else if edge {
                // after the resolved intervals when the budget is short
                split.push((f64::INFINITY, 0.5 * (x[i] + x[i + 1])));
            }
        }
        if split.is_empty() {
            break;
        }
        let room = o.max_samples.saturating_sub(x.len());
        if room == 0 {
            capped = true;
            break;
        }
        if split.len() > room {
            // the most promising intervals first
            split.sort_by(|p, q| p.0.total_cmp(&q.0));
            split.truncate(room);
            capped = true;
        }
        let new: Vec<f64> = split.iter().map(|s| s.1).collect();
        let values = eval(&new)?;
        for (xn, v) in new.iter().zip(&values) {
            let at = x.partition_point(|&xi| xi < *xn);
            x.insert(at, *xn);
            for (k, yk) in y.iter_mut().enumerate() {
                yk.insert(at, ln(v[k]));
            }
        }
        rounds += 1;
        if capped {
            break;
        }
    }
    let threshold = threshold_of(&y);
    let n = x.len();
    let mut candidates = Vec::new();
    for (k, yk) in y.iter().enumerate() {
        for i in 0..n {
            let is_min = yk[i].is_finite() && (i == 0 || yk[i] < yk[i - 1]) && (i + 1 == n || yk[i] <= yk[i + 1]);
            if !is_min {
                continue;
            }
            let lower = [i.checked_sub(1), (i + 1 < n).then_some(i)]
                .into_iter()
                .flatten()
                .filter_map(|j| interval_bound(&x, yk, j).map(|(err, lower)| lower.min(yk[i] - err)))
                .fold(yk[i], f64::min);
            candidates.push(Candidate { branch: k, index: i, lower, competitive: lower <= threshold });
        }
    }
    let gamma = y.iter().map(|yk| yk.iter().map(|v| v.exp()).collect()).collect();
    Ok(Located { x, gamma, candidates, rounds, capped })
}

/// `ln g`, `+inf` for an infeasible (infinite, zero or NaN) cost.
fn ln(g: f64) -> f64 {
    if g.is_finite() && g > 0.0 {
        g.ln()
    } else {
        f64::INFINITY
    }
}

/// The least finite value over every branch.
fn best(y: &[Vec<f64>]) -> f64 {
    y.iter().flatten().copied().filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min)
}

/// `(estimated error, lower bound)` of the surrogate of `y` on the interval
/// `[x[i], x[i + 1]]`: the cubic through the four nearest samples of the same feasible run,
/// its error from the fourth divided difference of the five nearest. `None` when an end of
/// the interval is infeasible; an infinite error when the run has fewer than five samples.
fn interval_bound(x: &[f64], y: &[f64], i: usize) -> Option<(f64, f64)> {
    if !(y[i].is_finite() && y[i + 1].is_finite()) {
        return None;
    }
    // the feasible run holding the interval
    let mut lo = i;
    while lo > 0 && y[lo - 1].is_finite() {
        lo -= 1;
    }
    let mut hi = i + 1;
    while hi + 1 < y.len() && y[hi + 1].is_finite() {
        hi += 1;
    }
    if hi - lo + 1 < 5 {
        return Some((f64::INFINITY, y[i].min(y[i + 1])));
    }
    let window = |len: usize, first: usize| first.clamp(lo, hi + 1 - len);
    let c4 = window(4, i.saturating_sub(1));
    let c5 = window(5, i.saturating_sub(2));
    let nodes = &x[c4..c4 + 4];
    let coef = divided_differences(nodes, &y[c4..c4 + 4]);
    let d4 = *divided_differences(&x[c5..c5 + 5], &y[c5..c5 + 5]).last().unwrap_or(&0.0);
    let spread = y[c5..c5 + 5].iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
        - y[c5..c5 + 5].iter().fold(f64::INFINITY, |m, &v| m.min(v));
    const PROBES: usize = 16;
    let (mut cubic_min, mut node_product) = (f64::INFINITY, 0.0f64);
    for s in 0..=PROBES {
        let t = x[i] + (x[i + 1] - x[i]) * s as f64 / PROBES as f64;
        cubic_min = cubic_min.min(newton_eval(nodes, &coef, t));
        node_product = node_product.max(nodes.iter().map(|xk| (t - xk).abs()).product());
    }
    let err = (d4.abs() * node_product).min(spread.max(0.0));
    Some((err, cubic_min - err))
}

/// The Newton divided differences `f[x0], f[x0, x1], ...` of the points.
fn divided_differences(x: &[f64], y: &[f64]) -> Vec<f64> {
    let mut c = y.to_vec();
    for j in 1..x.len() {
        for i in (j..x.len()).rev() {
            c[i] = (c[i] - c[i - 1]) / (x[i] - x[i - j]);
        }
    }
    c
}

/// The Newton-form interpolant with nodes `x` and coefficients `c` at `t`.
fn newton_eval(x: &[f64], c: &[f64], t: f64) -> f64 {
    let mut v = c[c.len() - 1];
    for k in (0..c.len() - 1).rev() {
        v = v * (t - x[k]) + c[k];
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluations of an analytic curve of one branch, counting calls.
    fn run(curve: &dyn Fn(f64) -> f64, a: f64, b: f64, o: &SurrogateOptions) -> (Located, usize) {
        let mut count = 0usize;
        let mut eval = |xs: &[f64]| -> Result<Vec<Vec<f64>>, ()> {
            count += xs.len();
            Ok(xs.iter().map(|&x| vec![curve(x)]).collect())
        };
        let l = locate(a, b, 1, o, &mut eval).expect("no error");
        (l, count)
    }

    #[test]
    fn divided_differences_reproduce_a_cubic() {
        let f = |t: f64| 2.0 - t + 0.5 * t * t - 0.25 * t * t * t;
        let x = [0.0, 0.3, 1.1, 2.0, 2.2];
        let y: Vec<f64> = x.iter().map(|&t| f(t)).collect();
        let c = divided_differences(&x, &y);
        assert!(c[4].abs() < 1e-12, "a cubic has no fourth difference: {}", c[4]);
        for t in [0.1, 0.7, 1.9] {
            assert!((newton_eval(&x[..4], &c[..4], t) - f(t)).abs() < 1e-12);
        }
    }

    #[test]
    fn locates_every_minimum_and_prunes_the_poor_ones() {
        // in ln w: a deep dip at 2.5, a shallow one at 0.8 (far above it), a narrow one at
        // 3.6 that the coarse grid only grazes, and a cusp maximum (a kink) at 1.6
        let curve = |x: f64| {
            let dip = |c: f64, depth: f64, width: f64| depth * (-((x - c) / width).powi(2)).exp();
            (1.0 + 0.3 * (-(x - 1.6).abs() / 0.2).exp()
                - dip(2.5, 0.9, 0.3)
                - dip(0.8, 0.2, 0.3)
                - dip(3.6, 0.85, 0.12))
            .exp()
        };
        let o = SurrogateOptions::default();
        let (l, count) = run(&curve, -1.6, 3.9, &o);
        assert!(!l.capped, "within the budget");
        assert!(count < 96, "fewer evaluations than a 96-point grid: {count}");
        let competitive: Vec<f64> = l.candidates.iter().filter(|c| c.competitive).map(|c| l.x[c.index]).collect();
        // both deep dips are found and kept; the shallow one is pruned
        assert!(competitive.iter().any(|&x| (x - 2.5).abs() < 0.1), "{competitive:?}");
        assert!(competitive.iter().any(|&x| (x - 3.6).abs() < 0.1), "{competitive:?}");
        assert!(!competitive.iter().any(|&x| (x - 0.8).abs() < 0.2), "{competitive:?}");
        assert!(l.candidates.iter().any(|c| !c.competitive && (l.x[c.index] - 0.8).abs() < 0.3));
        // no sample pile-up at the kink
        let near_kink = l.x.iter().filter(|&&x| (x - 1.6).abs() < 0.05).count();
        assert!(near_kink <= 2, "{near_kink} samples at the kink");
        // every lower bound is below the sampled value
        for c in &l.candidates {
            assert!(c.lower <= l.gamma[c.branch][c.index].ln());
        }
    }

    #[test]
    fn an_infeasible_band_splits_the_runs_and_the_budget_is_kept() {
        let curve = |x: f64| if (0.5..1.0).contains(&x) { f64::INFINITY } else { (1.0 + (x - 2.0).powi(2)).exp() };
        let (l, _) = run(&curve, -1.0, 3.0, &SurrogateOptions::default());
        let best = l.candidates.iter().filter(|c| c.competitive).map(|c| l.x[c.index]).collect::<Vec<_>>();
        assert!(best.iter().any(|&x| (x - 2.0).abs() < 0.2), "{best:?}");
        assert!(l.gamma[0].iter().any(|g| g.is_infinite()));
        // the band's edges are resolved to a 96-point grid's spacing
        let spacing = 4.0 / 95.0;
        for edge in [0.5, 1.0] {
            let gap =
                l.x.windows(2)
                    .zip(l.gamma[0].windows(2))
                    .filter(|(_, g)| g[0].is_finite() != g[1].is_finite())
                    .map(|(x, _)| (x[0], x[1]))
                    .find(|(x0, x1)| *x0 <= edge && edge <= *x1)
                    .expect("a sample on each side of the edge");
            assert!(gap.1 - gap.0 <= spacing, "edge {edge}: samples {gap:?}");
        }
        // a budget equal to the coarse grid stops at once, and says so
        let tight = SurrogateOptions { max_samples: 24, ..SurrogateOptions::default() };
        let (l, count) = run(&|x: f64| (x.sin() * 3.0).exp(), -1.0, 9.0, &tight);
        assert_eq!(count, 24);
        assert!(l.capped);
    }

    #[test]
    fn bad_settings_are_refused() {
        let d = SurrogateOptions::default();
        assert!(d.validate().is_ok());
        for bad in [
            SurrogateOptions { coarse: 4, ..d },
            SurrogateOptions { tol: 0.0, ..d },
            SurrogateOptions { margin: f64::NAN, ..d },
            SurrogateOptions { max_samples: 10, ..d },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
