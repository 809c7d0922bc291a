//! scratch
use std::time::Instant;
use wing_runtime::gait::*;
use wing_runtime::modes::natural_modes;
use wing_runtime::BilinearModel;

fn load(name: &str, k: Option<f64>) -> BilinearModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models").join(name);
    let m = wing_dsl::compile_file(&path).expect("model checks");
    let sym = wing_compiler::compile(&m).expect("compiles");
    let mut p = sym.default_params();
    if let Some(k) = k {
        let i = sym.tunables.iter().position(|t| t.name == "k").expect("k");
        p[i] = k;
    }
    sym.evaluate(&p).expect("evaluates")
}

#[test]
fn explore() {
    let t = Instant::now();
    let m0 = load("triangular.wing", None);
    println!("load {:?}", t.elapsed());
    let modes = natural_modes(&m0).expect("modes");
    let k0 = m0.parts.geometry.joints[0].stiffness;
    let w1 = modes.first_elastic_omega().unwrap();
    println!("k0 {k0} rigid {} {} w1 {w1} split {:?}", modes.rigid_expected, modes.rigid_detected, modes.split_check);
    let kc = k0 * (4.0 / w1).powi(2);
    let m = load("triangular.wing", Some(kc));
    let modes = natural_modes(&m).expect("modes");
    println!("kc {kc}: first modes {:?}", modes.elastic().take(6).map(|x| (x.omega, x.class)).collect::<Vec<_>>());
    std::fs::write("/tmp/h3scratch/triangular.json", serde_json::to_string(&m).unwrap()).unwrap();
    if std::env::var("H3_REFINED").is_ok() {
        let mr = wing_dsl::compile_file(std::path::Path::new("/tmp/h3scratch/triangular_d005.wing")).expect("checks");
        let sym = wing_compiler::compile(&mr).expect("compiles");
        let mut p = sym.default_params();
        let i = sym.tunables.iter().position(|t| t.name == "k").expect("k");
        p[i] = kc;
        let mr = sym.evaluate(&p).unwrap();
        println!("refined n_theta {}", mr.n_theta());
        std::fs::write("/tmp/h3scratch/triangular_d005.json", serde_json::to_string(&mr).unwrap()).unwrap();
    }
    let sys = GaitSystem::new(&m).expect("sys");
    println!(
        "n_theta {} l {} a_y {} v_y {} sparse nnz {:?} defect {:?}",
        sys.n_theta,
        sys.n_inputs,
        sys.a_y,
        sys.v_y,
        sys.sparse.as_ref().map(|s| s.nnz()),
        sys.symmetry_defect()
    );
    for w in [4.0, 8.0] {
        let t = Instant::now();
        let r = optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("gait");
        println!("w={w}: {:?} gamma {:?} branch {:?} sym {:?} anti {:?} roll {:?} pitch {:?} yaw {:?} checks {:?} waves {:?} branches {:?}", t.elapsed(), r.gamma, r.branch, r.theta.symmetric_fraction, r.theta.antisymmetric_fraction, r.theta.roll, r.theta.pitch, r.theta.yaw, r.checks, r.theta.wave_counts.iter().map(|w| (w.wing, w.station.clone(), w.waves)).collect::<Vec<_>>(), r.branches);
        let full = optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Full, Method::Dense).expect("gait");
        println!("   full dense gamma {:?} sym {:?}", full.gamma, full.theta.symmetric_fraction);
    }
    {
        let sp = sys.sparse.as_ref().unwrap();
        let t = Instant::now();
        let f = sp.factor(4.0).unwrap();
        println!("sparse factor {:?}", t.elapsed());
        let mut x = vec![num_complex::Complex64::new(1.0, 0.0); sys.n_theta];
        let t = Instant::now();
        for _ in 0..100 {
            f.solve(&mut x);
        }
        println!("solve {:?}", t.elapsed() / 100);
        let mut y = x.clone();
        let t = Instant::now();
        for _ in 0..100 {
            f.apply_h(&x, &mut y);
        }
        println!("apply_h {:?}", t.elapsed() / 100);
        println!(
            "lambda core nnz {} q core nnz {} j0 {} d {} k {}",
            m.lambda.core.nnz(),
            m.q_y.core.nnz(),
            m.parts.j0.core.nnz(),
            m.parts.d.core.nnz(),
            m.parts.k.core.nnz()
        );
    }
    for w in [0.3, 4.0, 8.0, 40.0] {
        let t = Instant::now();
        let mut fac = Factored::new(&sys, w).unwrap();
        let t1 = t.elapsed();
        let z = vec![num_complex::Complex64::new(1.0, 0.0); sys.n_inputs];
        let mut out = z.clone();
        let t = Instant::now();
        for _ in 0..10 {
            fac.apply_y(&sys, &z, &mut out);
        }
        let t2 = t.elapsed() / 10;
        let t = Instant::now();
        let p = wing_runtime::gait::theorem1::solve_factored(
            &sys,
            &mut fac,
            &Cost::effort(),
            Branch::Symmetric,
            Method::Lanczos,
        )
        .unwrap();
        let t3 = t.elapsed();
        println!(
            "w {w}: factor {t1:?} apply_y {t2:?} lanczos sym {t3:?} lanczos? {} res {}",
            p.lanczos, p.eigen_residual
        );
    }
    if std::env::var("H3_SEARCH").is_err() {
        return;
    }
    if std::env::var("H3_SEQ").is_ok() {
        faer::set_global_parallelism(faer::Par::Seq);
    }
    let t = Instant::now();
    let mut opts = SearchOptions::new(&sys, 0.2, 50.0);
    let r = optimal_search(&sys, &opts, None).expect("search");
    let c = r.curve.as_ref().unwrap();
    println!(
        "search {:?}: w* {:?} gamma {:?} branch {:?} minima {:?} crossings {:?} evals {}",
        t.elapsed(),
        c.optimum_omega,
        c.optimum_gamma,
        c.optimum_branch,
        c.local_minima,
        c.crossings,
        c.evaluations
    );
    for p in &c.points {
        println!("  {:.4} {:?} {:?}", p.omega, p.gamma_sym, p.gamma_anti);
    }
    opts.grid = 24;
    for name in ["high_aspect_single.wing", "low_aspect_single.wing"] {
        let m = load(name, None);
        let sys = GaitSystem::new(&m).expect("sys");
        let bg = basic_gait(&sys).expect("basic");
        let r = basic_result(&sys, &bg, Some(4.0));
        println!(
            "{name}: lambda {} min_omega {} waves {:?} info {:?}",
            bg.lambda_o, bg.min_omega, r.theta.wave_counts, r.basic
        );
    }
}
