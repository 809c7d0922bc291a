//! Projection bases: the lowest natural modes, optionally enriched by rational Krylov
//! vectors `A(w)^{-1} B` at chosen frequencies, J0-orthonormalized and, for a
//! mirror-symmetric model, each vector kept in one mirror class.

use super::ReduceError;
use crate::bilinear::BilinearModel;
use crate::gait::linalg::gen_sym_eigen_real;
use crate::gait::system::SymmetryBases;
use crate::gait::{solve_at, Branch, Cost, Factored, GaitError, GaitSystem, Method};
use crate::modes::{natural_modes, ModeClass};
use faer::linalg::solvers::{Llt, Solve};
use faer::Mat;
use faer::{c64, Side};
use serde::{Deserialize, Serialize};

/// A candidate whose J0-norm drops below this fraction of its initial norm when
/// orthogonalized against the basis adds no new direction and is dropped.
const DEFLATION_TOL: f64 = 1e-10;

/// How the basis vectors are chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BasisKind {
    /// The lowest `R` natural modes (rigid modes first): plain modal truncation.
    Modal,
    /// The lowest modes plus `extra` static-correction shapes `(K + sigma J0)^{-1} B` (the
    /// shift `sigma`, the lowest elastic `w^2`, keeps the rigid rotations regular), the part the
    /// modes miss, compressed to its dominant directions.
    Static {
        /// Number of correction vectors among the `R`.
        extra: usize,
    },
    /// The lowest modes plus `extra` rational Krylov vectors: real and imaginary parts of
    /// `A(w)^{-1} B` at each frequency of `omegas`, the part the modes miss, compressed to its
    /// dominant directions.
    Krylov {
        /// Number of Krylov vectors among the `R`.
        extra: usize,
        /// Expansion frequencies (rad/s).
        omegas: Vec<f64>,
    },
    /// The lowest modes plus `extra` goal-oriented (two-sided) rational Krylov vectors: real and
    /// imaginary parts of the full model's optimal gait shape `th_o = A(w)^{-1} B z_o(w)`
    /// (Theorem 1, actuation effort, each mirror branch) and of its adjoint
    /// `A(w)^{-H} H(w) th_o`, at each frequency of `omegas`, compressed to their dominant
    /// directions. With both in the span, `z_o` is an exact eigenvector of the reduced `Y_R(w)`.
    Gait {
        /// Number of gait-shape vectors among the `R`.
        extra: usize,
        /// Frequencies of the gait shapes (rad/s).
        omegas: Vec<f64>,
    },
}

impl BasisKind {
    /// The number of enrichment (non-modal) vectors asked for.
    pub fn extra(&self) -> usize {
        match self {
            BasisKind::Modal => 0,
            BasisKind::Static { extra } | BasisKind::Krylov { extra, .. } | BasisKind::Gait { extra, .. } => *extra,
        }
    }

    /// The family of the kind (its name without the parameters).
    pub fn family(&self) -> BasisFamily {
        match self {
            BasisKind::Modal => BasisFamily::Modal,
            BasisKind::Static { .. } => BasisFamily::Static,
            BasisKind::Krylov { .. } => BasisFamily::Krylov,
            BasisKind::Gait { .. } => BasisFamily::Gait,
        }
    }

    /// The expansion frequencies of the enrichment (empty for the modal and static bases).
    pub fn omegas(&self) -> Vec<f64> {
        match self {
            BasisKind::Modal | BasisKind::Static { .. } => Vec::new(),
            BasisKind::Krylov { omegas, .. } | BasisKind::Gait { omegas, .. } => omegas.clone(),
        }
    }
}

/// Gait-shape vectors of a [`BasisFamily::Gait`] basis of 24 or more vectors (fewer below:
/// in proportion, so that the modes keep the larger share of a small basis).
pub const GAIT_EXTRA: usize = 14;

/// Basis size from which [`GAIT_EXTRA`] gait vectors are used.
const GAIT_EXTRA_FROM: usize = 24;

