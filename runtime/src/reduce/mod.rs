//! Reduced-order (projection) models: the bilinear model (7) on `R` basis vectors.
//!
//! For a basis `V` (`n_theta x R`, `V^T J0 V = I`) every matrix `M` of the model becomes
//! `V^T M V`, `B` becomes `V^T B` and every vector `g` becomes `V^T g`; the shapes lift back
//! as `th ~ V th_R` (docs/reduction.md, docs/model.md#beyond-the-paper).
//!
//! The result is a [`ReducedModel`]: the basis, the projected matrices, and a
//! [`GaitSystem`] over the `R` reduced coordinates that every gait solver accepts
//! (`solve_at`, `optimal_gait`, `search_curve`, ...). It is not a [`BilinearModel`]: that type
//! carries the lattice geometry, whose coordinates the reduced ones are not (docs/reduction.md
//! explains the choice).

pub mod accuracy;
pub mod basic;
pub mod basis;
pub mod lift;
pub mod plant;
pub mod plant_run;
pub mod state_space;

pub use accuracy::{accuracy_at, AccuracyPoint};
pub use basic::reduced_basic_gait;
pub use basis::{build_basis, Basis, BasisFamily, BasisKind};
pub use lift::{lift_gait, LiftedGait, Reduction};
pub use plant::{Plant, PlantError, PlantState};
pub use plant_run::{simulate_plant, PlantLift};
pub use state_space::{state_space, OutputKind, StateSpace};

use crate::bilinear::{BilinearModel, BilinearParts};
use crate::gait::system::{curvature_matrix, dense_basis, DenseMatrices, SparseBasis, SymmetryBases, ThrustForm};
use crate::gait::{GaitError, GaitSystem, Symmetry, Theorem1Point};
use crate::geometry::Geometry;
use crate::modes::ModeClass;
use crate::sparse::{ComMatrix, ComRows, Csc};
use faer::{c64, Mat};

/// Why a reduced model cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ReduceError {
    /// `R` is 0 or larger than the number of coordinates.
    BadSize {
        /// The number of basis vectors asked for.
        r: usize,
        /// The number of coordinates of the full model.
        n_theta: usize,
    },
    /// The basis matrix does not fit the model (shape, or not J0-orthonormal).
    BadBasis(String),
    /// Other bad arguments.
    Invalid(String),
    /// A modal or gait computation on the full model failed.
    Gait(GaitError),
}

impl std::fmt::Display for ReduceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReduceError::BadSize { r, n_theta } => {
                write!(f, "the number of modes must be between 1 and the number of coordinates {n_theta}, got {r}")
            }
            ReduceError::BadBasis(why) => write!(f, "bad projection basis: {why}"),
            ReduceError::Invalid(why) => write!(f, "{why}"),
            ReduceError::Gait(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReduceError {}

impl From<GaitError> for ReduceError {
    fn from(e: GaitError) -> Self {
        ReduceError::Gait(e)
    }
}

/// Largest `|V^T J0 V - I|` accepted for a basis given from outside.
const ORTHONORMALITY_TOL: f64 = 1e-8;

/// The projected matrices, dense, over the reduced coordinates.
#[derive(Clone, Debug)]
pub struct ReducedMatrices {
    /// `V^T J0 V` (the identity up to rounding).
    pub j0: Mat<f64>,
    /// `V^T K V`.
    pub k: Mat<f64>,
    /// `V^T D V`.
    pub d: Mat<f64>,
    /// `V^T Lambda V`.
    pub lambda: Mat<f64>,
    /// `V^T Q_y V` (of the symmetrized `Q_y`).
    pub q_y: Mat<f64>,
    /// `V^T B`, `R x l`.
    pub b: Mat<f64>,
    /// `V_z^T Y_c V_z` (`V_z`: the mass rows of `V`), the curvature form of the cost.
    pub y_c: Mat<f64>,
    /// `V^T g` (gradient of `R_yy`).
    pub g: Vec<f64>,
    /// `V^T L(0) e_y`.
    pub l0_ey: Vec<f64>,
}

/// A named dense array (row-major, C order) for writers such as NPY.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedArray {
    /// The array's name (a file stem: `k`, `basis`, ...).
    pub name: &'static str,
    /// Its shape: `[rows, columns]` or `[length]`.
    pub shape: Vec<usize>,
    /// The values in row-major order.
    pub data: Vec<f64>,
}

