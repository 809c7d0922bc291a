/* The FMU instance of a wingc bilinear plant (the bilinear model (7) of the whole lattice)
 * and its equations, shared by the FMI 3 and FMI 2 glue (wingc_fmi3.c, wingc_fmi2.c); in
 * the FMU it is sources/wingc_fmu_core.h. It is the same for every model: what is the
 * model's comes from wingc_fmu_config.h (generated) and the model's generated C header,
 * which the configuration includes. See docs/fmi.md of wingc.
 *
 *   J0 th'' + D th' + s K th + sum_c L_c(th) v_c = B u
 *   m_t v_c' + L_c(th) . th' + sum_e Q_ce(th) v_e = 0,      r_c' = v_c
 *
 * with L_c(th) = L0 e_c + l1_c th and Q_ce(th) = r0 + r_grad . th + 1/2 th^T r_hess th,
 * every matrix over th held as its sparse core C in the form E^T C E, E = [I ; mu^T]
 * (docs/model.md of wingc). The matrices are evaluated from the model header at the FMU's
 * tunable parameters when initialization ends.
 *
 * Co-Simulation: a communication step of length h is one implicit-midpoint step, solved by
 * Newton's method with a dense LU of the step Jacobian that is reused over steps and
 * refreshed when the iteration slows down (the same steps as `wingc simulate --model
 * bilinear`). Model Exchange: the right-hand side with the continuous states
 * (th, th', v, r), th'' through a dense LU of J0 made once.
 *
 * Every failure (a bad parameter, a non-finite input, a step the integrator cannot take)
 * is logged through the importer's callback and returned as an error; nothing here aborts.
 */
#ifndef WINGC_FMU_CORE_H
#define WINGC_FMU_CORE_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wingc_fmu_config.h"

/* unknowns of a step: th' and the free translation velocities */
#define WF_NX (WF_NT + WF_NR)
/* number of continuous states: th, th', v, r */
#define WF_N_STATES (2 * WF_NT + 2 * WF_NR)
/* rows of a core: th and zeta = mu . th */
#define WF_NE (WF_NT + 1)
/* entries of Q: free axis pairs */
#define WF_NQ (WF_NR * WF_NR)
#define WF_NR_LEN (WF_NR > 0 ? WF_NR : 1)
#define WF_NQ_LEN (WF_NQ > 0 ? WF_NQ : 1)
#define WF_TUN_LEN (WF_N_TUNABLES > 0 ? WF_N_TUNABLES : 1)

/* Newton's method of a step (the values of `wingc simulate`'s stepper, with a tighter
   tolerance: the importer's result must not depend on how the iteration was stopped) */
#define WF_MAX_NEWTON 30
#define WF_NEWTON_TOL 1e-12
#define WF_JACOBIAN_REUSE 8
#define WF_SLOW_STEP_ITERATIONS 4
#define WF_STALL_RATIO 0.5
#define WF_STALL_TOLERANCE_FACTOR 300.0
#define WF_STALL_MIN_ITERATIONS 2

/* The importer's logger, wrapped by the glue: error = 1 for an error, 0 for information. */
typedef void (*wf_log_fn)(void *env, const char *instance, int error, const char *message);

/* A sparse matrix of the model header (pattern from the header, values owned). */
typedef struct {
    int nrows;
    int ncols;
    int nnz;
    const int *col_ptr;
    const int *row_idx;
    double *val;
} wf_csc;

/* One instance. */
typedef struct {
    double t;                  /* time, s */
    int initialized;           /* 1 once initialization is over: parameters are fixed */
    int ready;                 /* 1 when the matrices below belong to the current parameters */
    double u[WF_NU];           /* actuator torques, N m */
    double v0;                 /* parameter: initial forward speed, m/s */
    double k_scale;            /* parameter: factor on the stiffness */
    double tun[WF_TUN_LEN];    /* parameters: the model's tunables, declaration order */
    double theta[WF_NT];       /* th */
    double x[WF_NX];           /* th', v */
    double delta[WF_NX];       /* the last step's increment of x (the next step's predictor) */
    double pos[3];             /* centre-of-mass position, m (0 on fixed axes) */
    /* the model at the parameters */
    double *mu;                /* mu_a = m_a / m_t over th */
    double m_t;                /* total mass, kg */
    wf_csc j0, k, d, b, l0;
    wf_csc l1[WF_NR_LEN];      /* per free axis c: core of d R_{th, r_c} / d th */
    wf_csc rh[WF_NQ_LEN];      /* per pair (c, e): core of the Hessian of R_ce */
    double r0[WF_NQ_LEN];      /* R_rr(0), row-major */
    double *rg;                /* per pair: the gradient of R_ce over th (WF_NT each) */
    double *l0d;               /* per free axis: L(0) e_c over th (WF_NT each) */
    /* Newton and Model Exchange */
    double *jac;               /* the step Jacobian, then its LU (WF_NX^2) */
    int *piv;
    double jac_h;              /* the step size the Jacobian was made for (0: none) */
    int age;                   /* steps since the Jacobian was made */
    int last_it;               /* Newton iterations of the last step */
    double *j0lu;              /* LU of J0 (WF_NT^2), for Model Exchange */
    int *j0piv;
    double *work;              /* scratch */
    char name[128];            /* instance name, for the log */
    wf_log_fn log;
    void *env;
} wf_instance;

