//! The fastest gait of the parameter space when the target speed is not reached
//! (docs/refinement.md#when-the-target-is-out-of-reach).
//!
//! The speed is maximized on spheres `|p| = r` (fixed effort `g0/2 r^2`) by projected
//! gradient ascent, the sphere grown by 1.25 after each (1.1, then 1.04, when no periodic state is found at the larger one), from the fastest
//! amplitude-only point. It stops as soon as a point reaches the target (the caller then
//! refines from there), when the best speed of a sphere is below the previous sphere's
//! (the speed turned over along the best direction: the evidence that more effort does not
//! help), when no periodic state exists on the sphere, or after the allowed spheres.

use super::sqp::{Feasible, Speed};
use super::RefineError;
use serde::{Deserialize, Serialize};

/// Growths of the sphere radius tried in turn (effort grows by their square).
pub const RING_GROWTHS: [f64; 3] = [1.25, 1.1, 1.04];
/// The first ascent step turns the point by about this angle (radians).
const FIRST_TURN: f64 = 0.3;
/// Halvings of an ascent step.
const ASCENT_HALVINGS: usize = 3;

/// The best speed found on one sphere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ring {
    /// The radius `|p|` (the amplitude relative to the start input).
    pub radius: f64,
    /// The effort there, N^2 m^2.
    pub effort: f64,
    /// The best speed found on the sphere, m/s.
    pub speed: f64,
}

/// How the search ended.
#[derive(Clone, Debug)]
pub struct Fastest<A> {
    /// The fastest point found.
    pub best: Feasible<A>,
    /// Per sphere, the best speed.
    pub rings: Vec<Ring>,
    /// Per sphere, its fastest point (the same order as `rings`): where the caller falls
    /// back when a fuller stability analysis rejects `best`.
    pub levels: Vec<Feasible<A>>,
    /// Whether `best` reaches the target.
    pub reached: bool,
    /// Why the search stopped.
    pub stop: String,
    /// Gradient evaluations used.
    pub gradients: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Projected gradient ascent of the speed on the sphere through `start`; returns the best
/// point and the gradient evaluations used.
fn ascend<S: Speed>(
    model: &mut S,
    start: Feasible<S::At>,
    steps: usize,
    target: f64,
) -> Result<(Feasible<S::At>, usize), RefineError> {
    let r = dot(&start.p, &start.p).sqrt();
    let mut cur = start;
    let mut used = 0;
    for _ in 0..steps {
        if cur.speed >= target {
            break;
        }
        // without a gradient the search stays at the fastest point so far
        let Ok(g) = model.gradient(&cur.p, &cur.at) else { break };
        used += 1;
        let radial = dot(&g, &cur.p) / (r * r);
        let gt: Vec<f64> = g.iter().zip(&cur.p).map(|(a, b)| a - radial * b).collect();
        let gn = dot(&gt, &gt).sqrt();
        if gn == 0.0 {
            break;
        }
        let mut alpha = FIRST_TURN * r / gn;
        let mut better = None;
        for _ in 0..=ASCENT_HALVINGS {
            let q: Vec<f64> = cur.p.iter().zip(&gt).map(|(a, b)| a + alpha * b).collect();
            let qn = dot(&q, &q).sqrt();
            let q: Vec<f64> = q.iter().map(|x| x * r / qn).collect();
            if let Ok((v, at)) = model.speed(&q) {
                if v > cur.speed {
                    better = Some(Feasible { p: q, speed: v, at });
                    break;
                }
            }
            alpha *= 0.5;
        }
        match better {
            Some(b) => cur = b,
            None => break,
        }
    }
    Ok((cur, used))
}

/// Maximizes the speed on growing spheres from `start` (at most `rings` spheres, `steps`
/// ascent steps each).
pub fn fastest<S: Speed>(
    model: &mut S,
    g0: f64,
    start: Feasible<S::At>,
    target: f64,
    rings: usize,
    steps: usize,
) -> Result<Fastest<S::At>, RefineError> {
    let mut best = start.clone();
    let mut cur = start;
    let mut out_rings: Vec<Ring> = Vec::new();
    let mut levels: Vec<Feasible<S::At>> = Vec::new();
    let mut gradients = 0;
    let mut stop = format!("{rings} effort levels searched");
    for ring in 0..rings {
        let (top, used) = ascend(model, cur, steps, target)?;
        gradients += used;
        let r = dot(&top.p, &top.p).sqrt();
        out_rings.push(Ring { radius: r, effort: 0.5 * g0 * r * r, speed: top.speed });
        levels.push(top.clone());
        if top.speed > best.speed {
            best = top.clone();
        }
        if top.speed >= target {
            return Ok(Fastest {
                best,
                rings: out_rings,
                levels,
                reached: true,
                stop: "reached the target".into(),
                gradients,
            });
        }
        if ring + 1 == rings {
            // the search ends by its cap, not by evidence that the target is out of reach
            stop = match ring.checked_sub(1).map(|k| out_rings[k].speed) {
                Some(prev) if top.speed > prev => format!(
                    "{rings} effort levels searched and the best speed was still rising ({prev:.4} to {:.4} m/s \
                     on the last level): more effort levels may reach the target",
                    top.speed
                ),
                _ => format!("{rings} effort levels searched"),
            };
        }
        if ring > 0 && top.speed < out_rings[ring - 1].speed {
            stop = format!(
                "the best speed fell from {:.4} to {:.4} m/s as the effort grew from {:.4e} to {:.4e} N^2 m^2",
                out_rings[ring - 1].speed,
                top.speed,
                out_rings[ring - 1].effort,
                0.5 * g0 * r * r
            );
            break;
        }
        // the next sphere; a smaller growth when the periodic state is lost on the way
        let mut next = None;
        let mut last_err = String::new();
        for growth in RING_GROWTHS {
            let q: Vec<f64> = top.p.iter().map(|x| x * growth).collect();
            match model.speed(&q) {
                Ok((v, at)) => {
                    next = Some(Feasible { p: q, speed: v, at });
                    break;
                }
                Err(e) => last_err = e.to_string(),
            }
        }
        match next {
            Some(n) => cur = n,
            None => {
                let g = RING_GROWTHS[RING_GROWTHS.len() - 1];
                stop =
                    format!("no stable periodic state at even {g} times the amplitude of the fastest gait: {last_err}");
                break;
            }
        }
    }
    Ok(Fastest { best, rings: out_rings, levels, reached: false, stop, gradients })
}
