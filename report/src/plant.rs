//! The reduced plant's files (docs/controllers.md): `plant.json` (the self-contained plant
//! file), its C header `<model>_plant.h`, and with a sample time the discrete-time
//! state-space model (`ss_A.npy`, `ss_B.npy`, `ss_C.npy`, `ss_D.npy`, `state_space.json`,
//! `<model>_ss.h`). Everything is rendered before anything is written.

use crate::error::ReportError;
use crate::output::{json_string, OutputDir};
use crate::simulation::periodic::{forcing_of, periodic_error};
use crate::simulation::{drive_and_options, recorded_masses, Settings};
use serde::Serialize;
use std::collections::BTreeMap;
use std::time::Instant;
use wing_compiler::emit::c::StateSpaceTable;
use wing_compiler::emit::c::{plant_file_name, plant_header, state_space_file_name, state_space_header, OutputGroup};
use wing_compiler::emit::Real;
use wing_model::ReducedPlant;
use wing_runtime::gait::Factored;
use wing_runtime::gait::GaitResult;
use wing_runtime::periodic::{periodic_plant_state, PeriodicOptions, PeriodicState, Start};
use wing_runtime::reduce::state_space::row_major;
use wing_runtime::reduce::{simulate_plant, OutputKind, Plant, ReducedModel, StateSpace};
use wing_runtime::simulate::SimResult;
use wing_runtime::BilinearModel;

/// One output row of the state-space model, as `state_space.json` lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputRow {
    /// The name (`forward_velocity`, `joint_angle_<j>`, `z_<wing>_root` / `_tip`).
    pub name: String,
    /// `forward_velocity` (v - v0), `joint_angle` (actuated joint j), or `deflection` (mass i).
    pub kind: &'static str,
    /// The input index `j` of a joint angle, the theta index `i` of a deflection.
    pub index: Option<usize>,
    /// Unit.
    pub unit: &'static str,
}

/// `state_space.json`.
#[derive(Clone, Debug, Serialize)]
pub struct StateSpaceJson {
    /// Model name.
    pub model: String,
    /// Model hash of the model reduced.
    pub model_hash: String,
    /// Tunable values.
    pub tunables: BTreeMap<String, f64>,
    /// `zoh`: zero-order hold, `A = e^{Ac dt}`, `B = int_0^dt e^{Ac s} ds Bc`.
    pub discretization: &'static str,
    /// Sample time, s.
    pub dt: f64,
    /// Speed linearized at, m/s.
    pub v0: f64,
    /// Reduced coordinates `R`; the state is `(th, th', v - v0)`, `2R + 1` entries.
    pub r: usize,
    /// State length.
    pub nx: usize,
    /// Inputs (the actuator torques, N m).
    pub nu: usize,
    /// Outputs.
    pub ny: usize,
    /// The rows of `C`.
    pub outputs: Vec<OutputRow>,
}

/// The rendered plant files.
#[derive(Clone, Debug)]
pub struct PlantFiles {
    files: Vec<(String, Vec<u8>)>,
    arrays: Vec<(String, Vec<usize>, Vec<f64>)>,
}

fn rows(ss: &StateSpace, bil: &BilinearModel) -> Vec<OutputRow> {
    let masses: Vec<usize> =
        ss.outputs.iter().filter_map(|o| if let OutputKind::Deflection(i) = o { Some(*i) } else { None }).collect();
    let names = recorded_masses(&bil.parts.geometry, &masses);
    let mut next = names.into_iter();
    ss.outputs
        .iter()
        .map(|o| match *o {
            OutputKind::ForwardVelocity => {
                OutputRow { name: "forward_velocity".into(), kind: "forward_velocity", index: None, unit: "m/s" }
            }
            OutputKind::JointAngle(j) => {
                OutputRow { name: format!("joint_angle_{j}"), kind: "joint_angle", index: Some(j), unit: "rad" }
            }
            OutputKind::Deflection(i) => OutputRow {
                name: next.next().map_or_else(|| format!("z_{i}"), |m| m.column),
                kind: "deflection",
                index: Some(i),
                unit: "m",
            },
        })
        .collect()
}

fn groups(rows: &[OutputRow]) -> Vec<OutputGroup> {
    let mut out: Vec<OutputGroup> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        match out.last_mut() {
            Some(g) if g.name == r.kind.to_uppercase() => g.count += 1,
            _ => {
                let doc = match r.kind {
                    "forward_velocity" => "forward velocity minus v0, m/s",
                    "joint_angle" => "angles of the actuated joints in input order, rad",
                    _ => "body-frame z of each wing's root and tip mass of the middle row, m",
                };
                out.push(OutputGroup { name: r.kind.to_uppercase(), first: i, count: 1, doc: doc.into() });
            }
        }
    }
    out
}

