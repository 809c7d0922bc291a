//! Checks of the nonlinear model against its definitions (docs/model.md, sections
//! frames-body-and-lattice to fluid-and-body-drag).

use super::*;
use crate::geometry::JointKind;
use wing_testkit::{lattice_geometry, LatticeSpec, Planform, Rng};

/// Deterministic pseudo-random numbers in [-1, 1), one stream per `salt`.
fn wiggle(n: usize, salt: f64) -> Vec<f64> {
    Rng::new(salt.to_bits()).symmetric_vec(n)
}

/// A configuration with wing deflections of a few mm and angles of a few tenths of a radian.
fn config(m: &NonlinearModel, salt: f64) -> Vec<f64> {
    let mut th: Vec<f64> = wiggle(m.n_theta(), salt).iter().map(|v| 0.004 * v).collect();
    if m.rotation_free() {
        let n = m.n_masses();
        th[n] = 0.4 * (salt + 0.3).sin();
        th[n + 1] = 0.3 * (salt + 1.7).cos();
        th[n + 2] = -0.25 * (salt * 2.0).sin() + 0.1;
    }
    th
}

fn specs() -> Vec<LatticeSpec> {
    let mut out = Vec::new();
    let mut a = LatticeSpec::small(3, 4, false);
    a.jitter = 0.2;
    out.push(a.clone());
    let mut b = LatticeSpec::small(3, 4, true);
    b.jitter = 0.1;
    b.body_drag = [0.01, 0.02, 0.03];
    out.push(b.clone());
    let mut c = b.clone();
    c.free_axes = [false, true, true];
    out.push(c);
    let mut d = a.clone();
    d.rotation_free = false;
    d.free_axes = [true, true, false];
    out.push(d);
    let mut e = b;
    e.free_axes = [false, false, false];
    out.push(e);
    let mut f = LatticeSpec::small(1, 1, false);
    f.free_axes = [false, true, false];
    out.push(f);
    out
}

fn rel_close(a: f64, b: f64, tol: f64, what: &str) {
    let scale = a.abs().max(b.abs()).max(1e-300);
    assert!((a - b).abs() <= tol * scale, "{what}: {a} vs {b} (rel {})", (a - b).abs() / scale);
}

fn vee_of_skew(w: &M3) -> V3 {
    V3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)])
}

/// Velocities of the masses and the body, and the body angular velocity, by central
/// differences of the positions and of `R` along `q + s q'`.
fn fd_velocities(m: &NonlinearModel, q: &[f64], qdot: &[f64]) -> (Vec<V3>, V3, V3) {
    let h = 1e-6;
    let nt = m.n_theta();
    let at = |s: f64| -> (Vec<V3>, V3, M3) {
        let qs: Vec<f64> = q.iter().zip(qdot).map(|(a, b)| a + s * b).collect();
        let (ms, b) = m.positions_full(&qs[..nt], &qs[nt..]);
        (ms, b, rotation_matrix(&m.angles(&qs[..nt])))
    };
    let (mp, bp, rp) = at(h);
    let (mm, bm, rm) = at(-h);
    let vel: Vec<V3> = mp.iter().zip(&mm).map(|(a, b)| (a - b) / (2.0 * h)).collect();
    let r0 = rotation_matrix(&m.angles(&q[..nt]));
    let w = vee_of_skew(&(r0.transpose() * (rp - rm) / (2.0 * h)));
    (vel, (bp - bm) / (2.0 * h), w)
}

fn full_q(m: &NonlinearModel, theta: &[f64], salt: f64) -> Vec<f64> {
    let mut q = theta.to_vec();
    q.extend(wiggle(m.n_r(), salt).iter().map(|v| 0.05 * v));
    q
}

fn qdot_of(m: &NonlinearModel, salt: f64) -> Vec<f64> {
    let mut v: Vec<f64> = wiggle(m.n_q(), salt).iter().map(|x| 0.05 * x).collect();
    for x in v.iter_mut().skip(m.n_masses()) {
        *x *= 20.0; // angle rates and translation speeds of order 1
    }
    v
}

