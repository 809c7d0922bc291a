/* The equations of a wingc bilinear plant, the bilinear model (7) of the whole lattice, for
 * the lattice core (wingc_fmu_core.h, which documents the interface); in the FMU it is
 * sources/wingc_fmu_equations.h. See docs/fmi.md of wingc.
 *
 *   J0 th'' + D th' + s K th + sum_c L_c(th) v_c = B u
 *   m_t v_c' + L_c(th) . th' + sum_e Q_ce(th) v_e = 0
 *
 * with L_c(th) = L0 e_c + l1_c th and Q_ce(th) = r0 + r_grad . th + 1/2 th^T r_hess th,
 * every matrix over th held as its sparse core C in the form E^T C E, E = [I ; mu^T]
 * (docs/model.md of wingc). The matrices are evaluated from the model's generated C header
 * (included by wingc_fmu_config.h) at the FMU's tunable parameters.
 */
#ifndef WINGC_FMU_EQUATIONS_H
#define WINGC_FMU_EQUATIONS_H

/* rows of a core: th and zeta = mu . th */
#define WF_NE (WF_NT + 1)
/* entries of Q: free axis pairs */
#define WF_NQ (WF_NR * WF_NR)
#define WF_NQ_LEN (WF_NQ > 0 ? WF_NQ : 1)

static double wf_dot(const double *a, const double *b, int n)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        acc += a[i] * b[i];
    }
    return acc;
}

/* The bilinear plant at its tunables. */
typedef struct {
    double *mu;                /* mu_a = m_a / m_t over th */
    double m_t;                /* total mass, kg */
    wf_csc j0, k, d, b, l0;
    wf_csc l1[WF_NR_LEN];      /* per free axis c: core of d R_{th, r_c} / d th */
    wf_csc rh[WF_NQ_LEN];      /* per pair (c, e): core of the Hessian of R_ce */
    double r0[WF_NQ_LEN];      /* R_rr(0), row-major */
    double *rg;                /* per pair: the gradient of R_ce over th (WF_NT each) */
    double *l0d;               /* per free axis: L(0) e_c over th (WF_NT each) */
    double *j0lu;              /* LU of J0 (WF_NT^2), for the accelerations */
    int *j0piv;
    double *work;              /* scratch */
} wf_equations;

/* scratch vectors inside eq->work */
#define WF_W_XE(eq) ((eq)->work)
#define WF_W_YE(eq) ((eq)->work + WF_NE)
#define WF_W_A(eq) ((eq)->work + 2 * WF_NE)
#define WF_W_B(eq) ((eq)->work + 3 * WF_NE)
#define WF_W_LC(eq) ((eq)->work + 4 * WF_NE)
#define WF_W_Q(eq) ((eq)->work + 4 * WF_NE + WF_NR_LEN * WF_NT)
#define WF_WORK_LEN (4 * WF_NE + WF_NR_LEN * WF_NT + WF_NQ_LEN)

static void wf_eq_release(wf_equations *eq)
{
    int c;
    free(eq->mu);
    free(eq->j0.val);
    free(eq->k.val);
    free(eq->d.val);
    free(eq->b.val);
    free(eq->l0.val);
    for (c = 0; c < WF_NR_LEN; ++c) {
        free(eq->l1[c].val);
    }
    for (c = 0; c < WF_NQ_LEN; ++c) {
        free(eq->rh[c].val);
    }
    free(eq->rg);
    free(eq->l0d);
    free(eq->j0lu);
    free(eq->j0piv);
    free(eq->work);
    memset(eq, 0, sizeof *eq);
}

/* y = E^T C E x (C a core over (th, zeta)), or with `transpose` y = E^T C^T E x. */
static void wf_core_mul(wf_equations *eq, const wf_csc *c, const double *x, double *y, int transpose)
{
    double *xe = WF_W_XE(eq), *ye = WF_W_YE(eq);
    double zeta = 0.0;
    int i, j, p;
    for (i = 0; i < WF_NT; ++i) {
        xe[i] = x[i];
        zeta += eq->mu[i] * x[i];
    }
    xe[WF_NT] = zeta;
    if (transpose) {
        for (j = 0; j < WF_NE; ++j) {
            double acc = 0.0;
            for (p = c->col_ptr[j]; p < c->col_ptr[j + 1]; ++p) {
                acc += c->val[p] * xe[c->row_idx[p]];
            }
            ye[j] = acc;
        }
    } else {
        memset(ye, 0, sizeof(double) * WF_NE);
        for (j = 0; j < WF_NE; ++j) {
            for (p = c->col_ptr[j]; p < c->col_ptr[j + 1]; ++p) {
                ye[c->row_idx[p]] += c->val[p] * xe[j];
            }
        }
    }
    for (i = 0; i < WF_NT; ++i) {
        y[i] = ye[i] + eq->mu[i] * ye[WF_NT];
    }
}