impl NamedArray {
    fn matrix(name: &'static str, m: &Mat<f64>) -> Self {
        NamedArray { name, shape: vec![m.nrows(), m.ncols()], data: to_vec(m) }
    }

    fn vector(name: &'static str, v: &[f64]) -> Self {
        NamedArray { name, shape: vec![v.len()], data: v.to_vec() }
    }
}

impl ReducedMatrices {
    /// Every projected matrix and vector, named as its field (`j0`, `k`, `d`, `lambda`, `q_y`,
    /// `b`, `y_c`, `g`, `l0_ey`).
    pub fn arrays(&self) -> Vec<NamedArray> {
        vec![
            NamedArray::matrix("j0", &self.j0),
            NamedArray::matrix("k", &self.k),
            NamedArray::matrix("d", &self.d),
            NamedArray::matrix("lambda", &self.lambda),
            NamedArray::matrix("q_y", &self.q_y),
            NamedArray::matrix("b", &self.b),
            NamedArray::matrix("y_c", &self.y_c),
            NamedArray::vector("g", &self.g),
            NamedArray::vector("l0_ey", &self.l0_ey),
        ]
    }
}

impl Basis {
    /// The basis `V` as an `n_theta x R` array named `basis`.
    pub fn array(&self) -> NamedArray {
        NamedArray::matrix("basis", &self.vectors)
    }
}

/// A bilinear model projected on a basis, ready for the gait solvers.
#[derive(Clone, Debug)]
pub struct ReducedModel {
    /// The basis `V` and the mirror class of each column.
    pub basis: Basis,
    /// The projected matrices.
    pub matrices: ReducedMatrices,
    /// The gait system over the reduced coordinates (`n_theta = n_masses = R`; its geometry
    /// keeps the body and the joints, for the input report, but no masses).
    pub system: GaitSystem,
    /// Number of coordinates of the full model.
    pub n_theta_full: usize,
    /// How the basis was built (`None`: a basis given to [`ReducedModel::from_basis`]).
    pub kind: Option<BasisKind>,
}

impl ReducedModel {
    /// Projects `model` (with its gait system `sys`) on a basis of `kind` with `r` vectors.
    pub fn new(model: &BilinearModel, sys: &GaitSystem, r: usize, kind: &BasisKind) -> Result<Self, ReduceError> {
        let basis = build_basis(model, sys, r, kind)?;
        let reduced = Self::from_basis(model, sys, basis)?;
        Ok(ReducedModel { kind: Some(kind.clone()), ..reduced })
    }

