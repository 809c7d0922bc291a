//! Mesh convergence (docs/convergence.md): the same planforms at spacings `d_k = d_0 / 2^k`,
//! `k = 0..L-1`, each solved afresh. Per level: the lowest elastic natural frequencies, the
//! optimal cost `gamma` at fixed frequencies, the global optimum of a frequency search and
//! the basic gait's chordwise wave counts. Per quantity: the observed order from the last
//! three levels and the Richardson estimate of its limit.
//!
//! Two scalings ([`Scaling`]): `paper`, where the spacing changes and every coefficient
//! follows the model file (the paper's root stiffness and `c_t` do not refine consistently,
//! docs/language.md#continuum-properties), and `continuum`, where the root stiffness and
//! `c_t` of every wing are those of the coarsest level times `d_k / d_0` and `(d_k / d_0)^2`
//! (a root spring per length and a drag per area that stay fixed), the rest as the file
//! defines it. For a wing written with continuum-consistent plate properties (`bending` with
//! a `root:` per length, `density`, `areal_drag` with a constant tangential coefficient) the
//! two agree.

mod estimate;
mod scaling;

use crate::error::ReportError;
use crate::load::{compile_text, compile_text_adjusted, override_params, prepare};
use crate::output::OutputDir;
use crate::plot::{line_plot, LinePlot, Series, SeriesStyle};
use estimate::{estimates, statement};
pub use estimate::{richardson, MIN_ORDER};
use scaling::CoarsestCoefficients;
pub use scaling::Scaling;
use serde::Serialize;
use std::path::Path;
use wing_runtime::gait::{basic_gait, basic_result, optimal_gait, optimal_search, BranchChoice, Cost};
use wing_runtime::gait::{GaitSystem, Method, SearchOptions, SearchStrategy, SurrogateOptions};
use wing_runtime::modes::natural_modes;
use wing_runtime::BilinearModel;

/// Elastic natural frequencies reported per level.
pub const CONVERGE_MODES: usize = 6;
/// Estimated peak memory per mass of the finest level's solves (two search threads, each
/// holding a sparse factorization; measured 13 to 16 kB per mass for one, docs/scale.md).
pub const BYTES_PER_MASS: f64 = 32e3;

/// Most levels a study may ask for (12 levels multiply the masses by 4^11, far past the
/// language's limit for any wing of more than one mass).
pub const MAX_LEVELS: usize = 12;

/// What to compute.
#[derive(Clone, Debug)]
pub struct ConvergeOptions {
    /// Number of levels `L` (level `k` has spacing `d_0 / 2^k`).
    pub levels: usize,
    /// The parameter that sets every wing's spacing (`d` in the paper models).
    pub spacing_param: String,
    /// Frequencies of the fixed-frequency `gamma`, rad/s.
    pub omegas: Vec<f64>,
    /// The range of the optimum search (`None`: no search).
    pub search: Option<(f64, f64)>,
    /// Tunable overrides applied at every level.
    pub tunables: Vec<(String, f64)>,
    /// How the coefficients follow the spacing.
    pub scaling: Scaling,
}

/// `gamma` at one frequency.
#[derive(Clone, Debug, Serialize)]
pub struct GammaAt {
    /// Frequency, rad/s.
    pub omega: f64,
    /// `gamma(w)`; `None` when no gait reaches `v_y` there.
    pub gamma: Option<f64>,
}

/// The global optimum of one level.
#[derive(Clone, Debug, Serialize)]
pub struct Optimum {
    /// `w*`, rad/s.
    pub omega: f64,
    /// `gamma(w*)`.
    pub gamma: f64,
    /// Whether `w*` sits at an end of the search range (then it follows the range, not the
    /// lattice, and the optimum gets no Richardson estimate).
    pub at_boundary: bool,
}

/// One wave count of the basic gait.
#[derive(Clone, Debug, Serialize)]
pub struct Waves {
    /// Wing name.
    pub wing: String,
    /// `root` or `mid`.
    pub station: String,
    /// Waves along the chord.
    pub waves: f64,
}

/// Everything measured at one spacing.
#[derive(Clone, Debug, Serialize)]
pub struct Level {
    /// Level index `k`.
    pub k: usize,
    /// Spacing, m.
    pub d: f64,
    /// Number of masses.
    pub masses: usize,
    /// The lowest elastic natural frequencies, rad/s.
    pub modes: Vec<f64>,
    /// `gamma` at each requested frequency.
    pub gamma: Vec<GammaAt>,
    /// The global optimum (`None` without a search, or when nothing is feasible).
    pub optimum: Option<Optimum>,
    /// The basic gait's chordwise wave counts.
    pub basic_waves: Vec<Waves>,
    /// Wall-clock time of the level, s.
    pub wall_s: f64,
}

