//! Results on disk and on screen, and the paper's study.
//!
//! - [`load`]: a model from a path or a built-in name, with parameter and tunable values;
//! - [`export`]: `wingc export`'s `model.json` and matrices;
//! - [`sweep`]: sweep files, their points, and a sweep's result directory;
//! - [`output`]: result directories written atomically, JSON/CSV/NPY files;
//! - [`plot`]: SVG and PNG figures over the planform and over time/frequency;
//! - [`gait_out`]: a gait's solve, result directory, figures and text summary;
//! - [`simulation`]: one time simulation driven by a gait and its result directory;
//! - [`modes`]: natural modes in words and the stiffness calibration;
//! - [`reduce`]: a reduced-order model's accuracy and result directory;
//! - [`fmu`]: an FMU of the reduced plant: output rows, the compiled binary, the archive;
//! - [`place`]: an actuator placement's curve, table, figures and `place.json`;
//! - [`refine_out`]: a nonlinear refined gait's result directory and the frequency study;
//! - [`view`]: 3D views (glTF binary, the HTML player, animated GIF) of a gait or a mode;
//! - [`reproduce`]: the paper's study (claims, Markdown/HTML report, figures, simulations);
//! - [`error`]: [`ReportError`], what failed and whether the request was at fault.

pub mod converge;
pub mod error;
pub mod export;
pub mod fmu;
pub mod gait_out;
pub mod load;
pub mod modes;
pub mod output;
pub mod place;
pub mod plant;
pub mod plot;
pub mod reduce;
pub mod refine_out;
pub mod reproduce;
pub mod schedule;
pub mod simulation;
pub mod sweep;
pub mod view;

pub use error::ReportError;