/* scratch vectors inside in->work */
#define WF_W_XE(in) ((in)->work)
#define WF_W_YE(in) ((in)->work + WF_NE)
#define WF_W_A(in) ((in)->work + 2 * WF_NE)
#define WF_W_B(in) ((in)->work + 3 * WF_NE)
#define WF_W_THM(in) ((in)->work + 4 * WF_NE)
#define WF_W_XM(in) ((in)->work + 5 * WF_NE)
#define WF_W_R(in) ((in)->work + 5 * WF_NE + WF_NX)
#define WF_W_START(in) ((in)->work + 5 * WF_NE + 2 * WF_NX)
#define WF_W_LC(in) ((in)->work + 5 * WF_NE + 3 * WF_NX)
#define WF_W_Q(in) ((in)->work + 5 * WF_NE + 3 * WF_NX + WF_NR_LEN * WF_NT)
#define WF_W_BU(in) ((in)->work + 5 * WF_NE + 3 * WF_NX + WF_NR_LEN * WF_NT + WF_NQ_LEN)
#define WF_WORK_LEN (5 * WF_NE + 3 * WF_NX + WF_NR_LEN * WF_NT + WF_NQ_LEN + WF_NT)

/* Logs a formatted message. */
static void wf_logf(wf_instance *in, int error, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    if (in == NULL || in->log == NULL) {
        return;
    }
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    in->log(in->env, in->name, error, buf);
}

/* Frees the matrices and the scratch of an instance (they are made again when needed). */
static void wf_release(wf_instance *in)
{
    int c;
    free(in->mu);
    free(in->j0.val);
    free(in->k.val);
    free(in->d.val);
    free(in->b.val);
    free(in->l0.val);
    for (c = 0; c < WF_NR_LEN; ++c) {
        free(in->l1[c].val);
    }
    for (c = 0; c < WF_NQ_LEN; ++c) {
        free(in->rh[c].val);
    }
    free(in->rg);
    free(in->l0d);
    free(in->jac);
    free(in->piv);
    free(in->j0lu);
    free(in->j0piv);
    free(in->work);
    in->mu = NULL;
    in->j0.val = in->k.val = in->d.val = in->b.val = in->l0.val = NULL;
    for (c = 0; c < WF_NR_LEN; ++c) {
        in->l1[c].val = NULL;
    }
    for (c = 0; c < WF_NQ_LEN; ++c) {
        in->rh[c].val = NULL;
    }
    in->rg = in->l0d = in->jac = in->j0lu = in->work = NULL;
    in->piv = in->j0piv = NULL;
    in->ready = 0;
    in->jac_h = 0.0;
}

/* The state at rest with the default parameters (the logger and name stay). */
static void wf_defaults(wf_instance *in)
{
    wf_params p = wf_params_default();
    double values[WF_TUN_LEN];
    int i;
    in->t = 0.0;
    in->initialized = 0;
    in->v0 = 0.0;
    in->k_scale = 1.0;
    values[0] = 0.0;
    wf_params_to_array(&p, values);
    for (i = 0; i < WF_TUN_LEN; ++i) {
        in->tun[i] = values[i];
    }
    memset(in->u, 0, sizeof in->u);
    memset(in->theta, 0, sizeof in->theta);
    memset(in->x, 0, sizeof in->x);
    memset(in->delta, 0, sizeof in->delta);
    memset(in->pos, 0, sizeof in->pos);
    in->age = 0;
    in->last_it = 0;
}

/* A new instance at rest with the default parameters (NULL when out of memory). */
static wf_instance *wf_new(const char *name, wf_log_fn log, void *env)
{
    wf_instance *in = (wf_instance *)calloc(1, sizeof(wf_instance));
    if (in == NULL) {
        return NULL;
    }
    in->log = log;
    in->env = env;
    snprintf(in->name, sizeof in->name, "%s", name != NULL ? name : "wingc");
    wf_defaults(in);
    return in;
}

/* Frees an instance of wf_new (NULL is allowed). */
static void wf_free(wf_instance *in)
{
    if (in != NULL) {
        wf_release(in);
        free(in);
    }
}

/* Back to the state after wf_new (the logger stays). */
static void wf_reset(wf_instance *in)
{
    wf_release(in);
    wf_defaults(in);
}

