//! The FMU of a plant over the whole lattice (docs/fmi.md#the-lattice-plants): the bilinear
//! model (7) or the nonlinear equations (6). Both take their data from the model's own
//! generated C header (in double, its data inline), evaluated at the FMU's tunable
//! parameters: the bilinear plant its sparse matrices, the nonlinear plant its geometry
//! tables and coefficients. A model-independent core (`c/wingc_fmu_lattice.h`, shipped as
//! `sources/wingc_fmu_core.h`) integrates either with the same implicit-midpoint steps as
//! `wingc simulate --model bilinear|nonlinear`; the equations are
//! `sources/wingc_fmu_equations.h` (`c/wingc_fmu_bilinear.h` or `c/wingc_fmu_nonlinear.h`).

use super::variables::{Causality, VarKind, Variable};
use super::{build_description, glue, num, render_model_description, xml, FmiVersion, FmuFile, FmuSources};
use super::{EmbeddedSchedule, XmlHead, COMMON, CONFIG_FILE, STANDARD_HEADERS};
use crate::emit::c::{c_safe, element};
use crate::emit::hash::Fnv64;
use crate::emit::Real;
use askama::Template;

/// The most coordinates a lattice FMU takes: its Newton step factors a dense matrix of
/// `(n_theta + n_r)^2` numbers (32 MB at this size, and `n^3/3` flops per refresh).
pub const MAX_LATTICE_COORDINATES: usize = 2048;

/// The core of both lattice plants (the same for every model).
const CORE: &str = include_str!("c/wingc_fmu_lattice.h");
/// The bilinear model's equations.
const BILINEAR: &str = include_str!("c/wingc_fmu_bilinear.h");
/// The nonlinear equations.
const NONLINEAR: &str = include_str!("c/wingc_fmu_nonlinear.h");

/// Which equations a lattice FMU integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticePlant {
    /// The bilinear model (7): the header's sparse matrices at the tunables.
    Bilinear,
    /// The nonlinear equations (6): the header's geometry tables and coefficients at the
    /// tunables, evaluated at any configuration.
    Nonlinear,
}

/// One deflection output: the body-frame z displacement of one mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Deflection {
    /// The variable name (`z_right_tip`, as in `wingc simulate`'s time series).
    pub name: String,
    /// What it is, for the description attribute.
    pub description: String,
    /// The mass's coordinate index in theta.
    pub index: usize,
}

/// Everything an FMU of a plant over the whole lattice is made of.
#[derive(Clone, Debug)]
pub struct LatticeFmuSpec<'a> {
    /// The model's name (`model NAME` of the `.wing` file).
    pub model: &'a str,
    /// The model hash, as `0x...` text.
    pub model_hash: String,
    /// The equations.
    pub plant: LatticePlant,
    /// The model's generated C header in double with its data inline (`emit::c::emit_with`):
    /// both plants evaluate its arrays at the FMU's tunable parameters.
    pub header: &'a str,
    /// Coordinates n_theta.
    pub n_theta: usize,
    /// Point masses n (the orientation angles follow them in theta).
    pub n_masses: usize,
    /// Actuator inputs l.
    pub n_inputs: usize,
    /// The inertial axis (0 x, 1 y, 2 z) of each free translation, in the model's order.
    pub free_axes: Vec<usize>,
    /// Whether the body rotates (yaw, roll and pitch are then theta's last three entries).
    pub rotation_free: bool,
    /// The tunables with their start values, declaration order.
    pub tunables: Vec<(String, f64)>,
    /// The deflection outputs.
    pub deflections: Vec<Deflection>,
    /// What each actuator input is.
    pub input_descriptions: Vec<String>,
    /// The speed schedule driving the inputs, when the FMU takes a commanded speed
    /// (Co-Simulation only).
    pub schedule: Option<EmbeddedSchedule>,
    /// The default experiment: stop time and step size, s.
    pub default_experiment: (f64, f64),
    /// The generating wingc's version.
    pub wingc_version: &'a str,
}

