//! The sections of the paper's study: the claims, the calibration, the basic and optimal
//! gaits, the search, the simulations, the rerun commands and the run time.

use super::super::claims::num;
use super::super::Results;
use super::render::Block;

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_else(|| "infeasible".into())
}

/// The title and how the report was made.
pub(super) fn intro_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    let total = r.timing.iter().find(|t| t.0 == "total").map(|t| t.1).unwrap_or(f64::NAN);
    b.push(Heading(1, "Flapping-wing rectifiers: the paper's study, reproduced".into()));
    b.push(Para(format!(
        "Written by `wingc reproduce` (wingc {}) in {:.1} s from the models compiled into wingc, following \
         the model of docs/model.md (after Blair & Iwasaki, \"Modeling of Flapping-Wing Rectifier Systems and Optimal \
         Gait Analysis\"). \
         Nothing here is tuned to match the paper: every number is what the model as specified gives. The numbers \
         are also in `results.json`; every gait has its own directory with `gait.json`, CSV and NPY files.",
        r.version, total
    )));
}

/// The table of the paper's claims with verdicts and figures.
pub(super) fn claims_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "The paper's claims (docs/model.md, section Paper targets and calibration)".into()));
    let fig_ref = |prefix: &str| -> String {
        let idx: Vec<String> = r
            .figures
            .iter()
            .enumerate()
            .filter(|(_, f)| f.png.contains(prefix))
            .map(|(i, _)| (i + 1).to_string())
            .collect();
        if idx.is_empty() {
            "-".into()
        } else {
            format!("Fig. {}", idx.join(", "))
        }
    };
    let rows = r
        .claims
        .iter()
        .map(|c| {
            let figs = match c.id.get(..3).unwrap_or("") {
                _ if c.id.ends_with(", refined") => fig_ref("refinement/"),
                "7.1" => fig_ref("basic_"),
                "7.2" if c.id == "7.2g" || c.id == "7.2h" => fig_ref("gamma_curve"),
                "7.2" => fig_ref("optimal_"),
                "7.4" => fig_ref("sim_"),
                _ => "-".into(),
            };
            vec![c.id.clone(), c.paper.clone(), c.measured.clone(), c.verdict.clone(), c.reason.clone(), figs]
        })
        .collect();
    b.push(Table(
        ["claim", "the paper", "our measurement", "verdict", "criterion / reason", "figures"]
            .map(String::from)
            .to_vec(),
        rows,
    ));
}

/// The stiffness calibration and the natural modes.
pub(super) fn calibration_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    let c = &r.calibration;
    b.push(Heading(2, "Stiffness calibration and natural modes (docs/model.md#paper-targets-and-calibration)".into()));
    b.push(Para(format!(
        "The model file gives {} = {:.6e} N m/rad, whose lowest elastic mode of the triangular free-body model is at {} rad/s. \
         Every joint stiffness is proportional to {}, and `J0` does not depend on it, so w^2 scales with it: \
         {} = {:.6e} N m/rad puts the lowest elastic mode of `(K - w^2 J0) x = 0` at {} rad/s ({} rigid rotation modes \
         skipped by count). {}",
        c.param,
        c.default_value,
        num(c.default_first_omega),
        c.param,
        c.param,
        c.value,
        num(c.first_omega),
        c.rigid,
        if c.used_value == c.default_value {
            format!(
                "The file's value differs from it by {:.1e} relative (the file holds ten digits), so every result \
                 below uses the file's value, in every model: the study's gaits are those of the model files as \
                 shipped, and `wingc simulate` and `wingc view` take them without `--set`. The modes below are at \
                 that value.",
                ((c.value - c.default_value) / c.default_value).abs()
            )
        } else {
            format!(
                "The file's value is not calibrated, so every result below uses {} = {:e}, in every model (the \
                 rerun commands pass it as `--set`).",
                c.param, c.used_value
            )
        }
    )));
    b.push(Table(
        ["elastic mode", "w [rad/s]", "f [Hz]", "class"].map(String::from).to_vec(),
        c.modes.iter().map(|m| vec![m.order.to_string(), num(m.omega), num(m.hertz), m.class.clone()]).collect(),
    ));
}

/// The basic gaits of the single wings.
pub(super) fn basic_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Basic gait of the single wings (paper Figs. 4-7, docs/model.md#the-basic-gait)".into()));
    b.push(Para(format!(
        "One wing, body translating in y only, no rotation; the shape maximizing thrust over curvature, `(j S) th = \
         lambda Y_c th`. The shape does not depend on the frequency; it is scaled to swim at v_y at w = {} rad/s, above \
         both wings' minimum frequencies.",
        r.basic.first().map(|x| num(x.omega)).unwrap_or_default()
    )));
    b.push(Table(
        [
            "model",
            "lambda_o",
            "min w [rad/s]",
            "v_y [m/s]",
            "largest |z| [m]",
            "waves root",
            "waves mid",
            "outward growth",
        ]
        .map(String::from)
        .to_vec(),
        r.basic
            .iter()
            .map(|x| {
                vec![
                    x.model.clone(),
                    num(x.lambda_o),
                    num(x.min_omega),
                    num(x.v_y),
                    num(x.max_amplitude),
                    num(x.waves_root),
                    num(x.waves_mid),
                    num(x.outward_growth),
                ]
            })
            .collect(),
    ));
    warning_para(b, r.basic.iter().map(|x| (x.model.clone(), &x.warnings)));
    for f in r.figures.iter().filter(|f| f.png.contains("basic_")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
}

/// A paragraph with the small-amplitude warnings of the gaits of a table (docs/gait-json.md#validity).
fn warning_para<'a>(b: &mut Vec<Block>, gaits: impl Iterator<Item = (String, &'a Vec<String>)>) {
    let lines: Vec<String> = gaits.flat_map(|(name, ws)| ws.iter().map(move |w| format!("{name}: {w}"))).collect();
    if !lines.is_empty() {
        b.push(Block::Para(format!("Validity warnings: {}.", lines.join("; "))));
    }
}

