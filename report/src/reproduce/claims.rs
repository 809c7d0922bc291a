//! The paper's claims (docs/model.md#paper-targets-and-calibration) judged against our
//! measurements. Every criterion is fixed here, before any number is seen, and stated in the
//! claim's reason.

use super::{BasicSummary, Calibration, Claim, OptimalSummary, RefinementRow, SearchSummary, SimRow};

/// A mirror-split fraction at or above this counts as "symmetric" (or "antisymmetric").
const PURE: f64 = 0.99;
/// A body angle below this fraction of the other one counts as absent ("no roll").
const ABSENT: f64 = 1e-3;
/// "Approximately at the second natural mode": within this relative distance.
const NEAR_MODE: f64 = 0.15;
/// The bilinear prediction "holds" when the simulated mean speed is within this of it.
const SPEED_TOL: f64 = 0.10;

fn claim(id: &str, paper: &str, measured: String, holds: Option<bool>, reason: String) -> Claim {
    Claim {
        id: id.into(),
        paper: paper.into(),
        measured,
        verdict: match holds {
            Some(true) => "holds",
            Some(false) => "differs",
            None => "cannot be judged",
        }
        .into(),
        reason,
    }
}

/// Shortest readable form of a small or large number.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// 7.1: the basic gaits of the high- and low-aspect single wings.
fn judge_basic(basic: &[BasicSummary]) -> Vec<Claim> {
    let mut out = Vec::new();
    let high = basic.iter().find(|b| b.model.contains("high"));
    let low = basic.iter().find(|b| b.model.contains("low"));
    // 7.1 basic gaits
    if let (Some(h), Some(l)) = (high, low) {
        let more = l.waves_root.abs() > h.waves_root.abs() && l.waves_mid.abs() > h.waves_mid.abs();
        out.push(claim(
            "7.1a",
            "High-aspect wing flaps (few waves along the chord); low-aspect wing undulates (more waves along the chord).",
            format!(
                "chordwise waves (root / mid-span): high-aspect {} / {}, low-aspect {} / {}",
                num(h.waves_root),
                num(h.waves_mid),
                num(l.waves_root),
                num(l.waves_mid)
            ),
            Some(more),
            "holds when the low-aspect wing has more waves than the high-aspect one at both stations".into(),
        ));
        let grows = h.outward_growth >= 0.9 && l.outward_growth >= 0.9;
        out.push(claim(
            "7.1b",
            "Amplitude grows smoothly away from the body.",
            format!(
                "share of spanwise neighbour pairs whose amplitude grows outward: high-aspect {}, low-aspect {}",
                num(h.outward_growth),
                num(l.outward_growth)
            ),
            Some(grows),
            "holds when at least 90% of the spanwise neighbour pairs grow outward on both wings".into(),
        ));
        out.push(claim(
            "7.1c",
            "On the high-aspect wing the amplitude grows in a roughly radial manner.",
            format!(
                "correlation of the amplitude with the span sp / with the distance from the root-chord midpoint: \
                 high-aspect {} / {} (low-aspect {} / {})",
                num(h.corr_span),
                num(h.corr_radial),
                num(l.corr_span),
                num(l.corr_radial)
            ),
            Some(h.corr_radial >= h.corr_span),
            "holds when the high-aspect amplitude follows the radial distance at least as closely as the span \
             coordinate (the paper says this of the high-aspect plots only)"
                .into(),
        ));
        let head_to_tail = [h.waves_root, h.waves_mid, l.waves_root, l.waves_mid].iter().all(|w| *w > 0.0);
        out.push(claim(
            "7.1d",
            "A travelling wave runs from head to tail (+y to -y).",
            format!(
                "wave counts (positive = head to tail): high {} / {}, low {} / {}",
                num(h.waves_root),
                num(h.waves_mid),
                num(l.waves_root),
                num(l.waves_mid)
            ),
            Some(head_to_tail),
            "holds when the phase lags from head to tail (positive count) at the root and mid-span of both wings"
                .into(),
        ));
    }

    out
}

