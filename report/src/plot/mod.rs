//! Figures as SVG and PNG, from plain data (slices of `f64`, labels, units).
//!
//! Three kinds of figure, each written as `stem.svg` and `stem.png`:
//! - [`contour_over_planform`]: values at the lattice points of one or two
//!   wings as coloured cells of size `d`, one panel per quantity (amplitude in
//!   metres, phase in units of 2 pi with a cyclic colour map), each with a
//!   colour bar and a colour scale given by the caller, so that several figures
//!   can share it (docs/model.md#reporting-conventions; the paper's Figs.
//!   5, 7, 9, 11);
//! - [`surface_snapshots`]: the wing surface(s) `z(x, y)` in 3D at several
//!   instants (t = 0, T/4, T/2, 3T/4), on a common z range (Figs. 4, 6, 8, 10);
//! - [`heat_map`]: a value over a two-parameter grid (a sweep), one cell per point;
//! - [`line_plot`]: named series with gaps, linear or logarithmic axes and
//!   marked points (gamma(w) with its branches, velocity against time).
//!
//! [`PlanformLayout`] takes the point positions and outlines from a model's
//! [`wing_model::Geometry`] (body frame, or one wing in span/chord coordinates).
//!
//! Callers never touch plotters. Text in PNGs is drawn with the DejaVu Sans
//! font embedded in the library (`runtime/assets/`, its licence beside it), so
//! figures come out the same on a machine without any system font. Both files
//! are rendered in memory and written atomically ([`crate::output::write_atomic`]).

mod colormap;
mod contour;
mod glyphs;
mod heatmap;
mod layout;
mod line;
mod surface;

pub use colormap::{ColorMap, ColorScale};
pub use contour::{contour_grid_over_planform, contour_over_planform, ContourPanel, Planform};
pub use heatmap::{heat_map, HeatMap};
pub use layout::PlanformLayout;
pub use line::{line_plot, LinePlot, Marker, Series, SeriesStyle};
pub use surface::{surface_snapshots, SurfaceFrame, Surfaces};

use crate::output::{write_atomic, OutputError};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The embedded font (DejaVu Sans 2.37, Bitstream Vera licence).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Font family name every figure uses; registered with plotters once.
const FONT: &str = "sans-serif";

/// Registers the embedded font with plotters, once per process.
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err("the embedded DejaVu Sans font could not be loaded".into())
    }
}

/// Result of drawing on one backend; the message says what failed.
type DrawResult = Result<(), String>;