/// The value-reference layout, shared by the XML and the C configuration header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LatticeLayout {
    /// 1 with a schedule.
    pub has_schedule: u8,
    /// Torque inputs (0 with a schedule).
    pub n_u: usize,
    /// First torque input.
    pub vr_u: u32,
    /// The commanded speed (with a schedule).
    pub vr_vcmd: u32,
    /// Initial forward speed.
    pub vr_v0: u32,
    /// Stiffness scale.
    pub vr_kscale: u32,
    /// First tunable parameter.
    pub vr_tun: u32,
    /// First free translation velocity.
    pub vr_vel: u32,
    /// First free position.
    pub vr_pos: u32,
    /// First orientation angle.
    pub vr_ori: u32,
    /// Orientation angles (3 with a free rotation, else 0).
    pub n_ori: usize,
    /// First deflection.
    pub vr_defl: u32,
    /// First coordinate (a continuous state).
    pub vr_th: u32,
    /// First coordinate rate.
    pub vr_thd: u32,
    /// First derivative (th', th'', v', r' in that order).
    pub vr_der: u32,
    /// One past the last value reference.
    pub vr_end: u32,
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl LatticeFmuSpec<'_> {
    /// The plant's name in descriptions: `bilinear` or `nonlinear`.
    pub fn plant_name(&self) -> &'static str {
        match self.plant {
            LatticePlant::Bilinear => "bilinear",
            LatticePlant::Nonlinear => "nonlinear",
        }
    }

    /// The model identifier: the C prefix of the model (also the binary's file name).
    pub fn model_identifier(&self) -> String {
        crate::emit::c::keywords::escape(self.model)
    }

    /// The model header's file name inside `sources/`.
    pub fn header_file(&self) -> String {
        format!("{}.h", self.model_identifier())
    }

    /// The value-reference layout.
    pub fn layout(&self) -> LatticeLayout {
        let n = |k: usize| k as u32;
        let nr = n(self.free_axes.len());
        let nt = n(self.n_theta);
        let has_schedule = u8::from(self.schedule.is_some());
        let n_u = if self.schedule.is_some() { 0 } else { self.n_inputs };
        let vr_u = 1;
        let vr_vcmd = vr_u + n(n_u);
        let vr_v0 = vr_vcmd + u32::from(has_schedule);
        let vr_kscale = vr_v0 + 1;
        let vr_tun = vr_kscale + 1;
        let vr_vel = vr_tun + n(self.tunables.len());
        let vr_pos = vr_vel + nr;
        let vr_ori = vr_pos + nr;
        let n_ori = if self.rotation_free { 3 } else { 0 };
        let vr_defl = vr_ori + n(n_ori);
        let vr_th = vr_defl + n(self.deflections.len());
        let vr_thd = vr_th + nt;
        let vr_der = vr_thd + nt;
        let vr_end = vr_der + 2 * nt + 2 * nr;
        LatticeLayout {
            has_schedule,
            n_u,
            vr_u,
            vr_vcmd,
            vr_v0,
            vr_kscale,
            vr_tun,
            vr_vel,
            vr_pos,
            vr_ori,
            n_ori,
            vr_defl,
            vr_th,
            vr_thd,
            vr_der,
            vr_end,
        }
    }

    /// The instantiation token: a fingerprint of the model header and the outputs.
    pub fn token(&self) -> String {
        let mut h = Fnv64::default();
        h.str(self.plant_name());
        h.str(&self.model_hash);
        h.str(self.header);
        for (k, v) in &self.tunables {
            h.str(k);
            h.f64(*v);
        }
        for d in &self.deflections {
            h.str(&d.name);
            h.usize(d.index);
        }
        if let Some(s) = &self.schedule {
            h.str(&s.header);
        }
        super::token_text(h)
    }

    /// The variables of the FMU in the order of `modelDescription.xml` for `version`.
    pub fn variables(&self, version: FmiVersion) -> Vec<Variable> {
        let l = self.layout();
        let me = version.model_exchange() && self.schedule.is_none();
        let mut out = Variable::leading(version);
        match &self.schedule {
            Some(s) => out.push(Variable::commanded_speed(l.vr_vcmd, s)),
            None => out.extend(Variable::torques(l.vr_u, l.n_u, &self.input_descriptions)),
        }
        let var = Variable::new;
        let param = |out: &mut Vec<Variable>, name: String, vr: u32, unit, description: String, start: f64| {
            let mut v = var(name, vr, Causality::Parameter, VarKind::Parameter, unit, description);
            v.initial = Some("exact");
            v.start = Some(start);
            out.push(v);
        };
        param(
            &mut out,
            "v0".into(),
            l.vr_v0,
            Some("m/s"),
            "initial forward (y) speed of the body (the shape starts at rest)".into(),
            0.0,
        );
        param(
            &mut out,
            "stiffness_scale".into(),
            l.vr_kscale,
            None,
            "factor on every joint stiffness (K becomes stiffness_scale K); 1 is the model, must be >= 0".into(),
            1.0,
        );
        for (i, (name, value)) in self.tunables.iter().enumerate() {
            param(
                &mut out,
                format!("tunable_{name}"),
                l.vr_tun + i as u32,
                None,
                format!(
                    "the model's tunable {name} (its .wing file's units); the {} are evaluated at it when initialization ends{}",
                    match self.plant {
                        LatticePlant::Bilinear => "matrices",
                        LatticePlant::Nonlinear => "masses, drag and stiffness coefficients",
                    },
                    if self.schedule.is_some() {
                        "; fixed at this value, at which the speed schedule was solved"
                    } else {
                        ""
                    }
                ),
                *value,
            );
        }
        let mut output = |name: String, vr: u32, unit, description: String| {
            let mut v = var(name, vr, Causality::Output, VarKind::Velocity, Some(unit), description);
            v.initial = Some("calculated");
            out.push(v);
        };
        for (c, &a) in self.free_axes.iter().enumerate() {
            output(
                format!("v_{}", AXES[a]),
                l.vr_vel + c as u32,
                "m/s",
                format!(
                    "centre-of-mass velocity along {} (the translation rate r_t', as the simulator records it)",
                    AXES[a]
                ),
            );
        }
        for (c, &a) in self.free_axes.iter().enumerate() {
            output(
                AXES[a].to_string(),
                l.vr_pos + c as u32,
                "m",
                format!("centre-of-mass position along {}, the integral of v_{} from 0", AXES[a], AXES[a]),
            );
        }
        if self.rotation_free {
            for (k, (name, what)) in [
                ("yaw", "yaw angle (about body z)"),
                ("roll", "roll angle (about body y)"),
                ("pitch", "pitch angle (about body x)"),
            ]
            .into_iter()
            .enumerate()
            {
                output(
                    name.into(),
                    l.vr_ori + k as u32,
                    "rad",
                    format!("{what}: coordinate {} of theta", self.n_masses + k),
                );
            }
        }
        for (k, d) in self.deflections.iter().enumerate() {
            output(d.name.clone(), l.vr_defl + k as u32, "m", d.description.clone());
        }
        for v in out.iter_mut().filter(|v| v.causality == Causality::Output) {
            v.kind = if v.unit == Some("m/s") { VarKind::Velocity } else { VarKind::Row };
        }
        if me {
            let coordinate = |i: usize| {
                if i < self.n_masses {
                    format!("z of mass {i}")
                } else {
                    ["yaw", "roll", "pitch"].get(i - self.n_masses).map_or("angle".into(), |a| a.to_string())
                }
            };
            for (base, what) in [(l.vr_th, "th"), (l.vr_thd, "thd")] {
                for i in 0..self.n_theta {
                    let mut v = var(
                        format!("{what}_{i}"),
                        base + i as u32,
                        Causality::Local,
                        VarKind::State,
                        Some(match (what, i < self.n_masses) {
                            ("th", true) => "m",
                            ("th", false) => "rad",
                            (_, true) => "m/s",
                            _ => "rad/s",
                        }),
                        format!(
                            "coordinate {i} of theta ({}){} (a continuous state)",
                            coordinate(i),
                            if what == "thd" { ", its rate" } else { "" }
                        ),
                    );
                    v.initial = Some("exact");
                    v.start = Some(0.0);
                    out.push(v);
                }
            }
            let mut states: Vec<(u32, String, &'static str)> = Vec::new();
            for i in 0..self.n_theta {
                states.push((l.vr_th + i as u32, format!("th_{i}"), if i < self.n_masses { "m/s" } else { "rad/s" }));
            }
            for i in 0..self.n_theta {
                states.push((
                    l.vr_thd + i as u32,
                    format!("thd_{i}"),
                    if i < self.n_masses { "m/s2" } else { "rad/s2" },
                ));
            }
            for (c, &a) in self.free_axes.iter().enumerate() {
                states.push((l.vr_vel + c as u32, format!("v_{}", AXES[a]), "m/s2"));
            }
            for (c, &a) in self.free_axes.iter().enumerate() {
                states.push((l.vr_pos + c as u32, AXES[a].to_string(), "m/s"));
            }
            for (k, (state, name, unit)) in states.into_iter().enumerate() {
                let mut d = var(
                    format!("der({name})"),
                    l.vr_der + k as u32,
                    Causality::Local,
                    VarKind::Derivative,
                    Some(unit),
                    format!("time derivative of {name}"),
                );
                d.initial = Some("calculated");
                d.derivative_of = Some(state);
                out.push(d);
            }
        }
        out
    }

    /// `modelDescription.xml`.
    pub fn model_description(&self, version: FmiVersion) -> String {
        let tunables: Vec<String> = self.tunables.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let head = XmlHead {
            name: xml(self.model),
            identifier: xml(&self.model_identifier()),
            token: self.token(),
            description: xml(&format!(
                "{} of model {} over all {} coordinates, driven by {}; tunables {} {} (model hash {})",
                match self.plant {
                    LatticePlant::Bilinear => "Bilinear plant (7)",
                    LatticePlant::Nonlinear => "Nonlinear plant (6)",
                },
                self.model,
                self.n_theta,
                if self.schedule.is_some() {
                    "the speed schedule's gait at the commanded speed v_cmd"
                } else {
                    "actuator torques"
                },
                if self.schedule.is_some() { "(fixed: the schedule was solved at them)" } else { "(start values)" },
                if tunables.is_empty() { "none".into() } else { tunables.join(", ") },
                self.model_hash
            )),
            version: xml(self.wingc_version),
            stop: num(self.default_experiment.0),
            step: num(self.default_experiment.1),
            me: self.schedule.is_none(),
        };
        render_model_description(head, &self.variables(version), version)
    }

    /// The configuration header `wingc_fmu_config.h`: the model header's names for the core
    /// and the value references.
    pub fn config_header(&self) -> String {
        let prefix = self.model_identifier();
        let forward = self.free_axes.iter().position(|&a| a == 1).map_or(-1, |c| c as i64);
        let cfg = LatticeConfig {
            model: c_safe(self.model),
            version: c_safe(self.wingc_version),
            plant: self.plant_name(),
            p: prefix.clone(),
            up: prefix.to_uppercase(),
            header_file: self.header_file(),
            tunable_values: self.tunables.iter().map(|(_, v)| element(*v, Real::Double)).collect(),
            schedule_file: self.schedule.as_ref().map(|s| s.file_name.clone()),
            vcmd_start: element(self.schedule.as_ref().map_or(0.0, |s| s.v_range.0), Real::Double),
            token: self.token(),
            axes: if self.free_axes.is_empty() { vec![0] } else { self.free_axes.clone() },
            forward,
            defl: if self.deflections.is_empty() {
                vec![0]
            } else {
                self.deflections.iter().map(|d| d.index).collect()
            },
            n_defl: self.deflections.len(),
            n_theta: self.n_theta,
            n_inputs: self.n_inputs,
            n_free: self.free_axes.len(),
            n_tunables: self.tunables.len(),
            l: self.layout(),
        };
        cfg.render().unwrap_or_else(|e| format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())))
    }

    /// Every file of the source FMU for `version` (no binary).
    pub fn files(&self, version: FmiVersion) -> Vec<FmuFile> {
        let file = |path: String, text: String| FmuFile { path, bytes: text.into_bytes() };
        let mut out = vec![file("modelDescription.xml".into(), self.model_description(version))];
        if version == FmiVersion::Fmi3 {
            out.push(file("sources/buildDescription.xml".into(), build_description(&self.model_identifier())));
        }
        out.push(file(format!("sources/{}", version.glue_file()), glue(version).to_string()));
        out.push(file("sources/wingc_fmu_core.h".into(), CORE.to_string()));
        out.push(file("sources/wingc_fmu_common.h".into(), COMMON.to_string()));
        out.push(file(format!("sources/{CONFIG_FILE}"), self.config_header()));
        let equations = match self.plant {
            LatticePlant::Bilinear => BILINEAR,
            LatticePlant::Nonlinear => NONLINEAR,
        };
        out.push(file("sources/wingc_fmu_equations.h".into(), equations.to_string()));
        out.push(file(format!("sources/{}", self.header_file()), self.header.to_string()));
        if let Some(s) = &self.schedule {
            out.push(file(format!("sources/{}", s.file_name), s.header.clone()));
        }
        for (name, text) in STANDARD_HEADERS {
            out.push(file(format!("sources/{name}"), text.to_string()));
        }
        out
    }
}

impl FmuSources for LatticeFmuSpec<'_> {
    fn files(&self, version: FmiVersion) -> Vec<FmuFile> {
        LatticeFmuSpec::files(self, version)
    }

    fn model_identifier(&self) -> String {
        LatticeFmuSpec::model_identifier(self)
    }
}

#[derive(Template)]
#[template(path = "fmu_lattice_config.h.txt", escape = "none")]
struct LatticeConfig {
    model: String,
    version: String,
    plant: &'static str,
    p: String,
    up: String,
    header_file: String,
    tunable_values: Vec<String>,
    schedule_file: Option<String>,
    vcmd_start: String,
    token: String,
    axes: Vec<usize>,
    forward: i64,
    defl: Vec<usize>,
    n_defl: usize,
    n_theta: usize,
    n_inputs: usize,
    n_free: usize,
    n_tunables: usize,
    l: LatticeLayout,
}
