//! Solving a schedule: the Theorem-1 gait at each grid speed (the system's `v_y` replaced by
//! the speed, [`GaitSystem::set_speed`]), phase alignment along the grid, and the error of
//! the interpolation at the midpoints against the gait solved there.

use super::tables::ScheduleTables;
use super::{FrequencyMode, MidpointError, Schedule, ScheduleError, SchedulePoint, INTERPOLATION};
use crate::gait::result::Harmonic;
use crate::gait::{
    joint_phasors, optimal_gait, optimal_search, steady_speed, BranchChoice, Cost, Factored, GaitError, GaitResult,
    GaitSystem, Method, SearchOptions,
};
use crate::reduce::{lift_gait, ReducedModel};
use faer::c64;

/// What to schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScheduleOptions {
    /// Lowest grid speed, m/s.
    pub lo: f64,
    /// Highest grid speed, m/s.
    pub hi: f64,
    /// Number of grid speeds (at least 2), evenly spaced.
    pub n: usize,
    /// Fixed or searched frequency.
    pub frequency: FrequencyMode,
    /// The inputs optimized over.
    pub choice: BranchChoice,
}

/// Largest relative difference of a solved gait's averaged speed (10) from its design speed
/// (Theorem 1 meets it to rounding; more means the solve itself failed).
pub const SPEED_CHECK_TOL: f64 = 1e-6;

/// The fewest grid speeds (an interpolation needs two).
pub const MIN_GRID: usize = 2;
/// The most grid speeds: each is a Theorem-1 solve (a search, with a frequency range), and
/// the table is held in memory and in the controller's flash.
pub const MAX_GRID: usize = 10_000;
/// The fewest grid points of a frequency search (a local minimum needs two neighbours).
pub const MIN_SEARCH_GRID: usize = 3;
/// The most grid points of a frequency search (as `wingc gait optimal --grid`).
pub const MAX_SEARCH_GRID: usize = 1_000_000;

impl ScheduleOptions {
    /// Checks the options before anything is solved.
    pub fn validate(&self) -> Result<(), ScheduleError> {
        let bad = |why: String| Err(ScheduleError::InvalidArgument(why));
        if !(self.lo > 0.0 && self.hi > self.lo && self.hi.is_finite()) {
            return bad(format!("the speed range must satisfy 0 < LO < HI, got {}..{}", self.lo, self.hi));
        }
        if !(MIN_GRID..=MAX_GRID).contains(&self.n) {
            return bad(format!("a schedule needs {MIN_GRID} to {MAX_GRID} grid speeds, got {}", self.n));
        }
        match self.frequency {
            FrequencyMode::Fixed(w) if !(w.is_finite() && w > 0.0) => {
                bad(format!("the frequency must be positive and finite, got {w} rad/s"))
            }
            FrequencyMode::Search { lo, hi, .. } if !(lo > 0.0 && hi > lo && hi.is_finite()) => {
                bad(format!("the frequency range must satisfy 0 < LO < HI, got {lo}..{hi} rad/s"))
            }
            FrequencyMode::Search { grid, .. } if !(MIN_SEARCH_GRID..=MAX_SEARCH_GRID).contains(&grid) => {
                bad(format!("a frequency search needs {MIN_SEARCH_GRID} to {MAX_SEARCH_GRID} grid points, got {grid}"))
            }
            _ => Ok(()),
        }
    }

    /// The evenly spaced grid speeds.
    pub fn speeds(&self) -> Vec<f64> {
        let steps = (self.n - 1) as f64;
        (0..self.n)
            .map(|k| if k + 1 == self.n { self.hi } else { self.lo + (self.hi - self.lo) * k as f64 / steps })
            .collect()
    }
}

/// The models the gaits are solved on: the full one (always: the joint shapes and the speed
/// checks are over its lattice) and, with `--modes`, a reduced one.
struct Plant {
    full: GaitSystem,
    reduced: Option<ReducedModel>,
}

impl Plant {
    /// The optimal gait at speed `v` over the full lattice; an infeasible speed is an error.
    fn gait_at(&mut self, v: f64, opts: &ScheduleOptions) -> Result<GaitResult, ScheduleError> {
        self.full.set_speed(v)?;
        let result = match &mut self.reduced {
            None => solve(&self.full, opts, v)?,
            Some(red) => {
                red.system.set_speed(v)?;
                let r = solve(&red.system, opts, v)?;
                lift_gait(&self.full, red, &r)?.result
            }
        };
        if result.gamma.is_none() || result.inputs.is_empty() {
            let where_ = match opts.frequency {
                FrequencyMode::Fixed(w) => format!("at w = {w} rad/s"),
                FrequencyMode::Search { lo, hi, .. } => format!("at any frequency of [{lo}, {hi}] rad/s"),
            };
            return Err(ScheduleError::Infeasible {
                speed: v,
                why: format!("no gait of {} reaches it {where_} (lambda_max(Y, X) <= 0)", self.full.name),
            });
        }
        // the solver's own check (on the model it solved): a gait that does not swim at v comes
        // from a numerically singular A(w) (e.g. w near 0, where K + v Lambda is singular)
        let off = |speed: f64| {
            let e = (speed / v - 1.0).abs();
            e.is_nan() || e > SPEED_CHECK_TOL
        };
        if let Some(c) = result.checks.as_ref().filter(|c| off(c.speed)) {
            return Err(ScheduleError::Infeasible {
                speed: v,
                why: format!(
                    "the gait solved at w = {} rad/s swims at {:.6e} m/s in the averaged equation (10), not at {v} m/s: \
                     A(w) is numerically singular there (choose another frequency)",
                    result.omega, c.speed
                ),
            });
        }
        Ok(result)
    }

