//! Which lattice points of each chordwise row lie in the planform, in time that grows with
//! the points plus the edges each row meets, not with points times edges.
//!
//! The answers are exactly those of [`super::point_in_polygon`] at every point: the same
//! boundary-distance test (only against the edges that can be within the tolerance of the
//! point) and the same even-odd crossings (computed once per row, not once per point).

use super::segment_distance;

/// One polygon edge with the rows it can matter for.
struct Edge {
    a: [f64; 2],
    b: [f64; 2],
    /// The first and last row index whose `y` can be within the tolerance of the edge.
    rows: (i64, i64),
}

/// The most edge visits and distance tests a scan makes: a planform of many edges that each
/// cross many rows (a fine zigzag) is refused rather than scanned for minutes.
pub(super) const MAX_SCAN_WORK: u64 = 100_000_000;

/// Scans the rows `k_lo..=k_hi` (row `k` at `y = y0 + (k + 1/2) d`) of the points
/// `sp = i d`, `i = 1..=i_max`, of `poly`, with boundary tolerance `tol`; `row` receives each
/// row's `k`, `y` and the ascending `i` inside (rows with none are skipped). Stops at the
/// first error `row` returns, or with `too_complex()` past [`MAX_SCAN_WORK`].
pub(super) fn scan<E>(
    poly: &[[f64; 2]],
    (y0, d, tol): (f64, f64, f64),
    (k_lo, k_hi, i_max): (i64, i64, usize),
    mut row: impl FnMut(i64, f64, Vec<usize>) -> Result<(), E>,
    too_complex: impl Fn() -> E,
) -> Result<(), E> {
    // a margin for rounding: edges are listed for a few rows and points more than they can
    // touch, and the exact tests decide
    let scale = poly.iter().fold(y0.abs(), |m, p| m.max(p[0].abs()).max(p[1].abs()));
    let reach = 2.0 * tol + 1e-12 * (1.0 + scale);
    let mut work: u64 = 0;
    let n = poly.len();
    let mut edges: Vec<Edge> = (0..n)
        .map(|e| {
            let (a, b) = (poly[e], poly[(e + 1) % n]);
            let (lo, hi) = (a[1].min(b[1]) - reach, a[1].max(b[1]) + reach);
            let first = ((lo - y0) / d - 0.5).floor() as i64 - 1;
            let last = ((hi - y0) / d - 0.5).ceil() as i64 + 1;
            Edge { a, b, rows: (first.max(k_lo), last.min(k_hi)) }
        })
        .filter(|e| e.rows.0 <= e.rows.1)
        .collect();
    edges.sort_by_key(|e| e.rows.0);
    let mut next = 0;
    let mut active: Vec<usize> = Vec::new();
    let mut on_boundary = vec![false; i_max + 1];
    let mut crossings: Vec<f64> = Vec::new();
    for k in k_lo..=k_hi {
        while next < edges.len() && edges[next].rows.0 <= k {
            active.push(next);
            next += 1;
        }
        active.retain(|&e| edges[e].rows.1 >= k);
        let y = y0 + (k as f64 + 0.5) * d;
        crossings.clear();
        on_boundary.iter_mut().for_each(|b| *b = false);
        work += active.len() as u64 + 1;
        for &e in &active {
            let Edge { a, b, .. } = edges[e];
            // the even-odd crossing along +sp, as `point_in_polygon` computes it
            if (a[1] > y) != (b[1] > y) {
                crossings.push(a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
            }
            // a point within `tol` of the edge is within `tol` of its part in the band
            // |y' - y| <= reach, so only the points over that part are tested
            let (x_lo, x_hi) = if a[1] == b[1] {
                (a[0].min(b[0]), a[0].max(b[0]))
            } else {
                let at = |yy: f64| a[0] + ((yy - a[1]) / (b[1] - a[1])).clamp(0.0, 1.0) * (b[0] - a[0]);
                let (x1, x2) = (at(y - reach), at(y + reach));
                (x1.min(x2), x1.max(x2))
            };
            let first = (((x_lo - reach) / d).floor().max(1.0)) as usize;
            let last = (((x_hi + reach) / d).ceil().min(i_max as f64)).max(0.0) as usize;
            work += (last + 1).saturating_sub(first) as u64;
            if work > MAX_SCAN_WORK {
                return Err(too_complex());
            }
            for (i, mark) in on_boundary.iter_mut().enumerate().take(last + 1).skip(first) {
                if !*mark && segment_distance([i as f64 * d, y], a, b) <= tol {
                    *mark = true;
                }
            }
        }
        crossings.sort_by(f64::total_cmp);
        let present: Vec<usize> = (1..=i_max)
            .filter(|&i| {
                let x = i as f64 * d;
                // crossings strictly beyond the point
                let beyond = crossings.len() - crossings.partition_point(|&c| c <= x);
                on_boundary[i] || beyond % 2 == 1
            })
            .collect();
        if !present.is_empty() {
            row(k, y, present)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::point_in_polygon;
    use super::*;

    /// Every point of every row against the point-by-point test.
    fn agrees(poly: &[[f64; 2]], d: f64) {
        let tol = 1e-9 * d;
        let y_min = poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let y_max = poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
        let sp_max = poly.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        let (y0, i_max) = (y_min, (sp_max / d + 1e-9).floor() as usize);
        let (k_lo, k_hi) = (-2, ((y_max - y0) / d).ceil() as i64 + 2);
        let mut seen = std::collections::BTreeMap::new();
        scan::<()>(
            poly,
            (y0, d, tol),
            (k_lo, k_hi, i_max),
            |k, _, present| {
                seen.insert(k, present);
                Ok(())
            },
            || (),
        )
        .expect("no error");
        for k in k_lo..=k_hi {
            let y = y0 + (k as f64 + 0.5) * d;
            let want: Vec<usize> = (1..=i_max).filter(|&i| point_in_polygon([i as f64 * d, y], poly, tol)).collect();
            assert_eq!(seen.get(&k).cloned().unwrap_or_default(), want, "row {k} of {poly:?}");
        }
    }

    #[test]
    fn rows_agree_with_the_point_by_point_test() {
        // the paper's triangle, a rectangle whose edges lie on lattice points, a notched
        // shape, and a polygon of many collinear vertices
        agrees(&[[0.0, 0.0], [0.2, 0.1], [0.0, 0.2]], 0.01);
        agrees(&[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05], [0.0, 0.05]], 0.01);
        agrees(&[[0.0, 0.0], [0.3, 0.0], [0.3, 0.1], [0.15, 0.05], [0.1, 0.1], [0.0, 0.1]], 0.01);
        let mut many: Vec<[f64; 2]> = (0..=200).map(|j| [0.2 * j as f64 / 200.0, 0.0]).collect();
        many.extend([[0.2, 0.105], [0.0, 0.105]]);
        agrees(&many, 0.01);
        // points exactly on edges and vertices at every spacing
        for d in [0.05, 0.025, 0.0125] {
            agrees(&[[0.0, 0.0], [0.1, 0.0], [0.2, 0.1], [0.1, 0.2], [0.0, 0.2]], d);
        }
        // far from the origin, where the rounding of the coordinates exceeds the tolerance
        agrees(&[[0.0, 70.0], [0.3, 70.1], [0.0, 70.2]], 0.001);
    }

    #[test]
    fn a_fine_zigzag_is_refused_not_scanned_for_minutes() {
        // 4,000 edges each crossing most of 10^6 rows
        let mut zigzag: Vec<[f64; 2]> = (0..2000).map(|j| [1e-3 * (1 + j % 2) as f64, j as f64]).collect();
        zigzag.extend([[0.0, 1999.0], [0.0, 0.0]]);
        let mut tall: Vec<[f64; 2]> = Vec::new();
        for (j, p) in zigzag.iter().enumerate() {
            tall.push(if j % 2 == 0 { [p[0], 0.0] } else { [p[0], 1999.0] });
        }
        let refused = scan(&tall, (0.0, 0.002, 2e-12), (0, 999_500, 1), |_, _, _| Ok(()), || "too complex");
        assert_eq!(refused, Err("too complex"));
    }
}
