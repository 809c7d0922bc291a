//! Actuator placement (docs/placement.md) against independent oracles: the ordinary gait
//! solvers on the model with the chosen actuators, the fully actuated bound, exhaustive
//! search on a small model; and `wingc place` on the command line, bad input included.

use std::path::{Path, PathBuf};

mod common;
use common::{code, json, num, read_json, stderr, wingc};
use wing_runtime::gait::{solve_at, Branch, Cost, GaitSystem, Method};
use wing_runtime::place::{
    exhaustive, fully_actuated, place, set_gamma, Candidates, Frequencies, Objective, PlaceOptions, Placement,
};
use wing_runtime::BilinearModel;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The triangular pair at a coarse spacing `d` (metres), so that it has few joints.
fn coarse_triangular(d: &str) -> BilinearModel {
    let src = std::fs::read_to_string(root().join("models/triangular.wing")).expect("paper model");
    let src = src.replace("param d = 0.01 [m]", &format!("param d = {d} [m]"));
    assert!(src.contains(&format!("param d = {d} [m]")));
    let m = wing_dsl::compile_source("coarse.wing", &src).expect("parses");
    wing_compiler::build_bilinear(&m).expect("compiles")
}

fn run(model: &BilinearModel, joints: Vec<usize>, count: usize, frequencies: Frequencies) -> Placement {
    let sys = GaitSystem::new(model).expect("gait system");
    let cand = Candidates::new(&model.parts.geometry, joints, false).expect("candidates");
    place(&sys, &cand, &PlaceOptions { count, frequencies }, &mut |_| {}).expect("places")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// `gamma` as a number, infinite when infeasible (for ordering).
fn g(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::INFINITY)
}

#[test]
fn all_candidates_give_the_models_own_gamma_and_the_curve_never_rises() {
    let model = coarse_triangular("0.025");
    let joints = model.parts.geometry.actuated_joints();
    let c = joints.len();
    let p = run(&model, joints, c, Frequencies::Fixed(4.0));
    assert_eq!(p.steps.len(), c);
    // the model as written actuates exactly the candidates: Theorem 1 on its own B (dense)
    let sys = GaitSystem::new(&model).expect("gait system");
    let own = solve_at(&sys, 4.0, &Cost::effort(), Branch::Full, Method::Dense).expect("solves").gamma;
    let last = p.steps.last().expect("steps");
    assert_eq!(last.count, c);
    assert!(close(g(last.gamma), g(own), 1e-9), "M = all: {:?} vs the model's {own:?}", last.gamma);
    for w in p.steps.windows(2) {
        assert!(
            g(w[1].gamma) <= g(w[0].gamma) * (1.0 + 1e-12),
            "gamma rises from M = {} to {}",
            w[0].count,
            w[1].count
        );
        assert!(w[1].lambda_max >= w[0].lambda_max - 1e-12 * w[0].lambda_max.abs());
    }
    // each step's gamma is what the ordinary solver gives with exactly those actuators
    for s in p.steps.iter().step_by(5) {
        let (want, _) = set_gamma(&model, &s.joints, Frequencies::Fixed(4.0)).expect("solves");
        assert!(close(g(s.gamma), g(want), 1e-9) || (s.gamma.is_none() && want.is_none()), "M = {}", s.count);
    }
}

#[test]
fn every_joint_as_candidate_reaches_the_fully_actuated_bound() {
    let model = coarse_triangular("0.05");
    let all: Vec<usize> = (0..model.parts.geometry.joints.len()).collect();
    let n = all.len();
    let p = run(&model, all, n, Frequencies::Fixed(4.0));
    let (full, _) = fully_actuated(&model, Frequencies::Fixed(4.0)).expect("bound");
    let full = full.expect("the fully actuated coarse model swims at w = 4");
    let last = p.steps.last().expect("steps");
    assert!(close(g(last.gamma), full, 1e-9), "M = all joints: {:?} vs {full:e}", last.gamma);
    for s in &p.steps {
        assert!(g(s.gamma) >= full * (1.0 - 1e-9), "M = {}: {:?} below the bound {full:e}", s.count, s.gamma);
    }
}

/// Greedy selection with swaps against every set on 12 candidates: the first two counts are
/// exact by construction (every single joint, every pair), later counts are never better
/// than the optimum, and the gap to it is printed (run with `--nocapture`; docs/placement.md
/// quotes it).
#[test]
fn greedy_with_swaps_against_the_exhaustive_optimum_on_a_small_model() {
    let model = coarse_triangular("0.05");
    let sys = GaitSystem::new(&model).expect("gait system");
    let joints: Vec<usize> = model.parts.geometry.actuated_joints();
    let joints: Vec<usize> = joints.into_iter().take(12).collect();
    assert_eq!(joints.len(), 12, "the coarse model has at least 12 spanwise joints");
    let cand = Candidates::new(&model.parts.geometry, joints.clone(), false).expect("candidates");
    for w in [1.5, 4.0, 9.0] {
        let objective = Objective::new(&sys, &cand, &[w]).expect("objective");
        let p = run(&model, joints.clone(), 4, Frequencies::Fixed(w));
        for m in 1..=4 {
            let (_, best) = exhaustive(&objective, &cand, m).expect("enumerates");
            let found = p.steps[m - 1].lambda_max;
            let gap = (best.lambda - found) / best.lambda.abs();
            eprintln!(
                "w = {w}, M = {m}: greedy lambda_max {found:.6e}, exhaustive {:.6e}, relative gap {gap:.3e}",
                best.lambda
            );
            assert!(gap >= -1e-9, "w = {w}, M = {m}: greedy {found:e} beats the exhaustive optimum {:e}", best.lambda);
            if m <= 2 {
                assert!(gap <= 1e-9, "w = {w}, M = {m}: greedy {found:e}, exhaustive {:e}", best.lambda);
            }
        }
    }
}