#[test]
fn kinetic_energy_from_positions_equals_quadratic_form() {
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, s as f64);
        let q = full_q(&m, &theta, 3.0);
        let qdot = qdot_of(&m, 5.0 + s as f64);
        let (vel, vb, w) = fd_velocities(&m, &q, &qdot);
        let g = lattice_geometry(spec);
        let jb = V3::from(g.body.inertia);
        let t_fd = 0.5 * vel.iter().zip(&g.masses).map(|(v, mi)| mi.mass * v.norm_squared()).sum::<f64>()
            + 0.5 * g.body.mass * vb.norm_squared()
            + 0.5 * w.dot(&jb.component_mul(&w));
        let mm = m.inertia(&theta);
        let nq = m.n_q();
        let mut quad = 0.0;
        for i in 0..nq {
            for j in 0..nq {
                quad += 0.5 * qdot[i] * mm[i * nq + j] * qdot[j];
            }
        }
        rel_close(t_fd, quad, 1e-7, "T from positions vs 1/2 q'Mq'");
        rel_close(m.kinetic_energy(&theta, &qdot), quad, 1e-12, "kinetic_energy vs 1/2 q'Mq'");
    }
}

#[test]
fn inertia_is_symmetric_positive_definite_and_block_diagonal() {
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, 0.7 + s as f64);
        let nq = m.n_q();
        let nt = m.n_theta();
        let mm = m.inertia(&theta);
        let scale = mm.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..nq {
            for j in 0..nq {
                assert!((mm[i * nq + j] - mm[j * nq + i]).abs() <= 1e-12 * scale, "M not symmetric at {i},{j}");
                let cross = (i < nt) != (j < nt);
                if cross {
                    assert!(mm[i * nq + j].abs() <= 1e-12 * scale, "theta/r_t coupling {} at {i},{j}", mm[i * nq + j]);
                }
                if i >= nt && j >= nt {
                    let expect = if i == j { m.total_mass() } else { 0.0 };
                    assert!((mm[i * nq + j] - expect).abs() <= 1e-12 * scale, "r_t block not m_t I");
                }
            }
        }
        let dm = DMatrix::from_row_slice(nq, nq, &mm);
        assert!(dm.cholesky().is_some(), "M not positive definite");
    }
}

#[test]
fn rotation_fixed_y_only_gives_diagonal_mass_matrix() {
    let mut spec = LatticeSpec::small(3, 4, true);
    spec.jitter = 0.3;
    spec.rotation_free = false;
    spec.free_axes = [false, true, false];
    let g = lattice_geometry(&spec);
    let m = NonlinearModel::new(&g);
    let mm = m.inertia(&vec![0.0; m.n_theta()]);
    let nq = m.n_q();
    for i in 0..nq {
        for j in 0..nq {
            let expect = if i != j {
                0.0
            } else if i < m.n_masses() {
                g.masses[i].mass
            } else {
                m.total_mass()
            };
            assert!((mm[i * nq + j] - expect).abs() < 1e-15, "J(0) at {i},{j}: {}", mm[i * nq + j]);
        }
    }
    // and the damping of the shape block is c_n I (normal motion only)
    let r = m.damping(&vec![0.0; m.n_theta()]);
    for i in 0..m.n_masses() {
        for j in 0..m.n_masses() {
            let expect = if i == j { g.masses[i].c_n } else { 0.0 };
            assert!((r[i * nq + j] - expect).abs() < 1e-15);
        }
    }
}

