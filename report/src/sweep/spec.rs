//! The sweep file (docs/sweeps.md): TOML naming the model, fixed parameter values, the
//! parameters to vary (lists or ranges), the computation per point and what to record.

use crate::error::ReportError;
use serde::Deserialize;

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepToml {
    model: String,
    #[serde(default)]
    set: toml::Table,
    vary: toml::Table,
    compute: Compute,
    #[serde(default)]
    record: Option<Vec<String>>,
}

/// The computation at every point.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Compute {
    /// Compile the model only (sizes, masses). (Empty braces, not a unit variant: serde
    /// refuses unknown keys only of a variant with fields, which a unit variant has none of.)
    Check {},
    /// The natural modes.
    Modes {},
    /// The optimal gait at one frequency.
    Gait {
        /// The frequency, rad/s.
        omega: f64,
        /// The inputs optimized over: both, sym, anti or full.
        #[serde(default)]
        branch: Option<String>,
    },
    /// The global optimal gait over a frequency range.
    Search {
        /// `[lo, hi]`, rad/s.
        range: [f64; 2],
        /// Log-spaced grid points (default 96).
        #[serde(default)]
        grid: Option<usize>,
        /// Search with the surrogate (`wingc gait optimal --surrogate`) instead of the grid.
        #[serde(default)]
        surrogate: bool,
        /// The inputs optimized over.
        #[serde(default)]
        branch: Option<String>,
    },
    /// The optimal gait at `omega` (or searched over `range`), then a time simulation of it.
    Simulate {
        /// The gait's frequency, rad/s (or give `range`).
        #[serde(default)]
        omega: Option<f64>,
        /// Search the gait's frequency over `[lo, hi]` instead.
        #[serde(default)]
        range: Option<[f64; 2]>,
        /// Grid points of the search.
        #[serde(default)]
        grid: Option<usize>,
        /// Search with the surrogate instead of the grid.
        #[serde(default)]
        surrogate: bool,
        /// The equations: reduced, bilinear or nonlinear.
        equations: String,
        /// Periods to simulate ([`DEFAULT_PERIODS`] when not given).
        #[serde(default)]
        periods: Option<usize>,
        /// Steps per period ([`DEFAULT_STEPS_PER_PERIOD`] when not given).
        #[serde(default)]
        steps_per_period: Option<usize>,
        /// Periods the mean speed is taken over ([`DEFAULT_AVERAGE_PERIODS`] when not given).
        #[serde(default)]
        average_periods: Option<usize>,
    },
}

/// Periods a sweep's simulation runs, when the file does not say.
pub const DEFAULT_PERIODS: usize = 10;
/// Steps per period of a sweep's simulation, when the file does not say.
pub const DEFAULT_STEPS_PER_PERIOD: usize = 200;
/// Periods a sweep's simulation averages the speed over, when the file does not say.
pub const DEFAULT_AVERAGE_PERIODS: usize = 2;