    /// Averaged speed (10) of the full model (at its current design speed) under `z` at `w`.
    fn speed_under(&self, w: f64, z: &[c64]) -> Result<f64, ScheduleError> {
        let th = Factored::new(&self.full, w)?.response(&self.full, z);
        Ok(steady_speed(&self.full, w, &th))
    }
}

/// Theorem 1 on `sys` (already at speed `v`) at the options' frequency or over its range.
fn solve(sys: &GaitSystem, opts: &ScheduleOptions, v: f64) -> Result<GaitResult, ScheduleError> {
    let r = match opts.frequency {
        FrequencyMode::Fixed(w) => optimal_gait(sys, w, &Cost::effort(), opts.choice, Method::Auto),
        FrequencyMode::Search { lo, hi, grid } => {
            let mut search = SearchOptions::new(sys, lo, hi);
            search.grid = grid;
            search.branches = opts.choice.branches(sys)?;
            optimal_search(sys, &search, None)
        }
    };
    r.map_err(|e| match e {
        GaitError::SingularDynamics(w) => {
            ScheduleError::Infeasible { speed: v, why: format!("A(w) is singular at w = {w} rad/s") }
        }
        e => ScheduleError::Gait(e),
    })
}

/// Solves the schedule of `opts` on `full` (or on `reduced`, a reduction of it). The systems
/// are taken by value: their design speed is changed in place, nothing is copied.
pub fn solve_schedule(
    full: GaitSystem,
    reduced: Option<ReducedModel>,
    opts: &ScheduleOptions,
) -> Result<Schedule, ScheduleError> {
    opts.validate()?;
    let joints = full.geometry.actuated_joints();
    let reduction = reduced.as_ref().map(ReducedModel::reduction);
    let mut plant = Plant { full, reduced };
    let mut points: Vec<SchedulePoint> = Vec::with_capacity(opts.n);
    let mut previous: Option<Vec<c64>> = None;
    let mut warnings = Vec::new();
    for v in opts.speeds() {
        let g = plant.gait_at(v, opts)?;
        let th = g.theta.theta();
        let mut z = g.z();
        let mut a = joint_phasors(&plant.full.geometry, &th, &joints);
        if let Some(prev) = &previous {
            // turn the gait so that <z_prev, z> is real and positive
            let c: c64 = prev.iter().zip(&z).map(|(p, x)| p.conj() * x).sum();
            if c.norm() > 0.0 {
                let r = (c / c.norm()).conj();
                z.iter_mut().for_each(|x| *x *= r);
                a.iter_mut().for_each(|x| *x *= r);
            }
        }
        let speed_check = plant.speed_under(g.omega, &z)?;
        // a common phase does not change any peak: the limits of the solved gait hold for z
        let limits = crate::gait::limit_report(&g, &plant.full);
        if let Some(last) = points.last().filter(|p| p.branch != g.branch) {
            warnings.push(format!(
                "the optimal inputs change from {} at {} m/s to {} at {v} m/s: the gaits between are mixtures",
                last.branch, last.speed, g.branch
            ));
        }
        for w in g.validity.iter().flat_map(|x| x.warnings.iter()) {
            warnings.push(format!("at {v} m/s: {w}"));
        }
        points.push(SchedulePoint {
            speed: v,
            omega: g.omega,
            gamma: g.gamma.unwrap_or(f64::NAN),
            branch: g.branch,
            z: z.iter().map(|&x| Harmonic::of(x)).collect(),
            joints: a.iter().map(|&x| Harmonic::of(x)).collect(),
            speed_check,
            validity: g.validity.clone(),
            limits,
        });
        previous = Some(z);
    }
    let mut schedule = Schedule {
        model: plant.full.name.clone(),
        frequency: opts.frequency,
        interpolation: INTERPOLATION.to_string(),
        joints,
        points,
        midpoints: Vec::new(),
        reduction,
        warnings,
    };
    schedule.midpoints = midpoint_errors(&mut plant, &schedule, opts)?;
    Ok(schedule)
}