#[test]
fn free_translation_coordinates_are_the_centre_of_mass() {
    for spec in specs() {
        let g = lattice_geometry(&spec);
        let m = NonlinearModel::new(&g);
        let theta = config(&m, 2.2);
        let r_t: Vec<f64> = wiggle(m.n_r(), 9.0);
        let (ms, b) = m.positions_full(&theta, &r_t);
        let mut com = b * g.body.mass;
        for (p, mi) in ms.iter().zip(&g.masses) {
            com += p * mi.mass;
        }
        com /= m.total_mass();
        for (c, &a) in m.free_axes().iter().enumerate() {
            assert!((com[a] - r_t[c]).abs() < 1e-14, "axis {a}: com {} vs r_t {}", com[a], r_t[c]);
        }
        for a in 0..3 {
            if !spec.free_axes[a] {
                assert_eq!(b[a], 0.0, "body held at 0 on fixed axis {a}");
            }
        }
    }
}

#[test]
fn dissipation_equals_power_of_drag_forces() {
    for (s, spec) in specs().iter().enumerate() {
        let g = lattice_geometry(spec);
        let m = NonlinearModel::new(&g);
        let theta = config(&m, 1.3 + s as f64);
        let q = full_q(&m, &theta, 1.0);
        let qdot = qdot_of(&m, 2.0 + s as f64);
        let (vel, vb, _) = fd_velocities(&m, &q, &qdot);
        let r = rotation_matrix(&m.angles(&theta));
        let mut power = 0.0;
        for (i, v) in vel.iter().enumerate() {
            let nv = V3::from(m.normal(&theta, i));
            let mi = &g.masses[i];
            let c = nv * nv.transpose() * mi.c_n + (M3::identity() - nv * nv.transpose()) * mi.c_t;
            let f = -(r * c * r.transpose() * v);
            power += f.dot(v);
        }
        let fb = -(r * M3::from_diagonal(&V3::from(g.body.drag)) * r.transpose() * vb);
        power += fb.dot(&vb);
        rel_close(m.dissipation_rate(&theta, &qdot), -power, 1e-7, "dissipation vs drag power");
        let rr = m.damping(&theta);
        let nq = m.n_q();
        let quad: f64 = (0..nq).map(|i| (0..nq).map(|j| qdot[i] * rr[i * nq + j] * qdot[j]).sum::<f64>()).sum();
        rel_close(quad, -power, 1e-7, "q'Rq' vs drag power");
    }
}

#[test]
fn damping_is_symmetric_positive_semidefinite() {
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, 4.1 + s as f64);
        let nq = m.n_q();
        let r = m.damping(&theta);
        let scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..nq {
            for j in 0..nq {
                assert!((r[i * nq + j] - r[j * nq + i]).abs() <= 1e-12 * scale, "R not symmetric");
            }
        }
        let eig = DMatrix::from_row_slice(nq, nq, &r).symmetric_eigen();
        let min = eig.eigenvalues.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(min >= -1e-12 * scale, "R has eigenvalue {min}");
        // the r_t blocks expose the same numbers
        let nt = m.n_theta();
        let nr = m.n_r();
        let rrr = m.damping_rr(&theta);
        let rtr = m.damping_theta_r(&theta);
        for a in 0..nr {
            for b in 0..nr {
                assert_eq!(rrr[a * nr + b], r[(nt + a) * nq + nt + b]);
            }
            for t in 0..nt {
                assert_eq!(rtr[t * nr + a], r[t * nq + nt + a]);
            }
        }
    }
}