/// One quantity across the levels, with its observed order and Richardson estimate.
#[derive(Clone, Debug, Serialize)]
pub struct Estimate {
    /// What it is, e.g. `"mode 1 w [rad/s]"`.
    pub quantity: String,
    /// Its value at each level (`None` where it does not exist).
    pub values: Vec<Option<f64>>,
    /// `p = log2((Q_1 - Q_0)/(Q_2 - Q_1))` of the last three levels; `None` with fewer than
    /// three, or when the differences change sign or vanish (not in the asymptotic range).
    pub order: Option<f64>,
    /// `Q_inf = Q_2 + (Q_2 - Q_1)/(2^p - 1)`.
    pub limit: Option<f64>,
    /// `(Q_inf - Q_0) / |Q_inf|` (or to the finest level when there is no estimate): how
    /// much the coarsest level's value moves.
    pub change_from_coarsest: Option<f64>,
}

/// The whole study (converge.json).
#[derive(Clone, Debug, Serialize)]
pub struct Convergence {
    /// Model name.
    pub model: String,
    /// How the coefficients follow the spacing: `"paper"` or `"continuum"` ([`Scaling`]).
    pub scaling: Scaling,
    /// The spacing parameter.
    pub spacing_param: String,
    /// The levels, coarsest first.
    pub levels: Vec<Level>,
    /// Observed orders and limits.
    pub estimates: Vec<Estimate>,
    /// The plain-language verdict on the coarsest level.
    pub statement: String,
}

/// The spacing of every wing of `model`, which must be one number.
fn common_spacing(model: &BilinearModel) -> Result<f64, ReportError> {
    let wings = &model.parts.geometry.wings;
    let d = wings.first().map(|w| w.spacing).ok_or_else(|| ReportError::Invalid("the model has no wings".into()))?;
    if wings.iter().any(|w| (w.spacing / d - 1.0).abs() > 1e-12) {
        return Err(ReportError::Invalid(
            "the wings have different spacings; a convergence study halves one common spacing".into(),
        ));
    }
    Ok(d)
}

/// The model of `text` with the spacing parameter set to `d`, checked to have that spacing
/// (with the continuum scaling, the coarsest level's coefficients carried to `d`).
fn level_model(
    file: &str,
    text: &str,
    opts: &ConvergeOptions,
    coarsest: &CoarsestCoefficients,
    d: f64,
) -> Result<BilinearModel, ReportError> {
    let text =
        override_params(text, &[(opts.spacing_param.clone(), d)]).map_err(|e| ReportError::Invalid(e.to_string()))?;
    let adjust = |m: &mut wing_dsl::model::Model| {
        if opts.scaling == Scaling::Continuum {
            coarsest.apply(m, d);
        }
    };
    let loaded = compile_text_adjusted(file.to_string(), &text, &adjust)
        .map_err(|diags| ReportError::Invalid(format!("at spacing {d} m: {diags}")))?;
    let model = prepare(loaded, &opts.tunables).map_err(|e| ReportError::Invalid(e.to_string()))?.bilinear;
    let got = common_spacing(&model)?;
    if (got / d - 1.0).abs() > 1e-9 {
        return Err(ReportError::Invalid(format!(
            "setting `{}` = {d} gives the wings a spacing of {got} m: the wings' `spacing` must be `{}`",
            opts.spacing_param, opts.spacing_param
        )));
    }
    Ok(model)
}

