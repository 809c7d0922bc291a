//! The reduced plant file (`plant.json`): a reduced-order model (10) on `R` basis vectors,
//! self-contained, so that code can be emitted from it without the eigen-solvers that built
//! it (`wingc reduce --out DIR` writes it; `wing_compiler::build::Config::reduced_plant` and
//! `wingc compile --plant` read it).
//!
//! The reduced equations (docs/model.md#the-reduced-model) over `th` (`R` coordinates) and
//! the forward speed `v`:
//! `J0 th'' + D th' + (K + v Lambda) th = B u`,
//! `m_t v' + (a_y + th^T Q_y th) v + th^T Lambda^T th' = 0`.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Version of the layout of `plant.json` (bumped when a field changes meaning).
pub const PLANT_FORMAT: u32 = 1;

/// A reduced plant: the projected matrices (row-major), the speed equation's scalars, and
/// where they came from (model hash and tunable values, the basis).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReducedPlant {
    /// [`PLANT_FORMAT`] of the writer.
    pub format: u32,
    /// The model's name.
    pub model: String,
    /// The model hash (`0x` and 16 hex digits) of the model reduced: the C header's
    /// `<MODEL>_MODEL_HASH`.
    pub model_hash: String,
    /// The tunable parameter values the matrices were evaluated with.
    pub tunables: BTreeMap<String, f64>,
    /// The basis kind (`modal`, `static`, `krylov`, `gait`, or `given`).
    pub basis: String,
    /// Mirror class of each basis vector (`symmetric` / `antisymmetric`; `null` without mirror symmetry).
    pub classes: Vec<Option<String>>,
    /// Enrichment frequencies of the basis, rad/s.
    pub frequencies: Vec<f64>,
    /// Number of coordinates of the full model.
    pub n_theta_full: usize,
    /// Number of reduced coordinates `R`.
    pub r: usize,
    /// Number of actuators `l` (the full model's inputs: they are not reduced).
    pub n_inputs: usize,
    /// Total mass `m_t`, kg.
    pub m_t: f64,
    /// Forward drag coefficient `a_y`, N s/m.
    pub a_y: f64,
    /// Design speed `v_y`, m/s.
    pub v_y: f64,
    /// `V^T J0 V` (`R x R`, row-major; the identity up to rounding).
    pub j0: Vec<f64>,
    /// `V^T D V`.
    pub d: Vec<f64>,
    /// `V^T K V`.
    pub k: Vec<f64>,
    /// `V^T Lambda V`.
    pub lambda: Vec<f64>,
    /// `V^T Q_y V`.
    pub q_y: Vec<f64>,
    /// `V^T B` (`R x l`, row-major).
    pub b: Vec<f64>,
}

impl ReducedPlant {
    /// The model hash as a number (`None` when the text is not `0x` and hex digits).
    pub fn hash(&self) -> Option<u64> {
        u64::from_str_radix(self.model_hash.strip_prefix("0x")?, 16).ok()
    }

    /// Checks the sizes, the format version and that every number is finite (and `m_t > 0`).
    pub fn check(&self) -> Result<(), String> {
        if self.format != PLANT_FORMAT {
            return Err(format!("plant format {} (this wingc reads format {PLANT_FORMAT})", self.format));
        }
        if self.r == 0 || self.n_inputs == 0 {
            return Err(format!("a plant needs R >= 1 and l >= 1, got R = {} and l = {}", self.r, self.n_inputs));
        }
        if self.hash().is_none() {
            return Err(format!("model_hash `{}` is not 0x and 16 hex digits", self.model_hash));
        }
        let rr = self.r * self.r;
        let sizes = [
            ("j0", &self.j0, rr),
            ("d", &self.d, rr),
            ("k", &self.k, rr),
            ("lambda", &self.lambda, rr),
            ("q_y", &self.q_y, rr),
            ("b", &self.b, self.r * self.n_inputs),
        ];
        for (name, v, want) in sizes {
            if v.len() != want {
                return Err(format!("{name} has {} entries, R = {} needs {want}", v.len(), self.r));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(format!("{name}[{i}] is not finite"));
            }
        }
        if self.classes.len() != self.r {
            return Err(format!("{} classes for R = {}", self.classes.len(), self.r));
        }
        if !(self.m_t.is_finite() && self.m_t > 0.0 && self.a_y.is_finite() && self.v_y.is_finite()) {
            return Err("m_t must be positive and a_y, v_y finite".into());
        }
        Ok(())
    }
}
