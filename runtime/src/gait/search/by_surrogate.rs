//! The surrogate-driven search ([`super::SearchStrategy::Surrogate`]): the samples come
//! from [`crate::gait::surrogate::locate`], the competitive minima are refined with exact
//! evaluations.

use super::*;
use crate::gait::surrogate::{locate, SurrogateOptions};

/// The surrogate search: [`locate`] samples the curve (the coarse grid in continuation runs,
/// each later sample started from its nearest sample's inputs), then the competitive minima
/// are refined by Brent's method with exact evaluations, bracketed by their neighbouring samples.
pub(super) fn search_surrogate(
    sys: &GaitSystem,
    opts: &SearchOptions,
    o: &SurrogateOptions,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Curve, GaitError> {
    let (a, b) = (opts.lo.ln(), opts.hi.ln());
    let mut store: Vec<(f64, PointSolves)> = Vec::new();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let located = {
        let mut eval = |xs: &[f64]| -> Result<Vec<Vec<f64>>, GaitError> {
            // the range's ends exactly
            let ws: Vec<f64> = xs
                .iter()
                .map(|&x| {
                    if x == b {
                        opts.hi
                    } else if x == a {
                        opts.lo
                    } else {
                        x.exp()
                    }
                })
                .collect();
            let total = store.len() + ws.len();
            let tick = |k: usize| {
                if let Some(p) = progress {
                    p(k, total)
                }
            };
            let solved = if store.is_empty() || !opts.continuation {
                // later samples start from the nearest stored one, whichever it is
                evaluate_runs(sys, opts, &ws, (&done, &tick), true)?
            } else {
                let known: Vec<f64> = store.iter().map(|s| s.0).collect();
                ws.par_iter()
                    .map(|&w| {
                        opts.check_cancel()?;
                        let starts: Vec<Start> = store[nearest(&known, w)].1.iter().map(|(_, z)| z.clone()).collect();
                        let r = gammas_from(sys, w, &opts.cost, &opts.branches, opts.method, &starts)?;
                        tick(done.fetch_add(1, Ordering::Relaxed) + 1);
                        Ok(r)
                    })
                    .collect::<Result<Vec<_>, GaitError>>()?
            };
            let values = solved.iter().map(|r| r.iter().map(|(g, _)| g.unwrap_or(f64::INFINITY)).collect()).collect();
            store.extend(ws.into_iter().zip(solved));
            Ok(values)
        };
        locate(a, b, opts.branches.len(), o, &mut eval)?
    };
    store.sort_by(|p, q| p.0.total_cmp(&q.0));
    let ws: Vec<f64> = store.iter().map(|s| s.0).collect();
    let mut points: Vec<CurvePoint> =
        ws.iter().map(|&omega| CurvePoint { omega, gamma: None, gamma_sym: None, gamma_anti: None }).collect();
    for (p, (_, solves)) in points.iter_mut().zip(&store) {
        for (&br, (g, _)) in opts.branches.iter().zip(solves) {
            put(p, br, *g);
        }
    }
    let mut evaluations = ws.len() * opts.branches.len();
    let mut minima: Vec<LocalMinimum> = Vec::new();
    for (k, &br) in opts.branches.iter().enumerate() {
        // the exact values (the locator's are exp(ln gamma), off by an ulp)
        let f: Vec<f64> = store.iter().map(|(_, solves)| solves[k].0.unwrap_or(f64::INFINITY)).collect();
        let mine = located.candidates.iter().filter(|c| c.branch == k);
        let refine: Vec<usize> = mine.clone().filter(|c| c.competitive).map(|c| c.index).collect();
        for c in mine.filter(|c| !c.competitive) {
            minima.push(minimum(opts, br, ws[c.index], f[c.index], false));
        }
        let objective = |w: f64| -> Result<f64, GaitError> {
            opts.check_cancel()?;
            let start = if opts.continuation { vec![store[nearest(&ws, w)].1[k].1.clone()] } else { Vec::new() };
            let r = gammas_from(sys, w, &opts.cost, &[br], opts.method, &start)?;
            Ok(r[0].0.unwrap_or(f64::INFINITY))
        };
        let (found, used) = refine_minima_at(&ws, &f, &refine, opts.rel_tol, &objective)?;
        evaluations += used;
        for (omega, gamma) in found {
            minima.push(minimum(opts, br, omega, gamma, true));
        }
    }
    minima.sort_by(|p, q| p.gamma.total_cmp(&q.gamma));
    // crossings are not located: between sparse samples across a cusp an interpolated
    // crossing can be off by a tenth of its frequency, and refining them would cost more
    // than the search
    let crossings = Vec::new();
    let summary = SurrogateSummary {
        options: *o,
        samples: ws.len(),
        rounds: located.rounds,
        capped: located.capped,
        refined: minima.iter().filter(|m| m.refined).count(),
        estimated: minima.iter().filter(|m| !m.refined).count(),
    };
    Ok(Curve::assemble(opts, points, minima, crossings, evaluations, Some(summary)))
}
