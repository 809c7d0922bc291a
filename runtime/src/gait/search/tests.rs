//! Checks of the grid refinement and Brent's method on known curves.

use super::*;

#[test]
fn grid_refinement_finds_every_minimum_of_a_known_curve() {
    // two dips (at w = 0.7 and w = 13), an infeasible band between 2 and 3, and a
    // decreasing end at the upper boundary 50
    let curve = |w: f64| -> f64 {
        if (2.0..3.0).contains(&w) {
            return f64::INFINITY;
        }
        let x = w.ln();
        let dip = |c: f64, depth: f64, width: f64| depth * (-((x - c.ln()) / width).powi(2)).exp();
        1.0 - dip(0.7, 0.5, 0.3) - dip(13.0, 0.8, 0.2) - 0.3 * (w / 50.0).powi(4)
    };
    let grid = log_grid(0.2, 50.0, 40);
    let values: Vec<f64> = grid.iter().map(|&w| curve(w)).collect();
    let (found, used) = refine_grid_minima(&grid, &values, 1e-6, &|w| Ok(curve(w))).expect("refines");
    assert!(used > 0);
    let ws: Vec<f64> = found.iter().map(|m| m.0).collect();
    assert_eq!(ws.len(), 3, "{ws:?}");
    // the dips are shifted a little by the other terms: compare with a fine scan
    for &w in &ws[..2] {
        let fine = (0..20001)
            .map(|k| w * (1.0 + 0.05 * (k as f64 / 10000.0 - 1.0)))
            .min_by(|a, b| curve(*a).total_cmp(&curve(*b)))
            .expect("scan");
        assert!((w / fine - 1.0).abs() < 1e-5, "{w} vs scan {fine}");
    }
    assert!((ws[0] / 0.7 - 1.0).abs() < 0.02 && (ws[1] / 13.0 - 1.0).abs() < 0.02);
    assert!((ws[2] / 50.0 - 1.0).abs() < 1e-6, "boundary minimum at {}", ws[2]);
    let best = found.iter().min_by(|a, b| a.1.total_cmp(&b.1)).expect("some");
    assert!((best.0 / 13.0 - 1.0).abs() < 0.02, "global minimum is the deeper dip");
}

#[test]
fn brent_finds_known_minima() {
    // smooth, asymmetric: minimum of (x - 0.3)^2 + 0.1 (x - 0.3)^3 near 0.3
    let mut f = |x: f64| (x - 0.3).powi(2) + 0.1 * (x - 0.3).powi(3);
    let f0 = f(0.0);
    let (x, _) = brent_min(&mut f, -1.0, 0.0, f0, 1.0, 1e-9);
    assert!((x - 0.3).abs() < 1e-7, "{x}");
    // minimum at the boundary of the bracket
    let mut g = |x: f64| x;
    let (x, _) = brent_min(&mut g, 0.0, 0.1, 0.1, 1.0, 1e-9);
    assert!(x < 1e-8, "{x}");
    // infeasible (infinite) region inside the bracket
    let mut h = |x: f64| if x > 0.6 { f64::INFINITY } else { (x - 0.5).abs().powf(1.5) };
    let h0 = h(0.2);
    let (x, _) = brent_min(&mut h, 0.0, 0.2, h0, 1.0, 1e-9);
    assert!((x - 0.5).abs() < 1e-6, "{x}");
}

/// A grid's ends are the range's ends exactly (`exp(ln 39)` is 38.99999999999999).
#[test]
fn a_log_grid_starts_and_ends_at_the_range() {
    for (lo, hi) in [(39.0, 41.0), (0.2, 50.0), (1e-3, 1e3)] {
        let g = log_grid(lo, hi, 96);
        assert_eq!((g[0], g[95]), (lo, hi));
        assert!(g.windows(2).all(|p| p[0] < p[1]), "{lo}..{hi}");
    }
}