/* The array of the model header called `name`, or NULL. */
static const wf_array *wf_find(const char *name)
{
    int i;
    for (i = 0; i < WF_N_ARRAYS; ++i) {
        if (strcmp(wf_arrays[i].name, name) == 0) {
            return &wf_arrays[i];
        }
    }
    return NULL;
}

/* Evaluates the array `name` at p into a new buffer of its `len` values; checks its shape
   (nrows x ncols, sparse or dense) and that every value is finite. */
static int wf_eval(wf_instance *in, const char *name, const wf_params *p, int nrows, int ncols, int sparse,
                   wf_csc *out, double **dense)
{
    const wf_array *a = wf_find(name);
    double *val;
    int i;
    if (a == NULL || a->nrows != nrows || a->ncols != ncols || (a->col_ptr != NULL) != (sparse != 0)) {
        wf_logf(in, 1, "the model header has no array %s of %d x %d: the FMU's sources do not belong together",
                name, nrows, ncols);
        return -1;
    }
    val = (double *)malloc(sizeof(double) * (size_t)(a->len > 0 ? a->len : 1));
    if (val == NULL) {
        wf_logf(in, 1, "out of memory evaluating %s", name);
        return -1;
    }
    a->values(p, val);
    for (i = 0; i < a->len; ++i) {
        if (!isfinite(val[i])) {
            wf_logf(in, 1, "entry %d of %s is not finite at the tunables given: check the tunable parameters", i,
                    name);
            free(val);
            return -1;
        }
    }
    if (sparse) {
        out->nrows = a->nrows;
        out->ncols = a->ncols;
        out->nnz = a->len;
        out->col_ptr = a->col_ptr;
        out->row_idx = a->row_idx;
        out->val = val;
    } else {
        *dense = val;
    }
    return 0;
}

/* y = E^T C E x (C a core over (th, zeta)), or with `transpose` y = E^T C^T E x. */
static void wf_core_mul(wf_instance *in, const wf_csc *c, const double *x, double *y, int transpose)
{
    double *xe = WF_W_XE(in), *ye = WF_W_YE(in);
    double zeta = 0.0;
    int i, j, p;
    for (i = 0; i < WF_NT; ++i) {
        xe[i] = x[i];
        zeta += in->mu[i] * x[i];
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
        y[i] = ye[i] + in->mu[i] * ye[WF_NT];
    }
}

/* M += alpha E^T C E, M the leading WF_NT x WF_NT block of a row-major matrix with ld columns. */
static void wf_core_dense_add(const wf_instance *in, const wf_csc *c, double alpha, double *m, int ld)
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
                    m[r * ld + i] += v * in->mu[i];
                }
            } else if (j < WF_NT) {
                for (i = 0; i < WF_NT; ++i) {
                    m[i * ld + j] += v * in->mu[i];
                }
            } else {
                for (i = 0; i < WF_NT; ++i) {
                    int k;
                    for (k = 0; k < WF_NT; ++k) {
                        m[i * ld + k] += v * in->mu[i] * in->mu[k];
                    }
                }
            }
        }
    }
}

/* LU with partial pivoting of the n x n row-major matrix a, in place; -1 when singular. */
static int wf_lu(double *a, int *piv, int n)
{
    int i, j, k;
    for (k = 0; k < n; ++k) {
        int best = k;
        double big = fabs(a[k * n + k]);
        for (i = k + 1; i < n; ++i) {
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                best = i;
            }
        }
        if (!(big > 0.0) || !isfinite(big)) {
            return -1;
        }
        piv[k] = best;
        if (best != k) {
            for (j = 0; j < n; ++j) {
                double tmp = a[k * n + j];
                a[k * n + j] = a[best * n + j];
                a[best * n + j] = tmp;
            }
        }
        for (i = k + 1; i < n; ++i) {
            const double f = a[i * n + k] / a[k * n + k];
            a[i * n + k] = f;
            if (f != 0.0) {
                for (j = k + 1; j < n; ++j) {
                    a[i * n + j] -= f * a[k * n + j];
                }
            }
        }
    }
    return 0;
}

/* Solves with the factors of wf_lu, b overwritten by the solution. */
static void wf_lu_solve(const double *a, const int *piv, int n, double *b)
{
    int i, j;
    for (i = 0; i < n; ++i) {
        if (piv[i] != i) {
            double tmp = b[i];
            b[i] = b[piv[i]];
            b[piv[i]] = tmp;
        }
    }
    for (i = 1; i < n; ++i) {
        double acc = b[i];
        for (j = 0; j < i; ++j) {
            acc -= a[i * n + j] * b[j];
        }
        b[i] = acc;
    }
    for (i = n - 1; i >= 0; --i) {
        double acc = b[i];
        for (j = i + 1; j < n; ++j) {
            acc -= a[i * n + j] * b[j];
        }
        b[i] = acc / a[i * n + i];
    }
}