/// The interpolated gait against the gait solved at each midpoint of the grid.
fn midpoint_errors(
    plant: &mut Plant,
    schedule: &Schedule,
    opts: &ScheduleOptions,
) -> Result<Vec<MidpointError>, ScheduleError> {
    let tables = ScheduleTables::new(schedule);
    let speeds = schedule.speeds();
    let mut out = Vec::with_capacity(speeds.len().saturating_sub(1));
    for pair in speeds.windows(2) {
        let v = 0.5 * (pair[0] + pair[1]);
        let solved = plant.gait_at(v, opts)?;
        let (w, z, _, _) = tables.phasors_at(v);
        let effort_solved = solved.gamma.unwrap_or(f64::NAN);
        let effort_interpolated = 0.5 * z.iter().map(|x| x.norm_sqr()).sum::<f64>();
        let speed_interpolated = plant.speed_under(w, &z)?;
        let speed_solved = plant.speed_under(solved.omega, &solved.z())?;
        out.push(MidpointError {
            speed: v,
            omega_solved: solved.omega,
            omega_interpolated: w,
            effort_solved,
            effort_interpolated,
            effort_error: effort_interpolated / effort_solved - 1.0,
            speed_interpolated,
            speed_error: speed_interpolated / v - 1.0,
            speed_solved,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schedule::ScheduleStatus;

    fn system() -> GaitSystem {
        GaitSystem::new(&wing_models::bilinear("high_aspect_single").expect("a paper model")).expect("system")
    }

    fn options(n: usize) -> ScheduleOptions {
        ScheduleOptions { lo: 0.05, hi: 0.15, n, frequency: FrequencyMode::Fixed(20.0), choice: BranchChoice::Both }
    }

    #[test]
    fn a_grid_gait_equals_the_gait_solved_at_that_speed() {
        let sys = system();
        let s = solve_schedule(sys.clone(), None, &options(3)).expect("schedule");
        let at = sys.with_speed(0.10).expect("speed");
        let g = optimal_gait(&at, 20.0, &Cost::effort(), BranchChoice::Both, Method::Auto).expect("gait");
        let p = &s.points[1];
        assert!((p.speed - 0.10).abs() < 1e-15);
        assert!((p.gamma / g.gamma.expect("feasible") - 1.0).abs() < 1e-12);
        assert!((p.speed_check / 0.10 - 1.0).abs() < 1e-9, "{}", p.speed_check);
        // aligned phases: <z_k, z_k+1> real and positive
        for w in s.points.windows(2) {
            let c: c64 = w[0].z.iter().zip(&w[1].z).map(|(a, b)| a.complex().conj() * b.complex()).sum();
            assert!(c.re > 0.0 && c.im.abs() < 1e-12 * c.norm(), "{c}");
        }
        // the tables reproduce the grid gaits at the grid speeds
        let t = ScheduleTables::new(&s);
        let (w, z, _, status) = t.phasors_at(0.10);
        assert_eq!((w, status), (20.0, ScheduleStatus::InRange));
        for (a, b) in z.iter().zip(&p.z) {
            assert!((a - b.complex()).norm() <= 1e-14 * b.amplitude.max(1e-300));
        }
    }

    #[test]
    fn the_phase_advances_continuously_and_speeds_outside_are_clamped() {
        let s = solve_schedule(system(), None, &options(2)).expect("schedule");
        let t = ScheduleTables::new(&s);
        let (nu, nj) = (t.n_inputs(), t.n_joints());
        let (mut u, mut a) = (vec![0.0; nu], vec![0.0; nj]);
        let mut phase = 6.0;
        assert_eq!(t.eval(1.0, 0.1, &mut phase, &mut u, &mut a), Ok(ScheduleStatus::Above));
        assert!((phase - (6.0 + 2.0 - std::f64::consts::TAU)).abs() < 1e-12);
        assert_eq!(t.eval(f64::NAN, 0.0, &mut phase, &mut u, &mut a), Ok(ScheduleStatus::Below));
        assert!(t.eval(0.1, 0.0, &mut phase, &mut u[1..], &mut a).is_err());
        // a speed step changes the amplitude, not the phase
        let before = phase;
        t.eval(0.06, 0.0, &mut phase, &mut u, &mut a).expect("sizes");
        assert_eq!(phase, before);
    }

    #[test]
    fn bad_options_are_refused() {
        let sys = system();
        for o in [
            ScheduleOptions { lo: 0.2, hi: 0.1, ..options(4) },
            ScheduleOptions { lo: 0.1, hi: 0.1, ..options(4) },
            options(1),
            ScheduleOptions { frequency: FrequencyMode::Fixed(0.0), ..options(4) },
        ] {
            let r = solve_schedule(sys.clone(), None, &o);
            assert!(matches!(r, Err(ScheduleError::InvalidArgument(_))), "{o:?}: {r:?}");
        }
    }
}