/* M += alpha E^T C E, M the leading WF_NT x WF_NT block of a row-major matrix with ld columns. */
static void wf_core_dense_add(const wf_equations *eq, const wf_csc *c, double alpha, double *m, int ld)
{
    int i, j, p;
    for (j = 0; j < WF_NE; ++j) {
        for (p = c->col_ptr[j]; p < c->col_ptr[j + 1]; ++p) {
            const int r = c->row_idx[p];
            const double v = alpha * c->val[p];
            if (r < WF_NT && j < WF_NT) {
                m[r * ld + j] += v;
            } else if (r < WF_NT) {
                for (i = 0; i < WF_NT; ++i) {
                    m[r * ld + i] += v * eq->mu[i];
                }
            } else if (j < WF_NT) {
                for (i = 0; i < WF_NT; ++i) {
                    m[i * ld + j] += v * eq->mu[i];
                }
            } else {
                for (i = 0; i < WF_NT; ++i) {
                    int k;
                    for (k = 0; k < WF_NT; ++k) {
                        m[i * ld + k] += v * eq->mu[i] * eq->mu[k];
                    }
                }
            }
        }
    }
}

/* Evaluates the model's matrices at the tunables and factors J0. */
static int wf_eq_build(wf_equations *eq, const double *tun, char *why, size_t n)
{
    wf_params p = wf_params_default();
    double *mass = NULL, *grad = NULL, *r0 = NULL;
    int c, e, i, j;
    char name[32];
    memset(eq, 0, sizeof *eq);
    wf_params_from_array(&p, tun);
    if (wf_check_physical(&p, why, n) != 0) {
        return -1;
    }
    eq->rg = (double *)calloc((size_t)WF_NQ_LEN * WF_NT, sizeof(double));
    eq->l0d = (double *)calloc((size_t)WF_NR_LEN * WF_NT, sizeof(double));
    eq->j0lu = (double *)calloc((size_t)WF_NT * WF_NT, sizeof(double));
    eq->j0piv = (int *)malloc(sizeof(int) * (size_t)WF_NT);
    eq->work = (double *)calloc((size_t)WF_WORK_LEN, sizeof(double));
    if (eq->rg == NULL || eq->l0d == NULL || eq->j0lu == NULL || eq->j0piv == NULL || eq->work == NULL) {
        snprintf(why, n, "out of memory: the bilinear plant of %d coordinates needs %.0f MB", WF_NT,
                 8e-6 * (double)WF_NT * WF_NT);
        return -1;
    }
    if (wf_eval("mu", &p, WF_NT, 1, 0, NULL, &eq->mu, why, n) != 0 ||
        wf_eval("total_mass", &p, 1, 1, 0, NULL, &mass, why, n) != 0 ||
        wf_eval("j0", &p, WF_NE, WF_NE, 1, &eq->j0, NULL, why, n) != 0 ||
        wf_eval("k", &p, WF_NE, WF_NE, 1, &eq->k, NULL, why, n) != 0 ||
        wf_eval("d", &p, WF_NE, WF_NE, 1, &eq->d, NULL, why, n) != 0 ||
        wf_eval("b", &p, WF_NT, WF_NU, 1, &eq->b, NULL, why, n) != 0 ||
        wf_eval("l0", &p, WF_NE, WF_NR, 1, &eq->l0, NULL, why, n) != 0 ||
        wf_eval("r0", &p, WF_NQ, 1, 0, NULL, &r0, why, n) != 0) {
        free(mass);
        return -1;
    }
    eq->m_t = mass[0];
    free(mass);
    for (e = 0; e < WF_NQ; ++e) {
        eq->r0[e] = r0[e];
    }
    free(r0);
    for (c = 0; c < WF_NR; ++c) {
        snprintf(name, sizeof name, "l1_%c", wf_axis_letters[wf_axes[c]]);
        if (wf_eval(name, &p, WF_NE, WF_NE, 1, &eq->l1[c], NULL, why, n) != 0) {
            return -1;
        }
        for (e = 0; e < WF_NR; ++e) {
            const int q = c * WF_NR + e;
            snprintf(name, sizeof name, "r_hess_%c%c", wf_axis_letters[wf_axes[c]], wf_axis_letters[wf_axes[e]]);
            if (wf_eval(name, &p, WF_NE, WF_NE, 1, &eq->rh[q], NULL, why, n) != 0) {
                return -1;
            }
            snprintf(name, sizeof name, "r_grad_%c%c", wf_axis_letters[wf_axes[c]], wf_axis_letters[wf_axes[e]]);
            if (wf_eval(name, &p, WF_NE, 1, 0, NULL, &grad, why, n) != 0) {
                return -1;
            }
            /* the gradient over (th, zeta) expanded to th: g_a + mu_a g_zeta */
            for (i = 0; i < WF_NT; ++i) {
                eq->rg[q * WF_NT + i] = grad[i] + eq->mu[i] * grad[WF_NT];
            }
            free(grad);
            grad = NULL;
        }
    }
    /* L(0) = E^T C over th */
    for (c = 0; c < WF_NR; ++c) {
        for (j = eq->l0.col_ptr[c]; j < eq->l0.col_ptr[c + 1]; ++j) {
            const int r = eq->l0.row_idx[j];
            if (r < WF_NT) {
                eq->l0d[c * WF_NT + r] += eq->l0.val[j];
            } else {
                for (i = 0; i < WF_NT; ++i) {
                    eq->l0d[c * WF_NT + i] += eq->mu[i] * eq->l0.val[j];
                }
            }
        }
    }
    if (!(eq->m_t > 0.0)) {
        snprintf(why, n, "the total mass is %g kg at the tunables given: it must be positive", eq->m_t);
        return -1;
    }
    /* a joint stiffness below zero shows as a negative diagonal entry of K's core */
    for (j = 0; j < WF_NT; ++j) {
        for (i = eq->k.col_ptr[j]; i < eq->k.col_ptr[j + 1]; ++i) {
            if (eq->k.row_idx[i] == j && eq->k.val[i] < 0.0) {
                snprintf(why, n, "the stiffness K has the negative diagonal entry %g at coordinate %d at the tunables "
                         "given: a negative stiffness has no rest state", eq->k.val[i], j);
                return -1;
            }
        }
    }
    wf_core_dense_add(eq, &eq->j0, 1.0, eq->j0lu, WF_NT);
    if (wf_lu(eq->j0lu, eq->j0piv, WF_NT) != 0) {
        snprintf(why, n, "the inertia J0 is singular at the tunables given");
        return -1;
    }
    return 0;
}

