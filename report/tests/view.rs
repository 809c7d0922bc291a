//! The 3D views (docs/view.md) read back with an independent glTF reader (the `gltf`
//! crate, which validates the document): meshes, accessor counts and bounds, the
//! animation over exactly one period, and the motion against the gait's own snapshots and
//! the mode's shape; the animated GIF decoded with the `gif` crate.

use gltf::animation::util::ReadOutputs;
use wing_report::gait_out::{solve_optimal, SolveOptions, Target};
use wing_report::view::animation::animation_gif;
use wing_report::view::glb::glb_bytes;
use wing_report::view::scene::{body_quaternion, AUTO_PEAK_FRACTION};
use wing_report::view::{Motion, ViewOptions, ViewScene};
use wing_runtime::gait::{GaitResult, GaitSystem};
use wing_runtime::modes::natural_modes;
use wing_runtime::BilinearModel;

fn model(name: &str) -> BilinearModel {
    let params = wing_models::default_params(name).expect("compiled-in model");
    wing_models::bilinear_at(name, &params).expect("parameters").expect("model")
}

fn optimal(bil: &BilinearModel, w: f64) -> GaitResult {
    let sys = GaitSystem::new(bil).expect("gait system");
    solve_optimal(&sys, Target::At(w), &SolveOptions::effort()).expect("optimal gait")
}

