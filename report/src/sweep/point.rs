//! One point of a sweep: load the model at the point's values, compute, pick the recorded
//! values out of the result, and the point's hash.

use super::spec::{self, Compute, SweepSpec};
use super::Sweep;
use crate::error::ReportError;
use crate::gait_out::{self, Annotations, SolveOptions, Target};
use crate::load::{compile_text, override_params, prepare, LoadError};
use crate::simulation::{self, Settings};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use wing_runtime::gait::{BranchChoice, GaitSystem};
use wing_runtime::simulate::ModelKind;

/// The result file of one point, `points/NNNNNN.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// The point's index (row of the table).
    pub index: usize,
    /// The hash of everything the point's result depends on (docs/sweeps.md#resuming): a
    /// file whose hash differs from the sweep's is stale and computed again.
    pub point_hash: String,
    /// The varied parameters' values, in axis order.
    pub params: Vec<(String, f64)>,
    /// `ok`, or `failed` with `error` saying why (an infeasible gait, a model error).
    pub status: String,
    /// Why the point failed.
    pub error: Option<String>,
    /// The recorded values, in record order (`null` where the result has none).
    pub record: Vec<(String, Value)>,
}

/// FNV-1a 64 of `bytes`, as `0x` and 16 hex digits.
pub fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("0x{h:016x}")
}

/// The hash of point `index`: the program version, the model text, the fixed values, the
/// computation, the record list and the point's own values (their exact bits).
pub fn point_hash(sweep: &Sweep, index: usize) -> String {
    let spec = &sweep.spec;
    let mut s = format!(
        "wingc {}\0{}\0{:?}\0{:?}\0{:?}\0",
        env!("CARGO_PKG_VERSION"),
        sweep.model_text,
        spec.set.iter().map(|(k, v)| (k, v.to_bits())).collect::<Vec<_>>(),
        spec.compute,
        spec.record
    );
    for (k, v) in spec.point(index) {
        s.push_str(&format!("{k}={:016x};", v.to_bits()));
    }
    fnv1a(s.as_bytes())
}

fn branch_of(b: &Option<String>) -> BranchChoice {
    match b.as_deref() {
        Some("sym" | "symmetric") => BranchChoice::Sym,
        Some("anti" | "antisymmetric") => BranchChoice::Anti,
        Some("full") => BranchChoice::Full,
        _ => BranchChoice::Both,
    }
}

/// The value at dotted `path` of `result` (`null` when absent).
fn pick(result: &Value, path: &str) -> Value {
    let mut v = result;
    for key in path.split('.') {
        v = match v {
            Value::Object(m) => match m.get(key) {
                Some(x) => x,
                None => return Value::Null,
            },
            Value::Array(items) => match key.parse::<usize>().ok().and_then(|i| items.get(i)) {
                Some(x) => x,
                None => return Value::Null,
            },
            _ => return Value::Null,
        };
    }
    v.clone()
}

fn json_of<T: Serialize>(x: &T) -> Result<Value, ReportError> {
    serde_json::to_value(x).map_err(|e| ReportError::Failed(e.to_string()))
}