/* L_c(th) = L0 e_c + l1_c th for every free axis, into WF_W_LC (WF_NT per axis). */
static void wf_l_cols(wf_equations *eq, const double *theta)
{
    double *lc = WF_W_LC(eq);
    int c, i;
    for (c = 0; c < WF_NR; ++c) {
        wf_core_mul(eq, &eq->l1[c], theta, lc + c * WF_NT, 0);
        for (i = 0; i < WF_NT; ++i) {
            lc[c * WF_NT + i] += eq->l0d[c * WF_NT + i];
        }
    }
}

/* Q(th) into WF_W_Q (row-major over the free axes). */
static void wf_q(wf_equations *eq, const double *theta)
{
    double *q = WF_W_Q(eq), *h = WF_W_A(eq);
    int e;
    for (e = 0; e < WF_NQ; ++e) {
        wf_core_mul(eq, &eq->rh[e], theta, h, 0);
        q[e] = eq->r0[e] + wf_dot(eq->rg + e * WF_NT, theta, WF_NT) + 0.5 * wf_dot(theta, h, WF_NT);
    }
}

static void wf_eq_input_force(wf_equations *eq, const double *u, double *bu)
{
    int j, p;
    memset(bu, 0, sizeof(double) * WF_NT);
    for (j = 0; j < WF_NU; ++j) {
        for (p = eq->b.col_ptr[j]; p < eq->b.col_ptr[j + 1]; ++p) {
            bu[eq->b.row_idx[p]] += eq->b.val[p] * u[j];
        }
    }
}

