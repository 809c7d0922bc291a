//! Results on disk and on screen.
//!
//! - [`output`]: result directories written atomically, JSON/CSV/NPY files;
//! - [`plot`]: SVG and PNG figures over the planform and over time/frequency.

pub mod output;
pub mod plot;
