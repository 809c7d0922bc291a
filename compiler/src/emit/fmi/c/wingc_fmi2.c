/* FMI 2.0 Co-Simulation glue of a wingc reduced plant (docs/fmi.md of wingc). The same for
 * every model; the model is wingc_fmu_config.h and its plant header.
 * Build: cc -std=c99 -shared -fPIC -I. wingc_fmi2.c -lm (one translation unit). */
#include "fmi2Functions.h"
/* Co-Simulation only: the core leaves out the continuous-state access */
#define WF_CO_SIMULATION_ONLY 1
#include "wingc_fmu_core.h"

/* The FMI 2 instance: the plant instance and the importer's callbacks. */
typedef struct {
    wf_instance *core;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    char name[128];
    int logging;
    int failed; /* a step failed: only fmi2GetStatus, fmi2Reset, fmi2Terminate and fmi2FreeInstance make sense */
    int terminated; /* fmi2Terminate was called: only fmi2Reset and fmi2FreeInstance make sense */
} wf2_instance;

/* The logger the core calls: errors always, information when logging is on. */
static void wf2_log(void *env, const char *name, int error, const char *message)
{
    wf2_instance *g = (wf2_instance *)env;
    if (g != NULL && g->logger != NULL && (error || g->logging)) {
        /* the message goes through "%s": it may contain '%' */
        g->logger(g->env, name, error ? fmi2Error : fmi2OK, error ? "logStatusError" : "logEvents", "%s", message);
    }
}

static fmi2Status wf2_unsupported(fmi2Component c, const char *what)
{
    wf2_instance *g = (wf2_instance *)c;
    if (g != NULL && g->core != NULL) {
        wf_logf(g->core, 1, "%s is not supported by this FMU (docs/fmi.md#limits)", what);
    }
    return fmi2Error;
}

#define WF2_CORE(c) (((wf2_instance *)(c))->core)

const char *fmi2GetTypesPlatform(void)
{
    return fmi2TypesPlatform;
}

const char *fmi2GetVersion(void)
{
    return fmi2Version;
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    (void)nCategories;
    (void)categories;
    if (c == NULL) {
        return fmi2Error;
    }
    ((wf2_instance *)c)->logging = loggingOn ? 1 : 0;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    wf2_instance *g;
    fmi2CallbackLogger logger = functions != NULL ? functions->logger : NULL;
    fmi2ComponentEnvironment env = functions != NULL ? functions->componentEnvironment : NULL;
    const char *name = instanceName != NULL ? instanceName : "wingc";
    (void)fmuResourceLocation;
    (void)visible;
    if (fmuType != fmi2CoSimulation) {
        if (logger != NULL) {
            logger(env, name, fmi2Error, "logStatusError",
                   "this FMI 2.0 FMU offers Co-Simulation only (the FMI 3.0 FMU of wingc offers Model Exchange)");
        }
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, WF_TOKEN) != 0) {
        if (logger != NULL) {
            logger(env, name, fmi2Error, "logStatusError",
                   "GUID %s does not match this FMU's %s: the model description is from another FMU",
                   fmuGUID != NULL ? fmuGUID : "(none)", WF_TOKEN);
        }
        return NULL;
    }
    g = (wf2_instance *)calloc(1, sizeof(wf2_instance));
    if (g == NULL) {
        if (logger != NULL) {
            logger(env, name, fmi2Error, "logStatusError", "out of memory");
        }
        return NULL;
    }
    g->logger = logger;
    g->env = env;
    g->logging = loggingOn ? 1 : 0;
    snprintf(g->name, sizeof g->name, "%s", name);
    g->core = wf_new(name, wf2_log, g);
    if (g->core == NULL) {
        if (logger != NULL) {
            logger(env, name, fmi2Error, "logStatusError", "out of memory");
        }
        free(g);
        return NULL;
    }
    return g;
}

