//! The build-time side of an FMU (docs/fmi.md): `modelDescription.xml` for FMI 3.0
//! (Co-Simulation and Model Exchange in one FMU) or FMI 2.0 (Co-Simulation), and the C
//! sources of a source FMU: the reduced plant header, a generated configuration header
//! (value references, output rows, the identity token) and the FMI glue, which is the same
//! for every model. Packaging into a zip and compiling the binary happen downstream
//! (`wing_report::fmu`); this module only renders text.

mod lattice;
mod variables;

pub use lattice::{Deflection, LatticeFmuSpec, LatticeLayout, LatticePlant, MAX_LATTICE_COORDINATES};
pub use variables::{Causality, VarKind, Variable};

use super::c::{c_safe, element, plant_file_name, plant_header};
use super::hash::Fnv64;
use super::Real;
use askama::Template;
use wing_model::ReducedPlant;

/// The FMI version of an FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    /// FMI 3.0: Co-Simulation and Model Exchange.
    Fmi3,
    /// FMI 2.0: Co-Simulation only.
    Fmi2,
}

impl FmiVersion {
    /// The `fmiVersion` attribute.
    pub fn attribute(self) -> &'static str {
        match self {
            FmiVersion::Fmi3 => "3.0",
            FmiVersion::Fmi2 => "2.0",
        }
    }

    /// The folder of the Linux x86-64 binary inside the FMU.
    pub fn linux_binary_dir(self) -> &'static str {
        match self {
            FmiVersion::Fmi3 => "binaries/x86_64-linux",
            FmiVersion::Fmi2 => "binaries/linux64",
        }
    }

    /// The glue source file of this version.
    pub fn glue_file(self) -> &'static str {
        match self {
            FmiVersion::Fmi3 => "wingc_fmi3.c",
            FmiVersion::Fmi2 => "wingc_fmi2.c",
        }
    }

    /// Whether the FMU also offers Model Exchange.
    pub fn model_exchange(self) -> bool {
        self == FmiVersion::Fmi3
    }
}

/// One output computed from the reduced coordinates as `row . th` (an orientation angle or
/// the deflection of one mass): a row of the basis.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputRow {
    /// The variable name (`yaw`, `z_right_tip`, ...).
    pub name: String,
    /// What it is, for the description attribute.
    pub description: String,
    /// Unit (`rad` or `m`).
    pub unit: &'static str,
    /// The basis row: `R` numbers.
    pub row: Vec<f64>,
}

/// A speed schedule embedded in the FMU: its header and its speed range.
#[derive(Clone, Debug, PartialEq)]
pub struct EmbeddedSchedule {
    /// The schedule header's file name (`<model>_schedule.h`).
    pub file_name: String,
    /// The schedule header (rendered in double).
    pub header: String,
    /// Lowest and highest grid speed, m/s.
    pub v_range: (f64, f64),
}

/// Everything an FMU of a reduced plant is made of.
#[derive(Clone, Debug)]
pub struct FmuSpec<'a> {
    /// The plant (its matrices are numbers at `plant.tunables`).
    pub plant: &'a ReducedPlant,
    /// Outputs beside the forward velocity and position.
    pub rows: Vec<OutputRow>,
    /// What each actuator input is (one per input, for the description attribute).
    pub input_descriptions: Vec<String>,
    /// The speed schedule driving the inputs, when the FMU takes a commanded speed.
    pub schedule: Option<EmbeddedSchedule>,
    /// The default experiment: stop time and step size, s.
    pub default_experiment: (f64, f64),
    /// The generating wingc's version.
    pub wingc_version: &'a str,
}

/// One file of an FMU: its path inside the archive and its bytes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FmuFile {
    /// Path inside the FMU (`modelDescription.xml`, `sources/...`).
    pub path: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// The vendored FMI standard headers (BSD-2-Clause, see `headers/LICENSE.txt`).
const STANDARD_HEADERS: [(&str, &str); 7] = [
    ("fmi3Functions.h", include_str!("headers/fmi3Functions.h")),
    ("fmi3FunctionTypes.h", include_str!("headers/fmi3FunctionTypes.h")),
    ("fmi3PlatformTypes.h", include_str!("headers/fmi3PlatformTypes.h")),
    ("fmi2Functions.h", include_str!("headers/fmi2Functions.h")),
    ("fmi2FunctionTypes.h", include_str!("headers/fmi2FunctionTypes.h")),
    ("fmi2TypesPlatform.h", include_str!("headers/fmi2TypesPlatform.h")),
    ("LICENSE_fmi_headers.txt", include_str!("headers/LICENSE.txt")),
];