/// Turns any plotters error into the message of a [`DrawResult`].
fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A figure that can draw itself on any plotters backend (SVG and bitmap).
trait Figure {
    /// Size in pixels (the SVG's nominal size too).
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root`, already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// `stem` with `.ext` appended (not replacing an extension-like part of the stem).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s = OsString::from(stem.as_os_str());
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Renders `fig` to `stem.svg` and `stem.png`; returns the two paths.
fn render<F: Figure>(stem: &Path, fig: &F) -> Result<Vec<PathBuf>, OutputError> {
    let svg_path = with_suffix(stem, "svg");
    let png_path = with_suffix(stem, "png");
    let plot_err = |path: &Path| {
        let path = path.to_path_buf();
        move |message: String| OutputError::Plot { path, message }
    };
    ensure_font().map_err(plot_err(&svg_path))?;
    let (w, h) = fig.size();

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(de).map_err(plot_err(&svg_path))?;
        fig.draw(&root).map_err(plot_err(&svg_path))?;
        root.present().map_err(de).map_err(plot_err(&svg_path))?;
    }

    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = glyphs::GlyphBackend(BitMapBackend::with_buffer(&mut rgb, (w, h))).into_drawing_area();
        root.fill(&WHITE).map_err(de).map_err(plot_err(&png_path))?;
        fig.draw(&root).map_err(plot_err(&png_path))?;
        root.present().map_err(de).map_err(plot_err(&png_path))?;
    }
    let png_bytes = encode_png(&rgb, w, h).map_err(plot_err(&png_path))?;

    write_atomic(&svg_path, svg.as_bytes())?;
    write_atomic(&png_path, &png_bytes)?;
    Ok(vec![svg_path, png_path])
}

/// PNG encoding of an 8-bit RGB buffer.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(de)?;
        writer.write_image_data(rgb).map_err(de)?;
        writer.finish().map_err(de)?;
    }
    Ok(out)
}

/// Font sizes (pixels) shared by all figures, so that they look alike.
mod font_size {
    pub const TITLE: u32 = 30;
    pub const CAPTION: u32 = 22;
    pub const AXIS: u32 = 20;
    pub const TICK: u32 = 16;
}

/// Width in pixels of the strip that holds a colour bar and its labels.
const BAR_W: u32 = 170;

/// The figure's title at the top of `root`; returns the area below it.
fn titled<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str) -> Result<DrawingArea<DB, Shift>, String> {
    root.margin(12, 0, 0, 0).titled(title, text(font_size::TITLE)).map_err(de)
}

/// A text style of the embedded font.
fn text(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// A tick-label formatter for values spaced about `step` apart: enough
/// decimals to tell neighbouring ticks apart, exponent form for very small or
/// very large magnitudes.
fn tick_label(v: f64, step: f64) -> String {
    let step = step.abs();
    let mag = v.abs().max(step);
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&mag) {
        let digits = ((mag / step).log10().floor().max(0.0) as usize).min(6);
        return format!("{v:.digits$e}");
    }
    let decimals = if step > 0.0 { (-step.log10().floor()).max(0.0) as usize } else { 3 };
    let decimals = decimals.min(8);
    let s = format!("{v:.decimals$}");
    if s.starts_with("-0") && s.trim_start_matches(['-', '0', '.']).is_empty() {
        "0".into()
    } else {
        s
    }
}

/// The range `(lo, hi)` of the finite values among `values`, widened when
/// degenerate so that an axis can be drawn; `None` if there are none.
fn finite_range<'a, I: IntoIterator<Item = &'a f64>>(values: I) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return None;
    }
    Some(widen(lo, hi))
}

/// Widens a degenerate interval (lo == hi) to a drawable one.
fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// Draws a vertical colour bar for `scale` in `area`, labelled `label`.
fn draw_colorbar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, scale: &ColorScale, label: &str) -> DrawResult {
    let (lo, hi) = (scale.min, scale.max);
    let mut chart = ChartBuilder::on(area)
        .margin_top(30)
        .margin_bottom(30)
        .margin_left(4)
        .margin_right(8)
        .set_label_area_size(LabelAreaPosition::Right, 100)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(de)?;
    let step = (hi - lo) / 8.0;
    let fmt = |v: &f64| tick_label(*v, step);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_labels(9)
        .y_label_formatter(&fmt)
        .y_label_style(text(font_size::TICK))
        .y_desc(label)
        .axis_desc_style(text(font_size::AXIS))
        .draw()
        .map_err(de)?;
    let n = 128;
    chart
        .draw_series((0..n).map(|i| {
            let v0 = lo + (hi - lo) * i as f64 / n as f64;
            let v1 = lo + (hi - lo) * (i + 1) as f64 / n as f64;
            Rectangle::new([(0.0, v0), (1.0, v1)], scale.color(0.5 * (v0 + v1)).filled())
        }))
        .map_err(de)?;
    chart.plotting_area().draw(&Rectangle::new([(0.0, lo), (1.0, hi)], BLACK.stroke_width(1))).map_err(de)?;
    Ok(())
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Checks shared by the figure tests: the files exist, the PNG decodes, has
    //! the figure's size and is not blank; the SVG holds the expected text.

    use std::collections::HashSet;
    use std::path::{Path, PathBuf};

    /// A fresh temporary directory for one test's figures.
    pub fn temp_dir() -> tempfile::TempDir {
        tempfile::Builder::new().prefix("wing-plot-test").tempdir().expect("temporary directory")
    }

    /// Decodes a PNG file into (width, height, RGB bytes).
    pub fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
        let file = std::fs::File::open(path).expect("PNG exists");
        let mut dec = png::Decoder::new(std::io::BufReader::new(file));
        dec.set_transformations(png::Transformations::normalize_to_color8());
        let mut reader = dec.read_info().expect("PNG header decodes");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("PNG data decodes");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    /// Number of distinct colours in an RGB buffer.
    pub fn distinct_colors(rgb: &[u8]) -> usize {
        rgb.chunks_exact(3).map(|p| (p[0], p[1], p[2])).collect::<HashSet<_>>().len()
    }

    /// Asserts the pair of files of a figure: `files == [stem.svg, stem.png]`,
    /// the PNG decodes with the given size and at least `min_colors` colours,
    /// and the SVG contains every string of `texts`. Returns the decoded PNG.
    pub fn check_figure(files: &[PathBuf], size: (u32, u32), min_colors: usize, texts: &[&str]) -> Vec<u8> {
        assert_eq!(files.len(), 2);
        assert_eq!(files[0].extension().and_then(|e| e.to_str()), Some("svg"));
        assert_eq!(files[1].extension().and_then(|e| e.to_str()), Some("png"));
        let svg = std::fs::read_to_string(&files[0]).expect("SVG is text");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for t in texts {
            assert!(svg.contains(t), "SVG lacks the text {t:?}");
        }
        let (w, h, rgb) = decode_png(&files[1]);
        assert_eq!((w, h), size);
        let n = distinct_colors(&rgb);
        assert!(n >= min_colors, "PNG has only {n} distinct colours");
        rgb
    }

    /// Copies the figure files into the directory named by the environment
    /// variable `WING_PLOT_KEEP`, when set, to look at them after the test.
    pub fn keep(files: &[PathBuf]) {
        if let Some(dir) = std::env::var_os("WING_PLOT_KEEP") {
            let dir = PathBuf::from(dir);
            std::fs::create_dir_all(&dir).expect("WING_PLOT_KEEP directory");
            for f in files {
                std::fs::copy(f, dir.join(f.file_name().expect("file name"))).expect("copy figure");
            }
        }
    }

    /// Number of pixels of `rgb` that are dark (text, axes, lines) inside the
    /// rectangle `[x0, x1) x [y0, y1)` of an image `w` pixels wide.
    pub fn dark_pixels(rgb: &[u8], w: u32, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> usize {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                let i = 3 * (y * w + x) as usize;
                if rgb[i] < 100 && rgb[i + 1] < 100 && rgb[i + 2] < 100 {
                    n += 1;
                }
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_and_distinct() {
        assert_eq!(tick_label(0.02, 0.01), "0.02");
        assert_eq!(tick_label(0.5, 0.125), "0.5");
        assert_eq!(tick_label(-1e-12, 0.1), "0");
        assert_eq!(tick_label(2e-5, 1e-5), "2e-5");
        assert_eq!(tick_label(150.0, 50.0), "150");
        let labels: Vec<String> = (0..9).map(|i| tick_label(0.1 + 0.0125 * i as f64, 0.0125)).collect();
        let set: std::collections::HashSet<_> = labels.iter().collect();
        assert_eq!(set.len(), labels.len(), "{labels:?}");
    }

    #[test]
    fn suffix_keeps_dots_in_the_stem() {
        assert_eq!(with_suffix(Path::new("out/gait.w4"), "svg"), PathBuf::from("out/gait.w4.svg"));
    }

    #[test]
    fn png_text_renders_without_system_fonts() {
        // The embedded font draws glyphs: a title makes dark pixels in the PNG.
        struct TextOnly;
        impl Figure for TextOnly {
            fn size(&self) -> (u32, u32) {
                (300, 80)
            }
            fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
                root.draw_text("γ(ω) 2π", &text(40), (10, 10)).map_err(de)
            }
        }
        let dir = test_support::temp_dir();
        let files = render(&dir.path().join("text"), &TextOnly).unwrap();
        let rgb = test_support::check_figure(&files, (300, 80), 3, &["γ(ω) 2π"]);
        assert!(test_support::dark_pixels(&rgb, 300, (0, 0, 300, 80)) > 200);
    }
}