void fmi2FreeInstance(fmi2Component c)
{
    if (c != NULL) {
        wf_free(WF2_CORE(c));
        free(c);
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (c == NULL) {
        return fmi2Error;
    }
    if (!isfinite(startTime)) {
        wf_logf(WF2_CORE(c), 1, "start time %g is not finite", startTime);
        return fmi2Error;
    }
    WF2_CORE(c)->t = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    return c != NULL ? fmi2OK : fmi2Error;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    return wf_initialize(WF2_CORE(c)) == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    ((wf2_instance *)c)->terminated = 1;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    wf_reset(WF2_CORE(c));
    ((wf2_instance *)c)->failed = 0;
    ((wf2_instance *)c)->terminated = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; ++i) {
        if (wf_get(WF2_CORE(c), vr[i], &value[i]) != 0) {
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    size_t i;
    double *old;
    if (c == NULL) {
        return fmi2Error;
    }
    /* all or nothing, as fmi3SetFloat64 */
    old = (double *)malloc((nvr > 0 ? nvr : 1) * sizeof *old);
    if (old == NULL) {
        wf_logf(WF2_CORE(c), 1, "fmi2SetReal: out of memory");
        return fmi2Error;
    }
    for (i = 0; i < nvr; ++i) {
        old[i] = value[i];
        (void)wf_get(WF2_CORE(c), vr[i], &old[i]);
        if (wf_set(WF2_CORE(c), vr[i], value[i]) != 0) {
            while (i-- > 0) {
                (void)wf_set(WF2_CORE(c), vr[i], old[i]);
            }
            free(old);
            return fmi2Error;
        }
    }
    free(old);
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    wf_instance *in;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (c == NULL) {
        return fmi2Error;
    }
    in = WF2_CORE(c);
    if (!in->initialized) {
        wf_logf(in, 1, "fmi2DoStep before fmi2ExitInitializationMode");
        return fmi2Error;
    }
    if (((wf2_instance *)c)->terminated) {
        wf_logf(in, 1, "fmi2DoStep after fmi2Terminate: reset or free the instance");
        return fmi2Error;
    }
    if (!isfinite(currentCommunicationPoint)) {
        wf_logf(in, 1, "communication point %g is not finite", currentCommunicationPoint);
        return fmi2Error;
    }
    in->t = currentCommunicationPoint;
    if (wf_do_step(in, communicationStepSize) != 0) {
        ((wf2_instance *)c)->failed = 1;
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (c == NULL) {
        return fmi2Error;
    }
    if (s != fmi2DoStepStatus) {
        return wf2_unsupported(c, "fmi2GetStatus of this kind");
    }
    *value = ((wf2_instance *)c)->failed ? fmi2Error : fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (c == NULL) {
        return fmi2Error;
    }
    if (s != fmi2LastSuccessfulTime) {
        return wf2_unsupported(c, "fmi2GetRealStatus of this kind");
    }
    *value = WF2_CORE(c)->t;
    return fmi2OK;
}

/* Everything below is part of the FMI 2 interface but not of this Co-Simulation FMU (no other
   variable types, no FMU state, no Model Exchange, no directional derivatives): it logs and
   returns an error. */

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2GetInteger");
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2GetBoolean");
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2GetString");
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2SetInteger");
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2SetBoolean");
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    (void)vr; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2SetString");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    (void)FMUstate;
    return wf2_unsupported(c, "fmi2GetFMUstate");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    (void)FMUstate;
    return wf2_unsupported(c, "fmi2SetFMUstate");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    (void)FMUstate;
    return wf2_unsupported(c, "fmi2FreeFMUstate");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size)
{
    (void)FMUstate; (void)size;
    return wf2_unsupported(c, "fmi2SerializedFMUstateSize");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
{
    (void)FMUstate; (void)serializedState; (void)size;
    return wf2_unsupported(c, "fmi2SerializeFMUstate");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate* FMUstate)
{
    (void)serializedState; (void)size; (void)FMUstate;
    return wf2_unsupported(c, "fmi2DeSerializeFMUstate");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
    const fmi2ValueReference vUnknown_ref[],
    size_t nUnknown,
    const fmi2ValueReference vKnown_ref[],
    size_t nKnown,
    const fmi2Real dvKnown[],
    fmi2Real dvUnknown[])
{
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return wf2_unsupported(c, "fmi2GetDirectionalDerivative");
}

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    return wf2_unsupported(c, "fmi2EnterEventMode");
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* fmi2eventInfo)
{
    (void)fmi2eventInfo;
    return wf2_unsupported(c, "fmi2NewDiscreteStates");
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return wf2_unsupported(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
    fmi2Boolean noSetFMUStatePriorToCurrentPoint,
    fmi2Boolean* enterEventMode,
    fmi2Boolean* terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
    return wf2_unsupported(c, "fmi2CompletedIntegratorStep");
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    (void)time;
    return wf2_unsupported(c, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    (void)x; (void)nx;
    return wf2_unsupported(c, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    (void)derivatives; (void)nx;
    return wf2_unsupported(c, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators; (void)ni;
    return wf2_unsupported(c, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    (void)x; (void)nx;
    return wf2_unsupported(c, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    (void)x_nominal; (void)nx;
    return wf2_unsupported(c, "fmi2GetNominalsOfContinuousStates");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
    const fmi2ValueReference vr[],
    size_t nvr,
    const fmi2Integer order[],
    const fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2SetRealInputDerivatives");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
    const fmi2ValueReference vr[],
    size_t nvr,
    const fmi2Integer order[],
    fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    if (nvr == 0) {
        return fmi2OK;
    }
    return wf2_unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return wf2_unsupported(c, "fmi2CancelStep");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value)
{
    (void)s; (void)value;
    return wf2_unsupported(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value)
{
    (void)s; (void)value;
    return wf2_unsupported(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value)
{
    (void)s; (void)value;
    return wf2_unsupported(c, "fmi2GetStringStatus");
}