    /// Projects `model` on a given basis (checked: right size, J0-orthonormal, classes
    /// matching the model's symmetry).
    pub fn from_basis(model: &BilinearModel, sys: &GaitSystem, basis: Basis) -> Result<Self, ReduceError> {
        let n = model.n_theta();
        let r = basis.len();
        if r == 0 || r > n {
            return Err(ReduceError::BadSize { r, n_theta: n });
        }
        if basis.vectors.nrows() != n || basis.classes.len() != r {
            return Err(ReduceError::BadBasis(format!(
                "{} x {} with {} classes for a model with {n} coordinates",
                basis.vectors.nrows(),
                basis.vectors.ncols(),
                basis.classes.len()
            )));
        }
        let v = &basis.vectors;
        let project = |m: &Mat<f64>| v.transpose() * m * v;
        let dm = sys.dense("model reduction")?;
        let j0 = project(&dm.j0);
        let defect = (0..r)
            .flat_map(|i| (0..r).map(move |j| (i, j)))
            .map(|(i, j)| (j0[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs())
            .fold(0.0, f64::max);
        if defect.is_nan() || defect > ORTHONORMALITY_TOL {
            return Err(ReduceError::BadBasis(format!("V^T J0 V differs from the identity by {defect:e}")));
        }
        if let Some(sym) = &sys.symmetry {
            check_classes(sym, &basis)?;
        }
        let nm = model.n_masses();
        let vz = Mat::from_fn(nm, r, |i, j| v[(i, j)]);
        let matvec = |x: &[f64]| -> Vec<f64> { (0..r).map(|j| (0..n).map(|i| v[(i, j)] * x[i]).sum()).collect() };
        let matrices = ReducedMatrices {
            j0,
            k: project(&dm.k),
            d: project(&dm.d),
            lambda: project(&dm.lambda),
            q_y: project(&dm.q_y),
            b: v.transpose() * &dm.b,
            y_c: vz.transpose() * curvature_matrix(&model.parts.geometry) * &vz,
            g: matvec(&model.g),
            l0_ey: matvec(&model.l0_ey),
        };
        let system = reduced_system(model, sys, &basis, &matrices);
        Ok(ReducedModel { basis, matrices, system, n_theta_full: n, kind: None })
    }

    /// Number of reduced coordinates `R`.
    pub fn r(&self) -> usize {
        self.basis.len()
    }

    /// `th = V th_R`: a reduced shape over the full coordinates.
    pub fn lift(&self, th_r: &[c64]) -> Vec<c64> {
        let v = &self.basis.vectors;
        (0..v.nrows()).map(|i| th_r.iter().enumerate().map(|(j, x)| x * v[(i, j)]).sum()).collect()
    }

    /// A Theorem-1 point of the reduced system with its shape lifted to the full coordinates.
    pub fn lift_point(&self, point: &Theorem1Point) -> Theorem1Point {
        let theta = if point.theta.is_empty() { Vec::new() } else { self.lift(&point.theta) };
        Theorem1Point { theta, ..point.clone() }
    }
}

/// Largest relative component of a basis vector outside its mirror class.
const CLASS_TOL: f64 = 1e-10;

/// Every column of `basis` lies in the class it is labelled with.
fn check_classes(sym: &Symmetry, basis: &Basis) -> Result<(), ReduceError> {
    let v = &basis.vectors;
    let bases = sym.bases("model reduction")?;
    for (j, class) in basis.classes.iter().enumerate() {
        let other = match class {
            Some(ModeClass::Symmetric) => &bases.theta_anti,
            Some(ModeClass::Antisymmetric) => &bases.theta_sym,
            None => {
                return Err(ReduceError::BadBasis("a mirror-symmetric model needs a class for every vector".into()))
            }
        };
        let col = v.col(j);
        let norm = col.norm_l2();
        let outside = (other.transpose() * col).norm_l2();
        if outside.is_nan() || outside > CLASS_TOL * norm {
            return Err(ReduceError::BadBasis(format!(
                "vector {j} is labelled {class:?} but {outside:e} of its norm {norm:e} is in the other class"
            )));
        }
    }
    Ok(())
}

/// The geometry the reduced system reports with: the body and the joints (the inputs are
/// the full model's), no wings or masses (the reduced coordinates are not lattice points).
fn reduced_geometry(g: &Geometry) -> Geometry {
    Geometry {
        wings: Vec::new(),
        masses: Vec::new(),
        joints: g.joints.clone(),
        body: g.body.clone(),
        rotation_free: false,
        free_axes: g.free_axes,
    }
}

/// The mirror symmetry in reduced coordinates: the inputs as in the full model, the
/// coordinates split by the class of their basis vector.
fn reduced_symmetry(full: &Symmetry, classes: &[Option<ModeClass>]) -> Symmetry {
    let select = |want: ModeClass| -> SparseBasis {
        (0..classes.len()).filter(|&j| classes[j] == Some(want)).map(|j| vec![(j, 1.0)]).collect()
    };
    let (theta_sym_cols, theta_anti_cols) = (select(ModeClass::Symmetric), select(ModeClass::Antisymmetric));
    let (l, r) = (full.input_mirror.len(), classes.len());
    let dense = Some(SymmetryBases {
        input_sym: dense_basis(l, &full.input_sym_cols),
        input_anti: dense_basis(l, &full.input_anti_cols),
        theta_sym: dense_basis(r, &theta_sym_cols),
        theta_anti: dense_basis(r, &theta_anti_cols),
    });
    Symmetry {
        // the reduced coordinates have no mirror images of their own
        mass_mirror: Vec::new(),
        input_mirror: full.input_mirror.clone(),
        input_sym_cols: full.input_sym_cols.clone(),
        input_anti_cols: full.input_anti_cols.clone(),
        theta_sym_cols,
        theta_anti_cols,
        dense,
    }
}

/// The [`GaitSystem`] of the projected matrices (dense LU: `R` is small).
fn reduced_system(model: &BilinearModel, sys: &GaitSystem, basis: &Basis, m: &ReducedMatrices) -> GaitSystem {
    let r = basis.len();
    // the classes were checked in `from_basis`
    let symmetry = sys.symmetry.as_ref().map(|s| reduced_symmetry(s, &basis.classes));
    let geometry = reduced_geometry(&model.parts.geometry);
    let thrust_model = thrust_carrier(model, &geometry, m);
    let s = Mat::from_fn(r, r, |i, j| 0.5 * (m.lambda[(i, j)] - m.lambda[(j, i)]));
    GaitSystem {
        name: sys.name.clone(),
        geometry,
        n_theta: r,
        n_masses: r,
        n_inputs: sys.n_inputs,
        torque_limits: sys.torque_limits.clone(),
        v_y: sys.v_y,
        a_y: sys.a_y,
        dense: Some(DenseMatrices {
            j0: m.j0.clone(),
            k: m.k.clone(),
            d: m.d.clone(),
            lambda: m.lambda.clone(),
            s,
            q_y: m.q_y.clone(),
            b: m.b.clone(),
            y_c: m.y_c.clone(),
        }),
        symmetry,
        no_symmetry_reason: sys.no_symmetry_reason.clone(),
        sparse: None,
        thrust: ThrustForm::new(&thrust_model),
        // no sparse cores: the defect is measured on the dense matrices
        core_symmetry_defect: None,
    }
}

fn to_vec(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect()
}

/// A bilinear model over the reduced coordinates (`mu = 0`, dense cores) carrying the
/// projected `Lambda` and `Q_y`, from which the structured thrust form is built. It lives only
/// inside [`reduced_system`]: its geometry has no masses, so it is no model to solve on.
fn thrust_carrier(model: &BilinearModel, geometry: &Geometry, m: &ReducedMatrices) -> BilinearModel {
    let r = m.j0.nrows();
    let cm = |x: &Mat<f64>| ComMatrix::from_dense(r, &to_vec(x));
    let parts = BilinearParts {
        name: model.parts.name.clone(),
        geometry: geometry.clone(),
        mu: vec![0.0; r],
        m_t: model.parts.m_t,
        v_y: model.parts.v_y,
        j0: cm(&m.j0),
        k: cm(&m.k),
        d: cm(&m.d),
        b: Csc::from_dense(r, m.b.ncols(), &to_vec(&m.b)),
        l0: ComRows { core: Csc::zeros(r + 1, 0) },
        l1: Vec::new(),
        r0: Vec::new(),
        r_grad: Vec::new(),
        r_hess: Vec::new(),
    };
    BilinearModel {
        parts,
        lambda: cm(&m.lambda),
        q_y: cm(&m.q_y),
        a_y: model.a_y,
        g: m.g.clone(),
        l0_ey: m.l0_ey.clone(),
        model_hash: model.model_hash,
        torque_limits: model.torque_limits.clone(),
    }
}