/// 7.2a, b: the optimal gait at w = 4 rad/s.
fn judge_w4(o: Option<&OptimalSummary>) -> Vec<Claim> {
    let mut out = Vec::new();
    // 7.2 optimal gaits
    if let Some(o) = o {
        let sym = o.symmetric_fraction >= PURE;
        out.push(claim(
            "7.2a",
            "At w = 4 rad/s the optimal gait is symmetric flapping.",
            format!(
                "optimal branch {}; symmetric fraction {}; gamma_sym {} vs gamma_anti {}",
                o.branch,
                num(o.symmetric_fraction),
                o.gamma_sym.map(num).unwrap_or_else(|| "infeasible".into()),
                o.gamma_anti.map(num).unwrap_or_else(|| "infeasible".into())
            ),
            Some(sym),
            format!("holds when the symmetric fraction of sum |z_i|^2 is at least {PURE}"),
        ));
        let no_roll = o.roll <= ABSENT * o.pitch;
        out.push(claim(
            "7.2b",
            "At w = 4 rad/s: slight body pitch and no roll.",
            format!(
                "pitch amplitude {} rad ({:.2} deg), roll amplitude {} rad",
                num(o.pitch),
                o.pitch.to_degrees(),
                num(o.roll)
            ),
            Some(no_roll && o.pitch > 0.0),
            format!(
                "holds when pitch is present and roll is below {ABSENT} of it; the paper gives no pitch magnitude \
                 (\"slight\", not shown), so the size is reported, not judged"
            ),
        ));
    }
    out
}

/// 7.2c-e: the optimal gait at w = 8 rad/s.
fn judge_w8(o: Option<&OptimalSummary>) -> Vec<Claim> {
    let mut out = Vec::new();
    if let Some(o) = o {
        let anti = o.antisymmetric_fraction >= PURE;
        out.push(claim(
            "7.2c",
            "At w = 8 rad/s the optimal gait is antisymmetric.",
            format!(
                "optimal branch {}; antisymmetric fraction {}; gamma_sym {} vs gamma_anti {}",
                o.branch,
                num(o.antisymmetric_fraction),
                o.gamma_sym.map(num).unwrap_or_else(|| "infeasible".into()),
                o.gamma_anti.map(num).unwrap_or_else(|| "infeasible".into())
            ),
            Some(anti),
            format!("holds when the antisymmetric fraction of sum |z_i|^2 is at least {PURE}"),
        ));
        let no_pitch = o.pitch <= ABSENT * o.roll;
        out.push(claim(
            "7.2d",
            "At w = 8 rad/s: body roll and no pitch.",
            format!(
                "roll amplitude {} rad ({:.2} deg), pitch amplitude {} rad",
                num(o.roll),
                o.roll.to_degrees(),
                num(o.pitch)
            ),
            Some(no_pitch && o.roll > 0.0),
            format!("holds when roll is present and pitch is below {ABSENT} of it"),
        ));
        out.push(claim(
            "7.2e",
            "At w = 8 rad/s, near the body the phase runs against the thrust direction; at the tips the usual \
             head-to-tail lag.",
            format!(
                "right-wing chordwise waves (positive = head to tail): root {}, mid-span {}",
                num(o.waves_root),
                num(o.waves_mid)
            ),
            Some(o.waves_root < 0.0 && o.waves_mid > 0.0),
            "holds when the wave runs tail to head at the root station (negative count) and head to tail at \
             mid-span (docs/model.md#reporting-conventions: the tip station of a triangle has too few masses)"
                .into(),
        ));
    }
    out
}

/// 7.2f: the studied frequencies against the natural modes.
fn judge_modes(cal: &Calibration) -> Vec<Claim> {
    let mut out = Vec::new();
    let second = cal.modes.get(1);
    if let Some(m2) = second {
        let near = ((m2.omega - 8.0) / 8.0).abs() <= NEAR_MODE;
        out.push(claim(
            "7.2f",
            "w = 4 and w = 8 rad/s are near the first and second natural modes.",
            format!(
                "first elastic mode {} rad/s ({}, by calibration), second {} rad/s ({}), third {} rad/s",
                num(cal.first_omega),
                cal.modes.first().map(|m| m.class.as_str()).unwrap_or("-"),
                num(m2.omega),
                m2.class,
                cal.modes.get(2).map(|m| num(m.omega)).unwrap_or_else(|| "-".into())
            ),
            Some(near),
            format!("holds when the second elastic mode lies within {:.0}% of 8 rad/s", NEAR_MODE * 100.0),
        ));
    }
    out
}

