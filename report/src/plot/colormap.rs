//! Colour maps and colour scales for the figures.

use plotters::style::RGBColor;

/// A colour map: a function from [0, 1] to a colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorMap {
    /// Perceptually uniform dark blue -> green -> yellow (matplotlib's
    /// viridis): for magnitudes such as amplitudes.
    Viridis,
    /// Cyclic: the colour at 1 equals the colour at 0 (red, yellow, green,
    /// cyan, blue, magenta, red), for phases in units of 2 pi; values outside
    /// the scale wrap around instead of being clipped.
    Cyclic,
    /// Diverging blue -> light grey -> red (Moreland's cool-warm): for signed
    /// values such as the displacement z, with 0 in the middle of a symmetric scale.
    Diverging,
}

const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

// The last entry repeats the first: the map closes on itself.
const CYCLIC: [(u8, u8, u8); 7] =
    [(214, 48, 49), (232, 170, 40), (110, 190, 70), (40, 175, 190), (55, 85, 200), (170, 65, 180), (214, 48, 49)];

const DIVERGING: [(u8, u8, u8); 5] = [(59, 76, 192), (141, 176, 254), (221, 221, 221), (244, 154, 123), (180, 4, 38)];

fn interpolate(table: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (table.len() - 1) as f64;
    let i = (t.floor() as usize).min(table.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (table[i], table[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl ColorMap {
    /// The colour at `t` in [0, 1] (clamped; wrapped for [`ColorMap::Cyclic`]).
    pub(crate) fn at(self, t: f64) -> RGBColor {
        match self {
            ColorMap::Viridis => interpolate(&VIRIDIS, t),
            ColorMap::Cyclic => interpolate(&CYCLIC, t.rem_euclid(1.0)),
            ColorMap::Diverging => interpolate(&DIVERGING, t),
        }
    }
}

/// Colour used for a missing value (NaN).
pub(crate) const MISSING: RGBColor = RGBColor(190, 190, 190);

/// A colour scale: the values `min..max` mapped onto a colour map. Pass the
/// same scale to several figures to make their colours comparable (the paper
/// uses one scale for the high- and the low-aspect wing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorScale {
    /// Value drawn with the first colour of the map.
    pub min: f64,
    /// Value drawn with the last colour of the map.
    pub max: f64,
    /// The colour map.
    pub map: ColorMap,
}

impl ColorScale {
    /// A scale from `min` to `max` on `map`.
    pub fn new(min: f64, max: f64, map: ColorMap) -> Self {
        Self { min, max, map }
    }

    /// Phase in units of 2 pi on [0, 1) with the cyclic map (docs/model.md#reporting-conventions).
    pub fn phase() -> Self {
        Self::new(0.0, 1.0, ColorMap::Cyclic)
    }

    /// Whether the scale can be drawn: finite and `min < max`.
    pub fn is_valid(&self) -> bool {
        self.min.is_finite() && self.max.is_finite() && self.min < self.max
    }

    /// The colour of value `v`: clamped to the ends of the scale (wrapped for a
    /// cyclic map), a neutral grey for NaN.
    pub(crate) fn color(&self, v: f64) -> RGBColor {
        if v.is_nan() {
            return MISSING;
        }
        self.map.at((v - self.min) / (self.max - self.min))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_hit_their_end_colours_and_clamp() {
        assert_eq!(ColorMap::Viridis.at(0.0), RGBColor(68, 1, 84));
        assert_eq!(ColorMap::Viridis.at(1.0), RGBColor(253, 231, 37));
        assert_eq!(ColorMap::Viridis.at(-3.0), ColorMap::Viridis.at(0.0));
        assert_eq!(ColorMap::Viridis.at(7.0), ColorMap::Viridis.at(1.0));
        assert_eq!(ColorMap::Diverging.at(0.5), RGBColor(221, 221, 221));
    }

    #[test]
    fn cyclic_map_wraps() {
        let s = ColorScale::phase();
        assert_eq!(s.color(0.0), s.color(1.0));
        assert_eq!(s.color(0.25), s.color(1.25));
        assert_eq!(s.color(-0.25), s.color(0.75));
        assert_ne!(s.color(0.0), s.color(0.5));
        assert_eq!(s.color(f64::NAN), MISSING);
    }

    #[test]
    fn scale_maps_min_and_max_to_the_ends() {
        let s = ColorScale::new(2.0, 4.0, ColorMap::Viridis);
        assert_eq!(s.color(2.0), ColorMap::Viridis.at(0.0));
        assert_eq!(s.color(4.0), ColorMap::Viridis.at(1.0));
        assert_eq!(s.color(3.0), ColorMap::Viridis.at(0.5));
        assert!(s.is_valid() && !ColorScale::new(1.0, 1.0, ColorMap::Viridis).is_valid());
    }
}
