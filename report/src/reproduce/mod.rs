//! `wingc reproduce [--out DIR]`: the paper's study from the models compiled into wingc:
//! the stiffness calibration and natural modes, the basic gait of the high- and low-aspect
//! single wings, the optimal gait of the triangular model at w = 4 and 8 and the global
//! search, the time-simulation check (docs/model.md#paper-targets-and-calibration); figures,
//! `results.json`, `report.md` and a self-contained `report.html` (docs/reproduce.md).

mod claims;
mod figures;
mod refinement;
mod report;
mod results;
mod sims;
mod steps;

pub use results::{
    AnimationRef, BasicSummary, Calibration, Claim, FigureRef, ModeRow, OptimalSummary, RefinementRow, Results,
    SearchSummary, SimRow,
};

use crate::error::{failed, ReportError};
use crate::output::OutputDir;
use std::path::Path;
use std::time::Instant;
use wing_runtime::BilinearModel;

/// The calibrated model of the study.
const TRIANGULAR: &str = "triangular";
/// The single wings of the basic-gait part.
const HIGH: &str = "high_aspect_single";
const LOW: &str = "low_aspect_single";
/// The tunable every joint stiffness is proportional to.
const STIFFNESS: &str = "k";
/// The calibration target: the lowest elastic mode of the triangular model, rad/s.
const TARGET_FIRST_MODE: f64 = 4.0;
/// The study runs at the model file's stiffness where the calibration reproduces it to this
/// relative difference. The files hold it to ten digits (a rounding of at most 5e-11), and
/// the frequencies go with its square root, so the first mode stays at 4 rad/s to 5e-10,
/// far inside the calibration's own tolerance of 1e-6.
pub(crate) const FILE_AGREEMENT: f64 = 1e-9;
/// The frequencies of the paper's optimal-gait figures, rad/s.
const OPTIMAL_OMEGAS: [f64; 2] = [4.0, 8.0];
/// The paper's search range, rad/s.
const SEARCH: (f64, f64) = (0.2, 50.0);
/// Frequency at which the basic-gait shapes are scaled to swim at v_y (their shape does
/// not depend on it); raised to twice the larger minimum frequency if that is higher.
const BASIC_OMEGA: f64 = 20.0;
/// Elastic modes listed in the report.
const REPORTED_MODES: usize = 12;
/// Steps of the study, for the progress lines.
const STEPS: usize = 7;
/// Levels of the `--deep` mesh convergence study (400 to 25,600 masses of the triangular model).
const DEEP_LEVELS: usize = 4;
/// Effort levels of the `--deep` refinements' fastest-gait search (where v_y is out of
/// reach, as at w = 8, it stops at the first unstable level; docs/refinement.md).
const DEEP_EFFORT_LEVELS: usize = 8;

/// Progress lines on stdout (a log that reads well in a terminal and in CI).
struct Progress {
    step: usize,
    total: usize,
    start: Instant,
    last: Instant,
    timing: Vec<(String, f64)>,
}

impl Progress {
    fn new(total: usize) -> Self {
        let now = Instant::now();
        Progress { step: 0, total, start: now, last: now, timing: Vec::new() }
    }

    fn begin(&mut self, what: &str) {
        self.step += 1;
        self.last = Instant::now();
        println!("[{}/{}] {what} ...", self.step, self.total);
    }

    fn done(&mut self, what: &str) {
        let dt = self.last.elapsed().as_secs_f64();
        self.timing.push((what.to_string(), dt));
        println!("      done in {dt:.2} s");
    }
}

/// The compiled-in model `name` with the tunable `k` set to `k` (others at their defaults).
fn model_at(name: &str, k: Option<f64>) -> Result<BilinearModel, ReportError> {
    let missing = || ReportError::Failed(format!("`{name}` is not compiled into wingc"));
    let names = wing_models::tunable_names(name).ok_or_else(missing)?;
    let mut params = wing_models::default_params(name).ok_or_else(missing)?;
    if let Some(k) = k {
        let i = names.iter().position(|n| *n == STIFFNESS).ok_or_else(|| {
            ReportError::Failed(format!("model `{name}` has no tunable stiffness `{STIFFNESS}` (tunables: {names:?})"))
        })?;
        params[i] = k;
    }
    match wing_models::bilinear_at(name, &params) {
        Some(r) => r.map_err(failed(name)),
        None => Err(ReportError::Failed(format!("`{name}`: wrong number of parameters"))),
    }
}