/// The four kinds of basis without their parameters (the command line's `--basis`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BasisFamily {
    /// Plain modal truncation.
    Modal,
    /// Modes and static-correction shapes.
    Static,
    /// Modes and block rational Krylov vectors.
    Krylov,
    /// Modes and goal-oriented (gait shape and adjoint) vectors.
    Gait,
}

impl BasisFamily {
    /// Every family, in the order of the docs.
    pub const ALL: [BasisFamily; 4] = [BasisFamily::Modal, BasisFamily::Static, BasisFamily::Krylov, BasisFamily::Gait];

    /// The default number of enrichment vectors in a basis of `r`: none (modal), `r/4`
    /// (static), `r/2` (Krylov), [`GAIT_EXTRA`] scaled down below `R = 24` (gait); the
    /// choices of the accuracy table in docs/reduction.md.
    pub fn default_extra(self, r: usize) -> usize {
        match self {
            BasisFamily::Modal => 0,
            BasisFamily::Static => r / 4,
            BasisFamily::Krylov => r / 2,
            BasisFamily::Gait => (GAIT_EXTRA * r / GAIT_EXTRA_FROM).min(GAIT_EXTRA),
        }
    }

    /// The basis kind with `extra` enrichment vectors (default: [`Self::default_extra`]) at
    /// the frequencies `omegas` (used by the Krylov and gait kinds only).
    pub fn kind(self, r: usize, extra: Option<usize>, omegas: &[f64]) -> BasisKind {
        let extra = extra.unwrap_or_else(|| self.default_extra(r));
        match self {
            BasisFamily::Modal => BasisKind::Modal,
            BasisFamily::Static => BasisKind::Static { extra },
            BasisFamily::Krylov => BasisKind::Krylov { extra, omegas: omegas.to_vec() },
            BasisFamily::Gait => BasisKind::Gait { extra, omegas: omegas.to_vec() },
        }
    }

    /// Whether the kind takes expansion frequencies.
    pub fn uses_frequencies(self) -> bool {
        matches!(self, BasisFamily::Krylov | BasisFamily::Gait)
    }
}

impl std::fmt::Display for BasisFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            BasisFamily::Modal => "modal",
            BasisFamily::Static => "static",
            BasisFamily::Krylov => "krylov",
            BasisFamily::Gait => "gait",
        })
    }
}

/// A projection basis `V` (`n_theta x R`, `V^T J0 V = I`) with the mirror class of each column.
#[derive(Clone, Debug)]
pub struct Basis {
    /// The columns `V`, J0-orthonormal.
    pub vectors: Mat<f64>,
    /// Mirror class of each column (`None` for a model without mirror symmetry).
    pub classes: Vec<Option<ModeClass>>,
    /// How many leading columns are natural modes (the rest are enrichment vectors).
    pub n_modes: usize,
}

impl Basis {
    /// Number of columns `R`.
    pub fn len(&self) -> usize {
        self.vectors.ncols()
    }

    /// Whether the basis has no columns (never true for a built basis).
    pub fn is_empty(&self) -> bool {
        self.vectors.ncols() == 0
    }
}

