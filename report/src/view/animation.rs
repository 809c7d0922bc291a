//! An animated GIF of a [`ViewScene`] for reports, where no WebGL runs: every frame is the
//! scene at one key, drawn by a small z-buffered rasterizer from the player's default
//! viewpoint (front right, above), flat-shaded in a fixed palette (docs/view.md).

use super::scene::ViewScene;
use crate::error::ReportError;

/// Shade levels of the wing and of the body colour in the palette.
const WING_LEVELS: usize = 64;
const BODY_LEVELS: usize = 32;
/// Palette entry of the background, then the wing shades, then the body shades.
const BACKGROUND: u8 = 0;
const WING_BASE: usize = 1;
const BODY_BASE: usize = WING_BASE + WING_LEVELS;

/// The view direction: the player's default orbit angles (docs/view.md).
const YAW: f64 = -0.9;
const PITCH: f64 = 0.35;
/// Direction of the light (glTF axes, normalized when used).
const LIGHT: [f64; 3] = [-0.7, 0.45, 0.55];

/// Linear RGB of the wing and the body (the `.glb`'s materials).
const WING_RGB: [f64; 3] = [0.16, 0.42, 0.80];
const BODY_RGB: [f64; 3] = [0.55, 0.55, 0.58];
const BACKGROUND_RGB: [u8; 3] = [244, 245, 247];

/// The palette `[r, g, b, ...]`: background, wing shades, body shades (gamma 2.2 as in the
/// player).
fn palette() -> Vec<u8> {
    let mut p = BACKGROUND_RGB.to_vec();
    let shade = |rgb: [f64; 3], levels: usize, p: &mut Vec<u8>| {
        for l in 0..levels {
            let s = 0.35 + 0.65 * l as f64 / (levels - 1) as f64;
            p.extend(rgb.map(|c| ((c * s).powf(1.0 / 2.2) * 255.0).round().clamp(0.0, 255.0) as u8));
        }
    };
    shade(WING_RGB, WING_LEVELS, &mut p);
    shade(BODY_RGB, BODY_LEVELS, &mut p);
    p
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn normalize(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        a.map(|c| c / l)
    } else {
        a
    }
}

/// Rotates `v` by the unit quaternion `q = [x, y, z, w]`.
fn rotate(q: [f32; 4], v: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = q.map(f64::from);
    let t = cross([x, y, z], v).map(|c| 2.0 * c);
    let u = cross([x, y, z], t);
    [v[0] + w * t[0] + u[0], v[1] + w * t[1] + u[1], v[2] + w * t[2] + u[2]]
}

/// One frame's triangles in world coordinates with their palette base and levels.
fn world_triangles(scene: &ViewScene, key: usize) -> Vec<([[f64; 3]; 3], usize, usize)> {
    let q = scene.rotations.as_ref().map(|r| r[key]).unwrap_or([0.0, 0.0, 0.0, 1.0]);
    let to_world = |p: [f32; 3]| rotate(q, p.map(f64::from));
    let mut out = Vec::new();
    let body: Vec<[f64; 3]> = scene.body.positions.iter().map(|p| to_world(*p)).collect();
    for t in &scene.body.triangles {
        out.push((t.map(|i| body[i as usize]), BODY_BASE, BODY_LEVELS));
    }
    for w in 0..scene.wings.len() {
        let pos: Vec<[f64; 3]> = scene.wing_at_key(w, key).into_iter().map(to_world).collect();
        for t in &scene.wings[w].triangles {
            out.push((t.map(|i| pos[i as usize]), WING_BASE, WING_LEVELS));
        }
    }
    out
}

/// The camera: orthographic, looking at `centre` from the default orbit angles.
struct Camera {
    centre: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
    toward: [f64; 3],
    scale: f64,
    width: usize,
    height: usize,
}