#[test]
fn a_searched_placement_matches_the_frequency_search_of_its_sets() {
    let model = coarse_triangular("0.05");
    let joints = model.parts.geometry.actuated_joints();
    let freqs = Frequencies::Search { lo: 0.5, hi: 20.0, grid: 24 };
    let p = run(&model, joints, 6, freqs);
    for s in &p.steps {
        let (want, _) = set_gamma(&model, &s.joints, freqs).expect("searches");
        match (s.gamma, want) {
            (Some(a), Some(b)) => assert!(close(a, b, 1e-5), "M = {}: {a:e} vs the search's {b:e}", s.count),
            (a, b) => assert_eq!(a.is_some(), b.is_some(), "M = {}: {a:?} vs {b:?}", s.count),
        }
    }
}

fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wingc-place-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn the_command_writes_the_curve_the_layout_and_says_from_which_m_a_gait_exists() {
    let dir = out_dir("tri");
    let d = dir.display().to_string();
    let o = wingc(&["place", "triangular", "--count", "8", "--omega", "4", "--out", &d, "--json"]);
    let v = json(&o);
    let curve = v["curve"].as_array().expect("curve");
    assert_eq!(curve.len(), 8);
    for (i, e) in curve.iter().enumerate() {
        assert_eq!(e["count"].as_u64(), Some(i as u64 + 1));
        assert_eq!(e["joints"].as_array().expect("joints").len(), i + 1);
        assert!(e["gamma"].is_null() || num(&e["gamma"]) > 0.0);
    }
    // one actuator of the triangular pair cannot reach v_y at w = 4
    assert!(curve[0]["gamma"].is_null(), "M = 1: {}", curve[0]["gamma"]);
    let full = num(&v["full_gamma"]);
    let from = v["feasible_from"].as_u64().expect("a gait exists by M = 8") as usize;
    for e in &curve[from - 1..] {
        assert!(num(&e["gamma"]) >= full * (1.0 - 1e-9));
    }
    assert!(v["model_hash"].as_str().expect("hash").starts_with("0x"));
    let file = read_json(&dir.join("place.json"));
    assert_eq!(file["curve"], v["curve"]);
    for f in ["curve.csv", "layout.svg", "layout.png", "gamma_of_m.svg", "gamma_of_m.png"] {
        assert!(dir.join(f).is_file(), "{f} written");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn fails(args: &[&str], dir: &Path, says: &str) {
    let o = wingc(args);
    assert_eq!(code(&o), 1, "wingc {}: {}", args.join(" "), stderr(&o));
    assert!(stderr(&o).contains(says), "wingc {}: {}", args.join(" "), stderr(&o));
    assert!(!dir.exists(), "nothing written for a bad request");
}

#[test]
fn bad_requests_fail_clearly_and_write_nothing() {
    let dir = out_dir("bad");
    let d = dir.display().to_string();
    let model = root().join("models/triangular.wing").display().to_string();
    fails(&["place", &model, "--count", "100000", "--omega", "4", "--out", &d], &dir, "above the number of candidate");
    fails(&["place", &model, "--count", "2", "--omega", "4", "--candidates", "", "--out", &d], &dir, "empty");
    for unbalanced in ["(", "(root, chordwise", "root)"] {
        let args = ["place", &model, "--count", "2", "--omega", "4", "--candidates", unbalanced, "--out", &d];
        fails(&args, &dir, "unbalanced parentheses");
    }
    fails(
        &["place", &model, "--count", "2", "--omega", "4", "--candidates", "spanwise(sp <= -1 [m])", "--out", &d],
        &dir,
        "selects no joint",
    );
    fails(&["place", &model, "--count", "3", "--omega", "4", "--symmetric", "--out", &d], &dir, "even");
    fails(&["place", &model, "--count", "0", "--omega", "4", "--out", &d], &dir, "at least 1");
}

#[test]
fn the_designs_place_with_chosen_candidates_and_mirror_pairs() {
    let manta = root().join("models/designs/manta.wing").display().to_string();
    let v = json(&wingc(&["place", &manta, "--count", "4", "--omega", "4", "--symmetric", "--json"]));
    let curve = v["curve"].as_array().expect("curve");
    assert_eq!(curve.iter().map(|e| e["count"].as_u64().unwrap_or(0)).collect::<Vec<_>>(), vec![2, 4]);
    assert_eq!(v["symmetric"], true);
    let fin = root().join("models/designs/graded_fin.wing").display().to_string();
    let v =
        json(&wingc(&["place", &fin, "--count", "3", "--omega", "4", "--candidates", "(root, chordwise)", "--json"]));
    assert_eq!(v["curve"].as_array().expect("curve").len(), 3);
    let n_cand = v["candidates"].as_array().expect("candidates").len();
    assert!(n_cand > 3, "{n_cand} candidates");
}