/// Memory available to this process, bytes (`MemAvailable` of /proc/meminfo), when known.
fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Checks the request before any solve: the level count, the language's mass limit at the
/// finest level and the memory it would need. Returns the coarsest model, its spacing and
/// the coefficients the continuum scaling carries from it.
fn plan(
    file: &str,
    text: &str,
    opts: &ConvergeOptions,
) -> Result<(BilinearModel, f64, CoarsestCoefficients), ReportError> {
    if opts.levels == 0 || opts.levels > MAX_LEVELS {
        return Err(ReportError::Invalid(format!(
            "--levels must be 1 to {MAX_LEVELS} (3 or more give observed orders; each level has 4 times the masses)"
        )));
    }
    if opts.omegas.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(ReportError::Invalid("every --omega must be a positive frequency".into()));
    }
    let loaded = compile_text(file.to_string(), text).map_err(|diags| ReportError::Invalid(diags.to_string()))?;
    let declared = loaded.model.params.iter().any(|p| p.name == opts.spacing_param);
    if !declared {
        return Err(ReportError::Invalid(format!(
            "the model declares no parameter `{}`; name the parameter its wings' `spacing` uses with --spacing-param",
            opts.spacing_param
        )));
    }
    let dsl0 = loaded.model.clone();
    let model0 = prepare(loaded, &opts.tunables).map_err(|e| ReportError::Invalid(e.to_string()))?.bilinear;
    let d0 = common_spacing(&model0)?;
    let coarsest = CoarsestCoefficients::of(&dsl0, d0);
    let refine = 4f64.powi(opts.levels as i32 - 1);
    let g = &model0.parts.geometry;
    for (w, wing) in g.wings.iter().enumerate() {
        let per_wing = g.masses.iter().filter(|m| m.wing == w).count() as f64 * refine;
        if per_wing > wing_dsl::eval::MAX_MASSES_PER_WING {
            let max_levels =
                1 + ((wing_dsl::eval::MAX_MASSES_PER_WING / (per_wing / refine)).ln() / 4f64.ln()).floor() as usize;
            return Err(ReportError::Invalid(format!(
                "{} levels would put about {per_wing:.0} masses on wing `{}` at the finest spacing {:e} m; the \
                 language allows {:.0} per wing, so use at most {max_levels} levels",
                opts.levels,
                wing.name,
                d0 / 2f64.powi(opts.levels as i32 - 1),
                wing_dsl::eval::MAX_MASSES_PER_WING
            )));
        }
    }
    let finest = model0.n_masses() as f64 * refine;
    // the sparse solves of the finest level, or the dense matrices (eight n_theta^2) of the
    // largest level still on the dense path, whichever is more
    let extra = model0.n_theta() as f64 - model0.n_masses() as f64;
    let dense_peak = (0..opts.levels)
        .map(|k| model0.n_masses() as f64 * 4f64.powi(k as i32) + extra)
        .filter(|&n| n <= wing_runtime::gait::system::MAX_DENSE_THETA as f64)
        .fold(0.0, f64::max);
    let need = (finest * BYTES_PER_MASS).max(8.0 * 8.0 * dense_peak * dense_peak);
    if let Some(have) = available_memory() {
        if need > have {
            return Err(ReportError::Invalid(format!(
                "the finest level (about {finest:.0} masses) needs about {:.1} GB; this machine has {:.1} GB \
                 available: use fewer levels",
                need / 1e9,
                have / 1e9
            )));
        }
    }
    Ok((model0, d0, coarsest))
}