/// Every tunable of the compiled-in model `name` with `k` set as in [`model_at`]: what a
/// gait solved on that model records as its `tunables` (with the model hash).
fn tunables_at(name: &str, k: Option<f64>) -> Vec<(String, f64)> {
    let names = wing_models::tunable_names(name).unwrap_or(&[]);
    let params = wing_models::default_params(name).unwrap_or_default();
    names.iter().zip(params).map(|(n, v)| (n.to_string(), if *n == STIFFNESS { k.unwrap_or(v) } else { v })).collect()
}

/// The model file's value of the stiffness of `name`.
fn default_k(name: &str) -> Result<f64, ReportError> {
    let names = wing_models::tunable_names(name).unwrap_or(&[]);
    let params = wing_models::default_params(name).unwrap_or_default();
    names
        .iter()
        .position(|n| *n == STIFFNESS)
        .and_then(|i| params.get(i).copied())
        .ok_or_else(|| ReportError::Failed(format!("model `{name}` has no tunable stiffness `{STIFFNESS}`")))
}

/// Runs the study and writes everything into `out`; `show_bar`: a progress bar for the search.
pub fn run(out: &Path, show_bar: bool, deep: bool) -> Result<(), ReportError> {
    let mut p = Progress::new(STEPS + 2 * usize::from(deep));
    let mut dir = OutputDir::create(out)?;
    // an earlier study's report goes first and this one's comes last, so a run cut short
    // leaves no report beside a mix of old and new figures
    for name in ["results.json", "report.md", "report.html"] {
        dir.remove_earlier(name)?;
    }
    let mut study = steps::Study::default();

    p.begin("calibrating the stiffness of the triangular model and its natural modes");
    let (cal, tri) = steps::calibration(&mut study)?;
    p.done("calibration and modes");

    p.begin("basic gaits of the high- and low-aspect single wings (paper Figs. 4-7)");
    let basics = steps::basic_gaits(&mut dir, &mut study, &cal)?;
    p.done("basic gaits");

    p.begin("optimal gaits of the triangular model at w = 4 and 8 rad/s (paper Figs. 8-11)");
    let (sys, optimal) = steps::optimal_gaits(&mut dir, &mut study, &tri, &cal)?;
    p.done("optimal gaits");

    p.begin("gamma(w) over [0.2, 50] rad/s with both branches and the global optimum");
    let (search, found) = steps::search(&mut dir, &mut study, &sys, tri.model_hash, &cal, &optimal, show_bar)?;
    p.done("search");

    p.begin("time simulation of the optimal gaits (reduced, bilinear, nonlinear) and the amplitude study");
    let (sim_rows, sim_figs, sim_rerun) = sims::simulations(&mut dir, &tri, &optimal, &study.kset)?;
    study.figures.extend(sim_figs);
    study.rerun.extend(sim_rerun);
    p.done("simulations");

    let convergence = if deep {
        p.begin("mesh convergence of the triangular model: 4 levels, 400 to 25,600 masses (--deep)");
        let c = deep_convergence(&mut dir, &mut study)?;
        p.done("mesh convergence");
        Some(c)
    } else {
        None
    };

    let refinement = if deep {
        p.begin("nonlinear refinement at w = 4, w = 8 and the global optimum (--deep, about 6 minutes)");
        let rows = deep_refinement(&mut dir, &mut study, &tri, &sys, &optimal, &found, &cal)?;
        p.done("nonlinear refinement");
        Some(rows)
    } else {
        None
    };

    p.begin("judging the paper's claims");
    let basic: Vec<BasicSummary> = basics.into_iter().map(|b| b.0).collect();
    let optimal: Vec<OptimalSummary> = optimal.into_iter().map(|o| o.0).collect();
    let claims = claims::judge(&cal, &basic, &optimal, &search, &sim_rows, refinement.as_deref());
    p.done("claims");

    p.begin("writing results.json, report.md and report.html");
    let mut results = Results {
        version: env!("CARGO_PKG_VERSION").into(),
        calibration: cal,
        basic,
        optimal,
        search,
        simulation: sim_rows,
        convergence,
        refinement,
        claims,
        figures: study.figures,
        animations: study.animations,
        rerun: study.rerun,
        timing: Vec::new(),
    };
    // the report's own time is not in its table
    results.timing = p.timing.clone();
    results.timing.push(("total".into(), p.start.elapsed().as_secs_f64()));
    report::write(&mut dir, &results)?;
    dir.write_json("results.json", &results)?;
    p.done("report");
    println!("wrote {} files to {} in {:.1} s", dir.files().len(), out.display(), p.start.elapsed().as_secs_f64());
    println!("report: {}", dir.path("report.md").display());
    Ok(())
}