impl Compute {
    /// The keys of a result's section (a record path's second part); the test
    /// `record_keys_are_those_of_computed_points` compares them with computed points.
    pub fn section_keys(section: &str) -> &'static [&'static str] {
        match section {
            "check" => &["a_y", "m_t", "model_hash", "n_inputs", "n_masses", "n_theta", "v_y"],
            "modes" => &[
                "first_elastic_omega",
                "lowest_only",
                "mirror_symmetric",
                "model",
                "modes",
                "n_theta",
                "rigid_detected",
                "rigid_expected",
                "split_check",
            ],
            "gait" => &[
                "basic",
                "branch",
                "branches",
                "checks",
                "cost_criterion",
                "curve",
                "gamma",
                "inputs",
                "kind",
                "model",
                "model_hash",
                "omega",
                "period",
                "theta",
                "tunables",
                "v_y",
                "validity",
            ],
            "simulation" => &[
                "amplitude_scale",
                "average_periods",
                "energy",
                "equations",
                "files",
                "gait",
                "initial_velocity",
                "max_newton_per_step",
                "mean_velocity",
                "model",
                "newton_iterations",
                "newton_refreshes",
                "omega",
                "periods",
                "predicted_velocity",
                "ratio",
                "recorded",
                "recorded_masses",
                "scheme",
                "step",
                "steps_per_period",
                "target_velocity",
            ],
            _ => &[],
        }
    }

    /// What a point's result holds: the sections a record path may start with.
    pub fn sections(&self) -> &'static [&'static str] {
        match self {
            Compute::Check {} => &["check"],
            Compute::Modes {} => &["check", "modes"],
            Compute::Gait { .. } | Compute::Search { .. } => &["check", "gait"],
            Compute::Simulate { .. } => &["check", "gait", "simulation"],
        }
    }

    /// What is recorded when the file does not say.
    pub fn default_record(&self) -> Vec<String> {
        let r: &[&str] = match self {
            Compute::Check {} => &["check.n_masses", "check.n_theta", "check.n_inputs"],
            Compute::Modes {} => &["check.n_theta", "modes.first_elastic_omega"],
            Compute::Gait { .. } | Compute::Search { .. } => &["gait.gamma", "gait.omega", "gait.branch"],
            Compute::Simulate { .. } => &["gait.gamma", "gait.omega", "simulation.mean_velocity", "simulation.ratio"],
        };
        r.iter().map(|s| s.to_string()).collect()
    }
}

/// One varied parameter and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The parameter (any `param` or `tunable` of the model).
    pub name: String,
    /// Its values, in the order the points take them.
    pub values: Vec<f64>,
}

/// A parsed and checked sweep file.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// The model: a path (relative to the sweep file) or a built-in name, as written.
    pub model: String,
    /// Parameters fixed for every point, in file order.
    pub set: Vec<(String, f64)>,
    /// The varied parameters, in file order: the first varies slowest.
    pub axes: Vec<Axis>,
    /// The computation per point.
    pub compute: Compute,
    /// Dotted paths into a point's result (`gait.gamma`, `simulation.mean_velocity`).
    pub record: Vec<String>,
}

/// The most points a sweep may have (a typo such as `n = 1e6` would otherwise fill a disk).
pub const MAX_POINTS: usize = 1_000_000;

fn number(v: &toml::Value, what: &str) -> Result<f64, ReportError> {
    let x = match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return Err(ReportError::Invalid(format!("{what}: expected a number, got {}", other.type_str())));
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ReportError::Invalid(format!("{what}: {x} is not a finite number")))
    }
}

/// The values of `vary.NAME`: a list, or `{ from, to, n [, log] }` (n points, ends
/// included, evenly spaced, or evenly in the logarithm with `log = true`).
fn axis_values(name: &str, v: &toml::Value) -> Result<Vec<f64>, ReportError> {
    let what = format!("vary.{name}");
    match v {
        toml::Value::Array(items) => {
            if items.is_empty() {
                return Err(ReportError::Invalid(format!("{what}: the list is empty")));
            }
            items.iter().enumerate().map(|(i, x)| number(x, &format!("{what}[{i}]"))).collect()
        }
        toml::Value::Table(t) => {
            for key in t.keys() {
                if !["from", "to", "n", "log"].contains(&key.as_str()) {
                    return Err(ReportError::Invalid(format!(
                        "{what}: unknown key `{key}` (a range is {{ from = A, to = B, n = N, log = false }})"
                    )));
                }
            }
            let get = |k: &str| {
                t.get(k).ok_or_else(|| {
                    ReportError::Invalid(format!("{what}: a range needs `{k}` ({{ from = A, to = B, n = N }})"))
                })
            };
            let (a, b) = (number(get("from")?, &format!("{what}.from"))?, number(get("to")?, &format!("{what}.to"))?);
            let n = match get("n")? {
                toml::Value::Integer(n) if *n >= 1 && (*n as u64) <= MAX_POINTS as u64 => *n as usize,
                other => {
                    return Err(ReportError::Invalid(format!(
                        "{what}.n: expected a whole number from 1 to {MAX_POINTS}, got {other:?}"
                    )))
                }
            };
            let log = match t.get("log") {
                None => false,
                Some(toml::Value::Boolean(b)) => *b,
                Some(other) => {
                    return Err(ReportError::Invalid(format!("{what}.log: expected true or false, got {other:?}")))
                }
            };
            if log && !(a > 0.0 && b > 0.0) {
                return Err(ReportError::Invalid(format!("{what}: a log range needs from > 0 and to > 0")));
            }
            if n == 1 {
                return Ok(vec![a]);
            }
            // the ends exactly as written (`exp(ln a)` is not always `a`); between them
            // `a (1 - s) + b s`, which stays finite for any finite ends (`b - a` may not)
            let f = |i: usize| {
                if i == 0 {
                    return a;
                }
                if i + 1 == n {
                    return b;
                }
                let s = i as f64 / (n - 1) as f64;
                if log {
                    (a.ln() * (1.0 - s) + b.ln() * s).exp()
                } else {
                    a * (1.0 - s) + b * s
                }
            };
            Ok((0..n).map(f).collect())
        }
        other => Err(ReportError::Invalid(format!(
            "{what}: expected a list of numbers or a range {{ from = A, to = B, n = N }}, got {}",
            other.type_str()
        ))),
    }
}

