/* What every wingc FMU core shares (wingc_fmu_core.h of the reduced plant and of the
 * lattice plants): the importer's logger, held by each instance, and the checks of the
 * parameters every plant has. See docs/fmi.md of wingc.
 */
#ifndef WINGC_FMU_COMMON_H
#define WINGC_FMU_COMMON_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The importer's logger, wrapped by the glue: error = 1 for an error, 0 for information. */
typedef void (*wf_log_fn)(void *env, const char *instance, int error, const char *message);

/* Where an instance's messages go. */
typedef struct {
    wf_log_fn log;
    void *env;
    char name[128]; /* instance name, for the log */
} wf_logger;

static void wf_logger_init(wf_logger *lg, const char *name, wf_log_fn log, void *env)
{
    lg->log = log;
    lg->env = env;
    snprintf(lg->name, sizeof lg->name, "%s", name != NULL ? name : "wingc");
}

/* Logs a formatted message (nothing without a logger). */
static void wf_log_at(const wf_logger *lg, int error, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    if (lg == NULL || lg->log == NULL) {
        return;
    }
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    lg->log(lg->env, lg->name, error, buf);
}

/* Logs through the instance `in` (which may be NULL). */
#define wf_logf(in, ...) wf_log_at((in) != NULL ? &(in)->lg : NULL, __VA_ARGS__)

/* Checks the parameters every plant has; logs and returns -1 when one is out of range. */
static int wf_check_common(const wf_logger *lg, double k_scale, double v0)
{
    if (!(isfinite(k_scale) && k_scale >= 0.0)) {
        wf_log_at(lg, 1, "stiffness_scale = %g: it must be a finite number >= 0 (a negative stiffness has no rest state)",
                  k_scale);
        return -1;
    }
    if (!isfinite(v0)) {
        wf_log_at(lg, 1, "v0 = %g: the initial forward speed must be finite", v0);
        return -1;
    }
    return 0;
}

/* Stores an input value in *slot; logs and returns -1 when it is not finite (`what` names
   it, `index` its number or -1). */
static int wf_set_input(const wf_logger *lg, double *slot, double value, const char *what, int index)
{
    if (!isfinite(value)) {
        if (index >= 0) {
            wf_log_at(lg, 1, "input u_%d = %g: an actuator torque must be a finite number", index, value);
        } else {
            wf_log_at(lg, 1, "input %s = %g: the commanded speed must be a finite number", what, value);
        }
        return -1;
    }
    *slot = value;
    return 0;
}

#endif /* WINGC_FMU_COMMON_H */
