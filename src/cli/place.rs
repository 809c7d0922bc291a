//! `wingc place MODEL --count M (--omega W | --search LO..HI) [--candidates SELECTION]
//! [--symmetric] [--out DIR] [--json]`: which `M` joints to actuate for the cheapest optimal
//! gait, for `M = 1..count` (docs/placement.md).

use super::gait::parse_range;
use super::load::{bilinear_of, compile_text, Loaded};
use super::model_args::{prepare, ModelArgs};
use super::CliError;
use clap::{ArgGroup, Args};
use std::path::PathBuf;
use std::time::Instant;
use wing_report::place::{summary_table, write_place_dir, PlaceFile, PlaceFrequency};
use wing_runtime::gait::GaitSystem;
use wing_runtime::geometry::Geometry;
use wing_runtime::place::greedy::check_count;
use wing_runtime::place::{fully_actuated, place, Candidates, Frequencies, PlaceOptions};

/// Default log-spaced grid points of a searched placement (each holds `Y` over all candidates).
pub const DEFAULT_PLACE_GRID: usize = 48;

/// Arguments of `wingc place`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("frequency").required(true).args(["omega", "search"])))]
pub struct PlaceArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The largest number of actuators M; the curve runs over M = 1..count.
    #[arg(long)]
    pub count: usize,
    /// Compare sets at this frequency, rad/s.
    #[arg(long)]
    pub omega: Option<f64>,
    /// Compare sets by their best frequency in `LO..HI` rad/s.
    #[arg(long, value_name = "LO..HI")]
    pub search: Option<String>,
    /// Log-spaced grid points of `--search`.
    #[arg(long, default_value_t = DEFAULT_PLACE_GRID)]
    pub grid: usize,
    /// The candidate joints, written as an `actuate` selection (docs/language.md#actuator-sets),
    /// e.g. `"(root, chordwise(sp <= 0.05 [m]))"`; default: the joints the model actuates.
    #[arg(long, value_name = "SELECTION")]
    pub candidates: Option<String>,
    /// Choose candidates by mirror pairs (the count is then a number of actuators, even).
    #[arg(long)]
    pub symmetric: bool,
    /// Write place.json, curve.csv and the figures into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Print place.json instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress lines and no "wrote N files" line.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `wingc place`.
pub fn run(args: &PlaceArgs, color: bool) -> Result<(), CliError> {
    let start = Instant::now();
    let prepared = prepare(&args.model, color)?;
    let model = &prepared.bilinear;
    let geometry = &model.parts.geometry;
    let (frequencies, frequency) = match (args.omega, &args.search) {
        (Some(w), _) => {
            if !(w.is_finite() && w > 0.0) {
                return Err(CliError::Failed(format!("--omega must be positive and finite, got {w} rad/s")));
            }
            (Frequencies::Fixed(w), PlaceFrequency::Fixed { omega: w })
        }
        (None, Some(s)) => {
            let (lo, hi) = parse_range(s).map_err(|e| CliError::Failed(format!("--search: {e}")))?;
            if args.grid < 3 {
                return Err(CliError::Failed(format!("--grid needs at least 3 points, got {}", args.grid)));
            }
            (Frequencies::Search { lo, hi, grid: args.grid }, PlaceFrequency::Search { lo, hi, grid: args.grid })
        }
        (None, None) => return Err(CliError::Usage("give --omega W or --search LO..HI".into())),
    };
    let joints = match &args.candidates {
        None => geometry.actuated_joints(),
        Some(sel) => candidate_joints(&prepared.loaded, geometry, sel, color)?,
    };
    let candidates =
        Candidates::new(geometry, joints, args.symmetric).map_err(|e| CliError::Failed(format!("candidates: {e}")))?;
    check_count(&candidates, args.count).map_err(|e| CliError::Failed(format!("--count: {e}")))?;
    let sys = GaitSystem::new(model).map_err(|e| CliError::Failed(e.to_string()))?;
    let opts = PlaceOptions { count: args.count, frequencies };
    let quiet = args.quiet || args.json;
    let mut progress = |s: &wing_runtime::place::PlacementStep| {
        if !quiet {
            let g = s.gamma.map_or_else(|| "infeasible".to_string(), |g| format!("gamma = {g:.6e}"));
            eprintln!("  M = {:>3}: {g} at w = {:.5} rad/s ({:.1} s)", s.count, s.omega, start.elapsed().as_secs_f64());
        }
    };
    let placement = place(&sys, &candidates, &opts, &mut progress).map_err(|e| CliError::Failed(e.to_string()))?;
    let full = fully_actuated(model, frequencies).map_err(|e| CliError::Failed(format!("fully actuated: {e}")))?;
    let file = PlaceFile::new(
        &model.parts.name,
        &placement,
        model.model_hash,
        &prepared.params,
        frequency,
        args.count,
        full,
        start.elapsed().as_secs_f64(),
    );
    if let Some(dir) = &args.out {
        let files = write_place_dir(dir, &file, geometry)?;
        if !quiet {
            eprintln!("wrote {} files to {}", files.len(), dir.display());
        }
    }
    if args.json {
        println!("{}", wing_report::output::json_string(&file)?);
    } else {
        print!("{}", summary_table(&file, geometry));
    }
    Ok(())
}