/// The file read back: the document and its binary chunk.
fn parse(bytes: &[u8]) -> (gltf::Document, Vec<u8>) {
    let g = gltf::Gltf::from_slice(bytes).expect("a valid glTF binary");
    (g.document, g.blob.expect("a BIN chunk"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Every mesh: vertex count, index count, the POSITION bounds against the data, and the
/// morph targets (count, length); returns each wing's rest positions and targets by name.
#[allow(clippy::type_complexity)]
fn check_meshes(
    doc: &gltf::Document,
    blob: &[u8],
    targets: usize,
) -> Vec<(String, Vec<[f32; 3]>, Vec<[u32; 3]>, Vec<Vec<[f32; 3]>>)> {
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        let name = mesh.name().unwrap_or("").to_string();
        for prim in mesh.primitives() {
            assert_eq!(prim.mode(), gltf::mesh::Mode::Triangles);
            let r = prim.reader(|_| Some(blob));
            let pos: Vec<[f32; 3]> = r.read_positions().expect("positions").collect();
            let idx: Vec<u32> = r.read_indices().expect("indices").into_u32().collect();
            assert_eq!(idx.len() % 3, 0);
            assert!(idx.iter().all(|&i| (i as usize) < pos.len()), "{name}: an index out of range");
            let acc = prim.get(&gltf::Semantic::Positions).expect("POSITION");
            assert_eq!(acc.count(), pos.len());
            let (min, max) = (acc.min().expect("min"), acc.max().expect("max"));
            for c in 0..3 {
                let lo = pos.iter().map(|p| p[c]).fold(f32::INFINITY, f32::min);
                let hi = pos.iter().map(|p| p[c]).fold(f32::NEG_INFINITY, f32::max);
                assert_eq!(min[c].as_f64().expect("number") as f32, lo, "{name}: min of component {c}");
                assert_eq!(max[c].as_f64().expect("number") as f32, hi, "{name}: max of component {c}");
            }
            let t: Vec<Vec<[f32; 3]>> = r
                .read_morph_targets()
                .map(|(p, _, _)| p.expect("target positions").collect::<Vec<[f32; 3]>>())
                .collect();
            if name == "body" {
                assert!(t.is_empty(), "the body has no morph targets");
                assert_eq!((pos.len(), idx.len()), (8, 36), "the body is a box");
            } else {
                assert_eq!(t.len(), targets, "{name}: morph targets");
                assert!(t.iter().all(|t| t.len() == pos.len()));
                let tri = idx.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                out.push((name.clone(), pos, tri, t));
            }
        }
    }
    out
}

/// The animation read back: key times, each wing's weights by node name, the rotations.
type Keyed = (Vec<f32>, Vec<(String, Vec<f32>)>, Option<Vec<[f32; 4]>>);

/// The animation's channels: key times (one period) and the outputs per target path.
fn animation(doc: &gltf::Document, blob: &[u8]) -> Keyed {
    let anim = doc.animations().next().expect("an animation");
    let mut times = None;
    let mut weights = Vec::new();
    let mut rotations = None;
    for ch in anim.channels() {
        let r = ch.reader(|_| Some(blob));
        let input: Vec<f32> = r.read_inputs().expect("inputs").collect();
        if let Some(t) = &times {
            assert_eq!(t, &input, "every channel keys the same instants");
        }
        times = Some(input);
        let node = ch.target().node().name().unwrap_or("").to_string();
        match r.read_outputs().expect("outputs") {
            ReadOutputs::MorphTargetWeights(w) => weights.push((node, w.into_f32().collect())),
            ReadOutputs::Rotations(q) => {
                assert_eq!(node, "model", "the body frame rotates");
                rotations = Some(q.into_f32().collect());
            }
            _ => panic!("unexpected channel"),
        }
    }
    (times.expect("channels"), weights, rotations)
}

#[test]
fn optimal_gait_view_reads_back_and_moves_like_the_gait() {
    let bil = model("triangular");
    let g = &bil.parts.geometry;
    let gait = optimal(&bil, 4.0);
    let scene =
        ViewScene::build(g, &bil.parts.name, &Motion::Gait { gait: &gait, higher: &[] }, &ViewOptions::default())
            .expect("scene");
    let bytes = glb_bytes(&scene, &serde_json::json!({"model": "triangular"})).expect("glb");
    let (doc, blob) = parse(&bytes);
    assert_eq!(doc.scenes().count(), 1);
    assert_eq!(doc.nodes().count(), 2 + g.wings.len());

    let wings = check_meshes(&doc, &blob, 2);
    assert_eq!(wings.len(), 2);
    for (w, info) in wings.iter().zip(&g.wings) {
        assert_eq!(w.0, info.name);
        let rows = g.masses[info.first_mass..info.first_mass + info.n_masses].iter().filter(|m| m.span_index == 1);
        assert_eq!(w.1.len(), info.n_masses + rows.count(), "{}: masses plus one root point per row", w.0);
    }

    // the animation spans exactly one period, from 0
    let (times, weights, rotations) = animation(&doc, &blob);
    let period = 2.0 * std::f64::consts::PI / gait.omega;
    assert_eq!(times[0], 0.0);
    assert!(close(*times.last().expect("keys") as f64, period, 1e-6), "last key {times:?} vs T = {period}");
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(weights.len(), 2, "one weights channel per wing");

    // oracle: the gait's snapshots theta(t) at t = 0, T/4, T/2, 3T/4, computed by the runtime
    let s = scene.exaggeration;
    let keys = times.len() - 1;
    let n = g.n_masses();
    for (si, snap) in gait.theta.snapshots.iter().enumerate() {
        let key = si * keys / 4;
        for (wi, (name, rest, _, targets)) in wings.iter().enumerate() {
            let wt = &weights.iter().find(|w| &w.0 == name).expect("weights of the wing").1[2 * key..2 * key + 2];
            let info = &g.wings[wi];
            // the masses follow the root points in each wing's vertex list
            let first = rest.len() - info.n_masses;
            for m in 0..info.n_masses {
                let v = first + m;
                let y = rest[v][1] + wt[0] * targets[0][v][1] + wt[1] * targets[1][v][1];
                let want = s * snap.theta[info.first_mass + m];
                assert!(
                    (f64::from(y) - want).abs()
                        <= 1e-5 * (s * gait.theta.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max)),
                    "{name} mass {m} at t = {} T: {y} vs {want}",
                    snap.fraction
                );
            }
            for v in 0..first {
                assert!(targets.iter().all(|t| t[v] == [0.0; 3]), "root points stay on the body");
            }
        }
        let rot = rotations.as_ref().expect("the triangular model's body rotates");
        let [yaw, roll, pitch] = [snap.theta[n], snap.theta[n + 1], snap.theta[n + 2]].map(|a| s * a);
        let want = body_quaternion(yaw, roll, pitch);
        assert!(rot[key].iter().zip(want).all(|(a, b)| (f64::from(*a) - b).abs() < 1e-5), "rotation at key {key}");
    }

    // the automatic exaggeration: the largest displacement is the documented fraction of the span
    let span = g.wings.iter().flat_map(|w| w.planform.iter().map(|p| p[0])).fold(0.0, f64::max);
    assert!(close(scene.exaggeration * scene.peak_displacement, AUTO_PEAK_FRACTION * span, 1e-9));
    // oracle of the peak: the gait's largest mass amplitude, plus the pitch amplitude times
    // the reach of the farthest mass (the triangular gait neither yaws nor rolls)
    let amp = gait.theta.masses.iter().map(|m| m.value.amplitude).fold(0.0, f64::max);
    let reach = g.masses.iter().map(|m| m.position.iter().map(|c| c * c).sum::<f64>().sqrt()).fold(0.0, f64::max);
    let angles = gait.theta.angles.iter().map(|a| a.value.amplitude).fold(0.0, f64::max);
    assert!(scene.peak_displacement <= amp + angles * reach + 1e-12);
    assert!(scene.peak_displacement >= amp, "{} < {amp}", scene.peak_displacement);
    // ... and the file says so
    let extras = doc.as_json().asset.extras.as_ref().expect("asset extras").get().to_string();
    let extras: serde_json::Value = serde_json::from_str(&extras).expect("JSON extras");
    assert_eq!(extras["exaggeration"].as_f64(), Some(scene.exaggeration));
    assert!(close(extras["period_s"].as_f64().expect("period"), period, 1e-12));
}

#[test]
fn rectangular_wing_covers_its_lattice_and_a_mode_animates_its_shape() {
    let bil = model("high_aspect_single");
    let g = &bil.parts.geometry;
    let modes = natural_modes(&bil).expect("modes");
    let mode = modes.elastic().nth(1).expect("a second elastic mode");
    let opts = ViewOptions { exaggeration: Some(0.01), ..ViewOptions::default() };
    let scene = ViewScene::build(g, &bil.parts.name, &Motion::Mode { mode, number: 2 }, &opts).expect("scene");
    assert_eq!(scene.exaggeration, 0.01);
    let bytes = glb_bytes(&scene, &serde_json::json!({})).expect("glb");
    let (doc, blob) = parse(&bytes);
    let wings = check_meshes(&doc, &blob, 1);
    let (_, rest, tri, targets) = &wings[0];

    // a 14 x 14 lattice plus its root column: 14 x 13 squares, two triangles each, which
    // tile the rectangle from the root line to the tip and from the first to the last row
    let info = &g.wings[0];
    let d = info.spacing;
    let spans = g.masses.iter().map(|m| m.span_index).max().expect("masses");
    let rows = g.masses.iter().map(|m| m.row).max().expect("masses") + 1;
    assert_eq!(tri.len(), 2 * spans * (rows - 1));
    let area: f64 = tri
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| rest[i as usize].map(f64::from));
            // the wing lies in the glTF X-Z plane at rest
            0.5 * ((b[0] - a[0]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[0] - a[0])).abs()
        })
        .sum();
    let want = (spans as f64 * d) * ((rows - 1) as f64 * d);
    assert!(close(area, want, 1e-6), "area {area} vs {want}");

    // the period of the mode, and its shape at t = T/4 (sin = 1), scaled by the factor
    let (times, weights, _) = animation(&doc, &blob);
    let period = 2.0 * std::f64::consts::PI / mode.omega;
    assert!(close(*times.last().expect("keys") as f64, period, 1e-6));
    let quarter = (times.len() - 1) / 4;
    let w = weights[0].1[quarter];
    assert!((w - 1.0).abs() < 1e-6);
    let first = rest.len() - info.n_masses;
    for m in 0..info.n_masses {
        let y = rest[first + m][1] + w * targets[0][first + m][1];
        assert!((f64::from(y) - 0.01 * mode.shape[m]).abs() < 1e-6, "mass {m}");
    }
}