impl SweepSpec {
    /// Parses the text of a sweep file; `name` is used in messages. Every error names the
    /// key (TOML syntax errors also the line and column).
    pub fn parse(name: &str, text: &str) -> Result<SweepSpec, ReportError> {
        let raw: SweepToml =
            toml::from_str(text).map_err(|e| ReportError::Invalid(format!("{name}: {}", e.to_string().trim_end())))?;
        let set = raw
            .set
            .iter()
            .map(|(k, v)| Ok((k.clone(), number(v, &format!("set.{k}"))?)))
            .collect::<Result<Vec<_>, ReportError>>()?;
        if raw.vary.is_empty() {
            return Err(ReportError::Invalid(format!("{name}: [vary] names no parameter")));
        }
        let axes = raw
            .vary
            .iter()
            .map(|(k, v)| Ok(Axis { name: k.clone(), values: axis_values(k, v)? }))
            .collect::<Result<Vec<_>, ReportError>>()?;
        for a in &axes {
            if set.iter().any(|(k, _)| k == &a.name) {
                return Err(ReportError::Invalid(format!("{name}: `{}` is both in [set] and in [vary]", a.name)));
            }
        }
        let total = axes.iter().try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()));
        if total.is_none_or(|t| t > MAX_POINTS) {
            return Err(ReportError::Invalid(format!("{name}: more than {MAX_POINTS} points")));
        }
        let compute = raw.compute;
        check_compute(name, &compute)?;
        let record = raw.record.unwrap_or_else(|| compute.default_record());
        if record.is_empty() {
            return Err(ReportError::Invalid(format!("{name}: `record` is empty")));
        }
        for r in &record {
            let head = r.split('.').next().unwrap_or_default();
            if !compute.sections().contains(&head) || !r.contains('.') {
                return Err(ReportError::Invalid(format!(
                    "{name}: record `{r}`: a path starts with one of {} for this computation (e.g. `{}`)",
                    compute.sections().join(", "),
                    compute.default_record()[0]
                )));
            }
            // the key under the section is checked too (deeper parts are the result's own
            // structure: an array index or a nested object, null where absent)
            let key = r.split('.').nth(1).unwrap_or_default();
            let keys = Compute::section_keys(head);
            if !keys.contains(&key) {
                return Err(ReportError::Invalid(format!(
                    "{name}: record `{r}`: `{head}` has no key `{key}` (its keys: {})",
                    keys.join(", ")
                )));
            }
        }
        Ok(SweepSpec { model: raw.model, set, axes, compute, record })
    }

    /// The number of points: the product of the axes' lengths.
    pub fn n_points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// The parameter values of point `index` (the last axis varies fastest).
    pub fn point(&self, index: usize) -> Vec<(String, f64)> {
        let mut rest = index;
        let mut out = vec![(String::new(), 0.0); self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len();
            out[k] = (a.name.clone(), a.values[rest % n]);
            rest /= n;
        }
        out
    }
}