/// Solves one level.
fn solve_level(k: usize, d: f64, model: &BilinearModel, opts: &ConvergeOptions) -> Result<Level, ReportError> {
    let start = std::time::Instant::now();
    let failed = |what: &'static str| {
        move |e: wing_runtime::gait::GaitError| ReportError::Failed(format!("level {k} (d = {d} m): {what}: {e}"))
    };
    let modes = natural_modes(model).map_err(failed("natural modes"))?;
    let sys = GaitSystem::new(model).map_err(failed("gait system"))?;
    let mut gamma = Vec::with_capacity(opts.omegas.len());
    for &w in &opts.omegas {
        let g =
            optimal_gait(&sys, w, &Cost::effort(), BranchChoice::Both, Method::Auto).map_err(failed("Theorem 1"))?;
        gamma.push(GammaAt { omega: w, gamma: g.gamma });
    }
    let optimum = match opts.search {
        Some((lo, hi)) => {
            // the surrogate finds the grid search's optimum (to 1e-9) from about a quarter of
            // the evaluations, which is most of a fine level's cost
            let search = SearchOptions {
                strategy: SearchStrategy::Surrogate(SurrogateOptions::default()),
                ..SearchOptions::new(&sys, lo, hi)
            };
            let r = optimal_search(&sys, &search, None).map_err(failed("the search"))?;
            let minima = r.curve.as_ref().map_or(&[][..], |c| &c.local_minima[..]);
            let at_boundary = minima.iter().find(|m| m.omega == r.omega).is_some_and(|m| m.at_boundary);
            r.gamma.map(|g| Optimum { omega: r.omega, gamma: g, at_boundary })
        }
        None => None,
    };
    let basic = basic_gait(&sys).map_err(failed("the basic gait"))?;
    let shape = basic_result(&sys, &basic, None).theta;
    let g = &model.parts.geometry;
    let basic_waves = shape
        .wave_counts
        .iter()
        .map(|c| Waves { wing: g.wings[c.wing].name.clone(), station: c.station.to_string(), waves: c.waves })
        .collect();
    Ok(Level {
        k,
        d,
        masses: model.n_masses(),
        modes: modes.elastic().take(CONVERGE_MODES).map(|m| m.omega).collect(),
        gamma,
        optimum,
        basic_waves,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// Runs the study of the model text `text` (`file` names it in errors); `progress` hears of
/// each level as it starts.
pub fn converge(
    file: &str,
    text: &str,
    opts: &ConvergeOptions,
    progress: &dyn Fn(usize, f64, usize),
) -> Result<Convergence, ReportError> {
    let (model0, d0, coarsest) = plan(file, text, opts)?;
    let mut levels = Vec::with_capacity(opts.levels);
    for k in 0..opts.levels {
        let d = d0 / 2f64.powi(k as i32);
        let model = if k == 0 { model0.clone() } else { level_model(file, text, opts, &coarsest, d)? };
        progress(k, d, model.n_masses());
        levels.push(solve_level(k, d, &model, opts)?);
    }
    let estimates = estimates(&levels);
    let statement = statement(&estimates, &levels);
    Ok(Convergence {
        model: model0.parts.name.clone(),
        scaling: opts.scaling,
        spacing_param: opts.spacing_param.clone(),
        levels,
        estimates,
        statement,
    })
}

/// The table of the estimates, one row per quantity.
pub fn table(c: &Convergence) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "mesh convergence of {} (spacing `{}` halved per level, {} scaling)\n",
        c.model,
        c.spacing_param,
        c.scaling.name()
    ));
    let masses: Vec<String> = c.levels.iter().map(|l| format!("{} masses", l.masses)).collect();
    s.push_str(&format!(
        "| quantity | {} | order p | estimate Q_inf | change from the coarsest |\n",
        masses.join(" | ")
    ));
    s.push_str(&format!("|---|{}---:|---:|---:|\n", "---:|".repeat(c.levels.len())));
    let num = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.6e}"));
    for e in &c.estimates {
        let vals: Vec<String> = e.values.iter().map(|v| num(*v)).collect();
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            e.quantity,
            vals.join(" | "),
            e.order.map_or("-".to_string(), |p| format!("{p:.2}")),
            num(e.limit),
            e.change_from_coarsest.map_or("-".to_string(), |c| format!("{:+.3} %", 100.0 * c)),
        ));
    }
    let times: Vec<String> = c.levels.iter().map(|l| format!("{:.1} s", l.wall_s)).collect();
    s.push_str(&format!("time per level: {}\n", times.join(", ")));
    s.push_str(&c.statement);
    s.push('\n');
    s
}

/// The files of a convergence directory besides converge.json.
const OWNED_FILES: [&str; 5] =
    ["convergence.csv", "convergence.svg", "convergence.png", "convergence_error.svg", "convergence_error.png"];

