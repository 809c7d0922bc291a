/* The FMU instance of a wingc reduced plant and its equations, shared by the FMI 3 and FMI 2
 * glue (wingc_fmi3.c, wingc_fmi2.c). It is the same for every model: what is the model's
 * comes from wingc_fmu_config.h (generated) and the plant header it includes. See
 * docs/fmi.md of wingc.
 *
 * Co-Simulation: a communication step of length h is one implicit-midpoint step of the
 * plant (<model>_plant_step_scaled) with the inputs set before the step, which the plant
 * takes at the step's midpoint. Model Exchange: the right-hand side of the reduced
 * equations (10) with the continuous states (th, th', v_y, y).
 *
 * Every failure (a bad parameter, a non-finite input, a step the integrator cannot take)
 * is logged through the importer's callback and returned as an error; nothing here aborts.
 */
#ifndef WINGC_FMU_CORE_H
#define WINGC_FMU_CORE_H

#include "wingc_fmu_common.h"
#include "wingc_fmu_config.h"

/* number of continuous states: th, th', v_y, y */
#define WF_N_STATES (2 * WF_R + 2)

/* One instance. */
typedef struct {
    wf_plant_state s;       /* th, th', v */
    wf_plant_workspace w;   /* scratch of a step */
    double y;               /* forward position, m */
    double t;               /* time, s */
    double u[WF_NU];        /* actuator torques, N m */
    double v_cmd;           /* commanded speed (with a schedule), m/s */
    double phase;           /* the schedule's phase, rad */
    double half_step;       /* half the previous step (the schedule's phase lags by it) */
    double v0;              /* parameter: initial forward speed, m/s */
    double k_scale;         /* parameter: factor on the stiffness */
    int initialized;        /* 1 once initialization is over: parameters are fixed */
    double m[WF_R * WF_R];  /* Model Exchange: J0, then its factor */
    double rhs[WF_R];       /* Model Exchange: right-hand side, then th'' */
#if WF_HAS_SCHEDULE
    double joint_ref[WF_SCHEDULE_NJ]; /* the schedule's joint references (not an output) */
#endif
    wf_logger lg;           /* where its messages go */
} wf_instance;

/* A new instance at rest with the default parameters (NULL when out of memory). */
static wf_instance *wf_new(const char *name, wf_log_fn log, void *env)
{
    wf_instance *in = (wf_instance *)calloc(1, sizeof(wf_instance));
    if (in == NULL) {
        return NULL;
    }
    wf_logger_init(&in->lg, name, log, env);
    in->k_scale = 1.0;
    in->v0 = 0.0;
#if WF_HAS_SCHEDULE
    in->v_cmd = WF_VCMD_START;
#endif
    wf_plant_init(&in->s, 0.0);
    return in;
}

/* Frees an instance of wf_new (NULL is allowed). */
static void wf_free(wf_instance *in)
{
    free(in);
}

/* Back to the state after wf_new (the logger stays). */
static void wf_reset(wf_instance *in)
{
    wf_logger lg = in->lg;
    memset(in, 0, sizeof *in);
    in->lg = lg;
    in->k_scale = 1.0;
#if WF_HAS_SCHEDULE
    in->v_cmd = WF_VCMD_START;
#endif
    wf_plant_init(&in->s, 0.0);
}

/* Checks the parameters; logs and returns -1 when one is out of range. */
static int wf_check_parameters(wf_instance *in)
{
    if (wf_check_common(&in->lg, in->k_scale, in->v0) != 0) {
        return -1;
    }
#if WF_HAS_SCHEDULE
    /* the schedule's gaits were solved for the plant at its own stiffness */
    if (in->k_scale != 1.0) {
        wf_logf(in, 1, "stiffness_scale = %g: the speed schedule was solved for the model's stiffness, and a "
                "scheduled FMU keeps stiffness_scale = 1", in->k_scale);
        return -1;
    }
#endif
    return 0;
}

