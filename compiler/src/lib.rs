//! The model compiler: checked model -> lattice -> symbolic bilinear model -> code.
