//! The FMU's variables and their value references (docs/fmi.md#variables). The value
//! references are the same in every FMI version; FMI 2 (Co-Simulation only) leaves out the
//! continuous states' derivatives and the time variable.

use super::{FmiVersion, FmuSpec};

/// The FMI `causality` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable (time, FMI 3 only).
    Independent,
    /// Set by the importer during the run.
    Input,
    /// Set before initialization, fixed after.
    Parameter,
    /// Computed by the FMU.
    Output,
    /// Inside the FMU, readable (states, derivatives, constants).
    Local,
}

impl Causality {
    /// The attribute text.
    pub fn attribute(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Input => "input",
            Causality::Parameter => "parameter",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// What a variable is for the glue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// Time.
    Time,
    /// An actuator torque.
    Torque,
    /// The commanded speed of the embedded schedule.
    CommandedSpeed,
    /// A parameter.
    Parameter,
    /// The forward velocity (also a continuous state).
    Velocity,
    /// The forward position (also a continuous state).
    Position,
    /// An output row (orientation angle or deflection).
    Row,
    /// A reduced coordinate or its rate (continuous states).
    State,
    /// The derivative of a continuous state.
    Derivative,
    /// A tunable's value the matrices were evaluated at (a constant).
    Tunable,
}

/// One scalar Float64 (FMI 2: Real) variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The name.
    pub name: String,
    /// The value reference.
    pub vr: u32,
    /// The causality.
    pub causality: Causality,
    /// `initial`: `exact` or `calculated` (`None` where FMI leaves it out).
    pub initial: Option<&'static str>,
    /// The start value.
    pub start: Option<f64>,
    /// The unit.
    pub unit: Option<&'static str>,
    /// The description.
    pub description: String,
    /// The value reference of the state this variable is the derivative of.
    pub derivative_of: Option<u32>,
    /// What it is.
    pub kind: VarKind,
}

impl Variable {
    /// A variable with no `initial`, `start` or derivative (set those on the result).
    pub fn new(
        name: String,
        vr: u32,
        causality: Causality,
        kind: VarKind,
        unit: Option<&'static str>,
        description: String,
    ) -> Variable {
        Variable { name, vr, causality, initial: None, start: None, unit, description, derivative_of: None, kind }
    }

    /// The variables every FMU starts with: `time` (FMI 3 only).
    pub(super) fn leading(version: FmiVersion) -> Vec<Variable> {
        if version == FmiVersion::Fmi3 {
            vec![Variable::new("time".into(), 0, Causality::Independent, VarKind::Time, Some("s"), "time".into())]
        } else {
            Vec::new()
        }
    }

    /// The actuator torques `u_0 ..` from value reference `vr_u` (start 0), each described by
    /// its entry of `descriptions`.
    pub(super) fn torques(vr_u: u32, n: usize, descriptions: &[String]) -> Vec<Variable> {
        (0..n)
            .map(|j| {
                let d = descriptions.get(j).cloned().unwrap_or_else(|| format!("actuator {j}"));
                let mut v =
                    Variable::new(format!("u_{j}"), vr_u + j as u32, Causality::Input, VarKind::Torque, Some("N.m"), d);
                v.start = Some(0.0);
                v
            })
            .collect()
    }

    /// The commanded speed of an FMU driven by the speed schedule `s` (start: its lowest
    /// grid speed).
    pub(super) fn commanded_speed(vr: u32, s: &super::EmbeddedSchedule) -> Variable {
        let mut v = Variable::new(
            "v_cmd".into(),
            vr,
            Causality::Input,
            VarKind::CommandedSpeed,
            Some("m/s"),
            format!(
                "commanded forward speed: the schedule's gait for it drives the actuators (grid {} .. {} m/s; clamped outside)",
                s.v_range.0, s.v_range.1
            ),
        );
        v.start = Some(s.v_range.0);
        v
    }

    /// The `variability` attribute.
    pub fn variability(&self) -> &'static str {
        match self.kind {
            VarKind::Parameter => "fixed",
            VarKind::Tunable => "constant",
            _ => "continuous",
        }
    }
}

/// The value-reference layout, shared by the XML and the C configuration header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Reduced coordinates R.
    pub r: usize,
    /// Actuator inputs (0 with a schedule).
    pub n_u: usize,
    /// The plant's inputs l.
    pub nu: usize,
    /// 1 with a schedule.
    pub has_schedule: u8,
    /// First torque input.
    pub vr_u: u32,
    /// The commanded speed (with a schedule).
    pub vr_vcmd: u32,
    /// Initial forward speed.
    pub vr_v0: u32,
    /// Stiffness scale.
    pub vr_kscale: u32,
    /// Forward velocity.
    pub vr_v: u32,
    /// Forward position.
    pub vr_y: u32,
    /// First output row.
    pub vr_rows: u32,
    /// First reduced coordinate.
    pub vr_th: u32,
    /// First reduced rate.
    pub vr_thd: u32,
    /// First derivative (th', th'', v', y' in that order).
    pub vr_der: u32,
    /// First tunable constant.
    pub vr_tun: u32,
    /// One past the last value reference.
    pub vr_end: u32,
}