fn check_compute(name: &str, c: &Compute) -> Result<(), ReportError> {
    use crate::gait_out::{MAX_SEARCH_GRID, MIN_SEARCH_GRID};
    let bad = |m: String| Err(ReportError::Invalid(format!("{name}: [compute] {m}")));
    let positive = |w: f64| w.is_finite() && w > 0.0;
    let range_ok = |r: &[f64; 2]| r[0] > 0.0 && r[1] > r[0] && r[1].is_finite();
    let branch_ok = |b: &Option<String>| {
        b.as_deref().is_none_or(|b| ["both", "sym", "anti", "full", "symmetric", "antisymmetric"].contains(&b))
    };
    match c {
        Compute::Check {} | Compute::Modes {} => Ok(()),
        Compute::Gait { omega, branch } => {
            if !positive(*omega) {
                return bad(format!("omega = {omega}: a positive frequency in rad/s"));
            }
            if !branch_ok(branch) {
                return bad("branch: one of both, sym, anti, full".into());
            }
            Ok(())
        }
        Compute::Search { range, grid, surrogate, branch } => {
            if !range_ok(range) {
                return bad(format!("range = {range:?}: needs 0 < lo < hi"));
            }
            if grid.is_some_and(|g| !(MIN_SEARCH_GRID..=MAX_SEARCH_GRID).contains(&g)) {
                return bad(format!("grid: {MIN_SEARCH_GRID} to {MAX_SEARCH_GRID} points"));
            }
            if *surrogate && grid.is_some() {
                return bad("surrogate: the surrogate search has no grid; give grid or surrogate = true".into());
            }
            if !branch_ok(branch) {
                return bad("branch: one of both, sym, anti, full".into());
            }
            Ok(())
        }
        Compute::Simulate { omega, range, grid, surrogate, equations, periods, steps_per_period, average_periods } => {
            match (omega, range) {
                (Some(w), None) if positive(*w) => {}
                (None, Some(r)) if range_ok(r) => {}
                _ => return bad("simulate needs omega = W (> 0) or range = [LO, HI], one of them".into()),
            }
            if omega.is_some() && (grid.is_some() || *surrogate) {
                return bad("grid, surrogate: they choose how range is searched; a fixed omega is not searched".into());
            }
            if grid.is_some_and(|g| !(MIN_SEARCH_GRID..=MAX_SEARCH_GRID).contains(&g)) {
                return bad(format!("grid: {MIN_SEARCH_GRID} to {MAX_SEARCH_GRID} points"));
            }
            if *surrogate && grid.is_some() {
                return bad("surrogate: the surrogate search has no grid; give grid or surrogate = true".into());
            }
            if !["reduced", "bilinear", "nonlinear"].contains(&equations.as_str()) {
                return bad(format!("equations = \"{equations}\": one of reduced, bilinear, nonlinear"));
            }
            let periods = periods.unwrap_or(DEFAULT_PERIODS);
            let steps = steps_per_period.unwrap_or(DEFAULT_STEPS_PER_PERIOD);
            let averaged = average_periods.unwrap_or(DEFAULT_AVERAGE_PERIODS);
            if periods == 0 {
                return bad("periods: at least 1".into());
            }
            if steps < crate::simulation::MIN_STEPS_PER_PERIOD {
                return bad(format!("steps_per_period: at least {}", crate::simulation::MIN_STEPS_PER_PERIOD));
            }
            if averaged == 0 || averaged > periods {
                return bad(format!("average_periods = {averaged}: between 1 and periods ({periods})"));
            }
            let limit = wing_runtime::simulate::MAX_STEPS;
            if periods.checked_mul(steps).is_none_or(|n| n > limit) {
                return bad(format!("periods x steps_per_period: at most {limit} steps"));
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"
model = "high_aspect_single"
set = { d = 0.02 }
[vary]
l_w = [0.1, 0.12, 0.14]
l_b = { from = 0.1, to = 0.2, n = 3 }
k = { from = 1e-3, to = 1e-1, n = 3, log = true }
[compute]
kind = "gait"
omega = 4.0
"#;

    #[test]
    fn points_run_over_the_axes_with_the_last_fastest() {
        let s = SweepSpec::parse("s.toml", FILE).expect("parses");
        assert_eq!(s.n_points(), 27);
        assert_eq!(s.set, vec![("d".to_string(), 0.02)]);
        let names: Vec<&str> = s.axes.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["l_w", "l_b", "k"]);
        assert_eq!(s.axes[1].values, vec![0.1, 0.15000000000000002, 0.2]);
        assert!((s.axes[2].values[1] - 1e-2).abs() < 1e-15);
        // the ends as written, and finite values between ends whose difference overflows
        assert_eq!((s.axes[2].values[0], s.axes[2].values[2]), (1e-3, 1e-1));
        let wide = SweepSpec::parse("s.toml", &FILE.replace("from = 0.1, to = 0.2", "from = -1e308, to = 1e308"))
            .expect("parses");
        assert_eq!(wide.axes[1].values, vec![-1e308, 0.0, 1e308]);
        let p = s.point(5);
        assert_eq!(p[0].1, 0.1);
        assert_eq!(p[1].1, s.axes[1].values[1]);
        assert_eq!(p[2].1, s.axes[2].values[2]);
        assert_eq!(s.record, ["gait.gamma", "gait.omega", "gait.branch"]);
    }

    #[test]
    fn mistakes_name_their_key() {
        let cases = [
            (FILE.replace("omega = 4.0", "omega = -1.0"), "omega"),
            (FILE.replace("n = 3 }", "n = 0 }"), "vary.l_b.n"),
            (FILE.replace("[0.1, 0.12, 0.14]", "[]"), "vary.l_w"),
            (FILE.replace("kind = \"gait\"", "kind = \"dance\""), "dance"),
            (FILE.replace("model =", "modle ="), "modle"),
            (format!("record = [\"simulation.ratio\"]\n{FILE}"), "simulation.ratio"),
            (format!("record = [\"gait.gama\"]\n{FILE}"), "gama"),
            (format!("record = [\"check.n_mases\"]\n{FILE}"), "n_mases"),
            (FILE.replace("log = true", "log = 1"), "vary.k.log"),
            (
                FILE.replace(
                    "kind = \"gait\"\nomega = 4.0",
                    "kind = \"search\"\nrange = [1.0, 50.0]\ngrid = 12\nsurrogate = true",
                ),
                "surrogate",
            ),
            // unknown keys of the computations without keys are refused as well
            (FILE.replace("kind = \"gait\"\nomega = 4.0", "kind = \"modes\"\nomega = 5.0"), "omega"),
            (FILE.replace("kind = \"gait\"\nomega = 4.0", "kind = \"check\"\nfoo = 5"), "foo"),
        ];
        // a simulation's settings are checked before any point is computed
        let simulate = |settings: &str| {
            FILE.replace(
                "kind = \"gait\"\nomega = 4.0",
                &format!("kind = \"simulate\"\nequations = \"bilinear\"\n{settings}"),
            )
        };
        let simulations = [
            (simulate("range = [1.0, 8.0]\ngrid = 2"), "grid"),
            (simulate("omega = 4.0\nsurrogate = true"), "surrogate"),
            (simulate("omega = 4.0\nperiods = 0"), "periods"),
            (simulate("omega = 4.0\nsteps_per_period = 3"), "steps_per_period"),
            (simulate("omega = 4.0\nperiods = 1"), "average_periods"),
            (
                simulate("omega = 4.0\nperiods = 2000000\nsteps_per_period = 200\naverage_periods = 1"),
                "x steps_per_period",
            ),
        ];
        assert!(SweepSpec::parse("s.toml", &simulate("omega = 4.0")).is_ok(), "{}", simulate("omega = 4.0"));
        for (text, key) in cases.into_iter().chain(simulations) {
            let Err(ReportError::Invalid(m)) = SweepSpec::parse("s.toml", &text) else { panic!("{text}") };
            assert!(m.contains(key), "{key}: {m}");
        }
    }
}
