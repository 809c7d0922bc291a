/* The equations of a wingc nonlinear plant, the full equations of motion (6) of the whole
 * lattice, for the lattice core (wingc_fmu_core.h, which documents the interface); in the
 * FMU it is sources/wingc_fmu_equations.h. See docs/fmi.md and docs/model.md of wingc.
 *
 *   M(th) q'' + h(th, q') + s K th + R(th) q' = B u,    q = (th, r_t)
 *
 * evaluated at any configuration, without Taylor expansion, from the model's generated C
 * header (included by wingc_fmu_config.h): its tables of the masses (nominal positions,
 * neighbours), the joints (stencils) and the wings, and its coefficient arrays (masses,
 * drag, stiffness, body) evaluated at the FMU's tunable parameters. It follows wing_runtime::nonlinear of wingc step by step: the velocity of
 * mass i is r_i' = r_b' + R (w x P_i + z_i' e_z), P_i = p_i + z_i e_z the body-frame point,
 * R = Rz(yaw) Ry(roll) Rx(pitch), w = E(phi) phi' the body angular velocity, and every
 * product M x, R q', h(th, q') is a generalized force sum_i W_i^T f_i, O(n).
 */
#ifndef WINGC_FMU_EQUATIONS_H
#define WINGC_FMU_EQUATIONS_H

/* global coordinates of the structured velocity map: zeta, the angles, r_t */
#define WF_NG (1 + 3 * WF_ROT + WF_NR)

/* The nonlinear plant at its tunables: the geometry and coefficients, and the scratch of
   the configuration-dependent quantities at the current th (the pose, the masses' body
   points and drag tensors) and the structured M's rows. */
typedef struct {
    double *mass;      /* m_i */
    double *cn;        /* normal drag c_n per mass */
    double *ct;        /* tangential drag c_t per mass */
    double *side;      /* the wing side s = +1 / -1 per mass */
    double *pos;       /* nominal body-frame position (3 per mass) */
    double *root;      /* root point of the mass's row (3 per mass) */
    int *nbr;          /* span_in, span_out, chord_prev, chord_next (4 per mass, -1: none) */
    double *jk;        /* stiffness per joint */
    double body[7];    /* m_b, J_b (x, y, z), a_b (x, y, z) */
    double m_t;        /* total mass */
    int free_ax[3];    /* 1 on the free translation axes */
    double rot[9];     /* R(phi), body to inertial, row-major */
    double e[9];       /* E(phi): w = E phi' (zero when the rotation is fixed) */
    double c[3];       /* centre of mass of masses and body, body frame: c_0 + zeta e_z */
    double phi[3];     /* yaw, roll, pitch */
    double *pt;        /* P_i, body frame (3 per mass) */
    double *drag;      /* C_i = c_n n n^T + c_t (I - n n^T), body frame (9 per mass) */
    double *vm;        /* mass velocities, inertial (3 per mass) */
    double *fm;        /* forces on the masses, inertial (3 per mass) */
    double *col;       /* a unit vector over q, and a column */
    double *hrows;     /* the rows of H of the structured M(th), WF_NG per mass */
    double *f;         /* forces over q */
    double c0[3];      /* centre of mass at the nominal shape */
} wf_equations;

static void wf_eq_release(wf_equations *eq)
{
    free(eq->mass);
    free(eq->cn);
    free(eq->ct);
    free(eq->side);
    free(eq->pos);
    free(eq->root);
    free(eq->nbr);
    free(eq->jk);
    free(eq->pt);
    free(eq->drag);
    free(eq->vm);
    free(eq->fm);
    free(eq->col);
    free(eq->hrows);
    free(eq->f);
    memset(eq, 0, sizeof *eq);
}

/* The geometry from the model header's tables and its coefficients at the tunables: per
   wing (m_i, c_n, c_t, spanwise and chordwise stiffness; the root joints take the spanwise
   one) for a uniform model, per mass and per joint for one with fields. */