/// 7.2g, h: the transition between the branches and the global optimum.
fn judge_search(optimal: &[OptimalSummary], search: &SearchSummary) -> Vec<Claim> {
    let mut out = Vec::new();
    let at = |w: f64| optimal.iter().find(|o| (o.omega - w).abs() < 1e-9);
    if let (Some(a), Some(b)) = (at(4.0), at(8.0)) {
        let between: Vec<String> =
            search.crossings.iter().filter(|c| c.0 > 4.0 && c.0 < 8.0).map(|c| num(c.0)).collect();
        let all: Vec<String> = search.crossings.iter().map(|c| num(c.0)).collect();
        out.push(claim(
            "7.2g",
            "The optimal gait changes from symmetric with pitch to antisymmetric with roll as the frequency increases \
             (a sudden transition past a critical frequency).",
            format!(
                "optimal branch at 4: {}, at 8: {}; branch crossings between them at w = {}; all crossings on [{}, {}]: {}",
                a.branch,
                b.branch,
                if between.is_empty() { "none".into() } else { between.join(", ") },
                search.lo,
                search.hi,
                if all.is_empty() { "none".into() } else { all.join(", ") }
            ),
            Some(a.branch == "sym" && b.branch == "anti" && !between.is_empty()),
            "holds when the symmetric branch is optimal at 4, the antisymmetric at 8, and the branches cross \
             between; more crossings above 8 rad/s mean the branches keep alternating"
                .into(),
        ));
    }
    out.push(claim(
        "7.2h",
        "Searched over [0.2, 50] rad/s for the global optimum.",
        format!(
            "global optimum at w = {} rad/s, {} branch, gamma = {}; next local minima: {}",
            num(search.optimum_omega),
            search.optimum_branch,
            num(search.optimum_gamma),
            search
                .local_minima
                .iter()
                .skip(1)
                .take(3)
                .map(|m| format!("{} at {} ({})", m.0, num(m.1), num(m.2)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        None,
        "the paper reports neither the frequency nor the cost of its global optimum".into(),
    ));

    out
}

/// 7.3: the stiffness calibration.
fn judge_stiffness(cal: &Calibration) -> Vec<Claim> {
    let mut out = Vec::new();
    // 7.3 stiffness
    out.push(claim(
        "7.3",
        "One joint stiffness k for spanwise and chordwise joints, chosen so that the lowest non-rigid undamped \
         natural frequency of the triangular free-body model is 4 rad/s; report the next ones.",
        format!(
            "k = {:.6e} N m/rad (model file: {:.6e}, giving {} rad/s; the study uses {}); w1 = {} rad/s after skipping {} \
             rigid modes; next: {}",
            cal.value,
            cal.default_value,
            num(cal.default_first_omega),
            if cal.used_value == cal.default_value { "the file's value" } else { "the calibrated value" },
            num(cal.first_omega),
            cal.rigid,
            cal.modes.iter().skip(1).take(5).map(|m| format!("{} ({})", num(m.omega), m.class)).collect::<Vec<_>>().join(", ")
        ),
        Some((cal.first_omega - 4.0).abs() <= 1e-6 * 4.0),
        "a specification, not a finding: holds when the calibration reaches 4 rad/s to 1e-6".into(),
    ));

    out
}

/// 7.4: the amplitudes and the time simulation.
fn judge_amplitudes(optimal: &[OptimalSummary], sims: &[SimRow]) -> Vec<Claim> {
    let mut out = Vec::new();
    // 7.4 amplitudes and the time simulation
    // the span the gaits' own small-amplitude check measured on the model
    let span = optimal.iter().map(|o| o.span).fold(f64::NAN, f64::max);
    let big = optimal.iter().map(|o| o.max_amplitude).fold(0.0, f64::max);
    out.push(claim(
        "7.4a",
        "The paper's speed, 2 body lengths per second, asks for large amplitudes.",
        format!(
            "largest |z_i| of the optimal gait: {} (span of the triangular wing: {} m)",
            optimal
                .iter()
                .map(|o| format!("{} m at w = {}", num(o.max_amplitude), o.omega))
                .collect::<Vec<_>>()
                .join(", "),
            num(span)
        ),
        span.is_finite().then_some(big >= 0.25 * span),
        "holds when the largest displacement is at least a quarter of the span, far outside small-amplitude theory"
            .into(),
    ));
    let full: Vec<&SimRow> =
        sims.iter().filter(|r| r.model == "nonlinear" && (r.amplitude_scale - 1.0).abs() < 1e-12).collect();
    if sims.is_empty() {
        out.push(claim(
            "7.4b",
            "The bilinear model assumes small amplitudes; the time simulation measures how far its prediction holds \
             at the paper's speed and at smaller ones.",
            "no simulation was run".into(),
            None,
            "the time simulator is not part of this build".into(),
        ));
    } else {
        let rows: Vec<String> = sims
            .iter()
            .map(|r| match &r.error {
                None => format!(
                    "{} w={} S={}: {} ({} of the reduced model)",
                    r.model,
                    num(r.omega),
                    num(r.amplitude_scale),
                    num(r.ratio),
                    num(r.vs_reduced)
                ),
                Some(_) => format!("{} w={} S={}: failed", r.model, num(r.omega), num(r.amplitude_scale)),
            })
            .collect();
        let verdict = if full.is_empty() {
            None
        } else {
            Some(full.iter().all(|r| r.ratio.is_finite() && (r.ratio - 1.0).abs() <= SPEED_TOL))
        };
        out.push(claim(
            "7.4b",
            "The bilinear model assumes small amplitudes; the time simulation measures how far its prediction holds \
             at the paper's speed and at smaller ones.",
            format!("mean velocity / (S^2 v_y): {}", rows.join("; ")),
            verdict,
            format!(
                "holds when the nonlinear model at the paper's speed (S = 1) swims within {:.0}% of v_y at both \
                 frequencies; the smaller S show where the bilinear prediction starts to hold",
                SPEED_TOL * 100.0
            ),
        ));
    }
    out
}

/// Tolerance of "reaches v_y" for a refined gait (0.5 %, docs/refinement.md).
const REFINED_SPEED_TOL: f64 = 5e-3;

/// What refinement achieves beside claim 7.4b (`--deep` only): not a claim of the paper, a
/// row that says whether the refined gaits reach v_y on the nonlinear equations.
pub(super) fn refinement_claim(rows: &[RefinementRow]) -> Claim {
    let each: Vec<String> = rows
        .iter()
        .map(|r| {
            let ratio = |e: Option<f64>| match (e, r.bilinear_gamma) {
                (Some(e), Some(g)) if g > 0.0 => format!("{:.3} gamma", e / g),
                _ => "-".into(),
            };
            // the label, with the frequency when it does not say it
            let where_ =
                if r.label.starts_with("w =") { r.label.clone() } else { format!("{} (w={})", r.label, num(r.omega)) };
            match (&r.error, r.reached) {
                (Some(e), _) => format!("{where_}: failed: {e}"),
                (None, true) => format!(
                    "{where_}: refined {} m/s at {} (amplitude-only {}{})",
                    r.refined_speed.map_or("-".into(), num),
                    ratio(r.refined_effort),
                    ratio(r.amplitude_only_effort),
                    if r.converged { "" } else { "; optimizer stopped short of its KKT tolerance" }
                ),
                (None, false) => format!(
                    "{where_}: v_y not reached, fastest gait {} m/s at {}",
                    r.refined_speed.map_or("-".into(), num),
                    ratio(r.refined_effort)
                ),
            }
        })
        .collect();
    let reached = |r: &RefinementRow| {
        r.error.is_none()
            && r.reached
            && r.refined_speed.is_some_and(|v| (v / r.target_velocity - 1.0).abs() <= REFINED_SPEED_TOL)
    };
    claim(
        "7.4b, refined",
        "Not a claim of the paper: what nonlinear refinement (wingc gait refine) achieves for the Theorem-1 gaits.",
        each.join("; "),
        (!rows.is_empty()).then(|| rows.iter().all(reached)),
        format!(
            "holds when every refined gait swims within {:.1} % of v_y on the nonlinear equations; a frequency where \
             no gait of the parameter space reaches v_y, or a refinement that fails, makes it differ",
            REFINED_SPEED_TOL * 100.0
        ),
    )
}

/// Judges every claim of the paper (docs/model.md#paper-targets-and-calibration), in the
/// order of its sections; with `--deep`'s refinements a row after claim 7.4b says what they
/// achieve.
pub fn judge(
    cal: &Calibration,
    basic: &[BasicSummary],
    optimal: &[OptimalSummary],
    search: &SearchSummary,
    sims: &[SimRow],
    refinement: Option<&[RefinementRow]>,
) -> Vec<Claim> {
    let at = |w: f64| optimal.iter().find(|o| (o.omega - w).abs() < 1e-9);
    let mut out = judge_basic(basic);
    out.extend(judge_w4(at(4.0)));
    out.extend(judge_w8(at(8.0)));
    out.extend(judge_modes(cal));
    out.extend(judge_search(optimal, search));
    out.extend(judge_stiffness(cal));
    out.extend(judge_amplitudes(optimal, sims));
    if let Some(rows) = refinement {
        out.push(refinement_claim(rows));
    }
    out
}
