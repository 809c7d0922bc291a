/* The FMU instance of a wingc plant over the whole lattice (the bilinear model (7) or the
 * nonlinear equations (6)), shared by the FMI 3 and FMI 2 glue (wingc_fmi3.c, wingc_fmi2.c);
 * in the FMU it is sources/wingc_fmu_core.h. It is the same for every model and both plants:
 * what is the model's comes from wingc_fmu_config.h (generated) and the model's generated C
 * header it includes (whose arrays give the coefficients at the tunable parameters), and
 * the equations from wingc_fmu_equations.h (one per plant). See docs/fmi.md of wingc.
 *
 * The state is (th, x) with x = (th', v): th the coordinates (the masses' z displacements,
 * then yaw, roll and pitch when the rotation is free), v the free centre-of-mass velocities.
 * The equations header provides, on that state:
 *
 *   wf_equations                      the plant's data at its parameters
 *   wf_eq_build(eq, tun, why, n)      makes it from the tunables (0, or -1 and a reason)
 *   wf_eq_release(eq)                 frees it
 *   wf_eq_input_force(eq, u, bu)      B u over th
 *   wf_eq_residual(eq, h, s, thm, xm, delta, bu, r)
 *                                     the implicit-midpoint equations' residual over x
 *   wf_eq_jacobian(eq, h, s, thm, xm, m)
 *                                     their Jacobian in delta, dense row-major
 *   wf_eq_accelerations(eq, s, th, x, bu, acc)
 *                                     x' (0, or -1 when a matrix is singular)
 *
 * with s the parameter stiffness_scale. Co-Simulation: a communication step of length h is
 * one implicit-midpoint step (th_m = th + h/2 th' + h/4 delta_th', x_m = x + delta/2), solved
 * by Newton's method with a dense LU of the Jacobian, reused over steps and refreshed when
 * the iteration slows down: the step of `wingc simulate --model bilinear|nonlinear`, solved
 * to a tighter tolerance (the two agree to the simulator's Newton tolerance).
 * Model Exchange: the states (th, th', v, r) and their derivatives. With a speed schedule
 * (WF_HAS_SCHEDULE) the input is the commanded speed, and the schedule's gait drives the
 * actuators: Co-Simulation only.
 *
 * Every failure (a bad parameter, a non-finite input, a step the integrator cannot take)
 * is logged through the importer's callback and returned as an error; nothing here aborts.
 */
#ifndef WINGC_FMU_CORE_H
#define WINGC_FMU_CORE_H

#include "wingc_fmu_common.h"
#include "wingc_fmu_config.h"

/* unknowns of a step: th' and the free translation velocities */
#define WF_NX (WF_NT + WF_NR)
/* number of continuous states: th, th', v, r */
#define WF_N_STATES (2 * WF_NT + 2 * WF_NR)
#define WF_NR_LEN (WF_NR > 0 ? WF_NR : 1)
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

/* A sparse matrix of the model header (pattern from the header, values owned). */
typedef struct {
    int nrows;
    int ncols;
    int nnz;
    const int *col_ptr;
    const int *row_idx;
    double *val;
} wf_csc;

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

/* Evaluates the array `name` at p into a new buffer of its values; checks its shape
   (nrows x ncols, sparse or dense) and that every value is finite. */
