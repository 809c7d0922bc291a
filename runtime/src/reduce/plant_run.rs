//! The plant file of a reduced model, and a time simulation of the reduced equations (10) on
//! the reduced coordinates with the plant stepper ([`super::plant`]): what
//! `wingc simulate --modes R --model reduced` runs.

use super::plant::{Plant, PlantError, PlantState};
use super::ReducedModel;
use crate::bilinear::BilinearModel;
use crate::gait::result::model_hash_text;
use crate::modes::ModeClass;
use crate::simulate::{
    default_recorded_masses, validate, Drive, EnergyBalance, ModelKind, SimError, SimOptions, SimResult, TimeSeries,
};
use faer::Mat;
use wing_model::plant::{ReducedPlant, PLANT_FORMAT};

fn row_major(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

impl ReducedModel {
    /// The self-contained plant file of this reduced model of `model`, evaluated with
    /// `tunables` (name and value of each tunable parameter).
    pub fn plant(&self, model: &BilinearModel, tunables: &[(String, f64)]) -> ReducedPlant {
        let m = &self.matrices;
        let class = |c: &Option<ModeClass>| {
            c.map(|c| match c {
                ModeClass::Symmetric => "symmetric".to_string(),
                ModeClass::Antisymmetric => "antisymmetric".to_string(),
            })
        };
        ReducedPlant {
            format: PLANT_FORMAT,
            model: model.parts.name.clone(),
            model_hash: model_hash_text(model.model_hash),
            tunables: tunables.iter().cloned().collect(),
            basis: self.kind.as_ref().map_or_else(|| "given".to_string(), |k| k.family().to_string()),
            classes: self.basis.classes.iter().map(class).collect(),
            frequencies: self.kind.as_ref().map(|k| k.omegas()).unwrap_or_default(),
            n_theta_full: self.n_theta_full,
            r: self.r(),
            n_inputs: m.b.ncols(),
            m_t: model.parts.m_t,
            a_y: model.a_y,
            v_y: model.parts.v_y,
            j0: row_major(&m.j0),
            d: row_major(&m.d),
            k: row_major(&m.k),
            lambda: row_major(&m.lambda),
            q_y: row_major(&m.q_y),
            b: row_major(&m.b),
        }
    }

    /// What a plant run records in the full coordinates: the basis rows of the recorded
    /// masses (`opts.recorded_masses`, else the default few) and of the body angles.
    pub fn plant_lift(&self, model: &BilinearModel, recorded: Option<&[usize]>) -> Result<PlantLift, SimError> {
        let g = &model.parts.geometry;
        let ids = recorded.map_or_else(|| default_recorded_masses(g), <[usize]>::to_vec);
        let n = g.n_masses();
        if let Some(bad) = ids.iter().find(|&&i| i >= n) {
            return Err(SimError::Invalid(format!("recorded mass {bad} out of range (n = {n})")));
        }
        let v = &self.basis.vectors;
        let row = |i: usize| (0..v.ncols()).map(|j| v[(i, j)]).collect::<Vec<f64>>();
        let orientation = (model.n_theta() > n).then(|| [row(n), row(n + 1), row(n + 2)]);
        Ok(PlantLift { mass_rows: ids.iter().map(|&i| row(i)).collect(), mass_ids: ids, orientation })
    }
}

/// Rows of the basis that turn reduced coordinates into recorded full ones.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantLift {
    /// Indices (in theta) of the recorded masses.
    pub mass_ids: Vec<usize>,
    /// The basis row of each recorded mass.
    pub mass_rows: Vec<Vec<f64>>,
    /// The basis rows of yaw, roll, pitch (`None` when rotation is fixed).
    pub orientation: Option<[Vec<f64>; 3]>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn record(series: &mut TimeSeries, lift: &PlantLift, t: f64, s: &PlantState, y: f64) {
    series.t.push(t);
    series.forward_velocity.push(s.v);
    series.velocity.push([0.0, s.v, 0.0]);
    series.position.push([0.0, y, 0.0]);
    series.orientation.push(
        lift.orientation
            .as_ref()
            .map_or([0.0; 3], |o| [dot(&o[0], &s.theta), dot(&o[1], &s.theta), dot(&o[2], &s.theta)]),
    );
    series.mass_z.push(lift.mass_rows.iter().map(|r| dot(r, &s.theta)).collect());
}

/// Simulates the reduced equations (10) on the plant's `R` coordinates with the plant
/// stepper, from rest at `opts.initial_forward_velocity`, the input `drive` taken at each
/// step's midpoint. The result is that of [`crate::simulate::simulate_reduced`] on the full
/// coordinates (series lifted through `lift`); Newton settings of `opts` do not apply (the
/// plant iterates on the speed to its own tolerance).
pub fn simulate_plant(
    plant: &Plant,
    lift: &PlantLift,
    drive: &Drive,
    opts: &SimOptions,
) -> Result<SimResult, SimError> {
    validate(drive, opts, plant.n_inputs(), usize::MAX)?;
    let h = drive.period() / opts.steps_per_period as f64;
    let total = opts.periods * opts.steps_per_period;
    let avg_from = (opts.periods - opts.average_periods) * opts.steps_per_period;
    let mut s = plant.init(opts.initial_forward_velocity);
    let mut series = TimeSeries { mass_ids: lift.mass_ids.clone(), ..Default::default() };
    let mut y = 0.0;
    record(&mut series, lift, 0.0, &s, y);
    let stored_initial = plant.stored_energy(&s);
    let (mut work, mut diss, mut sum_v, mut iters, mut iters_max) = (0.0, 0.0, 0.0, 0, 0);
    for step in 0..total {
        let t_m = (step as f64 + 0.5) * h;
        let m = plant.step(h, &drive.input(t_m), &mut s).map_err(|e| match e {
            PlantError::NotConverged => SimError::NoConvergence {
                model: ModelKind::Reduced,
                t: t_m,
                iterations: super::plant::PLANT_MAX_ITERATIONS,
            },
            PlantError::Singular => SimError::Linear(e.to_string()),
            PlantError::BadInput | PlantError::NotFinite => SimError::Unstable { model: ModelKind::Reduced, t: t_m },
        })?;
        work += h * dot(&m.theta_dot_m, &m.bu);
        diss += h * plant.dissipation(&m);
        y += h * m.v_m;
        if step >= avg_from {
            sum_v += h * m.v_m;
        }
        iters += m.iterations;
        iters_max = iters_max.max(m.iterations);
        if (step + 1) % opts.record_every == 0 || step + 1 == total {
            record(&mut series, lift, (step + 1) as f64 * h, &s, y);
        }
    }
    Ok(SimResult {
        model: ModelKind::Reduced,
        omega: drive.omega,
        amplitude_scale: drive.amplitude_scale,
        periods: opts.periods,
        step: h,
        mean_velocity: sum_v / ((total - avg_from) as f64 * h),
        average_periods: opts.average_periods,
        target_velocity: opts.target_velocity.or(Some(plant.file().v_y)),
        energy: EnergyBalance::new(work, diss, stored_initial, plant.stored_energy(&s)),
        newton_iterations: iters,
        max_newton_per_step: iters_max,
        // the plant assembles and solves a fresh dense matrix at every iteration
        newton_refreshes: iters,
        series,
    })
}