/// Computes point `index`'s result object: `check`, then `modes`, `gait`, `simulation` as
/// the computation asks. A failure is an error message (the point is recorded as failed).
fn compute_point(sweep: &Sweep, index: usize) -> Result<Value, String> {
    let spec: &SweepSpec = &sweep.spec;
    let mut values = spec.set.clone();
    values.extend(spec.point(index));
    // tunables are set on the compiled model (the model hash stays that of the file);
    // every other parameter is replaced in the text before compiling
    let tunable_names = &sweep.tunables;
    let (tunables, params): (Vec<_>, Vec<_>) = values.into_iter().partition(|(k, _)| tunable_names.contains(k));
    let text = override_params(&sweep.model_text, &params).map_err(|e| e.to_string())?;
    let loaded =
        compile_text(sweep.model_name.clone(), &text).map_err(|d| LoadError::Model(Box::new(d)).to_string())?;
    let prep = prepare(loaded, &tunables).map_err(|e| e.to_string())?;
    let bil = &prep.bilinear;
    let mut out = json!({
        "check": {
            "n_masses": bil.n_masses(),
            "n_theta": bil.n_theta(),
            "n_inputs": bil.n_inputs(),
            "m_t": bil.parts.m_t,
            "a_y": bil.a_y,
            "v_y": bil.parts.v_y,
            "model_hash": format!("0x{:016x}", bil.model_hash),
        }
    });
    let gait_target = match &spec.compute {
        Compute::Check {} => return Ok(out),
        Compute::Modes {} => {
            let modes = wing_runtime::modes::natural_modes(bil).map_err(|e| e.to_string())?;
            let mut v = json_of(&modes).map_err(|e| e.to_string())?;
            v["first_elastic_omega"] = json!(modes.first_elastic_omega());
            out["modes"] = v;
            return Ok(out);
        }
        Compute::Gait { omega, branch } => (Target::At(*omega), None, false, branch_of(branch)),
        Compute::Search { range, grid, surrogate, branch } => {
            (Target::Search((range[0], range[1])), *grid, *surrogate, branch_of(branch))
        }
        Compute::Simulate { omega: Some(w), .. } => (Target::At(*w), None, false, BranchChoice::Both),
        Compute::Simulate { range, grid, surrogate, .. } => {
            let r = range.unwrap_or([1.0, 2.0]);
            (Target::Search((r[0], r[1])), *grid, *surrogate, BranchChoice::Both)
        }
    };
    let (target, grid, surrogate, choice) = gait_target;
    let sys = GaitSystem::new(bil).map_err(|e| e.to_string())?;
    let opts = SolveOptions {
        grid: grid.unwrap_or(gait_out::DEFAULT_SEARCH_GRID),
        choice,
        surrogate: surrogate.then(wing_runtime::gait::SurrogateOptions::default),
        ..SolveOptions::effort()
    };
    let gait = gait_out::solve_optimal(&sys, target, &opts)
        .map_err(|e| e.to_string())?
        .with_provenance(bil.model_hash, &prep.params);
    let limits = gait_out::with_limits(&gait, &sys, &Annotations::new()).map_err(|e| e.to_string())?;
    out["gait"] = gait_out::annotated_json(&gait, &limits).map_err(|e| e.to_string())?;
    if let Compute::Simulate { equations, periods, steps_per_period, average_periods, .. } = &spec.compute {
        let kind = match equations.as_str() {
            "reduced" => ModelKind::Reduced,
            "bilinear" => ModelKind::Bilinear,
            _ => ModelKind::Nonlinear,
        };
        let (periods, steps_per_period) =
            (periods.unwrap_or(spec::DEFAULT_PERIODS), steps_per_period.unwrap_or(spec::DEFAULT_STEPS_PER_PERIOD));
        let settings = Settings {
            periods,
            steps_per_period,
            average_periods: average_periods.unwrap_or(spec::DEFAULT_AVERAGE_PERIODS),
            amplitude_scale: 1.0,
            initial_velocity: None,
            // a point keeps only the summary (its means come from the stepper's own sums):
            // the series is thinned only where it would pass the row limit
            record_every: periods.saturating_mul(steps_per_period) / crate::simulation::MAX_RECORDED_ROWS + 1,
            scheme: wing_runtime::simulate::Scheme::Midpoint,
        };
        let run = simulation::run_one(kind, bil, &gait, &settings).map_err(|e| e.to_string())?;
        let recorded = simulation::recorded_masses(&bil.parts.geometry, &run.series.mass_ids);
        let summary = simulation::summarize(&run, &gait, "gait", &settings, recorded, Vec::new());
        out["simulation"] = json_of(&summary).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Computes point `index` of `sweep`: its result file's content. Never fails: a point whose
/// model or computation fails is a result with `status = "failed"`.
pub fn run_point(sweep: &Sweep, index: usize) -> PointResult {
    let params = sweep.spec.point(index);
    let point_hash = point_hash(sweep, index);
    // one thread per point: the solvers split their work by the thread count, which
    // changes the last bits of a result, and a point must give the same numbers on a
    // laptop and on a cluster worker (the points themselves run in parallel)
    let serial = rayon::ThreadPoolBuilder::new().num_threads(1).build();
    let result = match serial {
        Ok(pool) => pool.install(|| compute_point(sweep, index)),
        Err(e) => Err(format!("cannot start a worker thread: {e}")),
    };
    match result {
        Ok(result) => PointResult {
            index,
            point_hash,
            params,
            status: "ok".into(),
            error: None,
            record: sweep.spec.record.iter().map(|r| (r.clone(), pick(&result, r))).collect(),
        },
        Err(e) => PointResult {
            index,
            point_hash,
            params,
            status: "failed".into(),
            error: Some(e),
            record: sweep.spec.record.iter().map(|r| (r.clone(), Value::Null)).collect(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::spec::Compute;

    /// The keys a record may name under each section are those computed points have.
    #[test]
    fn record_keys_are_those_of_computed_points() {
        let model = wing_models::source("high_aspect_single").expect("built in").replacen(
            "param d = 0.01 [m]",
            "param d = 0.04 [m]",
            1,
        );
        let kinds = [
            ("kind = \"modes\"", vec!["check", "modes"]),
            (
                "kind = \"simulate\"\nomega = 4.0\nequations = \"reduced\"\nperiods = 2\nsteps_per_period = 8",
                vec!["check", "gait", "simulation"],
            ),
        ];
        for (compute, sections) in kinds {
            let file = format!("model = \"m.wing\"\n[vary]\nl_w = [0.1]\n[compute]\n{compute}\n");
            let sweep = Sweep::from_parts("s.toml", &file, "m.wing", &model).expect("sweep");
            let result = compute_point(&sweep, 0).expect("the point computes");
            for section in sections {
                let mut keys: Vec<&str> =
                    result[section].as_object().expect(section).keys().map(String::as_str).collect();
                keys.sort_unstable();
                assert_eq!(keys, Compute::section_keys(section), "{section}");
            }
        }
    }
}