#[test]
fn at_rest_there_is_no_animation_and_bad_options_are_refused() {
    let bil = model("high_aspect_single");
    let g = &bil.parts.geometry;
    let scene = ViewScene::build(g, &bil.parts.name, &Motion::Rest, &ViewOptions::default()).expect("scene");
    let (doc, blob) = parse(&glb_bytes(&scene, &serde_json::json!({})).expect("glb"));
    assert_eq!(doc.animations().count(), 0);
    check_meshes(&doc, &blob, 0);
    for opts in [
        ViewOptions { exaggeration: Some(-1.0), ..ViewOptions::default() },
        ViewOptions { keys: 6, ..ViewOptions::default() },
    ] {
        assert!(ViewScene::build(g, &bil.parts.name, &Motion::Rest, &opts).is_err(), "{opts:?}");
    }
    // a gait of another model does not fit
    let other = model("triangular");
    let gait = optimal(&other, 4.0);
    let err = ViewScene::build(g, &bil.parts.name, &Motion::Gait { gait: &gait, higher: &[] }, &ViewOptions::default());
    assert!(err.is_err());
    // a gait.json edited by hand: a mass index out of range, or one mass twice, is an error
    let own = optimal(&bil, 4.0);
    let n = own.theta.masses.len();
    for (k, index) in [(0, n), (1, 0)] {
        let mut edited = own.clone();
        edited.theta.masses[k].index = index;
        let motion = Motion::Gait { gait: &edited, higher: &[] };
        let Err(e) = ViewScene::build(g, &bil.parts.name, &motion, &ViewOptions::default()) else {
            panic!("mass {k} given index {index} was accepted")
        };
        assert!(e.to_string().contains("out of range or repeated"), "{e}");
    }
    // the right total with one body angle traded for a mass (index n) is refused too: the
    // angles would land past the end of theta (the triangle's rotation is free)
    assert!(!gait.theta.angles.is_empty(), "the case needs a model with free rotation");
    let mut traded = gait.clone();
    let mut extra = traded.theta.masses[0].clone();
    extra.index = traded.theta.masses.len();
    traded.theta.masses.push(extra);
    traded.theta.angles.pop();
    let motion = Motion::Gait { gait: &traded, higher: &[] };
    let Err(e) = ViewScene::build(&other.parts.geometry, &other.parts.name, &motion, &ViewOptions::default()) else {
        panic!("a gait with a body angle traded for a mass was accepted")
    };
    assert!(e.to_string().contains("masses and"), "{e}");
}