/* The force of everything but inertia, f = B u - D th' - s K th - sum_c L_c v_c over th,
   and -(L_c . th' + Q v)_c over v, into f (WF_NX); L_c and Q are left in the scratch. */
static void wf_forces(wf_equations *eq, double s, const double *theta, const double *x, const double *bu, double *f)
{
    const double *w = x, *v = x + WF_NT;
    double *tmp = WF_W_B(eq);
    int i, c, e;
    wf_core_mul(eq, &eq->d, w, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        f[i] = bu[i] - tmp[i];
    }
    wf_core_mul(eq, &eq->k, theta, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        f[i] -= s * tmp[i];
    }
    wf_l_cols(eq, theta);
    wf_q(eq, theta);
    for (c = 0; c < WF_NR; ++c) {
        const double *l = WF_W_LC(eq) + c * WF_NT;
        double acc = wf_dot(l, w, WF_NT);
        for (i = 0; i < WF_NT; ++i) {
            f[i] -= l[i] * v[c];
        }
        for (e = 0; e < WF_NR; ++e) {
            acc += WF_W_Q(eq)[c * WF_NR + e] * v[e];
        }
        f[WF_NT + c] = -acc;
    }
}

/* r = (J0 delta_th - h f_th, m_t delta_v - h f_v) at the midpoint. */
static void wf_eq_residual(wf_equations *eq, double h, double s, const double *thm, const double *xm,
                           const double *delta, const double *bu, double *r)
{
    double *j0d = WF_W_A(eq);
    int i, c;
    wf_forces(eq, s, thm, xm, bu, r);
    wf_core_mul(eq, &eq->j0, delta, j0d, 0);
    for (i = 0; i < WF_NT; ++i) {
        r[i] = j0d[i] - h * r[i];
    }
    for (c = 0; c < WF_NR; ++c) {
        r[WF_NT + c] = eq->m_t * delta[WF_NT + c] - h * r[WF_NT + c];
    }
}

/* The residual's derivative in delta (th_m moves by h/4, x_m by 1/2 of it). */
static int wf_eq_jacobian(wf_equations *eq, double h, double s, const double *thm, const double *xm, double *m)
{
    const double *w = xm, *v = xm + WF_NT;
    double *tmp = WF_W_B(eq), *hth = WF_W_A(eq);
    const int ld = WF_NX;
    int i, c, e;
    memset(m, 0, sizeof(double) * (size_t)WF_NX * WF_NX);
    wf_core_dense_add(eq, &eq->j0, 1.0, m, ld);
    wf_core_dense_add(eq, &eq->d, 0.5 * h, m, ld);
    wf_core_dense_add(eq, &eq->k, 0.25 * h * h * s, m, ld);
    wf_l_cols(eq, thm);
    wf_q(eq, thm);
    for (c = 0; c < WF_NR; ++c) {
        const double *l = WF_W_LC(eq) + c * WF_NT;
        double *row = m + (size_t)(WF_NT + c) * ld;
        wf_core_dense_add(eq, &eq->l1[c], 0.25 * h * h * v[c], m, ld);
        wf_core_mul(eq, &eq->l1[c], w, tmp, 1);
        for (i = 0; i < WF_NT; ++i) {
            m[i * ld + WF_NT + c] = 0.5 * h * l[i];
            row[i] = 0.5 * h * l[i] + 0.25 * h * h * tmp[i];
        }
        for (e = 0; e < WF_NR; ++e) {
            const int q = c * WF_NR + e;
            wf_core_mul(eq, &eq->rh[q], thm, hth, 0);
            for (i = 0; i < WF_NT; ++i) {
                row[i] += 0.25 * h * h * v[e] * (eq->rg[q * WF_NT + i] + hth[i]);
            }
            row[WF_NT + e] = (c == e ? eq->m_t : 0.0) + 0.5 * h * WF_W_Q(eq)[q];
        }
    }
    return 0;
}

/* x' = (J0^{-1} f_th, f_v / m_t). */
static int wf_eq_accelerations(wf_equations *eq, double s, const double *theta, const double *x, const double *bu,
                               double *acc)
{
    int c;
    wf_forces(eq, s, theta, x, bu, acc);
    wf_lu_solve(eq->j0lu, eq->j0piv, WF_NT, acc);
    for (c = 0; c < WF_NR; ++c) {
        acc[WF_NT + c] /= eq->m_t;
    }
    return 0;
}

#endif /* WINGC_FMU_EQUATIONS_H */