#[test]
fn normals_nominal_and_on_a_tilted_wing() {
    let spec = LatticeSpec::small(3, 4, true);
    let g = lattice_geometry(&spec);
    let m = NonlinearModel::new(&g);
    let zero = vec![0.0; m.n_theta()];
    for i in 0..m.n_masses() {
        let nv = m.normal(&zero, i);
        assert!((nv[0]).abs() < 1e-15 && nv[1].abs() < 1e-15 && (nv[2] - 1.0).abs() < 1e-15, "{nv:?}");
    }
    // a wing bent linearly in span, z = slope * sp (root included): the surface
    // z = slope*(s x - w_b/2) has the upward normal (-s slope, 0, 1)/norm
    let slope = 0.3;
    let mut theta = zero.clone();
    for (i, mi) in g.masses.iter().enumerate() {
        theta[i] = slope * mi.span_index as f64 * spec.d;
    }
    for (i, mi) in g.masses.iter().enumerate() {
        let s = g.wings[mi.wing].side;
        let nv = m.normal(&theta, i);
        let norm = (1.0 + slope * slope).sqrt();
        let expect = [-s * slope / norm, 0.0, 1.0 / norm];
        for c in 0..3 {
            assert!((nv[c] - expect[c]).abs() < 1e-14, "mass {i}: {nv:?} vs {expect:?}");
        }
    }
    // twisted in chord, z = slope * y: normal (0, -slope, 1)/norm on both wings
    for (i, mi) in g.masses.iter().enumerate() {
        theta[i] = slope * mi.position[1];
    }
    // (the first mass of a row is excluded: its inner neighbour is the root point at z = 0)
    for (i, mi) in g.masses.iter().enumerate().filter(|(_, mi)| mi.span_index > 1) {
        let nv = m.normal(&theta, i);
        let norm = (1.0 + slope * slope).sqrt();
        assert!(
            mi.span_index > 1
                && nv[0].abs() < 1e-14
                && (nv[1] + slope / norm).abs() < 1e-14
                && (nv[2] - 1.0 / norm).abs() < 1e-14
        );
    }
}

#[test]
fn velocity_force_is_the_lagrange_term() {
    // h = (sum_j dM/dq_j q'_j) q' - 1/2 d/dq (q'^T M q'), from finite differences of M
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, 0.5 + s as f64);
        let qdot = qdot_of(&m, 7.0 + s as f64);
        let nq = m.n_q();
        let nt = m.n_theta();
        let eps = 1e-6;
        let mut dm = Vec::new();
        for j in 0..nt {
            let mut tp = theta.clone();
            tp[j] += eps;
            let mut tm = theta.clone();
            tm[j] -= eps;
            let (a, b) = (m.inertia(&tp), m.inertia(&tm));
            dm.push(a.iter().zip(&b).map(|(x, y)| (x - y) / (2.0 * eps)).collect::<Vec<f64>>());
        }
        let mut h_fd = vec![0.0; nq];
        for (j, dmj) in dm.iter().enumerate() {
            for r in 0..nq {
                let row: f64 = (0..nq).map(|c| dmj[r * nq + c] * qdot[c]).sum();
                h_fd[r] += row * qdot[j];
            }
            let quad: f64 = (0..nq).map(|r| qdot[r] * (0..nq).map(|c| dmj[r * nq + c] * qdot[c]).sum::<f64>()).sum();
            h_fd[j] -= 0.5 * quad;
        }
        let h = m.velocity_force(&theta, &qdot);
        let scale = h_fd.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        // with rotation fixed M is constant (masses move along a fixed z), so h vanishes
        assert_eq!(scale > 0.0, m.rotation_free(), "spec {s}: |h_fd| = {scale}");
        for r in 0..nq {
            assert!((h[r] - h_fd[r]).abs() <= 1e-6 * scale + 1e-300, "spec {s} row {r}: {} vs {}", h[r], h_fd[r]);
        }
    }
}

/// The fused step force equals the sum of its three parts, on every lattice (rotation
/// fixed and free, one and two wings).
#[test]
fn step_force_is_inertia_plus_velocity_and_drag_forces() {
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, 0.3 + s as f64);
        let qdot = qdot_of(&m, 3.0 + s as f64);
        let delta = qdot_of(&m, 11.0 + s as f64);
        let h = 0.0137;
        let fused = m.step_force(&theta, &qdot, &delta, h);
        let (mi, hv, rq) =
            (m.inertia_mul(&theta, &delta), m.velocity_force(&theta, &qdot), m.damping_mul(&theta, &qdot));
        let parts: Vec<f64> = (0..m.n_q()).map(|r| mi[r] + h * (hv[r] + rq[r])).collect();
        let scale = parts.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(scale > 0.0);
        for r in 0..m.n_q() {
            assert!((fused[r] - parts[r]).abs() <= 1e-13 * scale, "spec {s} row {r}: {} vs {}", fused[r], parts[r]);
        }
    }
}