/// The model-independent C of every FMU: the instance and its equations, and one glue file
/// per FMI version.
const CORE: &str = include_str!("c/wingc_fmu_core.h");
/// What every core shares: the logger and the common parameter checks.
const COMMON: &str = include_str!("c/wingc_fmu_common.h");
const GLUE3: &str = include_str!("c/wingc_fmi3.c");
const GLUE2: &str = include_str!("c/wingc_fmi2.c");

/// The name of the generated configuration header.
pub const CONFIG_FILE: &str = "wingc_fmu_config.h";

impl FmuSpec<'_> {
    /// The model identifier: the C prefix of the model (also the binary's file name).
    pub fn model_identifier(&self) -> String {
        super::c::keywords::escape(&self.plant.model)
    }

    /// The instantiation token (FMI 2 `guid`): a fingerprint of the plant, its outputs and
    /// its schedule, in the `{8-4-4-4-12}` form importers expect. The glue refuses to be
    /// instantiated with another.
    pub fn token(&self) -> String {
        let mut h = Fnv64::default();
        h.str(&self.plant.model_hash);
        h.str(&self.plant.basis);
        h.usize(self.plant.r);
        for (k, v) in &self.plant.tunables {
            h.str(k);
            h.f64(*v);
        }
        for v in [&self.plant.j0, &self.plant.d, &self.plant.k, &self.plant.lambda, &self.plant.q_y, &self.plant.b] {
            for x in v.iter() {
                h.f64(*x);
            }
        }
        for r in &self.rows {
            h.str(&r.name);
            for x in &r.row {
                h.f64(*x);
            }
        }
        if let Some(s) = &self.schedule {
            h.str(&s.header);
        }
        token_text(h)
    }

    /// The variables of the FMU in the order of `modelDescription.xml` for `version`.
    pub fn variables(&self, version: FmiVersion) -> Vec<Variable> {
        variables::list(self, version)
    }

    /// `modelDescription.xml`.
    pub fn model_description(&self, version: FmiVersion) -> String {
        let head = XmlHead {
            name: xml(&self.plant.model),
            identifier: xml(&self.model_identifier()),
            token: self.token(),
            description: fmu_description(self),
            version: xml(self.wingc_version),
            stop: num(self.default_experiment.0),
            step: num(self.default_experiment.1),
            me: self.schedule.is_none(),
        };
        render_model_description(head, &self.variables(version), version)
    }

    /// The configuration header `wingc_fmu_config.h`: sizes, value references, output rows.
    pub fn config_header(&self) -> String {
        let p = self.plant;
        let prefix = self.model_identifier();
        let l = variables::Layout::new(self);
        let rows: Vec<String> =
            self.rows.iter().flat_map(|r| r.row.iter().map(|&x| element(x, Real::Double))).collect();
        let cfg = ConfigHeader {
            model: c_safe(&p.model),
            version: c_safe(self.wingc_version),
            p: prefix.clone(),
            up: prefix.to_uppercase(),
            plant_file: plant_file_name(&p.model),
            schedule_file: self.schedule.as_ref().map(|s| s.file_name.clone()),
            token: self.token(),
            n_rows: self.rows.len(),
            rows: if rows.is_empty() { vec!["0.0".into()] } else { rows },
            tunables: p.tunables.iter().map(|(k, v)| (c_safe(k), element(*v, Real::Double))).collect(),
            n_tunables: p.tunables.len(),
            vcmd_start: element(self.schedule.as_ref().map_or(0.0, |s| s.v_range.0), Real::Double),
            l,
        };
        cfg.render().unwrap_or_else(|e| format!("#error \"wingc: template error: {}\"\n", c_safe(&e.to_string())))
    }

    /// Every file of the source FMU for `version` (no binary): the model description, the
    /// FMI 3 build description, the sources and the standard headers with their licence.
    pub fn files(&self, version: FmiVersion) -> Vec<FmuFile> {
        let file = |path: String, text: String| FmuFile { path, bytes: text.into_bytes() };
        let mut out = vec![file("modelDescription.xml".into(), self.model_description(version))];
        if version == FmiVersion::Fmi3 {
            out.push(file("sources/buildDescription.xml".into(), self.build_description()));
        }
        out.push(file(format!("sources/{}", version.glue_file()), glue(version).to_string()));
        out.push(file("sources/wingc_fmu_core.h".into(), CORE.to_string()));
        out.push(file("sources/wingc_fmu_common.h".into(), COMMON.to_string()));
        out.push(file(format!("sources/{CONFIG_FILE}"), self.config_header()));
        out.push(file(
            format!("sources/{}", plant_file_name(&self.plant.model)),
            plant_header(self.plant, Real::Double, self.wingc_version),
        ));
        if let Some(s) = &self.schedule {
            out.push(file(format!("sources/{}", s.file_name), s.header.clone()));
        }
        for (name, text) in STANDARD_HEADERS {
            out.push(file(format!("sources/{name}"), text.to_string()));
        }
        out
    }

    /// `sources/buildDescription.xml` of FMI 3: one source file, C99, `-lm`.
    fn build_description(&self) -> String {
        build_description(&self.model_identifier())
    }
}