/// Renders the plant files (and the state-space files when `ss` is given) in precision `real`.
pub fn plant_files(
    plant: &ReducedPlant,
    bil: &BilinearModel,
    real: Real,
    ss: Option<&StateSpace>,
) -> Result<PlantFiles, ReportError> {
    let version = env!("CARGO_PKG_VERSION");
    let mut files = vec![
        ("plant.json".to_string(), json_string(plant)?.into_bytes()),
        (plant_file_name(&plant.model), plant_header(plant, real, version).into_bytes()),
    ];
    let mut arrays = Vec::new();
    if let Some(ss) = ss {
        let rows = rows(ss, bil);
        let json = StateSpaceJson {
            model: plant.model.clone(),
            model_hash: plant.model_hash.clone(),
            tunables: plant.tunables.clone(),
            discretization: "zoh",
            dt: ss.dt,
            v0: ss.v0,
            r: ss.r,
            nx: ss.a.nrows(),
            nu: ss.b.ncols(),
            ny: ss.c.nrows(),
            outputs: rows.clone(),
        };
        let table = StateSpaceTable {
            model: &plant.model,
            description: format!("R = {} {} basis, dt = {} s, v0 = {} m/s", plant.r, plant.basis, ss.dt, ss.v0),
            model_hash: plant.hash().unwrap_or_default(),
            r: ss.r,
            nu: ss.b.ncols(),
            dt: ss.dt,
            v0: ss.v0,
            a: row_major(&ss.a),
            b: row_major(&ss.b),
            c: row_major(&ss.c),
            groups: groups(&rows),
            wingc_version: version,
            real,
        };
        files.push(("state_space.json".into(), json_string(&json)?.into_bytes()));
        files.push((state_space_file_name(&plant.model), state_space_header(&table).into_bytes()));
        for (name, m) in [("A", &ss.a), ("B", &ss.b), ("C", &ss.c), ("D", &ss.d)] {
            arrays.push((format!("ss_{name}.npy"), vec![m.nrows(), m.ncols()], row_major(m)));
        }
    }
    Ok(PlantFiles { files, arrays })
}

impl PlantFiles {
    /// Writes every file into `out`.
    pub fn write(&self, out: &mut OutputDir) -> Result<(), ReportError> {
        for (name, bytes) in &self.files {
            out.write_bytes(name, bytes)?;
        }
        for (name, shape, data) in &self.arrays {
            out.write_npy(name, shape, data)?;
        }
        Ok(())
    }
}

/// Simulates the reduced equations (10) on the reduced coordinates of `red` with the plant
/// stepper, driven by `gait` with the settings of `wingc simulate` (the same drive and
/// initial speed as [`crate::simulation::run_one`]).
pub fn run_plant(
    red: &ReducedModel,
    bil: &BilinearModel,
    params: &[(String, f64)],
    gait: &GaitResult,
    s: &Settings,
) -> Result<SimResult, ReportError> {
    s.validate()?;
    let failed = |e: String| ReportError::Failed(e);
    let plant = Plant::new(red.plant(bil, params)).map_err(failed)?;
    let lift = red.plant_lift(bil, None).map_err(|e| failed(e.to_string()))?;
    let (drive, opts) = drive_and_options(gait, s);
    simulate_plant(&plant, &lift, &drive, &opts).map_err(|e| failed(e.to_string()))
}

/// The periodic steady state of the reduced equations (10) on the reduced coordinates of
/// `red` driven by `gait` at the scale, step count and rule of `s` (the plant's period map,
/// `wing_runtime::periodic::periodic_plant_state`), started from the reduced model's linear
/// response to the gait's input; yaw and roll (their basis rows) are held at `t = 0` as on
/// the full coordinates. Returns it with its wall time.
pub fn run_periodic_plant(
    red: &ReducedModel,
    bil: &BilinearModel,
    params: &[(String, f64)],
    gait: &GaitResult,
    s: &Settings,
) -> Result<(PeriodicState, f64), ReportError> {
    s.validate_periodic()?;
    let failed = |e: String| ReportError::Failed(e);
    let forcing = forcing_of(gait, s);
    let lift = red.plant_lift(bil, Some(&[])).map_err(|e| failed(e.to_string()))?;
    // yaw and roll: nearly neutral in (10); pitch is not held there
    let held: Vec<Vec<f64>> = lift.orientation.map(|[yaw, roll, _]| vec![yaw, roll]).unwrap_or_default();
    let z = gait.z();
    let th_r = Factored::new(&red.system, gait.omega).map_err(|e| failed(e.to_string()))?.response(&red.system, &z);
    let opts = PeriodicOptions { steps_per_period: s.steps_per_period, scheme: s.scheme, ..PeriodicOptions::default() };
    let t0 = Instant::now();
    let plant = red.plant(bil, params);
    let p = periodic_plant_state(&plant, &held, &forcing, &Start::Shape(th_r), &opts).map_err(periodic_error)?;
    Ok((p, t0.elapsed().as_secs_f64()))
}