/// The `--deep` refinements: the Theorem-1 gaits at w = 4 and 8 and at the global optimum
/// refined on the nonlinear equations with the L-stable step (`--scheme sdirk2`, which the
/// paper model needs for the speed gradient; docs/refinement.md), into `refinement/`.
fn deep_refinement(
    dir: &mut OutputDir,
    study: &mut steps::Study,
    tri: &BilinearModel,
    sys: &wing_runtime::gait::GaitSystem,
    optimal: &[(OptimalSummary, wing_runtime::gait::GaitResult)],
    found: &wing_runtime::gait::GaitResult,
    cal: &Calibration,
) -> Result<Vec<RefinementRow>, ReportError> {
    use wing_runtime::periodic::PeriodicOptions;
    use wing_runtime::refine::RefineOptions;
    use wing_runtime::simulate::Scheme;
    let opts = RefineOptions {
        periodic: PeriodicOptions { scheme: Scheme::Sdirk2, ..PeriodicOptions::for_gradients() },
        rings: DEEP_EFFORT_LEVELS,
        ..RefineOptions::default()
    };
    let mut targets: Vec<refinement::Target<'_>> = optimal
        .iter()
        .map(|(s, g)| refinement::Target {
            label: format!("w = {}", s.omega),
            name: format!("w_{:.4}", s.omega),
            base: g,
        })
        .collect();
    targets.push(refinement::Target {
        label: "global optimum".into(),
        name: format!("optimum_w_{:.4}", found.omega),
        base: found,
    });
    let params = tunables_at(TRIANGULAR, Some(cal.used_value));
    let rows = refinement::refinements(dir, study, tri, sys, &targets, found.curve.as_ref(), &opts, &params, &|l| {
        println!("      refining the Theorem-1 gait at {l}")
    })?;
    for t in &targets {
        study.rerun.push((
            format!("nonlinear refinement at {} (--deep)", t.label),
            format!(
                "wingc gait refine {TRIANGULAR} --omega {} --scheme sdirk2 --effort-levels {DEEP_EFFORT_LEVELS}{} \
                 --out {}/{}",
                t.base.omega,
                study.kset,
                refinement::DIR,
                t.name
            ),
        ));
    }
    Ok(rows)
}

/// The `--deep` step: `wingc converge triangular --levels 4` into `convergence/`, its figures
/// and its rerun command recorded in the study.
fn deep_convergence(
    dir: &mut OutputDir,
    study: &mut steps::Study,
) -> Result<crate::converge::Convergence, ReportError> {
    use crate::converge::{converge, write, ConvergeOptions};
    let (file, text) =
        crate::load::read_source(TRIANGULAR).map_err(|e| ReportError::Failed(format!("{TRIANGULAR}: {e:?}")))?;
    let opts = ConvergeOptions {
        levels: DEEP_LEVELS,
        spacing_param: "d".into(),
        omegas: OPTIMAL_OMEGAS.to_vec(),
        search: Some(SEARCH),
        // every tunable at the default each level's model file gives it
        tunables: Vec::new(),
        scaling: crate::converge::Scaling::Paper,
    };
    let c = converge(&file, &text, &opts, &|k, d, n| println!("      level {k}: d = {d:e} m, {n} masses"))?;
    let files = write(&dir.path("convergence"), &c)?;
    dir.record_all(files);
    for (stem, caption) in [
        ("convergence", "Mesh convergence of the triangular model: each quantity over its Richardson estimate (or its finest value), against the lattice spacing."),
        ("convergence_error", "Relative error of each quantity to its Richardson estimate, log-log."),
    ] {
        if dir.path(&format!("convergence/{stem}.png")).exists() {
            study.figures.push(FigureRef { png: format!("convergence/{stem}.png"), caption: caption.into() });
        }
    }
    study.rerun.push((
        "mesh convergence (--deep)".into(),
        format!(
            "wingc converge {TRIANGULAR} --levels {DEEP_LEVELS} --omega 4 --omega 8 --search 0.2..50 --out convergence"
        ),
    ));
    Ok(c)
}