#[test]
fn animated_gif_shows_the_wing_moving() {
    let bil = model("triangular");
    let gait = optimal(&bil, 8.0);
    let scene = ViewScene::build(
        &bil.parts.geometry,
        &bil.parts.name,
        &Motion::Gait { gait: &gait, higher: &[] },
        &ViewOptions::default(),
    )
    .expect("scene");
    let bytes = animation_gif(&scene, 240, 160, 16).expect("gif");
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(bytes.as_slice()).expect("a GIF");
    assert_eq!((dec.width(), dec.height()), (240, 160));
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().expect("frame") {
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 16);
    for f in &frames {
        // wing-blue pixels: blue well above red
        let blue = f.chunks(4).filter(|p| i32::from(p[2]) > i32::from(p[0]) + 40).count();
        assert!(blue > 240 * 160 / 50, "a frame with {blue} wing pixels");
    }
    assert!(frames.windows(2).all(|w| w[0] != w[1]), "consecutive frames differ: the wing moves");
    assert!(animation_gif(&scene, 240, 160, 7).is_err(), "7 frames do not divide 64 keys");
}

/// `A x = b` by Gaussian elimination with partial pivoting (the test's own solver).
fn solve_dense(
    mut a: Vec<Vec<num_complex::Complex64>>,
    mut b: Vec<num_complex::Complex64>,
) -> Vec<num_complex::Complex64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].norm().total_cmp(&a[j][c].norm())).expect("rows");
        a.swap(c, p);
        b.swap(c, p);
        let (top, rest) = a.split_at_mut(c + 1);
        let pivot = &top[c];
        for (r, row) in rest.iter_mut().enumerate() {
            let f = row[c] / pivot[c];
            for (x, p) in row[c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            let v = b[c];
            b[c + 1 + r] -= f * v;
        }
    }
    let mut x = vec![num_complex::Complex64::new(0.0, 0.0); n];
    for r in (0..n).rev() {
        let s: num_complex::Complex64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

#[test]
fn two_harmonic_gait_moves_as_the_sum_of_its_harmonics() {
    use num_complex::Complex64 as C;
    use wing_runtime::gait::result::{InputHarmonic, ReIm};
    let bil = model("triangular");
    let g = &bil.parts.geometry;
    let mut gait = optimal(&bil, 4.0);
    // a second harmonic of order 5 made by hand from the first: another phase per actuator
    let z1 = gait.z();
    let z5: Vec<C> = z1.iter().enumerate().map(|(j, z)| z * C::from_polar(0.4, 0.7 + 0.3 * j as f64)).collect();
    let entry = |z: &[C]| z.iter().map(|v| ReIm { re: v.re, im: v.im }).collect();
    gait.harmonics =
        Some(vec![InputHarmonic { order: 1, inputs: entry(&z1) }, InputHarmonic { order: 5, inputs: entry(&z5) }]);
    // without the fifth harmonic's shape the view is refused rather than showing less
    let plain = Motion::Gait { gait: &gait, higher: &[] };
    assert!(ViewScene::build(g, &bil.parts.name, &plain, &ViewOptions::default()).is_err());

    let higher = wing_report::view::harmonic_shapes(&bil, &gait).expect("shapes");
    assert_eq!(higher.iter().map(|h| h.order).collect::<Vec<_>>(), [5]);
    let motion = Motion::Gait { gait: &gait, higher: &higher };
    let scene = ViewScene::build(g, &bil.parts.name, &motion, &ViewOptions::default()).expect("scene");
    let bytes = glb_bytes(&scene, &serde_json::json!({"model": "triangular"})).expect("glb");
    let (doc, blob) = parse(&bytes);
    let wings = check_meshes(&doc, &blob, 4);
    let (times, weights, rotations) = animation(&doc, &blob);
    // 16 keys per period of the fifth harmonic: 80, rounded up to a multiple of 64
    assert_eq!(times.len(), 129, "keys");
    let period = 2.0 * std::f64::consts::PI / gait.omega;
    assert!(close(*times.last().expect("keys") as f64, period, 1e-6));

    // oracle of the fifth harmonic's shape: A(5w) th = B z5 solved densely here
    let sys = GaitSystem::new(&bil).expect("gait system");
    let a = sys.dynamic_matrix(5.0 * gait.omega).expect("dense");
    let n_t = sys.n_theta;
    let rows = (0..n_t).map(|i| (0..n_t).map(|j| a[(i, j)]).collect()).collect();
    let rhs = (0..n_t)
        .map(|i| (0..sys.n_inputs).map(|j| z5[j] * sys.dense.as_ref().expect("dense").b[(i, j)]).sum())
        .collect();
    let th5 = solve_dense(rows, rhs);
    let th1 = gait.theta.theta();
    let s = scene.exaggeration;
    let n = g.n_masses();
    let keys = times.len() - 1;
    let scale = th1.iter().chain(&th5).take(n).map(|v| v.norm()).fold(0.0, f64::max);
    let mut peak = 0.0f64;
    for key in [0, keys / 4, keys / 2, 3 * keys / 4, 7] {
        let t = f64::from(times[key]);
        assert!(close(t, period * key as f64 / keys as f64, 1e-6));
        // the first harmonic by the gait's own snapshot where there is one
        let first: Vec<f64> = match gait.theta.snapshots.iter().find(|sn| sn.fraction * keys as f64 == key as f64) {
            Some(sn) => sn.theta.clone(),
            None => th1.iter().map(|v| (v * C::from_polar(1.0, gait.omega * t)).re).collect(),
        };
        let want: Vec<f64> =
            first.iter().zip(&th5).map(|(a, b)| a + (b * C::from_polar(1.0, 5.0 * gait.omega * t)).re).collect();
        peak = peak.max(want[..n].iter().fold(0.0, |m, v| m.max(v.abs())));
        for (wi, (name, rest, _, targets)) in wings.iter().enumerate() {
            let wt = &weights.iter().find(|w| &w.0 == name).expect("weights").1[4 * key..4 * key + 4];
            let info = &g.wings[wi];
            let first_v = rest.len() - info.n_masses;
            for m in 0..info.n_masses {
                let v = first_v + m;
                let y: f32 = rest[v][1] + (0..4).map(|k| wt[k] * targets[k][v][1]).sum::<f32>();
                let want = s * want[info.first_mass + m];
                assert!((f64::from(y) - want).abs() <= 1e-5 * s * scale, "{name} mass {m} at key {key}: {y} vs {want}");
            }
        }
        let rot = rotations.as_ref().expect("the body rotates");
        let q = body_quaternion(s * want[n], s * want[n + 1], s * want[n + 2]);
        assert!(rot[key].iter().zip(q).all(|(a, b)| (f64::from(*a) - b).abs() < 1e-5), "rotation at key {key}");
    }
    // the exaggeration is set by the summed motion
    assert!(scene.peak_displacement >= peak * (1.0 - 1e-12), "{} < {peak}", scene.peak_displacement);
    let span = g.wings.iter().flat_map(|w| w.planform.iter().map(|p| p[0])).fold(0.0, f64::max);
    assert!(close(scene.exaggeration * scene.peak_displacement, AUTO_PEAK_FRACTION * span, 1e-9));
    // the GIF follows the same keys: 32 frames divide 128
    assert!(animation_gif(&scene, 120, 80, 32).is_ok());
}