/// Writes converge.json, convergence.csv and the two figures (each quantity over its finest
/// value against `d`; the relative error to the estimate on log-log axes) into `dir`.
pub fn write(dir: &Path, c: &Convergence) -> Result<Vec<std::path::PathBuf>, ReportError> {
    let mut out = OutputDir::create(dir)?;
    // converge.json is the manifest: an earlier one goes first, this one comes last
    out.remove_earlier("converge.json")?;
    let d: Vec<f64> = c.levels.iter().map(|l| l.d).collect();
    let mut table = crate::output::Table::new().column("d", d.clone());
    for e in &c.estimates {
        table.push(e.quantity.clone(), e.values.iter().map(|v| v.unwrap_or(f64::NAN)).collect::<Vec<_>>());
    }
    out.write_csv("convergence.csv", &table)?;
    let normalized: Vec<(String, Vec<f64>)> = c
        .estimates
        .iter()
        .filter_map(|e| {
            let reference = e.limit.or_else(|| e.values.last().copied().flatten()).filter(|r| *r != 0.0)?;
            Some((e.quantity.clone(), e.values.iter().map(|v| v.map_or(f64::NAN, |x| x / reference)).collect()))
        })
        .collect();
    let errors: Vec<(String, Vec<f64>)> = c
        .estimates
        .iter()
        .filter_map(|e| {
            let limit = e.limit?;
            Some((
                e.quantity.clone(),
                e.values.iter().map(|v| v.map_or(f64::NAN, |x| ((x - limit) / limit).abs())).collect(),
            ))
        })
        .collect();
    let s1: Vec<Series> =
        normalized.iter().map(|(n, y)| Series { name: n, x: &d, y, style: SeriesStyle::LinePoints }).collect();
    let files = line_plot(
        &out.path("convergence"),
        &LinePlot {
            title: &format!("{}: quantities over their estimated limit", c.model),
            x_label: "lattice spacing d [m]",
            y_label: "Q / Q_inf",
            series: &s1,
            log_x: true,
            ..Default::default()
        },
    )?;
    out.record_all(files);
    if !errors.is_empty() {
        let s2: Vec<Series> =
            errors.iter().map(|(n, y)| Series { name: n, x: &d, y, style: SeriesStyle::LinePoints }).collect();
        let files = line_plot(
            &out.path("convergence_error"),
            &LinePlot {
                title: &format!("{}: relative error to the Richardson estimate", c.model),
                x_label: "lattice spacing d [m]",
                y_label: "|Q - Q_inf| / |Q_inf|",
                series: &s2,
                log_x: true,
                log_y: true,
                ..Default::default()
            },
        )?;
        out.record_all(files);
    }
    // a study without Richardson estimates draws no error figure: drop an earlier one
    out.remove_unwritten(&OWNED_FILES)?;
    out.write_json("converge.json", c)?;
    Ok(out.files().to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(levels: usize) -> ConvergeOptions {
        ConvergeOptions {
            levels,
            spacing_param: "d".into(),
            omegas: vec![4.0, 8.0],
            search: None,
            tunables: Vec::new(),
            scaling: Scaling::Paper,
        }
    }

    #[test]
    fn bad_requests_are_refused_before_any_solve() {
        let (file, text) = crate::load::read_source("triangular").expect("built-in");
        let too_many = converge(&file, &text, &options(12), &|_, _, _| panic!("no level may start")).unwrap_err();
        assert!(
            too_many.to_string().contains("masses on wing") && too_many.to_string().contains("at most"),
            "{too_many}"
        );
        let none = converge(&file, &text, &options(0), &|_, _, _| panic!("no level may start")).unwrap_err();
        assert!(none.to_string().contains("1 to 12"), "{none}");
        let wrong = ConvergeOptions { spacing_param: "l_w".into(), ..options(2) };
        let e = converge(&file, &text, &wrong, &|_, _, _| {}).unwrap_err();
        let huge = converge(&file, &text, &options(1 << 31), &|_, _, _| panic!("no level may start")).unwrap_err();
        assert!(huge.to_string().contains("1 to 12"), "{huge}");
        assert!(e.to_string().contains("spacing"), "{e}");
        let unknown = ConvergeOptions { spacing_param: "h".into(), ..options(2) };
        let e = converge(&file, &text, &unknown, &|_, _, _| panic!("no level may start")).unwrap_err();
        assert!(e.to_string().contains("declares no parameter `h`"), "{e}");
    }

    #[test]
    fn three_levels_of_a_paper_model() {
        // the single high-aspect wing from twice the paper's spacing: 49, 196 and 784 masses
        let (file, text) = crate::load::read_source("high_aspect_single").expect("built-in");
        let text = override_params(&text, &[("d".into(), 0.02)]).expect("override");
        let c = converge(&file, &text, &options(3), &|_, _, _| {}).expect("study");
        assert_eq!(c.levels.iter().map(|l| l.masses).collect::<Vec<_>>(), vec![49, 196, 784]);
        for e in &c.estimates {
            assert_eq!(e.values.len(), 3, "{}", e.quantity);
        }
        // the modes of a refined lattice converge: an order and a limit exist and the
        // finest level is closer to the limit than the coarsest
        let m1 = &c.estimates[0];
        let (lim, v) = (m1.limit.expect("limit"), &m1.values);
        assert!((v[2].expect("finest") - lim).abs() < (v[0].expect("coarsest") - lim).abs(), "{m1:?}");
        assert!(m1.order.expect("order") > 0.0);
        let dir = crate::plot::test_support::temp_dir();
        let files = write(dir.path(), &c).expect("written");
        assert!(files.iter().any(|f| f.ends_with("converge.json")));
        assert!(table(&c).contains("order p"));
    }

    /// The level model of `text` at spacing `d` under `scaling` (the coarsest level at `d0`).
    fn level_at(text: &str, scaling: Scaling, d0: f64, d: f64) -> BilinearModel {
        let opts = ConvergeOptions { scaling, ..options(2) };
        let (_, got_d0, coarsest) = plan("x.wing", text, &opts).expect("plan");
        assert_eq!(got_d0, d0);
        level_model("x.wing", text, &opts, &coarsest, d).expect("level model")
    }

    /// On the paper's triangular model, the continuum scaling gives the root joints of the
    /// level at `d0 / 2` half the coarsest stiffness and every mass a quarter of the coarsest
    /// `c_t`, and leaves the interior joints, the masses and `c_n` as the paper scaling has them.
    #[test]
    fn continuum_scaling_carries_the_coarsest_root_stiffness_and_c_t() {
        let (_, text) = crate::load::read_source("triangular").expect("built-in");
        let coarse = level_at(&text, Scaling::Paper, 0.01, 0.01);
        let paper = level_at(&text, Scaling::Paper, 0.01, 0.005);
        let continuum = level_at(&text, Scaling::Continuum, 0.01, 0.005);
        let (g0, gp, gc) = (&coarse.parts.geometry, &paper.parts.geometry, &continuum.parts.geometry);
        let k0 = g0.joints.iter().find(|j| j.kind == wing_runtime::geometry::JointKind::Root).expect("root").stiffness;
        let c_t0 = g0.masses[0].c_t;
        assert_eq!(gp.joints.len(), gc.joints.len());
        for (p, c) in gp.joints.iter().zip(&gc.joints) {
            let expected = if p.kind == wing_runtime::geometry::JointKind::Root { 0.5 * k0 } else { p.stiffness };
            assert!((c.stiffness / expected - 1.0).abs() < 1e-12, "{:?}: {} vs {expected}", p.kind, c.stiffness);
        }
        for (p, c) in gp.masses.iter().zip(&gc.masses) {
            assert!((c.c_t / (0.25 * c_t0) - 1.0).abs() < 1e-12, "c_t {} vs {}", c.c_t, 0.25 * c_t0);
            // the paper's c_t ~ d^1.5
            assert!((p.c_t / (c_t0 * 0.5f64.powf(1.5)) - 1.0).abs() < 1e-12);
            assert_eq!((p.mass, p.c_n), (c.mass, c.c_n));
        }
        // the root stiffness is also in the matrices: K differs, J0 does not
        assert_ne!(paper.parts.k, continuum.parts.k);
        assert_eq!(paper.parts.j0, continuum.parts.j0);
    }

    /// A wing written as a plate (`bending` with a root spring per length, `areal_drag`)
    /// already refines like the continuum scaling: the two scalings give the same model.
    #[test]
    fn continuum_and_paper_scaling_agree_on_a_plate_written_wing() {
        let (_, text) = crate::load::read_source("triangular").expect("built-in");
        let plate = text
            .replace("mass = rho * d^2 * t_w  # m_i", "density = rho\n  thickness = t_w")
            .replace("stiffness = (span: k, chord: k)", "bending = (span: k, chord: k, root: 57 [1/m] * k)")
            .replace(
                "drag = (\n    normal: 3 * rho * v_o * d^2 / 2,                     # c_n\n    tangential: 2.7 * d * sqrt(rho * mu * d * v_o) / 2,  # c_t\n  )",
                "areal_drag = (normal: 3 * rho * v_o / 2, tangential: 0.019 [N*s/m^3])",
            );
        assert!(plate.contains("areal_drag") && plate.contains("bending") && plate.contains("thickness"), "{plate}");
        let paper = level_at(&plate, Scaling::Paper, 0.01, 0.0025);
        let continuum = level_at(&plate, Scaling::Continuum, 0.01, 0.0025);
        let (gp, gc) = (&paper.parts.geometry, &continuum.parts.geometry);
        assert_eq!(gp.joints.len(), gc.joints.len());
        for (p, c) in gp.joints.iter().zip(&gc.joints) {
            assert!((c.stiffness / p.stiffness - 1.0).abs() < 1e-12, "{:?}", p.kind);
        }
        for (p, c) in gp.masses.iter().zip(&gc.masses) {
            assert!((c.c_t / p.c_t - 1.0).abs() < 1e-12 && p.c_t > 0.0);
        }
    }
}