impl Layout {
    /// The layout of `spec`.
    pub fn new(spec: &FmuSpec) -> Layout {
        let r = spec.plant.r;
        let n_u = if spec.schedule.is_some() { 0 } else { spec.plant.n_inputs };
        let n_rows = spec.rows.len();
        let vr_u = 1u32;
        let vr_vcmd = vr_u + n_u as u32;
        let vr_v0 = vr_vcmd + u32::from(spec.schedule.is_some());
        let vr_kscale = vr_v0 + 1;
        let vr_v = vr_kscale + 1;
        let vr_y = vr_v + 1;
        let vr_rows = vr_y + 1;
        let vr_th = vr_rows + n_rows as u32;
        let vr_thd = vr_th + r as u32;
        let vr_der = vr_thd + r as u32;
        let vr_tun = vr_der + 2 * r as u32 + 2;
        let vr_end = vr_tun + spec.plant.tunables.len() as u32;
        Layout {
            r,
            n_u,
            nu: spec.plant.n_inputs,
            has_schedule: u8::from(spec.schedule.is_some()),
            vr_u,
            vr_vcmd,
            vr_v0,
            vr_kscale,
            vr_v,
            vr_y,
            vr_rows,
            vr_th,
            vr_thd,
            vr_der,
            vr_tun,
            vr_end,
        }
    }
}

/// The variables of `spec` for `version`, in `ModelVariables` order.
pub(super) fn list(spec: &FmuSpec, version: FmiVersion) -> Vec<Variable> {
    let l = Layout::new(spec);
    let me = version.model_exchange() && spec.schedule.is_none();
    let mut out = Variable::leading(version);
    let var = Variable::new;
    if let Some(s) = &spec.schedule {
        out.push(Variable::commanded_speed(l.vr_vcmd, s));
    } else {
        out.extend(Variable::torques(l.vr_u, l.n_u, &spec.input_descriptions));
    }
    let mut v0 = var(
        "v0".into(),
        l.vr_v0,
        Causality::Parameter,
        VarKind::Parameter,
        Some("m/s"),
        "initial forward speed (the shape starts at rest)".into(),
    );
    v0.initial = Some("exact");
    v0.start = Some(0.0);
    out.push(v0);
    let mut ks = var(
        "stiffness_scale".into(),
        l.vr_kscale,
        Causality::Parameter,
        VarKind::Parameter,
        None,
        "factor on every joint stiffness (K becomes stiffness_scale K); 1 is the model as reduced, must be >= 0".into(),
    );
    ks.initial = Some("exact");
    ks.start = Some(1.0);
    out.push(ks);
    let mut v = var(
        "v_y".into(),
        l.vr_v,
        Causality::Output,
        VarKind::Velocity,
        Some("m/s"),
        "forward (body y) velocity".into(),
    );
    v.initial = Some("calculated");
    out.push(v);
    let mut y = var(
        "y".into(),
        l.vr_y,
        Causality::Output,
        VarKind::Position,
        Some("m"),
        "forward position, the integral of v_y from 0".into(),
    );
    y.initial = Some("calculated");
    out.push(y);
    for (i, row) in spec.rows.iter().enumerate() {
        let mut v = var(
            row.name.clone(),
            l.vr_rows + i as u32,
            Causality::Output,
            VarKind::Row,
            Some(row.unit),
            row.description.clone(),
        );
        v.initial = Some("calculated");
        out.push(v);
    }
    if me {
        for (base, what) in [(l.vr_th, "th"), (l.vr_thd, "thd")] {
            for i in 0..l.r {
                let mut v = var(
                    format!("{what}_{i}"),
                    base + i as u32,
                    Causality::Local,
                    VarKind::State,
                    None,
                    format!(
                        "reduced coordinate {i}{} (a continuous state; the basis mixes metres and radians)",
                        if what == "thd" { ", its rate" } else { "" }
                    ),
                );
                v.initial = Some("exact");
                v.start = Some(0.0);
                out.push(v);
            }
        }
        let states: Vec<(u32, String, Option<&'static str>)> = (0..l.r)
            .map(|i| (l.vr_th + i as u32, format!("th_{i}"), None))
            .chain((0..l.r).map(|i| (l.vr_thd + i as u32, format!("thd_{i}"), None)))
            .chain([(l.vr_v, "v_y".to_string(), Some("m/s2")), (l.vr_y, "y".to_string(), Some("m/s"))])
            .collect();
        for (k, (state, name, unit)) in states.into_iter().enumerate() {
            let mut d = var(
                format!("der({name})"),
                l.vr_der + k as u32,
                Causality::Local,
                VarKind::Derivative,
                unit,
                format!("time derivative of {name}"),
            );
            d.initial = Some("calculated");
            d.derivative_of = Some(state);
            out.push(d);
        }
    }
    for (i, (name, value)) in spec.plant.tunables.iter().enumerate() {
        let mut v = var(
            format!("tunable_{name}"),
            l.vr_tun + i as u32,
            Causality::Local,
            VarKind::Tunable,
            None,
            format!(
                "the tunable {name} the plant's matrices were evaluated at (fixed: make another FMU for another value)"
            ),
        );
        v.initial = Some("exact");
        v.start = Some(*value);
        out.push(v);
    }
    out
}