/* The end of initialization: the parameters are checked and fixed, the state starts at rest
   with forward speed v0 and position 0. */
static int wf_initialize(wf_instance *in)
{
    if (wf_check_parameters(in) != 0) {
        return -1;
    }
    in->initialized = 1;
    return 0;
}

/* The value of an output row. */
static double wf_row(const wf_instance *in, int k)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < WF_R; ++i) {
        acc += wf_rows[k * WF_R + i] * in->s.theta[i];
    }
    return acc;
}

/* Model Exchange: the derivatives of the continuous states (th', th'', v', y'); -1 (logged)
   when an input is not finite or J0 is singular. */
static int wf_derivatives(wf_instance *in, double *der)
{
    int i, j, status;
    double q = 0.0, pw = 0.0;
    for (j = 0; j < WF_NU; ++j) {
        if (!isfinite(in->u[j])) {
            wf_logf(in, 1, "input u_%d is not a finite number", j);
            return -1;
        }
    }
    for (i = 0; i < WF_R; ++i) {
        double acc = 0.0;
        for (j = 0; j < WF_NU; ++j) {
            acc += wf_plant_b[i * WF_NU + j] * in->u[j];
        }
        for (j = 0; j < WF_R; ++j) {
            const int e = i * WF_R + j;
            acc -= wf_plant_d[e] * in->s.theta_dot[j];
            acc -= (in->k_scale * wf_plant_k[e] + in->s.v * wf_plant_lambda[e]) * in->s.theta[j];
            in->m[e] = wf_plant_j0[e];
        }
        in->rhs[i] = acc;
    }
    status = wf_plant_solve(in->m, in->rhs);
    if (status != WF_PLANT_OK) {
        wf_logf(in, 1, "the inertia matrix J0 of the reduced plant is singular");
        return -1;
    }
    for (i = 0; i < WF_R; ++i) {
        double lq = 0.0, ll = 0.0;
        for (j = 0; j < WF_R; ++j) {
            lq += wf_plant_q_y[i * WF_R + j] * in->s.theta[j];
            ll += wf_plant_lambda[i * WF_R + j] * in->s.theta[j];
        }
        q += in->s.theta[i] * lq;
        pw += ll * in->s.theta_dot[i];
        der[i] = in->s.theta_dot[i];
        der[WF_R + i] = in->rhs[i];
    }
    der[2 * WF_R] = -((WF_A_Y + q) * in->s.v + pw) / WF_M_T;
    der[2 * WF_R + 1] = in->s.v;
    return 0;
}

#ifndef WF_CO_SIMULATION_ONLY
/* Model Exchange: the continuous states. */
static void wf_get_states(const wf_instance *in, double *x)
{
    int i;
    for (i = 0; i < WF_R; ++i) {
        x[i] = in->s.theta[i];
        x[WF_R + i] = in->s.theta_dot[i];
    }
    x[2 * WF_R] = in->s.v;
    x[2 * WF_R + 1] = in->y;
}