/* Checks the parameters; logs and returns -1 when one is out of range. */
static int wf_check_parameters(wf_instance *in)
{
    int i;
    if (!(isfinite(in->k_scale) && in->k_scale >= 0.0)) {
        wf_logf(in, 1, "stiffness_scale = %g: it must be a finite number >= 0 (a negative stiffness has no rest state)",
                in->k_scale);
        return -1;
    }
    if (!isfinite(in->v0)) {
        wf_logf(in, 1, "v0 = %g: the initial forward speed must be finite", in->v0);
        return -1;
    }
    for (i = 0; i < WF_N_TUNABLES; ++i) {
        if (!isfinite(in->tun[i])) {
            wf_logf(in, 1, "tunable_%s = %g: a tunable parameter must be a finite number", wf_tunable_names[i],
                    in->tun[i]);
            return -1;
        }
    }
    return 0;
}

/* Evaluates the model's matrices at the parameters and factors J0; -1 (logged) when the
   parameters give no valid model. */
static int wf_build(wf_instance *in)
{
    wf_params p = wf_params_default();
    double *mass = NULL, *grad = NULL;
    int c, e, i, j;
    char name[32];
    if (in->ready) {
        return 0;
    }
    wf_release(in);
    wf_params_from_array(&p, in->tun);
    in->rg = (double *)calloc((size_t)WF_NQ_LEN * WF_NT, sizeof(double));
    in->l0d = (double *)calloc((size_t)WF_NR_LEN * WF_NT, sizeof(double));
    in->jac = (double *)malloc(sizeof(double) * (size_t)WF_NX * WF_NX);
    in->piv = (int *)malloc(sizeof(int) * (size_t)WF_NX);
    in->j0lu = (double *)calloc((size_t)WF_NT * WF_NT, sizeof(double));
    in->j0piv = (int *)malloc(sizeof(int) * (size_t)WF_NT);
    in->work = (double *)calloc((size_t)WF_WORK_LEN, sizeof(double));
    if (in->rg == NULL || in->l0d == NULL || in->jac == NULL || in->piv == NULL || in->j0lu == NULL ||
        in->j0piv == NULL || in->work == NULL) {
        wf_logf(in, 1, "out of memory: the bilinear plant of %d coordinates needs %.0f MB", WF_NT,
                8e-6 * ((double)WF_NX * WF_NX + (double)WF_NT * WF_NT));
        wf_release(in);
        return -1;
    }
    if (wf_eval(in, "mu", &p, WF_NT, 1, 0, NULL, &in->mu) != 0 ||
        wf_eval(in, "total_mass", &p, 1, 1, 0, NULL, &mass) != 0 ||
        wf_eval(in, "j0", &p, WF_NE, WF_NE, 1, &in->j0, NULL) != 0 ||
        wf_eval(in, "k", &p, WF_NE, WF_NE, 1, &in->k, NULL) != 0 ||
        wf_eval(in, "d", &p, WF_NE, WF_NE, 1, &in->d, NULL) != 0 ||
        wf_eval(in, "b", &p, WF_NT, WF_NU, 1, &in->b, NULL) != 0 ||
        wf_eval(in, "l0", &p, WF_NE, WF_NR, 1, &in->l0, NULL) != 0) {
        free(mass);
        wf_release(in);
        return -1;
    }
    in->m_t = mass[0];
    free(mass);
    for (c = 0; c < WF_NR; ++c) {
        snprintf(name, sizeof name, "l1_%c", wf_axis_letters[wf_axes[c]]);
        if (wf_eval(in, name, &p, WF_NE, WF_NE, 1, &in->l1[c], NULL) != 0) {
            wf_release(in);
            return -1;
        }
    }
    {
        double *r0 = NULL;
        if (wf_eval(in, "r0", &p, WF_NQ, 1, 0, NULL, &r0) != 0) {
            wf_release(in);
            return -1;
        }
        for (e = 0; e < WF_NQ; ++e) {
            in->r0[e] = r0[e];
        }
        free(r0);
    }
    for (c = 0; c < WF_NR; ++c) {
        for (e = 0; e < WF_NR; ++e) {
            const int q = c * WF_NR + e;
            snprintf(name, sizeof name, "r_hess_%c%c", wf_axis_letters[wf_axes[c]], wf_axis_letters[wf_axes[e]]);
            if (wf_eval(in, name, &p, WF_NE, WF_NE, 1, &in->rh[q], NULL) != 0) {
                wf_release(in);
                return -1;
            }
            snprintf(name, sizeof name, "r_grad_%c%c", wf_axis_letters[wf_axes[c]], wf_axis_letters[wf_axes[e]]);
            if (wf_eval(in, name, &p, WF_NE, 1, 0, NULL, &grad) != 0) {
                wf_release(in);
                return -1;
            }
            /* the gradient over (th, zeta) expanded to th: g_a + mu_a g_zeta */
            for (i = 0; i < WF_NT; ++i) {
                in->rg[q * WF_NT + i] = grad[i] + in->mu[i] * grad[WF_NT];
            }
            free(grad);
            grad = NULL;
        }
    }
    /* L(0) = E^T C over th */
    for (c = 0; c < WF_NR; ++c) {
        for (j = in->l0.col_ptr[c]; j < in->l0.col_ptr[c + 1]; ++j) {
            const int r = in->l0.row_idx[j];
            if (r < WF_NT) {
                in->l0d[c * WF_NT + r] += in->l0.val[j];
            } else {
                for (i = 0; i < WF_NT; ++i) {
                    in->l0d[c * WF_NT + i] += in->mu[i] * in->l0.val[j];
                }
            }
        }
    }
    if (!(in->m_t > 0.0)) {
        wf_logf(in, 1, "the total mass is %g kg at the tunables given: it must be positive", in->m_t);
        wf_release(in);
        return -1;
    }
    /* a joint stiffness below zero shows as a negative diagonal entry of K's core */
    for (j = 0; j < WF_NT; ++j) {
        for (i = in->k.col_ptr[j]; i < in->k.col_ptr[j + 1]; ++i) {
            if (in->k.row_idx[i] == j && in->k.val[i] < 0.0) {
                wf_logf(in, 1, "the stiffness K has the negative diagonal entry %g at coordinate %d at the tunables "
                        "given: a negative stiffness has no rest state", in->k.val[i], j);
                wf_release(in);
                return -1;
            }
        }
    }
    wf_core_dense_add(in, &in->j0, 1.0, in->j0lu, WF_NT);
    if (wf_lu(in->j0lu, in->j0piv, WF_NT) != 0) {
        wf_logf(in, 1, "the inertia J0 is singular at the tunables given");
        wf_release(in);
        return -1;
    }
    in->ready = 1;
    in->jac_h = 0.0;
    return 0;
}

