//! The paper's numbers for small test models, written once (docs/model.md#fluid-and-body-drag,
//! docs/model.md#paper-targets-and-calibration).

/// Density of water (and of the body and wings), kg/m^3.
pub const RHO: f64 = 1000.0;
/// Dynamic viscosity of water `mu`, Pa s.
pub const MU: f64 = 1e-3;
/// Reference flow speed `v_o` of the drag coefficients, m/s.
pub const V_O: f64 = 0.1;
/// Lattice spacing `d` of the paper's models, m.
pub const SPACING: f64 = 0.01;
/// Wing thickness `t_w`, m.
pub const WING_THICKNESS: f64 = 0.01;
/// Body width `w_b` (and height `h_b`), m.
pub const BODY_WIDTH: f64 = 0.06;
/// Span and root chord of the triangular model (and its body length), m.
pub const TRIANGLE_SIZE: f64 = 0.2;
/// Joint stiffness of the calibrated triangular model, N m.
pub const TRIANGLE_STIFFNESS: f64 = 5.7e-3;
/// Body drag coefficient of the forward axis.
pub const BODY_DRAG_COEFFICIENT: f64 = 0.03;
/// Body reference area `A_b`, m^2.
pub const BODY_AREA: f64 = 0.012;
/// Swimming speed in body lengths per second (`v_y = 2 l_b`).
pub const BODY_LENGTHS_PER_SECOND: f64 = 2.0;

/// Normal drag coefficient of one mass at spacing `d`: `c_n = 3 rho v_o d^2 / 2`.
pub fn normal_drag(d: f64) -> f64 {
    3.0 * RHO * V_O * d * d / 2.0
}

/// Tangential drag coefficient at spacing `d`: `c_t = 2.7 d sqrt(rho mu d v_o) / 2`.
pub fn tangential_drag(d: f64) -> f64 {
    2.7 * d * (RHO * MU * d * V_O).sqrt() / 2.0
}

/// Forward body drag frozen at the target speed `v_y`: `a_b = 0.03 rho v_y A_b / 2`.
pub fn body_drag(v_y: f64) -> f64 {
    BODY_DRAG_COEFFICIENT * RHO * v_y * BODY_AREA / 2.0
}

/// The target speed `v_y = 2 l_b` of a body of length `l_b`.
pub fn target_speed(l_b: f64) -> f64 {
    BODY_LENGTHS_PER_SECOND * l_b
}
