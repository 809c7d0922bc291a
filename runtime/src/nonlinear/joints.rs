//! Joints and actuators of the nonlinear model: joint angles `a = T_tau z`, the elastic
//! energy and force, and the input matrix `B` (docs/model.md#energies-joints-and-actuators).

use super::NonlinearModel;

impl NonlinearModel {
    /// Joint angles `a = T_tau z` (docs/model.md#energies-joints-and-actuators), in joint order.
    pub fn joint_angles(&self, theta: &[f64]) -> Vec<f64> {
        self.joints.iter().map(|j| j.stencil.iter().map(|&(m, c)| c * theta[m]).sum()).collect()
    }

    /// Potential energy `V = 1/2 sum_j k_j a_j^2`.
    pub fn potential_energy(&self, theta: &[f64]) -> f64 {
        self.joints.iter().zip(self.joint_angles(theta)).map(|(j, a)| 0.5 * j.k * a * a).sum()
    }

    /// `K theta` in O(n) (zero on the angles).
    pub fn stiffness_mul(&self, theta: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n_theta()];
        for (j, a) in self.joints.iter().zip(self.joint_angles(theta)) {
            for &(m, c) in &j.stencil {
                out[m] += j.k * a * c;
            }
        }
        out
    }

    /// `B u` (length n_theta): the generalized actuator force, virtual work `sum_j u_j da_j`.
    pub fn input_mul(&self, u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n_theta()];
        for (&j, &uj) in self.actuated.iter().zip(u) {
            for &(m, c) in &self.joints[j].stencil {
                out[m] += c * uj;
            }
        }
        out
    }

    /// `B^T theta'`: the actuated joint rates (their product with `u` is the actuator power).
    pub fn input_t_mul(&self, theta_dot: &[f64]) -> Vec<f64> {
        self.actuated.iter().map(|&j| self.joints[j].stencil.iter().map(|&(m, c)| c * theta_dot[m]).sum()).collect()
    }

    /// The joint stencils as `(mass, coefficient)` lists with their stiffness (rows of `T_tau`).
    pub fn joint_stencils(&self) -> impl Iterator<Item = (&[(usize, f64)], f64)> + '_ {
        self.joints.iter().map(|j| (j.stencil.as_slice(), j.k))
    }

    /// Dense stiffness `K = T_tau^T diag(k_j) T_tau` padded with zeros on the angles (n_theta x n_theta).
    pub fn stiffness(&self) -> Vec<f64> {
        let nt = self.n_theta();
        let mut out = vec![0.0; nt * nt];
        for j in &self.joints {
            for &(a, ca) in &j.stencil {
                for &(b, cb) in &j.stencil {
                    out[a * nt + b] += j.k * ca * cb;
                }
            }
        }
        out
    }

    /// Dense input matrix `B = [T_a^T; 0]` (n_theta x l, row-major), actuated joints in joint order.
    pub fn input_matrix(&self) -> Vec<f64> {
        let nt = self.n_theta();
        let l = self.actuated.len();
        let mut out = vec![0.0; nt * l];
        for (c, &j) in self.actuated.iter().enumerate() {
            for &(m, v) in &self.joints[j].stencil {
                out[m * l + c] += v;
            }
        }
        out
    }
}