/* The end of initialization: the parameters are checked and fixed and the matrices made;
   the state starts at rest with forward speed v0 and position 0. */
static int wf_initialize(wf_instance *in)
{
    if (wf_check_parameters(in) != 0 || wf_build(in) != 0) {
        return -1;
    }
    in->initialized = 1;
    return 0;
}

/* L_c(th) = L0 e_c + l1_c th for every free axis, into WF_W_LC (WF_NT per axis). */
static void wf_l_cols(wf_instance *in, const double *theta)
{
    double *lc = WF_W_LC(in);
    int c, i;
    for (c = 0; c < WF_NR; ++c) {
        wf_core_mul(in, &in->l1[c], theta, lc + c * WF_NT, 0);
        for (i = 0; i < WF_NT; ++i) {
            lc[c * WF_NT + i] += in->l0d[c * WF_NT + i];
        }
    }
}

static double wf_dot(const double *a, const double *b, int n)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        acc += a[i] * b[i];
    }
    return acc;
}

/* Q(th) into WF_W_Q (row-major over the free axes). */
static void wf_q(wf_instance *in, const double *theta)
{
    double *q = WF_W_Q(in), *h = WF_W_A(in);
    int e;
    for (e = 0; e < WF_NQ; ++e) {
        wf_core_mul(in, &in->rh[e], theta, h, 0);
        q[e] = in->r0[e] + wf_dot(in->rg + e * WF_NT, theta, WF_NT) + 0.5 * wf_dot(theta, h, WF_NT);
    }
}

/* out = B u (over th). */
static void wf_input_force(const wf_instance *in, double *out)
{
    int j, p;
    memset(out, 0, sizeof(double) * WF_NT);
    for (j = 0; j < WF_NU; ++j) {
        for (p = in->b.col_ptr[j]; p < in->b.col_ptr[j + 1]; ++p) {
            out[in->b.row_idx[p]] += in->b.val[p] * in->u[j];
        }
    }
}

/* Model Exchange: the derivatives of the continuous states (th', th'', v', r'); -1
   (logged) when an input is not finite or the model cannot be made. */