#[test]
fn structured_form_equals_dense_matrices() {
    for (s, spec) in specs().iter().enumerate() {
        let m = NonlinearModel::new(&lattice_geometry(spec));
        let theta = config(&m, 3.3 + s as f64);
        let (wm, wr) = (1.0, 0.37);
        let sm = m.structured(&theta, wm, wr);
        let dense = sm.to_dense(m.mu());
        let mm = m.inertia(&theta);
        let rr = m.damping(&theta);
        let scale = mm.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (i, d) in dense.iter().enumerate() {
            let expect = wm * mm[i] + wr * rr[i];
            assert!((d - expect).abs() <= 1e-12 * scale, "entry {i}: {d} vs {expect}");
        }
    }
}

#[test]
fn stiffness_input_and_potential_follow_the_stencils() {
    let mut spec = LatticeSpec::small(3, 4, true);
    spec.k = 0.7;
    spec.k_chord = 0.7;
    let g = lattice_geometry(&spec);
    let m = NonlinearModel::new(&g);
    let nt = m.n_theta();
    let theta = config(&m, 0.9);
    let k = m.stiffness();
    let quad: f64 = (0..nt).map(|i| (0..nt).map(|j| 0.5 * theta[i] * k[i * nt + j] * theta[j]).sum::<f64>()).sum();
    rel_close(m.potential_energy(&theta), quad, 1e-12, "V vs 1/2 theta'K theta");
    let kt = m.stiffness_mul(&theta);
    for i in 0..nt {
        let dense: f64 = (0..nt).map(|j| k[i * nt + j] * theta[j]).sum();
        assert!((kt[i] - dense).abs() <= 1e-12 * dense.abs().max(1.0));
    }
    // no stiffness on the angles
    for i in m.n_masses()..nt {
        assert!((0..nt).all(|j| k[i * nt + j] == 0.0 && k[j * nt + i] == 0.0));
    }
    // B: an interior actuated joint pushes +u/d, -2u/d, +u/d on its masses
    let b = m.input_matrix();
    let l = m.n_inputs();
    assert_eq!(l, 2 * 4 * 3, "every spanwise joint (root included) is actuated");
    let interior = g.joints.iter().filter(|j| j.actuated).position(|j| j.kind == JointKind::Span).expect("span joint");
    let jt = &g.joints[g.actuated_joints()[interior]];
    for &(mi, c) in &jt.stencil {
        assert_eq!(b[mi * l + interior], c);
    }
    let d = spec.d;
    let coeffs: Vec<f64> = jt.stencil.iter().map(|s| s.1 * d).collect();
    assert!(coeffs == vec![-2.0, 1.0] || coeffs == vec![1.0, -2.0, 1.0], "{coeffs:?}");
    // virtual work: theta'^T B u = u . (T_a theta')
    let u = wiggle(l, 4.0);
    let bu = m.input_mul(&u);
    let rates = m.input_t_mul(&theta);
    let lhs: f64 = theta.iter().zip(&bu).map(|(a, b)| a * b).sum();
    let rhs: f64 = u.iter().zip(&rates).map(|(a, b)| a * b).sum();
    rel_close(lhs, rhs, 1e-12, "virtual work");
}