impl Camera {
    fn fit(scene: &ViewScene, width: usize, height: usize) -> Camera {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let all = scene.body.positions.iter().chain(scene.wings.iter().flat_map(|w| w.positions.iter()));
        for p in all {
            for ((l, h), v) in lo.iter_mut().zip(hi.iter_mut()).zip(p) {
                *l = l.min(f64::from(*v));
                *h = h.max(f64::from(*v));
            }
        }
        let centre = [0, 1, 2].map(|c| 0.5 * (lo[c] + hi[c]));
        // the eye direction of the player's orbit; up stays +Y
        let toward = [PITCH.cos() * YAW.sin(), PITCH.sin(), PITCH.cos() * YAW.cos()];
        let right = normalize(cross([0.0, 1.0, 0.0], toward));
        let up = cross(toward, right);
        // the rest shape's extent on the screen, with room for the motion (its largest
        // displacement is a fraction of the span, so a margin of a quarter of the extent)
        let corners = (0..8).map(|c| [0, 1, 2].map(|k| if (c >> k) & 1 == 0 { lo[k] } else { hi[k] }));
        let (mut half_w, mut half_h) = (1e-9f64, 1e-9f64);
        for p in corners {
            let d = sub(p, centre);
            half_w = half_w.max(dot(d, right).abs());
            half_h = half_h.max(dot(d, up).abs());
        }
        let scale = (0.5 * width as f64 / half_w).min(0.5 * height as f64 / half_h) / 1.25;
        Camera { centre, right, up, toward, scale, width, height }
    }

    /// Pixel coordinates and depth (larger is nearer) of `p`.
    fn project(&self, p: [f64; 3]) -> [f64; 3] {
        let d = sub(p, self.centre);
        [
            0.5 * self.width as f64 + self.scale * dot(d, self.right),
            0.5 * self.height as f64 - self.scale * dot(d, self.up),
            dot(d, self.toward),
        ]
    }
}

/// The scene at key `key` as palette indices, `width x height`, row by row.
pub fn render_key(scene: &ViewScene, key: usize, width: usize, height: usize) -> Vec<u8> {
    let cam = Camera::fit(scene, width, height);
    let light = normalize(LIGHT);
    let mut pixels = vec![BACKGROUND; width * height];
    let mut depth = vec![f64::NEG_INFINITY; width * height];
    for (tri, base, levels) in world_triangles(scene, key) {
        let n = normalize(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])));
        let shade = dot(n, light).abs();
        let colour = (base + (shade * (levels - 1) as f64).round() as usize) as u8;
        let [a, b, c] = tri.map(|p| cam.project(p));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if area.abs() < 1e-12 {
            continue;
        }
        let x0 = a[0].min(b[0]).min(c[0]).floor().max(0.0) as usize;
        let x1 = (a[0].max(b[0]).max(c[0]).ceil() as usize).min(width.saturating_sub(1));
        let y0 = a[1].min(b[1]).min(c[1]).floor().max(0.0) as usize;
        let y1 = (a[1].max(b[1]).max(c[1]).ceil() as usize).min(height.saturating_sub(1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) / area;
                let w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * a[2] + w1 * b[2] + w2 * c[2];
                let i = y * width + x;
                if z > depth[i] {
                    depth[i] = z;
                    pixels[i] = colour;
                }
            }
        }
    }
    pixels
}

/// An endlessly looping GIF of one period in `frames` frames (a divisor of the scene's
/// key count), `width x height` pixels; the period is played in `max(T, 2 s)`.
pub fn animation_gif(scene: &ViewScene, width: u16, height: u16, frames: usize) -> Result<Vec<u8>, ReportError> {
    let keys = scene.times.len().saturating_sub(1);
    if keys == 0 || keys.checked_rem(frames) != Some(0) {
        return Err(ReportError::Invalid(format!("{frames} frames do not divide the {keys} keys of the view")));
    }
    let err = |e: gif::EncodingError| ReportError::Failed(format!("animated GIF: {e}"));
    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, width, height, &palette()).map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        let delay = (100.0 * scene.period.max(2.0) / frames as f64).round().clamp(2.0, 6000.0) as u16;
        for f in 0..frames {
            let pixels = render_key(scene, f * keys / frames, usize::from(width), usize::from(height));
            let frame =
                gif::Frame { delay, width, height, buffer: std::borrow::Cow::Owned(pixels), ..Default::default() };
            enc.write_frame(&frame).map_err(err)?;
        }
    }
    Ok(out)
}