/// The optimal gaits of the triangular wings.
pub(super) fn optimal_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(
        2,
        "Optimal gaits of the triangular wings (paper Figs. 8-11, docs/model.md#the-optimal-gait-theorem-1)".into(),
    ));
    b.push(Para(
        "Two independent wings, body free in all six degrees of freedom, minimum actuation effort `mean(u^T u)` \
         (Theorem 1), both mirror branches solved separately; the gait is the cheaper branch."
            .into(),
    ));
    b.push(Table(
        [
            "w [rad/s]",
            "branch",
            "gamma",
            "gamma_sym",
            "gamma_anti",
            "sym. fraction",
            "roll [rad]",
            "pitch [rad]",
            "largest |z| [m]",
            "waves root",
            "waves mid",
        ]
        .map(String::from)
        .to_vec(),
        r.optimal
            .iter()
            .map(|o| {
                vec![
                    num(o.omega),
                    o.branch.clone(),
                    num(o.gamma),
                    opt(o.gamma_sym),
                    opt(o.gamma_anti),
                    num(o.symmetric_fraction),
                    num(o.roll),
                    num(o.pitch),
                    num(o.max_amplitude),
                    num(o.waves_root),
                    num(o.waves_mid),
                ]
            })
            .collect(),
    ));
    warning_para(b, r.optimal.iter().map(|o| (format!("w = {} rad/s", num(o.omega)), &o.warnings)));
    for f in r.figures.iter().filter(|f| f.png.contains("optimal_")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
    for a in &r.animations {
        b.push(Animation(a.gif.clone(), a.glb.clone(), a.html.clone(), a.caption.clone()));
    }
}

/// The cost curve and the global optimum.
pub(super) fn search_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    let s = &r.search;
    b.push(Heading(2, "The cost curve gamma(w) and the global optimum".into()));
    b.push(Para(format!(
        "Global optimum on [{}, {}] rad/s: w = {} rad/s, {} branch, gamma = {}. Branch crossings: {}.",
        s.lo,
        s.hi,
        num(s.optimum_omega),
        s.optimum_branch,
        num(s.optimum_gamma),
        if s.crossings.is_empty() {
            "none".to_string()
        } else {
            s.crossings.iter().map(|c| num(c.0)).collect::<Vec<_>>().join(", ")
        }
    )));
    b.push(Table(
        ["local minimum", "branch", "w [rad/s]", "gamma"].map(String::from).to_vec(),
        s.local_minima
            .iter()
            .enumerate()
            .map(|(i, m)| vec![(i + 1).to_string(), m.0.clone(), num(m.1), num(m.2)])
            .collect(),
    ));
    for f in r.figures.iter().filter(|f| f.png.contains("gamma_curve")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
}

/// The time simulation.
pub(super) fn simulation_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Time simulation of the optimal gaits (docs/simulate.md)".into()));
    if r.simulation.is_empty() {
        b.push(Para("No simulation: the time simulator is not part of this build.".into()));
    } else {
        b.push(Para(
            "The optimal gait's input `u(t) = S Re[z e^{jwt}]`, ramped in over the first period, drives the reduced \
             model (10), the bilinear model (7) and the full nonlinear equations (6). Since the bilinear velocity scales \
             with the square of the amplitude, the mean velocity over the last periods is divided by `S^2 v_y`: 1 means \
             the gait solver's prediction holds. The next column divides by the reduced model's mean speed at the same \
             S: the reduced model itself falls short at S < 1, because its shape equation uses the simulated speed \
             (`K + v Lambda`, v near `S^2 v_y`) where the gait was designed with `v_y`, so that ratio isolates the \
             approximations of the bilinear and nonlinear models."
                .into(),
        ));
        b.push(Table(
            [
                "model",
                "w [rad/s]",
                "S",
                "mean v [m/s]",
                "S^2 v_y [m/s]",
                "mean v / (S^2 v_y)",
                "mean v / reduced model's",
                "energy residual",
                "periods",
                "note",
            ]
            .map(String::from)
            .to_vec(),
            r.simulation
                .iter()
                .map(|x| {
                    vec![
                        x.model.clone(),
                        num(x.omega),
                        num(x.amplitude_scale),
                        num(x.mean_velocity),
                        num(x.amplitude_scale.powi(2) * x.target_velocity),
                        num(x.ratio),
                        num(x.vs_reduced),
                        num(x.energy_residual),
                        x.periods.to_string(),
                        x.error.clone().unwrap_or_default(),
                    ]
                })
                .collect(),
        ));
    }
    for f in r.figures.iter().filter(|f| f.png.contains("sim_")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
}

/// How to rerun each part.
pub(super) fn rerun_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "How to rerun each part".into()));
    b.push(Para(format!(
        "Each part is one `wingc` subcommand (`cargo run --release -- <subcommand>` from a checkout){}. Output \
             directories are relative to the report's.",
        if r.calibration.used_value == r.calibration.default_value {
            ", run on the model files as they are"
        } else {
            "; the `--set` flag gives the calibrated stiffness to the models, whose files carry another value"
        }
    )));
    b.push(Code(r.rerun.iter().map(|(what, cmd)| format!("# {what}\n{cmd}")).collect::<Vec<_>>().join("\n")));
}

/// The run time of each step.
pub(super) fn timing_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Run time".into()));
    b.push(Table(
        ["step", "seconds"].map(String::from).to_vec(),
        r.timing.iter().map(|(s, t)| vec![s.clone(), format!("{t:.2}")]).collect(),
    ));
}