static int wf_eq_build(wf_equations *eq, const double *tun, char *why, size_t n)
{
    wf_params p = wf_params_default();
    double *coef = NULL, *jst = NULL, *bodyc = NULL, *mt = NULL;
    const wf_array *per_mass = wf_find("mass_coefficients");
    int i, k;
    memset(eq, 0, sizeof *eq);
    wf_params_from_array(&p, tun);
    if (wf_check_physical(&p, why, n) != 0) {
        return -1;
    }
    eq->mass = (double *)malloc(sizeof(double) * WF_NM);
    eq->cn = (double *)malloc(sizeof(double) * WF_NM);
    eq->ct = (double *)malloc(sizeof(double) * WF_NM);
    eq->side = (double *)malloc(sizeof(double) * WF_NM);
    eq->pos = (double *)malloc(sizeof(double) * 3 * WF_NM);
    eq->root = (double *)malloc(sizeof(double) * 3 * WF_NM);
    eq->nbr = (int *)malloc(sizeof(int) * 4 * WF_NM);
    eq->jk = (double *)malloc(sizeof(double) * (WF_N_JOINTS > 0 ? WF_N_JOINTS : 1));
    eq->pt = (double *)malloc(sizeof(double) * 3 * WF_NM);
    eq->drag = (double *)malloc(sizeof(double) * 9 * WF_NM);
    eq->vm = (double *)malloc(sizeof(double) * 3 * WF_NM);
    eq->fm = (double *)malloc(sizeof(double) * 3 * WF_NM);
    eq->col = (double *)malloc(sizeof(double) * 2 * WF_NX);
    eq->hrows = (double *)malloc(sizeof(double) * WF_NG * WF_NM);
    eq->f = (double *)malloc(sizeof(double) * WF_NX);
    if (eq->mass == NULL || eq->cn == NULL || eq->ct == NULL || eq->side == NULL || eq->pos == NULL ||
        eq->root == NULL || eq->nbr == NULL || eq->jk == NULL || eq->pt == NULL || eq->drag == NULL ||
        eq->vm == NULL || eq->fm == NULL || eq->col == NULL || eq->hrows == NULL || eq->f == NULL) {
        snprintf(why, n, "out of memory: the nonlinear plant of %d masses", WF_NM);
        return -1;
    }
    if (wf_eval("body_coefficients", &p, 7, 1, 0, NULL, &bodyc, why, n) != 0 ||
        wf_eval("total_mass", &p, 1, 1, 0, NULL, &mt, why, n) != 0) {
        free(bodyc);
        return -1;
    }
    memcpy(eq->body, bodyc, sizeof eq->body);
    eq->m_t = mt[0];
    free(bodyc);
    free(mt);
    if (per_mass != NULL) {
        if (wf_eval("mass_coefficients", &p, 3 * WF_NM, 1, 0, NULL, &coef, why, n) != 0 ||
            wf_eval("joint_stiffness", &p, WF_N_JOINTS, 1, 0, NULL, &jst, why, n) != 0) {
            free(coef);
            return -1;
        }
        for (i = 0; i < WF_NM; ++i) {
            eq->mass[i] = coef[3 * i];
            eq->cn[i] = coef[3 * i + 1];
            eq->ct[i] = coef[3 * i + 2];
        }
        for (i = 0; i < WF_N_JOINTS; ++i) {
            eq->jk[i] = jst[i];
        }
    } else {
        if (wf_eval("wing_coefficients", &p, 5 * WF_N_WINGS, 1, 0, NULL, &coef, why, n) != 0) {
            return -1;
        }
        for (i = 0; i < WF_NM; ++i) {
            const double *w = coef + 5 * wf_masses[i].wing;
            eq->mass[i] = w[0];
            eq->cn[i] = w[1];
            eq->ct[i] = w[2];
        }
        for (i = 0; i < WF_N_JOINTS; ++i) {
            const double *w = coef + 5 * wf_joints[i].wing;
            eq->jk[i] = wf_joints[i].kind == WF_JOINT_CHORD ? w[4] : w[3];
        }
    }
    free(coef);
    free(jst);
    for (i = 0; i < WF_NM; ++i) {
        eq->side[i] = wf_wings[wf_masses[i].wing].side;
        for (k = 0; k < 3; ++k) {
            eq->pos[3 * i + k] = wf_masses[i].position[k];
            eq->root[3 * i + k] = wf_masses[i].root_point[k];
        }
        eq->nbr[4 * i] = wf_masses[i].span_in;
        eq->nbr[4 * i + 1] = wf_masses[i].span_out;
        eq->nbr[4 * i + 2] = wf_masses[i].chord_prev;
        eq->nbr[4 * i + 3] = wf_masses[i].chord_next;
    }
    eq->free_ax[0] = WF_FREE_X;
    eq->free_ax[1] = WF_FREE_Y;
    eq->free_ax[2] = WF_FREE_Z;
    if (!(eq->m_t > 0.0)) {
        snprintf(why, n, "the total mass is %g kg at the tunables given: it must be positive", eq->m_t);
        return -1;
    }
    /* masses, drags and stiffnesses were checked by wf_check_physical */
    for (k = 0; k < 3; ++k) {
        eq->c0[k] = 0.0;
        for (i = 0; i < WF_NM; ++i) {
            eq->c0[k] += eq->pos[3 * i + k] * (eq->mass[i] / eq->m_t);
        }
    }
    return 0;
}