/* Model Exchange: sets the continuous states; -1 (logged) when one is not finite. */
static int wf_set_states(wf_instance *in, const double *x)
{
    int i;
    for (i = 0; i < WF_N_STATES; ++i) {
        if (!isfinite(x[i])) {
            wf_logf(in, 1, "continuous state %d set to a value that is not finite", i);
            return -1;
        }
    }
    for (i = 0; i < WF_R; ++i) {
        in->s.theta[i] = x[i];
        in->s.theta_dot[i] = x[WF_R + i];
    }
    in->s.v = x[2 * WF_R];
    in->y = x[2 * WF_R + 1];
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
    } else if (vr == WF_VR_V) {
        *value = in->s.v;
    } else if (vr == WF_VR_Y) {
        *value = in->y;
    } else if (vr >= WF_VR_ROWS && vr < WF_VR_ROWS + WF_N_ROWS) {
        *value = wf_row(in, (int)(vr - WF_VR_ROWS));
    } else if (vr >= WF_VR_TH && vr < WF_VR_TH + WF_R) {
        *value = in->s.theta[vr - WF_VR_TH];
    } else if (vr >= WF_VR_THD && vr < WF_VR_THD + WF_R) {
        *value = in->s.theta_dot[vr - WF_VR_THD];
    } else if (vr >= WF_VR_DER && vr < WF_VR_DER + WF_N_STATES) {
        double der[WF_N_STATES];
        if (wf_derivatives(in, der) != 0) {
            return -1;
        }
        *value = der[vr - WF_VR_DER];
    } else if (vr >= WF_VR_TUN && vr < WF_VR_TUN + WF_N_TUNABLES) {
        *value = wf_tunables[vr - WF_VR_TUN];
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
    } else if (vr == WF_VR_V0 || vr == WF_VR_KSCALE) {
        if (in->initialized) {
            wf_logf(in, 1, "%s is a fixed parameter: it can be set only before initialization ends",
                    vr == WF_VR_V0 ? "v0" : "stiffness_scale");
            return -1;
        }
        if (vr == WF_VR_V0) {
            in->v0 = value;
            in->s.v = value;
        } else {
            in->k_scale = value;
        }
    } else if (vr >= WF_VR_TH && vr < WF_VR_THD + WF_R) {
        if (!isfinite(value)) {
            wf_logf(in, 1, "a reduced coordinate set to %g: it must be finite", value);
            return -1;
        }
        if (vr < WF_VR_THD) {
            in->s.theta[vr - WF_VR_TH] = value;
        } else {
            in->s.theta_dot[vr - WF_VR_THD] = value;
        }
    } else {
        wf_logf(in, 1, "the variable with value reference %u cannot be set", vr);
        return -1;
    }
    return 0;
}

/* Why the plant step failed, in words. */
static const char *wf_step_error(int status)
{
    switch (status) {
    case WF_PLANT_BAD_INPUT:
        return "the step size is not a finite positive number, or an input or the state is not finite";
    case WF_PLANT_SINGULAR:
        return "the step matrix J0 + h/2 D + h^2/4 (K + v Lambda) is singular";
    case WF_PLANT_NOT_CONVERGED:
        return "the midpoint speed did not converge: the step is too long for the integrator, take shorter steps";
    case WF_PLANT_NOT_FINITE:
        return "the new state is not finite: the step is too long or the motion diverged";
    default:
        return "unknown plant status";
    }
}

/* Co-Simulation: one step of length h from the current time; -1 (logged) on failure, and
   then the state is unchanged. */
static int wf_do_step(wf_instance *in, double h)
{
    double v_before = in->s.v;
    int status;
    if (!(isfinite(h) && h > 0.0)) {
        wf_logf(in, 1, "communication step size %g: it must be a finite positive number", h);
        return -1;
    }
#if WF_HAS_SCHEDULE
    {
        /* the plant takes its input at the step's midpoint: the phase runs half a step ahead */
        double phase = in->phase;
        double u[WF_NU];
        int j;
        (void)wf_schedule_eval(in->v_cmd, in->half_step + 0.5 * h, &phase, u, in->joint_ref);
        for (j = 0; j < WF_NU; ++j) {
            in->u[j] = u[j];
        }
        status = wf_plant_step_scaled(h, in->u, in->k_scale, &in->s, &in->w);
        if (status == WF_PLANT_OK) {
            in->phase = phase;
            in->half_step = 0.5 * h;
        }
    }
#else
    status = wf_plant_step_scaled(h, in->u, in->k_scale, &in->s, &in->w);
#endif
    if (status != WF_PLANT_OK) {
        wf_logf(in, 1, "step from t = %g s of length h = %g s failed: %s", in->t, h, wf_step_error(status));
        return -1;
    }
    in->y += h * 0.5 * (v_before + in->s.v);
    in->t += h;
    return 0;
}

#endif /* WINGC_FMU_CORE_H */
