//! `report.md` and the self-contained `report.html` (PNG figures inlined as base64), both
//! rendered from one list of blocks so that they say the same thing.

use super::claims::num;
use super::{FigureRef, RefinementRow, Results};
use crate::error::ReportError;
use crate::output::OutputDir;

/// A piece of the report.
enum Block {
    /// A heading of level 1..3.
    Heading(u8, String),
    /// A paragraph (inline `code` spans allowed).
    Para(String),
    /// A table: header and rows.
    Table(Vec<String>, Vec<Vec<String>>),
    /// A figure: PNG path relative to the report, caption.
    Figure(String, String),
    /// An animated view: GIF, glTF binary and HTML player paths relative to the report,
    /// caption.
    Animation(String, String, String, String),
    /// A block of commands.
    Code(String),
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn to_markdown(blocks: &[Block]) -> String {
    let mut s = String::new();
    let mut fig = 0;
    let mut anim = 0;
    for b in blocks {
        match b {
            Block::Heading(l, t) => s.push_str(&format!("{} {t}\n\n", "#".repeat(*l as usize))),
            Block::Para(t) => s.push_str(&format!("{t}\n\n")),
            Block::Table(h, rows) => {
                s.push_str(&format!("| {} |\n", h.iter().map(|c| md_cell(c)).collect::<Vec<_>>().join(" | ")));
                s.push_str(&format!("|{}\n", "---|".repeat(h.len())));
                for r in rows {
                    s.push_str(&format!("| {} |\n", r.iter().map(|c| md_cell(c)).collect::<Vec<_>>().join(" | ")));
                }
                s.push('\n');
            }
            Block::Figure(png, caption) => {
                fig += 1;
                s.push_str(&format!("![Figure {fig}]({png})\n\n*Figure {fig}.* {caption}\n\n"));
            }
            Block::Animation(gif, glb, html, caption) => {
                anim += 1;
                s.push_str(&format!(
                    "![Animation {anim}]({gif})\n\n*Animation {anim}.* {caption} Files: [{html}]({html}), \
                     [{glb}]({glb}).\n\n"
                ));
            }
            Block::Code(t) => s.push_str(&format!("```sh\n{t}\n```\n\n")),
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Escapes `s` and turns `code` spans into <code> elements.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in s.split('`').enumerate() {
        if i % 2 == 1 {
            out.push_str(&format!("<code>{}</code>", esc(part)));
        } else {
            out.push_str(&esc(part).replace("**", ""));
        }
    }
    out
}

/// Standard base64 (RFC 4648) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        s.push(T[(n >> 18) as usize & 63] as char);
        s.push(T[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 { T[(n >> 6) as usize & 63] as char } else { '=' });
        s.push(if c.len() > 2 { T[n as usize & 63] as char } else { '=' });
    }
    s
}

fn to_html(blocks: &[Block], dir: &OutputDir) -> Result<String, ReportError> {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>wingc reproduce: flapping-wing rectifier study</title>\n<style>\n\
         body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\n\
         table{border-collapse:collapse;margin:1em 0;font-size:0.92em}\n\
         th,td{border:1px solid #bbb;padding:0.3em 0.5em;vertical-align:top;text-align:left}\n\
         th{background:#eee} figure{margin:1.5em 0} figure img{max-width:100%;border:1px solid #ddd}\n\
         figcaption{font-size:0.92em;color:#333} pre{background:#f4f4f4;padding:0.8em;overflow-x:auto}\n\
         td.holds{background:#e3f4e3} td.differs{background:#fbe3e3} td.cannot{background:#f3f0dc}\n\
         </style>\n</head>\n<body>\n",
    );
    let mut fig = 0;
    let mut anim = 0;
    for b in blocks {
        match b {
            Block::Heading(l, t) => s.push_str(&format!("<h{l}>{}</h{l}>\n", inline(t))),
            Block::Para(t) => s.push_str(&format!("<p>{}</p>\n", inline(t))),
            Block::Table(h, rows) => {
                s.push_str("<table>\n<tr>");
                for c in h {
                    s.push_str(&format!("<th>{}</th>", inline(c)));
                }
                s.push_str("</tr>\n");
                for r in rows {
                    s.push_str("<tr>");
                    for c in r {
                        let class = match c.as_str() {
                            "holds" => " class=\"holds\"",
                            "differs" => " class=\"differs\"",
                            "cannot be judged" => " class=\"cannot\"",
                            _ => "",
                        };
                        s.push_str(&format!("<td{class}>{}</td>", inline(c)));
                    }
                    s.push_str("</tr>\n");
                }
                s.push_str("</table>\n");
            }
            Block::Figure(png, caption) => {
                fig += 1;
                let path = dir.path(png);
                let bytes = std::fs::read(&path)
                    .map_err(|e| ReportError::Failed(format!("cannot read {}: {e}", path.display())))?;
                s.push_str(&format!(
                    "<figure>\n<img alt=\"Figure {fig}\" src=\"data:image/png;base64,{}\">\n\
                     <figcaption><b>Figure {fig}.</b> {}</figcaption>\n</figure>\n",
                    base64(&bytes),
                    inline(caption)
                ));
            }
            Block::Animation(gif, glb, html, caption) => {
                anim += 1;
                let path = dir.path(gif);
                let bytes = std::fs::read(&path)
                    .map_err(|e| ReportError::Failed(format!("cannot read {}: {e}", path.display())))?;
                // the GIF inline like the figures; the 3D files are linked, they are too big to inline
                s.push_str(&format!(
                    "<figure>\n<img alt=\"Animation {anim}\" src=\"data:image/gif;base64,{}\">\n\
                     <figcaption><b>Animation {anim}.</b> {} Files: <a href=\"{}\">{}</a>, <a href=\"{}\">{}</a>.\
                     </figcaption>\n</figure>\n",
                    base64(&bytes),
                    inline(caption),
                    esc(html),
                    esc(html),
                    esc(glb),
                    esc(glb)
                ));
            }
            Block::Code(t) => s.push_str(&format!("<pre><code>{}</code></pre>\n", esc(t))),
        }
    }
    s.push_str("</body>\n</html>\n");
    Ok(s)
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_else(|| "infeasible".into())
}

/// The title and how the report was made.
fn intro_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn claims_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn calibration_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    let c = &r.calibration;
    b.push(Heading(2, "Stiffness calibration and natural modes (docs/model.md#paper-targets-and-calibration)".into()));
    b.push(Para(format!(
        "The model file gives {} = {:.6e} N m/rad, whose lowest elastic mode of the triangular free-body model is at {} rad/s. \
         Every joint stiffness is proportional to {}, and `J0` does not depend on it, so w^2 scales with it: \
         {} = {:.6e} N m/rad puts the lowest elastic mode of `(K - w^2 J0) x = 0` at {} rad/s ({} rigid rotation modes \
         skipped by count). All results below use this value, in every model.",
        c.param,
        c.default_value,
        num(c.default_first_omega),
        c.param,
        c.param,
        c.value,
        num(c.first_omega),
        c.rigid
    )));
    b.push(Table(
        ["elastic mode", "w [rad/s]", "f [Hz]", "class"].map(String::from).to_vec(),
        c.modes.iter().map(|m| vec![m.order.to_string(), num(m.omega), num(m.hertz), m.class.clone()]).collect(),
    ));
}

/// The basic gaits of the single wings.
fn basic_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn optimal_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn search_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn simulation_blocks(r: &Results, b: &mut Vec<Block>) {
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
fn rerun_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "How to rerun each part".into()));
    b.push(Para(
        "Each part is one `wingc` subcommand (`cargo run --release -- <subcommand>` from a checkout); the `--set` flag \
         gives the calibrated stiffness to the models, whose files carry the uncalibrated value. Output directories \
         are relative to the report's."
            .into(),
    ));
    b.push(Code(r.rerun.iter().map(|(what, cmd)| format!("# {what}\n{cmd}")).collect::<Vec<_>>().join("\n")));
}

/// The mesh convergence study (`--deep`), or how to get it.
fn convergence_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Mesh convergence (docs/convergence.md)".into()));
    let Some(c) = &r.convergence else {
        b.push(Para(
            "Not computed in this run: `wingc reproduce --deep` adds the triangular model at 400, 1,600, 6,400 and \
             25,600 masses (`wingc converge triangular --levels 4`), with observed orders and Richardson estimates; \
             it takes several minutes."
                .into(),
        ));
        return;
    };
    b.push(Para(c.statement.clone()));
    let mut header = vec!["quantity".to_string()];
    header.extend(c.levels.iter().map(|l| format!("{} masses", l.masses)));
    header.extend(["order p", "estimate", "change from the paper's lattice"].map(String::from));
    let rows = c
        .estimates
        .iter()
        .map(|e| {
            let mut row = vec![e.quantity.clone()];
            let cell = |v: Option<f64>| v.map_or("-".to_string(), num);
            row.extend(e.values.iter().map(|v| cell(*v)));
            row.push(e.order.map_or("-".into(), |p| format!("{p:.2}")));
            row.push(cell(e.limit));
            row.push(e.change_from_coarsest.map_or("-".into(), |x| format!("{:+.2} %", 100.0 * x)));
            row
        })
        .collect();
    b.push(Table(header, rows));
    for f in r.figures.iter().filter(|f| f.png.starts_with("convergence/")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
}

/// The nonlinear refinements (`--deep`), or how to get them.
fn refinement_blocks(refinement: Option<&[RefinementRow]>, figures: &[FigureRef], b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Gaits that hold in the nonlinear equations (docs/refinement.md)".into()));
    let Some(rows) = refinement else {
        b.push(Para(
            "Not computed in this run: `wingc reproduce --deep` refines the Theorem-1 gaits at w = 4, w = 8 and the \
             global optimum on the nonlinear equations (6) (`wingc gait refine`, L-stable steps), with the \
             amplitude-only correction beside them; it takes about 25 minutes."
                .into(),
        ));
        return;
    };
    b.push(Para(
        "Each Theorem-1 gait is refined on the nonlinear equations: the gait of least effort whose periodic state \
         swims at v_y, over its first harmonic in the span of the Theorem-1 eigenvectors. The amplitude-only \
         correction scales the Theorem-1 input until the nonlinear speed is v_y. Where no gait of that space reaches \
         v_y, the row gives the fastest stable gait found instead. Efforts are also given as multiples of gamma."
            .into(),
    ));
    let cell = |v: Option<f64>| v.map_or("-".to_string(), num);
    let ratio = |e: Option<f64>, g: Option<f64>| match (e, g) {
        (Some(e), Some(g)) if g > 0.0 => format!("{} ({:.3} gamma)", num(e), e / g),
        _ => "-".into(),
    };
    let header = [
        "frequency",
        "w [rad/s]",
        "bilinear gamma",
        "Theorem-1 gait, nonlinear speed [m/s]",
        "amplitude-only scale",
        "amplitude-only effort",
        "refined effort",
        "refined speed [m/s]",
        "outcome",
    ]
    .map(String::from)
    .to_vec();
    let body = rows
        .iter()
        .map(|x| {
            let outcome = match (&x.error, x.reached, x.converged) {
                (Some(e), _, _) => format!("failed: {e}"),
                (None, true, true) => format!(
                    "reached v_y; residual {}, Floquet {}, {} iterations, {:.0} s",
                    cell(x.periodic_residual),
                    cell(x.floquet_max),
                    x.iterations,
                    x.wall_s
                ),
                (None, true, false) => format!(
                    "reached v_y, optimizer stopped short ({}); {:.0} s",
                    x.stop.as_deref().unwrap_or("-"),
                    x.wall_s
                ),
                (None, false, _) => format!(
                    "v_y out of reach: fastest stable gait ({}); {:.0} s",
                    x.stop.as_deref().unwrap_or("-"),
                    x.wall_s
                ),
            };
            vec![
                x.label.clone(),
                num(x.omega),
                cell(x.bilinear_gamma),
                cell(x.theorem1_speed),
                cell(x.amplitude_only_scale),
                ratio(x.amplitude_only_effort, x.bilinear_gamma),
                ratio(x.refined_effort, x.bilinear_gamma),
                cell(x.refined_speed),
                outcome,
            ]
        })
        .collect();
    b.push(Table(header, body));
    for f in figures.iter().filter(|f| f.png.starts_with("refinement/")) {
        b.push(Figure(f.png.clone(), f.caption.clone()));
    }
}

/// The run time of each step.
fn timing_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Run time".into()));
    b.push(Table(
        ["step", "seconds"].map(String::from).to_vec(),
        r.timing.iter().map(|(s, t)| vec![s.clone(), format!("{t:.2}")]).collect(),
    ));
}

fn blocks(r: &Results) -> Vec<Block> {
    let mut b = Vec::new();
    intro_blocks(r, &mut b);
    claims_blocks(r, &mut b);
    calibration_blocks(r, &mut b);
    basic_blocks(r, &mut b);
    optimal_blocks(r, &mut b);
    search_blocks(r, &mut b);
    simulation_blocks(r, &mut b);
    convergence_blocks(r, &mut b);
    refinement_blocks(r.refinement.as_deref(), &r.figures, &mut b);
    rerun_blocks(r, &mut b);
    timing_blocks(r, &mut b);
    b
}

/// Writes `report.md` and `report.html` into `dir`.
pub fn write(dir: &mut OutputDir, r: &Results) -> Result<(), ReportError> {
    let blocks = blocks(r);
    dir.write_text("report.md", &to_markdown(&blocks))?;
    let html = to_html(&blocks, dir)?;
    dir.write_text("report.html", &html)?;
    Ok(())
}

/// The refinement section of `rows` as Markdown (the tests' view of it).
#[cfg(test)]
pub(super) fn refinement_markdown(rows: Option<&[RefinementRow]>, figures: &[FigureRef]) -> String {
    let mut b = Vec::new();
    refinement_blocks(rows, figures, &mut b);
    to_markdown(&b)
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (i, o) in
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("foobar", "Zm9vYmFy")]
        {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }
}