/* out = m v, m row-major 3 x 3. */
static void wf_m3v(const double *m, const double *v, double *out)
{
    int r;
    for (r = 0; r < 3; ++r) {
        out[r] = m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2];
    }
}

/* out = m^T v. */
static void wf_m3tv(const double *m, const double *v, double *out)
{
    int c;
    for (c = 0; c < 3; ++c) {
        out[c] = m[c] * v[0] + m[3 + c] * v[1] + m[6 + c] * v[2];
    }
}

static void wf_cross(const double *a, const double *b, double *out)
{
    const double x = a[1] * b[2] - a[2] * b[1];
    const double y = a[2] * b[0] - a[0] * b[2];
    const double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* c = a b (3 x 3, row-major). */
static void wf_m3m(const double *a, const double *b, double *c)
{
    int r, k;
    for (r = 0; r < 3; ++r) {
        for (k = 0; k < 3; ++k) {
            c[3 * r + k] = a[3 * r] * b[k] + a[3 * r + 1] * b[3 + k] + a[3 * r + 2] * b[6 + k];
        }
    }
}

/* Everything that depends on th alone: the pose, the body points, the normals' drag. */
static void wf_at(wf_equations *eq, const double *theta)
{
    double zeta = 0.0;
    int i, k;
    for (i = 0; i < WF_NM; ++i) {
        zeta += (eq->mass[i] / eq->m_t) * theta[i];
    }
    for (k = 0; k < 3; ++k) {
        eq->phi[k] = WF_ROT ? theta[WF_NM + k] : 0.0;
    }
    {
        const double sa = sin(eq->phi[0]), ca = cos(eq->phi[0]);
        const double sb = sin(eq->phi[1]), cb = cos(eq->phi[1]);
        const double sg = sin(eq->phi[2]), cg = cos(eq->phi[2]);
        const double rz[9] = {ca, -sa, 0.0, sa, ca, 0.0, 0.0, 0.0, 1.0};
        const double ry[9] = {cb, 0.0, sb, 0.0, 1.0, 0.0, -sb, 0.0, cb};
        const double rx[9] = {1.0, 0.0, 0.0, 0.0, cg, -sg, 0.0, sg, cg};
        double t[9];
        wf_m3m(rz, ry, t);
        wf_m3m(t, rx, eq->rot);
        if (WF_ROT) {
            const double e[9] = {-sb, 0.0, 1.0, cb * sg, cg, 0.0, cb * cg, -sg, 0.0};
            memcpy(eq->e, e, sizeof e);
        } else {
            memset(eq->e, 0, sizeof eq->e);
        }
    }
    eq->c[0] = eq->c0[0];
    eq->c[1] = eq->c0[1];
    eq->c[2] = eq->c0[2] + zeta;
    for (i = 0; i < WF_NM; ++i) {
        eq->pt[3 * i] = eq->pos[3 * i];
        eq->pt[3 * i + 1] = eq->pos[3 * i + 1];
        eq->pt[3 * i + 2] = eq->pos[3 * i + 2] + theta[i];
    }
    for (i = 0; i < WF_NM; ++i) {
        const int *nb = eq->nbr + 4 * i;
        const double *here = eq->pt + 3 * i;
        double inner[3], ts[3], tc[3], cr[3], norm, s;
        int r, q;
        for (k = 0; k < 3; ++k) {
            inner[k] = nb[0] >= 0 ? eq->pt[3 * nb[0] + k] : eq->root[3 * i + k];
        }
        for (k = 0; k < 3; ++k) {
            ts[k] = (nb[1] >= 0 ? eq->pt[3 * nb[1] + k] : here[k]) - inner[k];
        }
        for (k = 0; k < 3; ++k) {
            if (nb[2] >= 0 && nb[3] >= 0) {
                tc[k] = eq->pt[3 * nb[3] + k] - eq->pt[3 * nb[2] + k];
            } else if (nb[3] >= 0) {
                tc[k] = eq->pt[3 * nb[3] + k] - here[k];
            } else if (nb[2] >= 0) {
                tc[k] = here[k] - eq->pt[3 * nb[2] + k];
            } else {
                tc[k] = k == 1 ? 1.0 : 0.0;
            }
        }
        wf_cross(ts, tc, cr);
        norm = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        s = eq->side[i] / norm;
        for (k = 0; k < 3; ++k) {
            cr[k] *= s;
        }
        for (r = 0; r < 3; ++r) {
            for (q = 0; q < 3; ++q) {
                const double nn = cr[r] * cr[q];
                eq->drag[9 * i + 3 * r + q] = nn * eq->cn[i] + ((r == q ? 1.0 : 0.0) - nn) * eq->ct[i];
            }
        }
    }
}

/* The velocities at the current th for the rates qdot (over q): the masses' into eq->vm,
   the body centre's, w and phi'. */
static void wf_velocities(wf_equations *eq, const double *qdot, double *body, double *omega, double *phi_dot)
{
    double zeta_dot = 0.0, rt_dot[3] = {0.0, 0.0, 0.0}, t[3], t2[3];
    int i, k, c;
    for (i = 0; i < WF_NM; ++i) {
        zeta_dot += (eq->mass[i] / eq->m_t) * qdot[i];
    }
    for (k = 0; k < 3; ++k) {
        phi_dot[k] = WF_ROT ? qdot[WF_NM + k] : 0.0;
    }
    wf_m3v(eq->e, phi_dot, omega);
    for (c = 0; c < WF_NR; ++c) {
        rt_dot[wf_axes[c]] = qdot[WF_NT + c];
    }
    /* r_b' = F (r_t' - R (w x c + zeta' e_z)) */
    wf_cross(omega, eq->c, t);
    t[2] += zeta_dot;
    wf_m3v(eq->rot, t, t2);
    for (k = 0; k < 3; ++k) {
        body[k] = eq->free_ax[k] ? rt_dot[k] - t2[k] : 0.0;
    }
    for (i = 0; i < WF_NM; ++i) {
        wf_cross(omega, eq->pt + 3 * i, t);
        t[2] += qdot[i];
        wf_m3v(eq->rot, t, t2);
        for (k = 0; k < 3; ++k) {
            eq->vm[3 * i + k] = body[k] + t2[k];
        }
    }
}

/* out (over q) = sum_i W_i^T f_i + W_b^T f_b + E^T tau for the forces eq->fm on the masses,
   f_b on the body centre (inertial) and the body-frame torque tau. */
static void wf_generalized_force(wf_equations *eq, const double *fb, const double *tau, double *out)
{
    const double ez[3] = {0.0, 0.0, 1.0};
    double a[3], total[3], moment[3], t[3], t2[3], gsum[WF_NG];
    int i, k, c;
    wf_m3v(eq->rot, ez, a);
    for (k = 0; k < 3; ++k) {
        total[k] = fb[k];
        moment[k] = tau[k];
    }
    for (i = 0; i < WF_NM; ++i) {
        const double *f = eq->fm + 3 * i;
        out[i] = a[0] * f[0] + a[1] * f[1] + a[2] * f[2];
        for (k = 0; k < 3; ++k) {
            total[k] += f[k];
        }
        wf_m3tv(eq->rot, f, t);
        wf_cross(eq->pt + 3 * i, t, t2);
        for (k = 0; k < 3; ++k) {
            moment[k] += t2[k];
        }
    }
    /* G_b^T total: column 0 is -F R e_z, columns 1..3 F R [c]x E, then the unit columns of r_t */
    gsum[0] = 0.0;
    for (k = 0; k < 3; ++k) {
        if (eq->free_ax[k]) {
            gsum[0] -= a[k] * total[k];
        }
    }
    if (WF_ROT) {
        double ft[3], rtf[3], cxe[3];
        for (k = 0; k < 3; ++k) {
            ft[k] = eq->free_ax[k] ? total[k] : 0.0;
        }
        /* (F R [c]x E)^T ft = E^T [c]x^T R^T ft = -E^T (c x (R^T ft)) */
        wf_m3tv(eq->rot, ft, rtf);
        wf_cross(eq->c, rtf, cxe);
        for (k = 0; k < 3; ++k) {
            cxe[k] = -cxe[k];
        }
        wf_m3tv(eq->e, cxe, t);
        for (k = 0; k < 3; ++k) {
            gsum[1 + k] = t[k];
        }
    }
    for (c = 0; c < WF_NR; ++c) {
        gsum[1 + 3 * WF_ROT + c] = total[wf_axes[c]];
    }
    for (i = 0; i < WF_NM; ++i) {
        out[i] += (eq->mass[i] / eq->m_t) * gsum[0];
    }
    if (WF_ROT) {
        wf_m3tv(eq->e, moment, t);
        for (k = 0; k < 3; ++k) {
            out[WF_NM + k] = gsum[1 + k] + t[k];
        }
    }
    for (c = 0; c < WF_NR; ++c) {
        out[WF_NT + c] = gsum[1 + 3 * WF_ROT + c];
    }
}

/* out = M(th) x at the current th. */
static void wf_inertia_mul(wf_equations *eq, const double *x, double *out)
{
    double body[3], omega[3], phi_dot[3], fb[3], tau[3];
    int i, k;
    wf_velocities(eq, x, body, omega, phi_dot);
    for (i = 0; i < WF_NM; ++i) {
        for (k = 0; k < 3; ++k) {
            eq->fm[3 * i + k] = eq->vm[3 * i + k] * eq->mass[i];
        }
    }
    for (k = 0; k < 3; ++k) {
        tau[k] = eq->body[1 + k] * omega[k];
        fb[k] = body[k] * eq->body[0];
    }
    wf_generalized_force(eq, fb, tau, out);
}

/* out = R(th) qdot (minus the fluid and body-drag force) at the current th. */
static void wf_damping_mul(wf_equations *eq, const double *qdot, double *out)
{
    double body[3], omega[3], phi_dot[3], fb[3], t[3], t2[3];
    const double zero[3] = {0.0, 0.0, 0.0};
    int i, k;
    wf_velocities(eq, qdot, body, omega, phi_dot);
    for (i = 0; i < WF_NM; ++i) {
        wf_m3tv(eq->rot, eq->vm + 3 * i, t);
        wf_m3v(eq->drag + 9 * i, t, t2);
        wf_m3v(eq->rot, t2, eq->fm + 3 * i);
    }
    wf_m3tv(eq->rot, body, t);
    for (k = 0; k < 3; ++k) {
        t2[k] = eq->body[4 + k] * t[k];
    }
    wf_m3v(eq->rot, t2, fb);
    wf_generalized_force(eq, fb, zero, out);
}

/* out = h(th, qdot), the velocity-product force of Lagrange's equations, at the current th. */
static void wf_velocity_force(wf_equations *eq, const double *qdot, double *out)
{
    double body[3], w[3], pd[3], wdot0[3] = {0.0, 0.0, 0.0}, zeta_dot = 0.0, ab[3], acc[3], t[3], t2[3];
    double tau[3], jw[3], fb[3];
    int i, k;
    wf_velocities(eq, qdot, body, w, pd);
    if (WF_ROT) {
        const double sb = sin(eq->phi[1]), cb = cos(eq->phi[1]);
        const double sg = sin(eq->phi[2]), cg = cos(eq->phi[2]);
        const double ad = pd[0], bd = pd[1], gd = pd[2];
        wdot0[0] = -ad * bd * cb;
        wdot0[1] = -bd * gd * sg + ad * (-bd * sb * sg + gd * cb * cg);
        wdot0[2] = -bd * gd * cg + ad * (-bd * sb * cg - gd * cb * sg);
    }
    for (i = 0; i < WF_NM; ++i) {
        zeta_dot += (eq->mass[i] / eq->m_t) * qdot[i];
    }
    /* accel(pt, zd) = w0' x pt + w x (w x pt) + 2 zd (w x e_z) */
#define WF_ACCEL(pt, zd, out_)                                                                                        \
    do {                                                                                                               \
        double a1_[3], a2_[3], a3_[3];                                                                                 \
        wf_cross(wdot0, (pt), a1_);                                                                                    \
        wf_cross(w, (pt), a2_);                                                                                        \
        wf_cross(w, a2_, a3_);                                                                                         \
        (out_)[0] = a1_[0] + a3_[0] + 2.0 * (zd) * w[1];                                                               \
        (out_)[1] = a1_[1] + a3_[1] - 2.0 * (zd) * w[0];                                                               \
        (out_)[2] = a1_[2] + a3_[2];                                                                                   \
    } while (0)
    WF_ACCEL(eq->c, zeta_dot, acc);
    wf_m3v(eq->rot, acc, t);
    for (k = 0; k < 3; ++k) {
        ab[k] = eq->free_ax[k] ? -t[k] : 0.0;
    }
    for (i = 0; i < WF_NM; ++i) {
        WF_ACCEL(eq->pt + 3 * i, qdot[i], acc);
        wf_m3v(eq->rot, acc, t2);
        for (k = 0; k < 3; ++k) {
            eq->fm[3 * i + k] = (ab[k] + t2[k]) * eq->mass[i];
        }
    }
#undef WF_ACCEL
    for (k = 0; k < 3; ++k) {
        jw[k] = eq->body[1 + k] * w[k];
    }
    wf_cross(w, jw, t);
    for (k = 0; k < 3; ++k) {
        tau[k] = eq->body[1 + k] * wdot0[k] + t[k];
        fb[k] = ab[k] * eq->body[0];
    }
    wf_generalized_force(eq, fb, tau, out);
}

/* out (over th) += s K th: K = T_tau^T diag(k_j) T_tau over the joints' stencils. */
static void wf_stiffness_add(const wf_equations *eq, double s, const double *theta, double *out)
{
    int j, p;
    for (j = 0; j < WF_N_JOINTS; ++j) {
        const int p0 = wf_joints[j].stencil_start, p1 = p0 + wf_joints[j].stencil_len;
        double a = 0.0;
        for (p = p0; p < p1; ++p) {
            a += wf_stencil_coeff[p] * theta[wf_stencil_mass[p]];
        }
        for (p = p0; p < p1; ++p) {
            out[wf_stencil_mass[p]] += s * eq->jk[j] * a * wf_stencil_coeff[p];
        }
    }
}

static void wf_eq_input_force(wf_equations *eq, const double *u, double *bu)
{
    int a, p;
    (void)eq;
    memset(bu, 0, sizeof(double) * WF_NT);
    for (a = 0; a < WF_NU; ++a) {
        const int j = wf_actuators[a];
        const int p0 = wf_joints[j].stencil_start, p1 = p0 + wf_joints[j].stencil_len;
        for (p = p0; p < p1; ++p) {
            bu[wf_stencil_mass[p]] += wf_stencil_coeff[p] * u[a];
        }
    }
}

/* The forces but inertia, h(th, q') + R(th) q' + s K th - B u, over q, at th (into r). */
static void wf_other_forces(wf_equations *eq, double s, const double *theta, const double *x, const double *bu,
                            double *r)
{
    int i;
    wf_at(eq, theta);
    wf_velocity_force(eq, x, r);
    wf_damping_mul(eq, x, eq->f);
    for (i = 0; i < WF_NX; ++i) {
        r[i] += eq->f[i];
    }
    for (i = 0; i < WF_NT; ++i) {
        r[i] -= bu[i];
    }
    wf_stiffness_add(eq, s, theta, r);
}

/* r = M(th_m) delta + h (h(th_m, x_m) + R(th_m) x_m + s K th_m - B u). */
static void wf_eq_residual(wf_equations *eq, double h, double s, const double *thm, const double *xm,
                           const double *delta, const double *bu, double *r)
{
    int i;
    wf_other_forces(eq, s, thm, xm, bu, r);
    wf_inertia_mul(eq, delta, eq->f);
    for (i = 0; i < WF_NX; ++i) {
        r[i] = eq->f[i] + h * r[i];
    }
}

/* M(th_m) + h/2 R(th_m) + h^2/4 s K: the Jacobian without the velocity-product force's and
   the normals' drift (as in wingc's simulator: Newton converges with it, the residual is
   exact). */
static int wf_eq_jacobian(wf_equations *eq, double h, double s, const double *thm, const double *xm, double *m)
{
    double *e = eq->col, *out = eq->col + WF_NX;
    int i, j, p, q;
    (void)xm;
    wf_at(eq, thm);
    memset(e, 0, sizeof(double) * WF_NX);
    for (j = 0; j < WF_NX; ++j) {
        e[j] = 1.0;
        wf_inertia_mul(eq, e, out);
        wf_damping_mul(eq, e, eq->f);
        e[j] = 0.0;
        for (i = 0; i < WF_NX; ++i) {
            m[i * WF_NX + j] = out[i] + 0.5 * h * eq->f[i];
        }
    }
    for (j = 0; j < WF_N_JOINTS; ++j) {
        const double w = 0.25 * h * h * s * eq->jk[j];
        const int p0 = wf_joints[j].stencil_start, p1 = p0 + wf_joints[j].stencil_len;
        for (p = p0; p < p1; ++p) {
            for (q = p0; q < p1; ++q) {
                m[wf_stencil_mass[p] * WF_NX + wf_stencil_mass[q]] += w * wf_stencil_coeff[p] * wf_stencil_coeff[q];
            }
        }
    }
    return 0;
}

/* G_b (3 x WF_NG, row-major): the body centre's velocity per global rate g = (zeta, phi, r_t),
   r_b' = G_b g'. Column 0 is -F R e_z, columns 1..3 F R [c]x E, then a unit column per free
   translation. */
static void wf_g_body(const wf_equations *eq, double *gb)
{
    int r, k, c;
    memset(gb, 0, sizeof(double) * 3 * WF_NG);
    for (r = 0; r < 3; ++r) {
        gb[r * WF_NG] = eq->free_ax[r] ? -eq->rot[3 * r + 2] : 0.0;
    }
    if (WF_ROT) {
        const double cx[9] = {0.0, -eq->c[2], eq->c[1], eq->c[2], 0.0, -eq->c[0], -eq->c[1], eq->c[0], 0.0};
        double rc[9], rce[9];
        wf_m3m(eq->rot, cx, rc);
        wf_m3m(rc, eq->e, rce);
        for (r = 0; r < 3; ++r) {
            for (k = 0; k < 3; ++k) {
                gb[r * WF_NG + 1 + k] = eq->free_ax[r] ? rce[3 * r + k] : 0.0;
            }
        }
    }
    for (c = 0; c < WF_NR; ++c) {
        gb[wf_axes[c] * WF_NG + 1 + 3 * WF_ROT + c] = 1.0;
    }
}

/* q'' = M(th)^{-1} (B u - h(th, q') - R(th) q' - s K th), with M in its structured form
   M = D + H Pi + Pi^T H^T + Pi^T C_g Pi (wing_runtime::nonlinear::StructuredMatrix): D the
   masses m_i, H one row m_i G_i^T a per mass, C_g = sum m_i G_i^T G_i + m_b G_b^T G_b
   + E^T J_b E, Pi the map to g. Writing it as D' + U S U^T (D' with 1 on the rows of the
   angles and translations, U = [H~ Pi^T], S = [[0 I] [I C_g - P]]) the Woodbury identity
   solves it in O(n WF_NG^2). */
static int wf_eq_accelerations(wf_equations *eq, double s, const double *theta, const double *x, const double *bu,
                               double *acc)
{
    enum { K = WF_NG, K2 = 2 * WF_NG };
    const double ez[3] = {0.0, 0.0, 1.0};
    double gb[3 * WF_NG], cg[WF_NG * WF_NG], a[3], small[K2 * K2], rhs[K2];
    double *h = eq->hrows;
    int i, r, c, k, p;
    int piv[K2];
    wf_other_forces(eq, s, theta, x, bu, acc);
    for (i = 0; i < WF_NX; ++i) {
        acc[i] = -acc[i];
    }
    wf_g_body(eq, gb);
    wf_m3v(eq->rot, ez, a);
    memset(cg, 0, sizeof cg);
    for (i = 0; i < WF_NM; ++i) {
        double gi[3 * WF_NG];
        const double m = eq->mass[i];
        memcpy(gi, gb, sizeof gi);
        if (WF_ROT) {
            const double *pt = eq->pt + 3 * i;
            const double px[9] = {0.0, -pt[2], pt[1], pt[2], 0.0, -pt[0], -pt[1], pt[0], 0.0};
            double rp[9], rpe[9];
            wf_m3m(eq->rot, px, rp);
            wf_m3m(rp, eq->e, rpe);
            for (r = 0; r < 3; ++r) {
                for (k = 0; k < 3; ++k) {
                    gi[r * WF_NG + 1 + k] -= rpe[3 * r + k];
                }
            }
        }
        for (c = 0; c < K; ++c) {
            h[i * K + c] = m * (gi[c] * a[0] + gi[WF_NG + c] * a[1] + gi[2 * WF_NG + c] * a[2]);
            for (k = 0; k < K; ++k) {
                cg[c * K + k] += m * (gi[c] * gi[k] + gi[WF_NG + c] * gi[WF_NG + k] + gi[2 * WF_NG + c] * gi[2 * WF_NG + k]);
            }
        }
    }
    for (c = 0; c < K; ++c) {
        for (k = 0; k < K; ++k) {
            cg[c * K + k] += eq->body[0] * (gb[c] * gb[k] + gb[WF_NG + c] * gb[WF_NG + k] + gb[2 * WF_NG + c] * gb[2 * WF_NG + k]);
        }
    }
    if (WF_ROT) {
        for (c = 0; c < 3; ++c) {
            for (k = 0; k < 3; ++k) {
                double acc_ = 0.0;
                for (p = 0; p < 3; ++p) {
                    acc_ += eq->e[3 * p + c] * eq->body[1 + p] * eq->e[3 * p + k];
                }
                cg[(1 + c) * K + 1 + k] += acc_;
            }
        }
    }
    /* y = D'^{-1} b, and U^T y; U's columns: H~ e_c (c < K), then Pi^T e_c */
#define WF_U(col, row) ((col) < K ? ((row) < WF_NM ? h[(row) * K + (col)] : 0.0) \
                                  : ((col) == K ? ((row) < WF_NM ? eq->mass[row] / eq->m_t : 0.0) \
                                                : ((row) == WF_NM + (col) - K - 1 ? 1.0 : 0.0)))
    for (i = 0; i < WF_NM; ++i) {
        acc[i] /= eq->mass[i];
    }
    /* S^{-1} + U^T D'^{-1} U, with S^{-1} = [[-(C_g - P) I] [I 0]] */
    for (r = 0; r < K2; ++r) {
        for (c = 0; c < K2; ++c) {
            double v = 0.0;
            if (r < K && c < K) {
                v = -(cg[r * K + c] - (r == c && r > 0 ? 1.0 : 0.0));
            } else if (r - K == c || c - K == r) {
                v = 1.0;
            }
            small[r * K2 + c] = v;
        }
    }
    for (r = 0; r < K2; ++r) {
        double t = 0.0;
        for (i = 0; i < WF_NM; ++i) {
            t += WF_U(r, i) * acc[i];
        }
        for (i = WF_NM; i < WF_NX; ++i) {
            t += WF_U(r, i) * acc[i];
        }
        rhs[r] = t;
        for (c = 0; c < K2; ++c) {
            double v = 0.0;
            for (i = 0; i < WF_NM; ++i) {
                v += WF_U(r, i) * WF_U(c, i) / eq->mass[i];
            }
            for (i = WF_NM; i < WF_NX; ++i) {
                v += WF_U(r, i) * WF_U(c, i);
            }
            small[r * K2 + c] += v;
        }
    }
    if (wf_lu(small, piv, K2) != 0) {
        return -1;
    }
    wf_lu_solve(small, piv, K2, rhs);
    /* x = y - D'^{-1} U z */
    for (i = 0; i < WF_NX; ++i) {
        double t = 0.0;
        for (c = 0; c < K2; ++c) {
            t += WF_U(c, i) * rhs[c];
        }
        acc[i] -= i < WF_NM ? t / eq->mass[i] : t;
    }
#undef WF_U
    return 0;
}

#endif /* WINGC_FMU_EQUATIONS_H */