/// What packaging needs of an FMU's specification: its files and its model identifier.
pub trait FmuSources {
    /// Every file of the source FMU for `version` (no binary).
    fn files(&self, version: FmiVersion) -> Vec<FmuFile>;
    /// The model identifier (the binary's file name).
    fn model_identifier(&self) -> String;
}

impl FmuSources for FmuSpec<'_> {
    fn files(&self, version: FmiVersion) -> Vec<FmuFile> {
        FmuSpec::files(self, version)
    }

    fn model_identifier(&self) -> String {
        FmuSpec::model_identifier(self)
    }
}

/// `sources/buildDescription.xml` of FMI 3 for the model `identifier`: one source file,
/// C99, `-lm`.
fn build_description(identifier: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiBuildDescription fmiVersion=\"3.0\">\n  \
         <BuildConfiguration modelIdentifier=\"{}\" description=\"C99; link with the math library (-lm)\">\n    \
         <SourceFileSet language=\"C99\">\n      <SourceFile name=\"{}\"/>\n    </SourceFileSet>\n    \
         <Library name=\"m\"/>\n  </BuildConfiguration>\n</fmiBuildDescription>\n",
        xml(identifier),
        FmiVersion::Fmi3.glue_file()
    )
}

/// A token of 128 bits from the hash `h` of everything the FMU is made of, in the
/// `{8-4-4-4-12}` form importers expect.
fn token_text(mut h: Fnv64) -> String {
    let a = h.finish();
    h.u64(a);
    let b = h.finish();
    let hex = format!("{a:016x}{b:016x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// The glue source of `version` (the same for every model).
pub fn glue(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::Fmi3 => GLUE3,
        FmiVersion::Fmi2 => GLUE2,
    }
}

/// Text escaped for an XML attribute.
pub fn xml(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            c if (c as u32) < 0x20 => s.push(' '),
            c => s.push(c),
        }
    }
    s
}

/// A number as an XML attribute: the shortest text that reads back exactly.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// The `description` attribute of the whole FMU.
fn fmu_description(spec: &FmuSpec) -> String {
    let p = spec.plant;
    let tunables: Vec<String> = p.tunables.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    let drive =
        if spec.schedule.is_some() { "a commanded speed through its speed schedule" } else { "actuator torques" };
    xml(&format!(
        "Reduced plant of model {} (R = {} {} basis of {} coordinates), driven by {drive}; matrices evaluated at {} (model hash {})",
        p.model,
        p.r,
        p.basis,
        p.n_theta_full,
        if tunables.is_empty() { "no tunables".into() } else { tunables.join(", ") },
        p.model_hash
    ))
}

/// A variable as the templates see it (every text escaped).
struct XmlVar {
    name: String,
    vr: u32,
    causality: &'static str,
    variability: &'static str,
    initial: Option<&'static str>,
    start: Option<String>,
    unit: Option<&'static str>,
    description: String,
    derivative: Option<u32>,
}

fn xml_vars(vars: &[Variable]) -> Vec<XmlVar> {
    vars.iter()
        .map(|v| XmlVar {
            name: xml(&v.name),
            vr: v.vr,
            causality: v.causality.attribute(),
            variability: v.variability(),
            initial: v.initial,
            start: v.start.map(num),
            unit: v.unit,
            description: xml(&v.description),
            derivative: v.derivative_of,
        })
        .collect()
}

