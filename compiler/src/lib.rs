//! The model compiler: checked model -> lattice -> symbolic bilinear model -> code.
//!
//! - [`lattice`]: point masses, neighbours and joints (docs/model.md#frames-body-and-lattice,
//!   docs/model.md#energies-joints-and-actuators);
//! - [`symbolic`]: the project's own symbolic engine (hash-consed expressions,
//!   exact derivatives, truncated Taylor jets, evaluation tapes);
//! - [`derive`]: the bilinear model (7) by stencil templates
//!   (docs/model.md#the-bilinear-model);
//! - [`ir`]: the symbolic bilinear model, evaluated in-process or emitted as code.
//!
//! ```no_run
//! let model = wing_dsl::compile_file("models/triangular.wing".as_ref()).unwrap();
//! let bilinear = wing_compiler::build_bilinear(&model).unwrap();
//! println!("a_y = {}", bilinear.a_y);
//! ```

pub mod build;
pub mod derive;
pub mod emit;
pub mod ir;
pub mod lattice;
pub mod symbolic;

pub use ir::SymbolicBilinear;
use wing_dsl::{Diagnostic, Model};
use wing_model::bilinear::{BilinearModel, ModelError};

/// Why a checked model could not be compiled.
#[derive(Clone, Debug, PartialEq)]
pub enum CompileError {
    /// The lattice is invalid (each diagnostic points at a planform).
    Lattice(Vec<Diagnostic>),
    /// The model compiles but cannot swim (e.g. the forward axis is fixed).
    Model(ModelError),
}

impl std::fmt::Display for CompileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CompileError::Lattice(d) => {
                for (i, item) in d.iter().enumerate() {
                    if i > 0 {
                        writeln!(f)?;
                    }
                    write!(f, "{}", item.message)?;
                }
                Ok(())
            }
            CompileError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CompileError {}

/// Builds the lattice and derives the symbolic bilinear model (tunables stay symbols).
pub fn compile(model: &Model) -> Result<SymbolicBilinear, CompileError> {
    let lattice = lattice::build(model).map_err(CompileError::Lattice)?;
    Ok(derive::derive(model, lattice))
}

/// The numeric bilinear model at the model's default parameter values (the in-process path).
pub fn build_bilinear(model: &Model) -> Result<BilinearModel, CompileError> {
    let symbolic = compile(model)?;
    symbolic.evaluate(&symbolic.default_params()).map_err(CompileError::Model)
}
