//! Point positions and outlines of a model's masses, for the planform figures.

use super::Planform;
use wing_model::geometry::Geometry;

/// Where the masses of a model (or of one of its wings) are drawn in
/// [`super::contour_over_planform`] and [`super::surface_snapshots`], with the
/// outlines to draw around them. Owns its data; [`PlanformLayout::planform`]
/// borrows it as a [`Planform`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanformLayout {
    /// Horizontal coordinate of each point, metres.
    pub x: Vec<f64>,
    /// Chord coordinate `y` of each point, metres.
    pub y: Vec<f64>,
    /// Lattice spacing `d` (the smallest of the wings drawn), metres.
    pub cell: f64,
    /// Planform polygons (and the body rectangle in the body frame).
    pub outlines: Vec<Vec<[f64; 2]>>,
    /// Label of the horizontal axis with unit.
    pub x_label: &'static str,
    /// Label of the vertical axis with unit.
    pub y_label: &'static str,
}

impl PlanformLayout {
    /// Every mass at its nominal body-frame position `(x, y)` (docs/model.md#frames-body-and-lattice:
    /// `x = s (w_b/2 + i d)`), in theta order, so that the values of
    /// all `n` masses are drawn as they are; outlines: each wing's planform
    /// placed on its side and the body's `w_b x l_b` rectangle.
    pub fn body_frame(g: &Geometry) -> Self {
        let half_w = g.body.size[0] / 2.0;
        let half_l = g.body.size[1] / 2.0;
        let mut outlines: Vec<Vec<[f64; 2]>> =
            g.wings.iter().map(|w| w.planform.iter().map(|p| [w.side * (half_w + p[0]), p[1]]).collect()).collect();
        outlines.push(vec![[-half_w, -half_l], [half_w, -half_l], [half_w, half_l], [-half_w, half_l]]);
        Self {
            x: g.masses.iter().map(|m| m.position[0]).collect(),
            y: g.masses.iter().map(|m| m.position[1]).collect(),
            cell: min_spacing(g.wings.iter().map(|w| w.spacing)),
            outlines,
            x_label: "body x [m]",
            y_label: "body y [m]",
        }
    }

    /// The masses of wing `wing` in its own planform coordinates (span
    /// `sp = i d` outward from the root, chord `y`), in theta order: the values
    /// to draw are the entries `first_mass .. first_mass + n_masses` of the
    /// wing ([`wing_model::geometry::WingInfo`]). `None` if there is no such wing.
    pub fn wing(g: &Geometry, wing: usize) -> Option<Self> {
        let w = g.wings.get(wing)?;
        let masses = g.masses.get(w.first_mass..w.first_mass + w.n_masses)?;
        Some(Self {
            x: masses.iter().map(|m| m.span_index as f64 * w.spacing).collect(),
            y: masses.iter().map(|m| m.position[1]).collect(),
            cell: w.spacing,
            outlines: vec![w.planform.clone()],
            x_label: "span sp [m]",
            y_label: "chord y [m]",
        })
    }

    /// The layout as a [`Planform`] for [`super::contour_over_planform`].
    pub fn planform(&self) -> Planform<'_> {
        Planform {
            x: &self.x,
            y: &self.y,
            cell: self.cell,
            outlines: &self.outlines,
            x_label: self.x_label,
            y_label: self.y_label,
        }
    }
}

fn min_spacing<I: Iterator<Item = f64>>(it: I) -> f64 {
    let m = it.filter(|d| d.is_finite() && *d > 0.0).fold(f64::INFINITY, f64::min);
    // A model without wings has no lattice; any positive cell keeps the figures drawable.
    if m.is_finite() {
        m
    } else {
        0.01
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wing_model::geometry::{BodyInfo, MassInfo, WingInfo};

    /// Two mirrored rectangular wings of 2 x 2 masses, `d = 0.01`, `w_b = 0.06`.
    fn two_wings() -> Geometry {
        let d = 0.01;
        let mut masses = vec![];
        let mut wings = vec![];
        for (wi, (name, side)) in [("right", 1.0), ("left", -1.0)].into_iter().enumerate() {
            wings.push(WingInfo {
                name: name.into(),
                side,
                spacing: d,
                first_mass: masses.len(),
                n_masses: 4,
                planform: vec![[0.0, -0.01], [0.02, -0.01], [0.02, 0.01], [0.0, 0.01]],
                mirror_of: if wi == 1 { Some("right".into()) } else { None },
            });
            for row in 0..2 {
                for i in 1..=2 {
                    let y = -0.01 + (row as f64 + 0.5) * d;
                    masses.push(MassInfo {
                        wing: wi,
                        row,
                        span_index: i,
                        position: [side * (0.03 + i as f64 * d), y, 0.0],
                        root_point: [side * 0.03, y, 0.0],
                        mass: 1e-3,
                        c_n: 0.0,
                        c_t: 0.0,
                        span_in: None,
                        span_out: None,
                        chord_prev: None,
                        chord_next: None,
                    });
                }
            }
        }
        Geometry {
            wings,
            masses,
            joints: vec![],
            body: BodyInfo { size: [0.06, 0.02, 0.06], mass: 1.0, inertia: [1.0; 3], drag: [0.0; 3] },
            rotation_free: true,
            free_axes: [true; 3],
        }
    }

    #[test]
    fn body_frame_puts_wings_on_their_sides() {
        let g = two_wings();
        let l = PlanformLayout::body_frame(&g);
        assert_eq!(l.x.len(), 8);
        assert!((l.x[0] - 0.04).abs() < 1e-15 && (l.x[4] + 0.04).abs() < 1e-15);
        assert_eq!(l.outlines.len(), 3);
        // The left planform is mirrored through the body's centre line.
        assert!(l.outlines[1].iter().all(|p| p[0] <= -0.03 + 1e-15));
        assert_eq!(l.cell, 0.01);
    }

    #[test]
    fn wing_layout_uses_span_coordinates() {
        let g = two_wings();
        let l = PlanformLayout::wing(&g, 1).unwrap();
        let close = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-15);
        assert!(close(&l.x, &[0.01, 0.02, 0.01, 0.02]), "{:?}", l.x);
        assert!(close(&l.y, &[-0.005, -0.005, 0.005, 0.005]), "{:?}", l.y);
        assert!(PlanformLayout::wing(&g, 2).is_none());
        let p = l.planform();
        assert_eq!(p.x.len(), 4);
    }
}
