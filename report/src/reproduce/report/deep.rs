//! The sections only `--deep` computes: the mesh convergence study and the nonlinear
//! refinements (each says how to get it when it was not computed).

use super::super::claims::num;
use super::super::{FigureRef, RefinementRow, Results};
use super::render::Block;

/// The mesh convergence study (`--deep`), or how to get it.
pub(super) fn convergence_blocks(r: &Results, b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Mesh convergence (docs/convergence.md)".into()));
    let Some(c) = &r.convergence else {
        b.push(Para(
            "Not computed in this run: `wingc reproduce --deep` adds the triangular model at 400, 1,600, 6,400 and \
             25,600 masses (`wingc converge triangular --levels 4`), with observed orders and Richardson estimates; \
             it takes about 1.5 minutes."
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
pub(super) fn refinement_blocks(refinement: Option<&[RefinementRow]>, figures: &[FigureRef], b: &mut Vec<Block>) {
    use Block::*;
    b.push(Heading(2, "Gaits that hold in the nonlinear equations (docs/refinement.md)".into()));
    let Some(rows) = refinement else {
        b.push(Para(
            "Not computed in this run: `wingc reproduce --deep` refines the Theorem-1 gaits at w = 4, w = 8 and the \
             global optimum on the nonlinear equations (6) (`wingc gait refine`, L-stable steps), with the \
             amplitude-only correction beside them; it takes about 6 minutes."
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