/// Builds the basis of `kind` with `r` columns for `model` (`sys` is its gait system,
/// used for the Krylov solves).
pub fn build_basis(model: &BilinearModel, sys: &GaitSystem, r: usize, kind: &BasisKind) -> Result<Basis, ReduceError> {
    let n = model.n_theta();
    if r == 0 || r > n {
        return Err(ReduceError::BadSize { r, n_theta: n });
    }
    let extra = kind.extra();
    if extra >= r {
        return Err(ReduceError::Invalid(format!(
            "{extra} enrichment vectors leave no room for the modes in a basis of {r} (need extra < R)"
        )));
    }
    let j0 = symmetric(&sys.dense("model reduction")?.j0);
    let modes = natural_modes(model)?;
    let candidates = match kind {
        _ if extra == 0 => Vec::new(),
        BasisKind::Modal => Vec::new(),
        BasisKind::Static { .. } => {
            let sigma = modes.first_elastic_omega().unwrap_or(1.0).powi(2);
            static_candidates(sys, sigma)?
        }
        BasisKind::Krylov { omegas, .. } => krylov_candidates(sys, omegas)?,
        BasisKind::Gait { omegas, .. } => gait_candidates(sys, omegas)?,
    };
    let symmetry = match &sys.symmetry {
        Some(s) => Some(s.bases("model reduction")?),
        None => None,
    };
    // when the candidates span fewer than `extra` new directions, more modes fill the basis
    let mut want_modes = r - extra;
    loop {
        let mut gs = J0Basis::new(&j0, symmetry);
        for m in modes.modes.iter() {
            if gs.len() == want_modes {
                break;
            }
            gs.push(&m.shape, m.class);
        }
        let n_modes = gs.len();
        if !candidates.is_empty() {
            gs.add_compressed(&candidates, r - n_modes)?;
        }
        if gs.len() == r {
            return Ok(Basis { vectors: gs.matrix(n), classes: gs.classes, n_modes });
        }
        if n_modes < want_modes || want_modes >= r {
            // the modes ran out too
            return Err(ReduceError::Invalid(format!(
                "only {} independent basis vectors could be built, {r} asked for",
                gs.len()
            )));
        }
        want_modes = (want_modes + r - gs.len()).min(r);
    }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// `(M + M^T) / 2`.
pub(crate) fn symmetric(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// Candidate vectors of one mirror class (or of the whole space).
struct Candidates {
    class: Option<ModeClass>,
    vectors: Vec<Vec<f64>>,
}

/// The input bases of the mirror classes (or the identity for a model without symmetry).
/// The input basis of one mirror class (`None`: all inputs of a model without symmetry).
type InputClass = (Option<ModeClass>, Mat<f64>);

fn input_classes(sys: &GaitSystem) -> Result<Vec<InputClass>, GaitError> {
    Ok(match &sys.symmetry {
        Some(s) => {
            let b = s.bases("model reduction")?;
            vec![
                (Some(ModeClass::Symmetric), b.input_sym.clone()),
                (Some(ModeClass::Antisymmetric), b.input_anti.clone()),
            ]
        }
        None => vec![(None, Mat::identity(sys.n_inputs, sys.n_inputs))],
    })
}

/// Columns of `(K + sigma J0)^{-1} B U` for the input basis `U` of each class.
fn static_candidates(sys: &GaitSystem, sigma: f64) -> Result<Vec<Candidates>, ReduceError> {
    let n = sys.n_theta;
    let dm = sys.dense("model reduction")?;
    let a =
        Mat::from_fn(n, n, |i, j| 0.5 * (dm.k[(i, j)] + dm.k[(j, i)]) + sigma * 0.5 * (dm.j0[(i, j)] + dm.j0[(j, i)]));
    let llt = Llt::new(a.as_ref(), Side::Lower)
        .map_err(|_| ReduceError::Gait(GaitError::NotPositiveDefinite("K + sigma J0 (static correction)".into())))?;
    let mut out = Vec::new();
    for (class, u) in input_classes(sys)? {
        let x = llt.solve(&dm.b * &u);
        out.push(Candidates { class, vectors: (0..x.ncols()).map(|j| (0..n).map(|i| x[(i, j)]).collect()).collect() });
    }
    Ok(out)
}

/// Real and imaginary parts of the full model's optimal gait shape of each branch at each `w`,
/// and of its adjoint shape `A^{-H} H th_o` (`Y z_o = B^T A^{-H} H th_o / (2 a_y v_y)`).
fn gait_candidates(sys: &GaitSystem, omegas: &[f64]) -> Result<Vec<Candidates>, ReduceError> {
    if omegas.is_empty() {
        return Err(ReduceError::Invalid("a gait-shape basis needs at least one frequency".into()));
    }
    let branches: Vec<(Option<ModeClass>, Branch)> = if sys.symmetry.is_some() {
        vec![(Some(ModeClass::Symmetric), Branch::Symmetric), (Some(ModeClass::Antisymmetric), Branch::Antisymmetric)]
    } else {
        vec![(None, Branch::Full)]
    };
    let mut out: Vec<Candidates> =
        branches.iter().map(|(c, _)| Candidates { class: *c, vectors: Vec::new() }).collect();
    let n = sys.n_theta;
    for &w in omegas {
        // A(w)^H, for the adjoint shapes A^{-H} H th_o that make z_o an exact eigenvector of Y_R
        let adjoint = sys.dynamic_matrix(w)?.adjoint().to_owned().partial_piv_lu();
        for (k, (_, b)) in branches.iter().enumerate() {
            let p = solve_at(sys, w, &Cost::effort(), *b, Method::Auto)?;
            if p.theta.is_empty() {
                continue;
            }
            let mut h = vec![c64::new(0.0, 0.0); n];
            sys.thrust.apply(w, &p.theta, &mut h);
            let q = adjoint.solve(Mat::from_fn(n, 1, |i, _| h[i]));
            out[k].vectors.push(p.theta.iter().map(|x| x.re).collect());
            out[k].vectors.push(p.theta.iter().map(|x| x.im).collect());
            out[k].vectors.push((0..n).map(|i| q[(i, 0)].re).collect());
            out[k].vectors.push((0..n).map(|i| q[(i, 0)].im).collect());
        }
    }
    Ok(out)
}

/// Real and imaginary parts of `A(w)^{-1} B U` for each `w`, where `U` spans the symmetric
/// or antisymmetric inputs (so each response is in one class) or all inputs.
fn krylov_candidates(sys: &GaitSystem, omegas: &[f64]) -> Result<Vec<Candidates>, ReduceError> {
    if omegas.is_empty() {
        return Err(ReduceError::Invalid("a Krylov basis needs at least one expansion frequency".into()));
    }
    let classes = input_classes(sys)?;
    let mut out: Vec<Candidates> = classes.iter().map(|(c, _)| Candidates { class: *c, vectors: Vec::new() }).collect();
    for &w in omegas {
        let mut fac = Factored::new(sys, w)?;
        let p = fac.p(sys).clone();
        for (k, (_, u)) in classes.iter().enumerate() {
            for j in 0..u.ncols() {
                let mut re = vec![0.0; sys.n_theta];
                let mut im = vec![0.0; sys.n_theta];
                for i in 0..sys.n_theta {
                    for a in 0..u.nrows() {
                        let c = p[(i, a)] * u[(a, j)];
                        re[i] += c.re;
                        im[i] += c.im;
                    }
                }
                out[k].vectors.push(re);
                if w > 0.0 {
                    out[k].vectors.push(im);
                }
            }
        }
    }
    Ok(out)
}

/// A growing J0-orthonormal basis, each vector kept in its mirror class.
struct J0Basis<'a> {
    j0: &'a Mat<f64>,
    symmetry: Option<&'a SymmetryBases>,
    columns: Vec<Vec<f64>>,
    /// `J0 v` of each column, so that projections cost O(n).
    images: Vec<Vec<f64>>,
    classes: Vec<Option<ModeClass>>,
}

impl<'a> J0Basis<'a> {
    fn new(j0: &'a Mat<f64>, symmetry: Option<&'a SymmetryBases>) -> Self {
        J0Basis { j0, symmetry, columns: Vec::new(), images: Vec::new(), classes: Vec::new() }
    }

    fn len(&self) -> usize {
        self.columns.len()
    }

    fn j0_apply(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let mut out = vec![0.0; n];
        for (j, &xj) in x.iter().enumerate() {
            if xj != 0.0 {
                for (i, o) in out.iter_mut().enumerate() {
                    *o += self.j0[(i, j)] * xj;
                }
            }
        }
        out
    }

    fn j0_dot(&self, x: &[f64], y: &[f64]) -> f64 {
        dot(&self.j0_apply(x), y)
    }

    /// Projects `x` on the subspace of `class` (a mirror-adapted basis of theta has
    /// orthonormal columns, so `V_c V_c^T x` is the orthogonal projection).
    fn project_class(&self, x: &[f64], class: Option<ModeClass>) -> Vec<f64> {
        let basis = match (self.symmetry, class) {
            (Some(s), Some(ModeClass::Symmetric)) => &s.theta_sym,
            (Some(s), Some(ModeClass::Antisymmetric)) => &s.theta_anti,
            _ => return x.to_vec(),
        };
        let mut out = vec![0.0; x.len()];
        for c in 0..basis.ncols() {
            let a: f64 = (0..x.len()).map(|i| basis[(i, c)] * x[i]).sum();
            if a != 0.0 {
                for (i, o) in out.iter_mut().enumerate() {
                    *o += basis[(i, c)] * a;
                }
            }
        }
        out
    }

    /// `x` in its class, J0-orthogonalized against the basis (twice, for rounding), and its
    /// norm relative to the norm before orthogonalization.
    fn orthogonalize(&self, x: &[f64], class: Option<ModeClass>) -> (Vec<f64>, f64, f64) {
        let mut v = self.project_class(x, class);
        let n0 = self.j0_dot(&v, &v).max(0.0).sqrt();
        for _ in 0..2 {
            for ((col, img), c) in self.columns.iter().zip(&self.images).zip(&self.classes) {
                if class.is_some() && *c != class {
                    continue;
                }
                let a = dot(img, &v);
                for (vi, ci) in v.iter_mut().zip(col) {
                    *vi -= a * ci;
                }
            }
        }
        let v = self.project_class(&v, class);
        let n1 = self.j0_dot(&v, &v).max(0.0).sqrt();
        (v, n1, n0)
    }

    /// Adds `x` (normalized) unless it is (numerically) in the span already.
    fn push(&mut self, x: &[f64], class: Option<ModeClass>) -> bool {
        let (v, n1, n0) = self.orthogonalize(x, class);
        if n0 == 0.0 || n1.is_nan() || n1 <= DEFLATION_TOL * n0 {
            return false;
        }
        let col: Vec<f64> = v.iter().map(|a| a / n1).collect();
        self.images.push(self.j0_apply(&col));
        self.columns.push(col);
        self.classes.push(class);
        true
    }

    /// Adds the `count` dominant directions (J0-POD) of the candidates' components outside the
    /// basis, pooled over the classes by their energy.
    fn add_compressed(&mut self, candidates: &[Candidates], count: usize) -> Result<(), ReduceError> {
        // (energy, class, direction) of every POD direction of every class
        let mut pool: Vec<(f64, Option<ModeClass>, Vec<f64>)> = Vec::new();
        for cand in candidates {
            // each candidate at unit norm: the energy left measures what the basis misses of it
            let residual: Vec<Vec<f64>> = cand
                .vectors
                .iter()
                .filter_map(|x| {
                    let (v, _, n0) = self.orthogonalize(x, cand.class);
                    (n0 > 0.0).then(|| v.iter().map(|a| a / n0).collect())
                })
                .collect();
            let m = residual.len();
            if m == 0 {
                continue;
            }
            let images: Vec<Vec<f64>> = residual.iter().map(|x| self.j0_apply(x)).collect();
            let gram = Mat::from_fn(m, m, |a, b| dot(&images[a], &residual[b]));
            let gram = symmetric(&gram);
            let eig = gen_sym_eigen_real(&gram, &Mat::identity(m, m), "the identity")
                .map_err(|e| ReduceError::Invalid(format!("compressing the enrichment vectors: {e}")))?;
            for k in (0..m).rev() {
                let energy = eig.values[k];
                if energy.is_nan() || energy <= 0.0 {
                    continue;
                }
                let mut dir = vec![0.0; residual[0].len()];
                for (a, r) in residual.iter().enumerate() {
                    let c = eig.vectors[(a, k)];
                    for (d, x) in dir.iter_mut().zip(r) {
                        *d += c * x;
                    }
                }
                pool.push((energy, cand.class, dir));
            }
        }
        pool.sort_by(|a, b| b.0.total_cmp(&a.0));
        let target = self.len() + count;
        for (_, class, dir) in pool {
            if self.len() == target {
                break;
            }
            self.push(&dir, class);
        }
        Ok(())
    }

    fn matrix(&self, n: usize) -> Mat<f64> {
        Mat::from_fn(n, self.columns.len(), |i, j| self.columns[j][i])
    }
}