static int wf_eval(const char *name, const wf_params *p, int nrows, int ncols, int sparse, wf_csc *out,
                   double **dense, char *why, size_t n)
{
    const wf_array *a = wf_find(name);
    double *val;
    int i;
    if (a == NULL || a->nrows != nrows || a->ncols != ncols || (a->col_ptr != NULL) != (sparse != 0)) {
        snprintf(why, n, "the model header has no array %s of %d x %d: the FMU's sources do not belong together",
                 name, nrows, ncols);
        return -1;
    }
    val = (double *)malloc(sizeof(double) * (size_t)(a->len > 0 ? a->len : 1));
    if (val == NULL) {
        snprintf(why, n, "out of memory evaluating %s", name);
        return -1;
    }
    a->values(p, val);
    for (i = 0; i < a->len; ++i) {
        if (!isfinite(val[i])) {
            snprintf(why, n, "entry %d of %s is not finite at the tunables given: check the tunable parameters", i,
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

/* Refuses tunables where the model has no physical meaning: a body or point mass or body
   inertia that is not positive, a drag coefficient or joint stiffness below zero (the
   compiler checks these at the defaults only). Per wing for a uniform model, per mass and
   joint for one with fields. */
static int wf_check_physical(const wf_params *p, char *why, size_t n)
{
    double *body = NULL, *coef = NULL, *jst = NULL;
    const char *what[3] = {"point mass", "normal drag c_n", "tangential drag c_t"};
    int i, k, bad = 0;
    if (wf_eval("body_coefficients", p, 7, 1, 0, NULL, &body, why, n) != 0) {
        return -1;
    }
    if (!(body[0] > 0.0)) {
        snprintf(why, n, "the body mass is %g kg at the tunables given: it must be positive", body[0]);
        bad = 1;
    }
    for (k = 0; k < 3 && !bad; ++k) {
        if (WF_ROT && !(body[1 + k] > 0.0)) {
            snprintf(why, n, "the body inertia about axis %d is %g at the tunables given: it must be positive", k,
                     body[1 + k]);
            bad = 1;
        } else if (!(body[4 + k] >= 0.0)) {
            snprintf(why, n, "the body drag along axis %d is %g at the tunables given: it must be zero or positive",
                     k, body[4 + k]);
            bad = 1;
        }
    }
    free(body);
    if (bad) {
        return -1;
    }
    if (wf_find("mass_coefficients") != NULL) {
        if (wf_eval("mass_coefficients", p, 3 * WF_NM, 1, 0, NULL, &coef, why, n) != 0 ||
            wf_eval("joint_stiffness", p, WF_N_JOINTS, 1, 0, NULL, &jst, why, n) != 0) {
            free(coef);
            return -1;
        }
        for (i = 0; i < WF_NM && !bad; ++i) {
            for (k = 0; k < 3 && !bad; ++k) {
                const double x = coef[3 * i + k];
                if (k == 0 ? !(x > 0.0) : !(x >= 0.0)) {
                    snprintf(why, n, "the %s of mass %d is %g at the tunables given: it must be %s", what[k], i, x,
                             k == 0 ? "positive" : "zero or positive");
                    bad = 1;
                }
            }
        }
        for (i = 0; i < WF_N_JOINTS && !bad; ++i) {
            if (!(jst[i] >= 0.0)) {
                snprintf(why, n, "joint %d has the stiffness %g at the tunables given: a negative stiffness has no rest state", i,
                         jst[i]);
                bad = 1;
            }
        }
    } else {
        /* per wing: m_i, c_n, c_t, spanwise and chordwise stiffness */
        if (wf_eval("wing_coefficients", p, 5 * WF_N_WINGS, 1, 0, NULL, &coef, why, n) != 0) {
            return -1;
        }
        for (i = 0; i < WF_N_WINGS && !bad; ++i) {
            for (k = 0; k < 5 && !bad; ++k) {
                const double x = coef[5 * i + k];
                if (k == 0 ? !(x > 0.0) : !(x >= 0.0)) {
                    snprintf(why, n, "the %s of wing %d is %g at the tunables given: %s",
                             k < 3 ? what[k] : (k == 3 ? "spanwise stiffness" : "chordwise stiffness"), i, x,
                             k == 0 ? "it must be positive"
                                    : (k < 3 ? "it must be zero or positive" : "a negative stiffness has no rest state"));
                    bad = 1;
                }
            }
        }
    }
    free(coef);
    free(jst);
    return bad ? -1 : 0;
}

#include "wingc_fmu_equations.h"

/* One instance. */
typedef struct {
    double t;                  /* time, s */
    int initialized;           /* 1 once initialization is over: parameters are fixed */
    int ready;                 /* 1 when eq belongs to the current parameters */
    double u[WF_NU];           /* actuator torques, N m */
    double v_cmd;              /* commanded speed (with a schedule), m/s */
    double phase;              /* the schedule's phase, rad */
    double half_step;          /* half the previous step (the schedule's phase lags by it) */
#if WF_HAS_SCHEDULE
    double joint_ref[WF_SCHEDULE_NJ]; /* the schedule's joint references (not an output) */
#endif
    double v0;                 /* parameter: initial forward speed, m/s */
    double k_scale;            /* parameter: factor on the stiffness */
    double tun[WF_TUN_LEN];    /* the model's tunables, declaration order */
    double theta[WF_NT];       /* th */
    double x[WF_NX];           /* th', v */
    double delta[WF_NX];       /* the last step's increment of x (the next step's predictor) */
    double pos[3];             /* centre-of-mass position, m (0 on fixed axes) */
    wf_equations eq;           /* the plant at the parameters */
    double *jac;               /* the step Jacobian, then its LU (WF_NX^2) */
    int *piv;
    double jac_h;              /* the step size the Jacobian was made for (0: none) */
    int age;                   /* steps since the Jacobian was made */
    int last_it;               /* Newton iterations of the last step */
    double thm[WF_NT];         /* the step's midpoint */
    double xm[WF_NX];
    double r[WF_NX];           /* residual, then Newton correction */
    double start[WF_NX];       /* the step's predictor */
    double bu[WF_NT];          /* B u */
    wf_logger lg;              /* where its messages go */
} wf_instance;

/* Frees the plant and the Jacobian (they are made again when needed). */
static void wf_release(wf_instance *in)
{
    wf_eq_release(&in->eq);
    free(in->jac);
    free(in->piv);
    in->jac = NULL;
    in->piv = NULL;
    in->ready = 0;
    in->jac_h = 0.0;
}

/* The state at rest with the default parameters (the logger and name stay). */
static void wf_defaults(wf_instance *in)
{
    int i;
    in->t = 0.0;
    in->initialized = 0;
    in->v0 = 0.0;
    in->k_scale = 1.0;
    for (i = 0; i < WF_TUN_LEN; ++i) {
        in->tun[i] = wf_tunables[i];
    }
    memset(in->u, 0, sizeof in->u);
    in->v_cmd = WF_VCMD_START;
    in->phase = 0.0;
    in->half_step = 0.0;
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
    wf_logger_init(&in->lg, name, log, env);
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

/* Checks the parameters; logs and returns -1 when one is out of range. */
static int wf_check_parameters(wf_instance *in)
{
    int i;
    if (wf_check_common(&in->lg, in->k_scale, in->v0) != 0) {
        return -1;
    }
    for (i = 0; i < WF_N_TUNABLES; ++i) {
        if (!isfinite(in->tun[i])) {
            wf_logf(in, 1, "tunable_%s = %g: a tunable parameter must be a finite number", wf_tunable_names[i],
                    in->tun[i]);
            return -1;
        }
    }
#if WF_HAS_SCHEDULE
    /* the schedule's gaits were solved for this model at these values: another plant would
       be driven by gaits that are not its own */
    for (i = 0; i < WF_N_TUNABLES; ++i) {
        if (in->tun[i] != wf_tunables[i]) {
            wf_logf(in, 1, "tunable_%s = %g: the speed schedule was solved at %g, and a scheduled FMU keeps it "
                    "(make the schedule and the FMU again with --set %s=...)", wf_tunable_names[i], in->tun[i],
                    wf_tunables[i], wf_tunable_names[i]);
            return -1;
        }
    }
    if (in->k_scale != 1.0) {
        wf_logf(in, 1, "stiffness_scale = %g: the speed schedule was solved for the model's stiffness, and a "
                "scheduled FMU keeps stiffness_scale = 1", in->k_scale);
        return -1;
    }
#endif
    return 0;
}

/* Makes the plant at the parameters, if not made yet; -1 (logged) when they give none. */
static int wf_build(wf_instance *in)
{
    char why[256];
    if (in->ready) {
        return 0;
    }
    wf_release(in);
    why[0] = '\0';
    if (wf_eq_build(&in->eq, in->tun, why, sizeof why) != 0) {
        wf_logf(in, 1, "%s", why);
        wf_release(in);
        return -1;
    }
    in->ready = 1;
    in->jac_h = 0.0;
    return 0;
}

/* The end of initialization: the parameters are checked and fixed and the plant made; the
   state starts at rest with forward speed v0 and position 0. */
static int wf_initialize(wf_instance *in)
{
    if (wf_check_parameters(in) != 0 || wf_build(in) != 0) {
        return -1;
    }
    in->initialized = 1;
    return 0;
}

/* Model Exchange: the derivatives of the continuous states (th', th'', v', r'); -1
   (logged) when an input is not finite or the plant cannot be made. */
static int wf_derivatives(wf_instance *in, double *der)
{
    int j, c;
    if (wf_check_parameters(in) != 0) {
        return -1;
    }
    for (j = 0; j < WF_NU; ++j) {
        if (!isfinite(in->u[j])) {
            wf_logf(in, 1, "input u_%d is not a finite number", j);
            return -1;
        }
    }
    if (wf_build(in) != 0) {
        return -1;
    }
    wf_eq_input_force(&in->eq, in->u, in->bu);
    if (wf_eq_accelerations(&in->eq, in->k_scale, in->theta, in->x, in->bu, der + WF_NT) != 0) {
        wf_logf(in, 1, "the inertia matrix is singular at this state");
        return -1;
    }
    for (j = 0; j < WF_NT; ++j) {
        der[j] = in->x[j];
    }
    for (c = 0; c < WF_NR; ++c) {
        der[2 * WF_NT + WF_NR + c] = in->x[WF_NT + c];
    }
    for (j = 0; j < WF_N_STATES; ++j) {
        if (!isfinite(der[j])) {
            wf_logf(in, 1, "the derivative of continuous state %d is not finite: the state or the inputs are out of "
                    "the plant's range", j);
            return -1;
        }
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
    /* a state set from outside: the last step's increment no longer predicts the next */
    memset(in->delta, 0, sizeof in->delta);
    in->jac_h = 0.0;
    return 0;
}
#endif

/* Reads the variable with value reference vr; -1 (logged) when there is none. */
static int wf_get(wf_instance *in, unsigned vr, double *value)
{
    if (vr == WF_VR_TIME) {
        *value = in->t;
    } else if (vr >= WF_VR_U && vr < WF_VR_U + WF_N_U) {
        *value = in->u[vr - WF_VR_U];
    } else if (WF_HAS_SCHEDULE && vr == WF_VR_VCMD) {
        *value = in->v_cmd;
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
    if (vr >= WF_VR_U && vr < WF_VR_U + WF_N_U) {
        return wf_set_input(&in->lg, &in->u[vr - WF_VR_U], value, "u", (int)(vr - WF_VR_U));
    } else if (WF_HAS_SCHEDULE && vr == WF_VR_VCMD) {
        return wf_set_input(&in->lg, &in->v_cmd, value, "v_cmd", -1);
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
        memset(in->delta, 0, sizeof in->delta);
        in->jac_h = 0.0;
    } else {
        wf_logf(in, 1, "the variable with value reference %u cannot be set", vr);
        return -1;
    }
    return 0;
}

/* The midpoint of a step with the increment in->delta. */
static void wf_midpoint(wf_instance *in, double h)
{
    int i;
    for (i = 0; i < WF_NT; ++i) {
        in->thm[i] = in->theta[i] + 0.5 * h * in->x[i] + 0.25 * h * in->delta[i];
    }
    for (i = 0; i < WF_NX; ++i) {
        in->xm[i] = in->x[i] + 0.5 * in->delta[i];
    }
}

/* Makes and factors the Jacobian of the midpoint equations at the current midpoint. */
static int wf_refresh(wf_instance *in, double h)
{
    if (in->jac == NULL) {
        /* made on the first step: Model Exchange never needs it */
        in->jac = (double *)malloc(sizeof(double) * (size_t)WF_NX * WF_NX);
        in->piv = (int *)malloc(sizeof(int) * (size_t)WF_NX);
        if (in->jac == NULL || in->piv == NULL) {
            free(in->jac);
            free(in->piv);
            in->jac = NULL;
            in->piv = NULL;
            in->jac_h = 0.0;
            return -1;
        }
    }
    if (wf_eq_jacobian(&in->eq, h, in->k_scale, in->thm, in->xm, in->jac) != 0 ||
        wf_lu(in->jac, in->piv, WF_NX) != 0) {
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
static int wf_newton(wf_instance *in, double h)
{
    double prev = HUGE_VAL;
    int it, i;
    for (it = 1; it <= WF_MAX_NEWTON; ++it) {
        double scale = 0.0, corr, tol;
        int stalled;
        wf_eq_residual(&in->eq, h, in->k_scale, in->thm, in->xm, in->delta, in->bu, in->r);
        wf_lu_solve(in->jac, in->piv, WF_NX, in->r);
        for (i = 0; i < WF_NX; ++i) {
            in->delta[i] -= in->r[i];
            if (fabs(in->x[i] + in->delta[i]) > scale) {
                scale = fabs(in->x[i] + in->delta[i]);
            }
        }
        wf_midpoint(in, h);
        corr = wf_max_abs(in->r, WF_NX);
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
    int i, c, it, fresh = 0;
#if WF_HAS_SCHEDULE
    double phase = in->phase;
#endif
    if (!(isfinite(h) && h > 0.0)) {
        wf_logf(in, 1, "communication step size %g: it must be a finite positive number", h);
        return -1;
    }
#if WF_HAS_SCHEDULE
    /* the step takes its input at the midpoint: the phase runs half a step ahead */
    (void)wf_schedule_eval(in->v_cmd, in->half_step + 0.5 * h, &phase, in->u, in->joint_ref);
#endif
    for (i = 0; i < WF_NU; ++i) {
        if (!isfinite(in->u[i])) {
            wf_logf(in, 1, "input u_%d is not a finite number", i);
            return -1;
        }
    }
    if (wf_build(in) != 0) {
        return -1;
    }
    wf_eq_input_force(&in->eq, in->u, in->bu);
    memcpy(in->start, in->delta, sizeof in->start);
    wf_midpoint(in, h);
    if (in->jac_h != h || in->age >= WF_JACOBIAN_REUSE || in->last_it > WF_SLOW_STEP_ITERATIONS) {
        if (wf_refresh(in, h) != 0) {
            goto singular;
        }
        fresh = 1;
    }
    it = wf_newton(in, h);
    if (it <= 0 && !fresh) {
        /* a reused Jacobian failed: once more from the predictor with a fresh one */
        memcpy(in->delta, in->start, sizeof in->delta);
        wf_midpoint(in, h);
        if (wf_refresh(in, h) != 0) {
            goto singular;
        }
        it = wf_newton(in, h);
    }
    if (it <= 0) {
        memcpy(in->delta, in->start, sizeof in->delta);
        in->jac_h = 0.0;
        wf_logf(in, 1, "step from t = %g s of length h = %g s failed: %s", in->t, h,
                it == 0 ? "Newton's method did not converge: the step is too long for the integrator or the "
                          "motion is leaving the plant's range, take shorter steps"
                        : "the iteration diverged: the step is too long or the motion diverged");
        return -1;
    }
    for (i = 0; i < WF_NX; ++i) {
        if (!isfinite(in->x[i] + in->delta[i]) || (i < WF_NT && !isfinite(in->theta[i] + h * in->xm[i]))) {
            memcpy(in->delta, in->start, sizeof in->delta);
            in->jac_h = 0.0;
            wf_logf(in, 1, "step from t = %g s of length h = %g s failed: the new state is not finite: the step is "
                    "too long or the motion diverged", in->t, h);
            return -1;
        }
    }
    for (i = 0; i < WF_NT; ++i) {
        in->theta[i] += h * in->xm[i];
    }
    for (c = 0; c < WF_NR; ++c) {
        in->pos[wf_axes[c]] += h * in->xm[WF_NT + c];
    }
    for (i = 0; i < WF_NX; ++i) {
        in->x[i] += in->delta[i];
    }
    in->age += 1;
    in->last_it = it;
    in->t += h;
#if WF_HAS_SCHEDULE
    in->phase = phase;
    in->half_step = 0.5 * h;
#endif
    return 0;
singular:
    memcpy(in->delta, in->start, sizeof in->delta);
    wf_logf(in, 1, "step from t = %g s of length h = %g s failed: the step Jacobian is singular (or there is no "
            "memory for it)", in->t, h);
    return -1;
}

#endif /* WINGC_FMU_CORE_H */