static int wf_derivatives(wf_instance *in, double *der)
{
    double *rhs = der + WF_NT, *tmp;
    const double *w = in->x, *v = in->x + WF_NT;
    int i, j, c, e;
    for (j = 0; j < WF_NU; ++j) {
        if (!isfinite(in->u[j])) {
            wf_logf(in, 1, "input u_%d is not a finite number", j);
            return -1;
        }
    }
    if (wf_build(in) != 0) {
        return -1;
    }
    tmp = WF_W_B(in);
    wf_input_force(in, rhs);
    wf_core_mul(in, &in->d, w, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        rhs[i] -= tmp[i];
    }
    wf_core_mul(in, &in->k, in->theta, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        rhs[i] -= in->k_scale * tmp[i];
    }
    wf_l_cols(in, in->theta);
    wf_q(in, in->theta);
    for (c = 0; c < WF_NR; ++c) {
        const double *l = WF_W_LC(in) + c * WF_NT;
        double acc = wf_dot(l, w, WF_NT);
        for (i = 0; i < WF_NT; ++i) {
            rhs[i] -= l[i] * v[c];
        }
        for (e = 0; e < WF_NR; ++e) {
            acc += WF_W_Q(in)[c * WF_NR + e] * v[e];
        }
        der[2 * WF_NT + c] = -acc / in->m_t;
        der[2 * WF_NT + WF_NR + c] = v[c];
    }
    wf_lu_solve(in->j0lu, in->j0piv, WF_NT, rhs);
    for (i = 0; i < WF_NT; ++i) {
        der[i] = w[i];
    }
    return 0;
}

#ifndef WF_CO_SIMULATION_ONLY
/* Model Exchange: the continuous states. */
static void wf_get_states(const wf_instance *in, double *x)
{
    int i, c;
    for (i = 0; i < WF_NT; ++i) {
        x[i] = in->theta[i];
        x[WF_NT + i] = in->x[i];
    }
    for (c = 0; c < WF_NR; ++c) {
        x[2 * WF_NT + c] = in->x[WF_NT + c];
        x[2 * WF_NT + WF_NR + c] = in->pos[wf_axes[c]];
    }
}

/* Model Exchange: sets the continuous states; -1 (logged) when one is not finite. */
static int wf_set_states(wf_instance *in, const double *x)
{
    int i, c;
    for (i = 0; i < WF_N_STATES; ++i) {
        if (!isfinite(x[i])) {
            wf_logf(in, 1, "continuous state %d set to a value that is not finite", i);
            return -1;
        }
    }
    for (i = 0; i < WF_NT; ++i) {
        in->theta[i] = x[i];
        in->x[i] = x[WF_NT + i];
    }
    for (c = 0; c < WF_NR; ++c) {
        in->x[WF_NT + c] = x[2 * WF_NT + c];
        in->pos[wf_axes[c]] = x[2 * WF_NT + WF_NR + c];
    }
    return 0;
}
#endif

/* Reads the variable with value reference vr; -1 (logged) when there is none. */
static int wf_get(wf_instance *in, unsigned vr, double *value)
{
    if (vr == WF_VR_TIME) {
        *value = in->t;
    } else if (vr >= WF_VR_U && vr < WF_VR_U + WF_NU) {
        *value = in->u[vr - WF_VR_U];
    } else if (vr == WF_VR_V0) {
        *value = in->v0;
    } else if (vr == WF_VR_KSCALE) {
        *value = in->k_scale;
    } else if (vr >= WF_VR_TUN && vr < WF_VR_TUN + WF_N_TUNABLES) {
        *value = in->tun[vr - WF_VR_TUN];
    } else if (vr >= WF_VR_VEL && vr < WF_VR_VEL + WF_NR) {
        *value = in->x[WF_NT + (vr - WF_VR_VEL)];
    } else if (vr >= WF_VR_POS && vr < WF_VR_POS + WF_NR) {
        *value = in->pos[wf_axes[vr - WF_VR_POS]];
    } else if (vr >= WF_VR_ORI && vr < WF_VR_ORI + WF_N_ORI) {
        *value = in->theta[WF_NM + (vr - WF_VR_ORI)];
    } else if (vr >= WF_VR_DEFL && vr < WF_VR_DEFL + WF_N_DEFL) {
        *value = in->theta[wf_defl_index[vr - WF_VR_DEFL]];
    } else if (vr >= WF_VR_TH && vr < WF_VR_TH + WF_NT) {
        *value = in->theta[vr - WF_VR_TH];
    } else if (vr >= WF_VR_THD && vr < WF_VR_THD + WF_NT) {
        *value = in->x[vr - WF_VR_THD];
    } else if (vr >= WF_VR_DER && vr < WF_VR_DER + WF_N_STATES) {
        double *der = (double *)malloc(sizeof(double) * WF_N_STATES);
        int status;
        if (der == NULL) {
            wf_logf(in, 1, "out of memory");
            return -1;
        }
        status = wf_derivatives(in, der);
        if (status == 0) {
            *value = der[vr - WF_VR_DER];
        }
        free(der);
        return status;
    } else {
        wf_logf(in, 1, "no Float64 variable has value reference %u", vr);
        return -1;
    }
    return 0;
}

/* Sets the variable with value reference vr; -1 (logged) when it cannot be set now or the
   value is not allowed. */