/// The units every FMU defines (those the variables use).
const UNITS: [(&str, &str); 5] = [
    ("s", "s=\"1\""),
    ("m", "m=\"1\""),
    ("m/s", "m=\"1\" s=\"-1\""),
    ("m/s2", "m=\"1\" s=\"-2\""),
    ("rad", "rad=\"1\""),
];
/// Units of the torques and their rates, defined when the FMU takes torques.
const TORQUE_UNITS: [(&str, &str); 3] =
    [("N.m", "kg=\"1\" m=\"2\" s=\"-2\""), ("rad/s", "rad=\"1\" s=\"-1\""), ("rad/s2", "rad=\"1\" s=\"-2\"")];

fn units() -> Vec<(&'static str, &'static str)> {
    UNITS.iter().chain(TORQUE_UNITS.iter()).copied().collect()
}

/// The attributes of `modelDescription.xml` beside the variables (every text escaped).
struct XmlHead {
    name: String,
    identifier: String,
    token: String,
    description: String,
    version: String,
    stop: String,
    step: String,
    /// Whether the FMU offers Model Exchange (FMI 3 only).
    me: bool,
}

/// `modelDescription.xml` of `version` with the attributes `head` and the variables `vars`.
fn render_model_description(head: XmlHead, vars: &[Variable], version: FmiVersion) -> String {
    let render = match version {
        FmiVersion::Fmi3 => Fmi3Xml::new(head, vars).render(),
        FmiVersion::Fmi2 => Fmi2Xml::new(head, vars).render(),
    };
    render.unwrap_or_else(|e| format!("<!-- wingc: template error: {} -->\n", xml(&e.to_string())))
}

#[derive(Template)]
#[template(path = "fmi3_model_description.xml.txt", escape = "none")]
struct Fmi3Xml {
    name: String,
    identifier: String,
    token: String,
    description: String,
    version: String,
    units: Vec<(&'static str, &'static str)>,
    stop: String,
    step: String,
    vars: Vec<XmlVar>,
    outputs: Vec<u32>,
    derivatives: Vec<u32>,
    initial_unknowns: Vec<u32>,
    me: bool,
}

impl Fmi3Xml {
    fn new(head: XmlHead, vars: &[Variable]) -> Self {
        let pick = |f: &dyn Fn(&Variable) -> bool| vars.iter().filter(|v| f(v)).map(|v| v.vr).collect::<Vec<_>>();
        Fmi3Xml {
            name: head.name,
            identifier: head.identifier,
            token: head.token,
            description: head.description,
            version: head.version,
            units: units(),
            stop: head.stop,
            step: head.step,
            vars: xml_vars(vars),
            outputs: pick(&|v| v.causality == Causality::Output),
            derivatives: pick(&|v| v.kind == VarKind::Derivative),
            initial_unknowns: pick(&|v| v.initial == Some("calculated")),
            me: head.me,
        }
    }
}

#[derive(Template)]
#[template(path = "fmi2_model_description.xml.txt", escape = "none")]
struct Fmi2Xml {
    name: String,
    identifier: String,
    token: String,
    description: String,
    version: String,
    units: Vec<(&'static str, &'static str)>,
    stop: String,
    step: String,
    vars: Vec<XmlVar>,
    /// 1-based indices of the outputs in ModelVariables.
    outputs: Vec<usize>,
    initial_unknowns: Vec<usize>,
    glue: &'static str,
}

impl Fmi2Xml {
    fn new(head: XmlHead, vars: &[Variable]) -> Self {
        let pick = |f: &dyn Fn(&Variable) -> bool| {
            vars.iter().enumerate().filter(|(_, v)| f(v)).map(|(i, _)| i + 1).collect::<Vec<_>>()
        };
        Fmi2Xml {
            name: head.name,
            identifier: head.identifier,
            token: head.token,
            description: head.description,
            version: head.version,
            units: units(),
            stop: head.stop,
            step: head.step,
            vars: xml_vars(vars),
            outputs: pick(&|v| v.causality == Causality::Output),
            initial_unknowns: pick(&|v| v.initial == Some("calculated")),
            glue: FmiVersion::Fmi2.glue_file(),
        }
    }
}

#[derive(Template)]
#[template(path = "fmu_config.h.txt", escape = "none")]
struct ConfigHeader {
    model: String,
    version: String,
    p: String,
    up: String,
    plant_file: String,
    schedule_file: Option<String>,
    token: String,
    n_rows: usize,
    rows: Vec<String>,
    tunables: Vec<(String, String)>,
    n_tunables: usize,
    /// The commanded speed's start value (the schedule's lowest speed; 0 without one), as
    /// modelDescription.xml declares it.
    vcmd_start: String,
    l: variables::Layout,
}

#[cfg(test)]
mod tests;