#[test]
fn symmetric_model_has_no_yaw_forward_coupling_and_a_y_is_body_plus_tangential_drag() {
    // R_theta,y(0) vanishes on the antisymmetric combination only; here the plain check:
    // the yaw column of R(0) vs forward motion is the body drag moment-free, so R_{yaw,y}(0) = 0
    let spec = LatticeSpec::small(3, 4, true);
    let m = NonlinearModel::new(&lattice_geometry(&spec));
    let zero = vec![0.0; m.n_theta()];
    let l = m.damping_theta_r(&zero);
    let nr = m.n_r();
    let iy = 1; // all axes free: x, y, z
    let yaw = m.n_masses();
    assert!(l[yaw * nr + iy].abs() < 1e-15, "{}", l[yaw * nr + iy]);
    // and R_yy(0) = a_by + sum c_t (tangential drag of the wings)
    let rr = m.damping_rr(&zero);
    let g = lattice_geometry(&spec);
    let expect = spec.body_drag[1] + g.masses.iter().map(|mi| mi.c_t).sum::<f64>();
    rel_close(rr[iy * nr + iy], expect, 1e-13, "a_y");
}

#[test]
fn rotation_is_yaw_roll_pitch_in_that_order() {
    use nalgebra::{Rotation3, Unit};
    let (a, b, c) = (0.7, -0.4, 0.25);
    let rz = Rotation3::from_axis_angle(&Unit::new_normalize(V3::z()), a);
    let ry = Rotation3::from_axis_angle(&Unit::new_normalize(V3::y()), b);
    let rx = Rotation3::from_axis_angle(&Unit::new_normalize(V3::x()), c);
    let expect = (rz * ry * rx).into_inner();
    let got = rotation_matrix(&V3::new(a, b, c));
    assert!((got - expect).norm() < 1e-15);
    // E(phi) phi' is the body angular velocity: R^T R' by differences
    let phi = V3::new(a, b, c);
    let rate = V3::new(0.3, -1.1, 0.8);
    let h = 1e-6;
    let dr = (rotation_matrix(&(phi + rate * h)) - rotation_matrix(&(phi - rate * h))) / (2.0 * h);
    let w = vee_of_skew(&(got.transpose() * dr));
    assert!((w - euler_rate_matrix(&phi) * rate).norm() < 1e-9);
    // and (dE/dt) phi' is the derivative of E(phi(t)) phi' along phi(t) = phi + t rate
    let dw = (euler_rate_matrix(&(phi + rate * h)) * rate - euler_rate_matrix(&(phi - rate * h)) * rate) / (2.0 * h);
    assert!((dw - euler_rate_bias(&phi, &rate)).norm() < 1e-8);
}

#[test]
fn lattice_builder_reproduces_the_paper_mass_counts() {
    let mut tri = LatticeSpec::small(20, 20, true);
    tri.planform = Planform::Triangle;
    let g = lattice_geometry(&tri);
    assert_eq!(g.wings[0].n_masses, 200, "the paper's triangular wing has 200 masses");
    assert_eq!(g.n_masses(), 400);
    let rect = lattice_geometry(&LatticeSpec::small(8, 26, false));
    assert_eq!(rect.n_masses(), 208, "the paper's low-aspect wing has 8 x 26 masses");
    // every spanwise joint is actuated: one per mass (root joint of a row + interior ones)
    assert_eq!(g.actuated_joints().len(), g.n_masses());
    for (i, m) in g.masses.iter().enumerate() {
        if let Some(j) = m.span_in {
            assert_eq!(g.masses[j].span_out, Some(i));
            assert_eq!(g.masses[j].span_index + 1, m.span_index);
        } else {
            assert_eq!(m.span_index, 1);
        }
        if let Some(j) = m.chord_next {
            assert_eq!(g.masses[j].chord_prev, Some(i));
        }
    }
    // the triangular model's normals are +e_z at the nominal shape too (short rows, tips)
    let nl = NonlinearModel::new(&g);
    let zero = vec![0.0; nl.n_theta()];
    for i in 0..nl.n_masses() {
        let nv = nl.normal(&zero, i);
        assert!((nv[2] - 1.0).abs() < 1e-15, "{i}: {nv:?}");
    }
}