static int wf_set(wf_instance *in, unsigned vr, double value)
{
    if (vr >= WF_VR_U && vr < WF_VR_U + WF_NU) {
        if (!isfinite(value)) {
            wf_logf(in, 1, "input u_%u = %g: an actuator torque must be a finite number", vr - WF_VR_U, value);
            return -1;
        }
        in->u[vr - WF_VR_U] = value;
    } else if (vr == WF_VR_V0 || vr == WF_VR_KSCALE || (vr >= WF_VR_TUN && vr < WF_VR_TUN + WF_N_TUNABLES)) {
        if (in->initialized) {
            wf_logf(in, 1, "the parameter with value reference %u is fixed: it can be set only before "
                    "initialization ends", vr);
            return -1;
        }
        if (vr == WF_VR_V0) {
            in->v0 = value;
            if (WF_FORWARD >= 0) {
                in->x[WF_NT + WF_FORWARD] = value;
            }
        } else if (vr == WF_VR_KSCALE) {
            in->k_scale = value;
        } else {
            in->tun[vr - WF_VR_TUN] = value;
            in->ready = 0;
        }
    } else if (vr >= WF_VR_TH && vr < WF_VR_THD + WF_NT) {
        if (!isfinite(value)) {
            wf_logf(in, 1, "a coordinate set to %g: it must be finite", value);
            return -1;
        }
        if (vr < WF_VR_THD) {
            in->theta[vr - WF_VR_TH] = value;
        } else {
            in->x[vr - WF_VR_THD] = value;
        }
    } else {
        wf_logf(in, 1, "the variable with value reference %u cannot be set", vr);
        return -1;
    }
    return 0;
}

/* The midpoint of a step with increment delta: th_m = th + h/2 th' + h/4 delta_th,
   x_m = x + delta/2. */
static void wf_midpoint(wf_instance *in, double h)
{
    double *thm = WF_W_THM(in), *xm = WF_W_XM(in);
    int i;
    for (i = 0; i < WF_NT; ++i) {
        thm[i] = in->theta[i] + 0.5 * h * in->x[i] + 0.25 * h * in->delta[i];
    }
    for (i = 0; i < WF_NX; ++i) {
        xm[i] = in->x[i] + 0.5 * in->delta[i];
    }
}

/* The midpoint equations' residual at the current delta into WF_W_R (bu: B u). */
static void wf_residual(wf_instance *in, double h, const double *bu)
{
    const double *thm = WF_W_THM(in), *xm = WF_W_XM(in);
    const double *w = xm, *v = xm + WF_NT;
    double *r = WF_W_R(in), *tmp = WF_W_B(in);
    int i, c, e;
    wf_core_mul(in, &in->j0, in->delta, r, 0);
    wf_core_mul(in, &in->d, w, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        r[i] += h * (tmp[i] - bu[i]);
    }
    wf_core_mul(in, &in->k, thm, tmp, 0);
    for (i = 0; i < WF_NT; ++i) {
        r[i] += h * in->k_scale * tmp[i];
    }
    wf_l_cols(in, thm);
    wf_q(in, thm);
    for (c = 0; c < WF_NR; ++c) {
        const double *l = WF_W_LC(in) + c * WF_NT;
        double acc = wf_dot(l, w, WF_NT);
        for (i = 0; i < WF_NT; ++i) {
            r[i] += h * l[i] * v[c];
        }
        for (e = 0; e < WF_NR; ++e) {
            acc += WF_W_Q(in)[c * WF_NR + e] * v[e];
        }
        r[WF_NT + c] = in->m_t * in->delta[WF_NT + c] + h * acc;
    }
}

/* Makes and factors the Jacobian of the midpoint equations at the current midpoint. */
static int wf_refresh(wf_instance *in, double h)
{
    const double *thm = WF_W_THM(in), *xm = WF_W_XM(in);
    const double *w = xm, *v = xm + WF_NT;
    double *m = in->jac, *tmp = WF_W_B(in), *hth = WF_W_A(in);
    const int ld = WF_NX;
    int i, c, e;
    memset(m, 0, sizeof(double) * (size_t)WF_NX * WF_NX);
    wf_core_dense_add(in, &in->j0, 1.0, m, ld);
    wf_core_dense_add(in, &in->d, 0.5 * h, m, ld);
    wf_core_dense_add(in, &in->k, 0.25 * h * h * in->k_scale, m, ld);
    wf_l_cols(in, thm);
    wf_q(in, thm);
    for (c = 0; c < WF_NR; ++c) {
        const double *l = WF_W_LC(in) + c * WF_NT;
        double *row = m + (size_t)(WF_NT + c) * ld;
        wf_core_dense_add(in, &in->l1[c], 0.25 * h * h * v[c], m, ld);
        wf_core_mul(in, &in->l1[c], w, tmp, 1);
        for (i = 0; i < WF_NT; ++i) {
            m[i * ld + WF_NT + c] = 0.5 * h * l[i];
            row[i] = 0.5 * h * l[i] + 0.25 * h * h * tmp[i];
        }
        for (e = 0; e < WF_NR; ++e) {
            const int q = c * WF_NR + e;
            wf_core_mul(in, &in->rh[q], thm, hth, 0);
            for (i = 0; i < WF_NT; ++i) {
                row[i] += 0.25 * h * h * v[e] * (in->rg[q * WF_NT + i] + hth[i]);
            }
            row[WF_NT + e] = (c == e ? in->m_t : 0.0) + 0.5 * h * WF_W_Q(in)[q];
        }
    }
    if (wf_lu(m, in->piv, WF_NX) != 0) {
        in->jac_h = 0.0;
        return -1;
    }
    in->jac_h = h;
    in->age = 0;
    return 0;
}