/// The joints a selection picks: the model's text with every original wing's `actuate`
/// replaced by `selection` (a mirror wing mirrors it), compiled; its actuated joints index
/// the same lattice, which is checked.
fn candidate_joints(
    loaded: &Loaded,
    geometry: &Geometry,
    selection: &str,
    color: bool,
) -> Result<Vec<usize>, CliError> {
    if selection.trim().is_empty() {
        return Err(CliError::Failed(
            "--candidates: the selection is empty\n  hint: write an actuate selection, e.g. `spanwise` or \
             `(root, chordwise(sp <= 0.05 [m]))`"
                .into(),
        ));
    }
    if selection.contains(['{', '}', '\n', '#']) {
        return Err(CliError::Failed(format!("--candidates: `{selection}` is not an actuator selection")));
    }
    // an unclosed parenthesis would run on into the model's next lines, and its error would
    // point there, not at the selection
    let mut depth = 0i64;
    for c in selection.chars() {
        depth += match c {
            '(' => 1,
            ')' => -1,
            _ => 0,
        };
        if depth < 0 {
            break;
        }
    }
    if depth != 0 {
        return Err(CliError::Failed(format!(
            "--candidates: `{selection}` has unbalanced parentheses\n  hint: close every `(` of the selection, \
             e.g. `(root, chordwise(sp <= 0.05 [m]))`"
        )));
    }
    // the text the spans index (with any --set applied), not the file read again: it may
    // have changed since (under `wingc watch`), and the candidates need the same values
    let (file_name, text) = (&loaded.file_name, &loaded.text);
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    for w in loaded.model.wings.iter().filter(|w| w.mirror_of.is_none()) {
        let span = w.spans.actuate;
        let written = &text[span.start..span.end];
        match written.find('{') {
            // no `actuate` written: the span is the block's
            Some(open) => {
                let at = span.start + open + 1;
                edits.push((at, at, format!("\n  actuate = {selection}\n")));
            }
            None => edits.push((span.start, span.end, selection.to_string())),
        }
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut edited = text.clone();
    for (a, b, new) in edits {
        edited.replace_range(a..b, &new);
    }
    let shown = format!("{file_name} (actuate = {selection}, from --candidates)");
    let cand = compile_text(shown, &edited).map_err(|d| CliError::Model(d.render(color)))?;
    let b = bilinear_of(&cand)?;
    let g = &b.parts.geometry;
    let same = g.joints.len() == geometry.joints.len()
        && g.joints.iter().zip(&geometry.joints).all(|(a, b)| a.kind == b.kind && a.mass == b.mass);
    if !same {
        return Err(CliError::Failed("--candidates: the selection changed the lattice (a bug; please report)".into()));
    }
    Ok(g.actuated_joints())
}