static double wf_max_abs(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        if (fabs(v[i]) > m || v[i] != v[i]) {
            m = fabs(v[i]);
        }
    }
    return m;
}

/* Newton's method on the midpoint equations with the factored Jacobian: the iterations
   used when converged, 0 when every iteration was used, -1 when it diverged. */
static int wf_newton(wf_instance *in, double h, const double *bu)
{
    double prev = HUGE_VAL;
    int it, i;
    for (it = 1; it <= WF_MAX_NEWTON; ++it) {
        double *r = WF_W_R(in);
        double scale = 0.0, corr, tol;
        int stalled;
        wf_residual(in, h, bu);
        wf_lu_solve(in->jac, in->piv, WF_NX, r);
        for (i = 0; i < WF_NX; ++i) {
            in->delta[i] -= r[i];
            if (fabs(in->x[i] + in->delta[i]) > scale) {
                scale = fabs(in->x[i] + in->delta[i]);
            }
        }
        wf_midpoint(in, h);
        corr = wf_max_abs(r, WF_NX);
        if (!isfinite(corr)) {
            return -1;
        }
        tol = WF_NEWTON_TOL * scale;
        stalled = it > WF_STALL_MIN_ITERATIONS && corr > WF_STALL_RATIO * prev &&
                  corr <= WF_STALL_TOLERANCE_FACTOR * tol;
        if (corr <= tol || corr == 0.0 || stalled) {
            return it;
        }
        prev = corr;
    }
    return 0;
}

/* Co-Simulation: one implicit-midpoint step of length h from the current time; -1
   (logged) on failure, and then the state is unchanged. */
static int wf_do_step(wf_instance *in, double h)
{
    double *bu, *start;
    int i, c, it, fresh = 0;
    if (!(isfinite(h) && h > 0.0)) {
        wf_logf(in, 1, "communication step size %g: it must be a finite positive number", h);
        return -1;
    }
    for (i = 0; i < WF_NU; ++i) {
        if (!isfinite(in->u[i])) {
            wf_logf(in, 1, "input u_%d is not a finite number", i);
            return -1;
        }
    }
    if (wf_build(in) != 0) {
        return -1;
    }
    bu = WF_W_BU(in);
    wf_input_force(in, bu);
    start = WF_W_START(in);
    memcpy(start, in->delta, sizeof(double) * WF_NX);
    wf_midpoint(in, h);
    if (in->jac_h != h || in->age >= WF_JACOBIAN_REUSE || in->last_it > WF_SLOW_STEP_ITERATIONS) {
        if (wf_refresh(in, h) != 0) {
            goto singular;
        }
        fresh = 1;
    }
    it = wf_newton(in, h, bu);
    if (it <= 0 && !fresh) {
        /* a reused Jacobian failed: once more from the predictor with a fresh one */
        memcpy(in->delta, start, sizeof(double) * WF_NX);
        wf_midpoint(in, h);
        if (wf_refresh(in, h) != 0) {
            goto singular;
        }
        it = wf_newton(in, h, bu);
    }
    if (it <= 0) {
        memcpy(in->delta, start, sizeof(double) * WF_NX);
        in->jac_h = 0.0;
        wf_logf(in, 1, "step from t = %g s of length h = %g s failed: %s", in->t, h,
                it == 0 ? "Newton's method did not converge: the step is too long for the integrator or the "
                          "motion is leaving the bilinear model's range, take shorter steps"
                        : "the iteration diverged: the step is too long or the motion diverged");
        return -1;
    }
    {
        const double *xm = WF_W_XM(in);
        for (i = 0; i < WF_NT; ++i) {
            in->theta[i] += h * xm[i];
        }
        for (c = 0; c < WF_NR; ++c) {
            in->pos[wf_axes[c]] += h * xm[WF_NT + c];
        }
        for (i = 0; i < WF_NX; ++i) {
            in->x[i] += in->delta[i];
        }
    }
    in->age += 1;
    in->last_it = it;
    in->t += h;
    return 0;
singular:
    memcpy(in->delta, start, sizeof(double) * WF_NX);
    wf_logf(in, 1, "step from t = %g s of length h = %g s failed: the step Jacobian is singular", in->t, h);
    return -1;
}

#endif /* WINGC_FMU_CORE_H */
