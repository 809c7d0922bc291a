/* FMI 3.0 glue of a wingc reduced plant: Co-Simulation and Model Exchange (docs/fmi.md of
 * wingc). The same for every model; the model is wingc_fmu_config.h and its plant header.
 * Build: cc -std=c99 -shared -fPIC -I. wingc_fmi3.c -lm (one translation unit). */
#include "fmi3Functions.h"
#include "wingc_fmu_core.h"

/* The FMI 3 instance: the plant instance and what the importer handed over. */
typedef struct {
    wf_instance *core;
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
    int logging;
    int model_exchange;
    int terminated;
} wf3_instance;

/* The logger the core calls: errors always, information when logging is on. */
static void wf3_log(void *env, const char *name, int error, const char *message)
{
    wf3_instance *g = (wf3_instance *)env;
    (void)name;
    if (g != NULL && g->log != NULL && (error || g->logging)) {
        g->log(g->env, error ? fmi3Error : fmi3OK, error ? "logStatusError" : "logEvents", message);
    }
}

static fmi3Status wf3_unsupported(fmi3Instance instance, const char *what)
{
    wf3_instance *g = (wf3_instance *)instance;
    if (g != NULL && g->core != NULL) {
        wf_logf(g->core, 1, "%s is not supported by this FMU (docs/fmi.md#limits)", what);
    }
    return fmi3Error;
}

static fmi3Instance wf3_instantiate(fmi3String instanceName, fmi3String instantiationToken, fmi3Boolean loggingOn,
                                    fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage, int me)
{
    wf3_instance *g = (wf3_instance *)calloc(1, sizeof(wf3_instance));
    if (g == NULL) {
        if (logMessage != NULL) {
            logMessage(env, fmi3Error, "logStatusError", "out of memory");
        }
        return NULL;
    }
    g->log = logMessage;
    g->env = env;
    g->logging = loggingOn ? 1 : 0;
    g->model_exchange = me;
    g->core = wf_new(instanceName, wf3_log, g);
    if (g->core == NULL) {
        if (logMessage != NULL) {
            logMessage(env, fmi3Error, "logStatusError", "out of memory");
        }
        free(g);
        return NULL;
    }
    if (instantiationToken == NULL || strcmp(instantiationToken, WF_TOKEN) != 0) {
        wf_logf(g->core, 1, "instantiation token %s does not match this FMU's %s: the model description is from another FMU",
                instantiationToken != NULL ? instantiationToken : "(none)", WF_TOKEN);
        wf_free(g->core);
        free(g);
        return NULL;
    }
    return g;
}

#define WF3_CORE(instance) (((wf3_instance *)(instance))->core)

const char *fmi3GetVersion(void)
{
    return fmi3Version;
}

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    (void)nCategories;
    (void)categories;
    if (instance == NULL) {
        return fmi3Error;
    }
    ((wf3_instance *)instance)->logging = loggingOn ? 1 : 0;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)resourcePath;
    (void)visible;
#if WF_HAS_SCHEDULE
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "an FMU with a speed schedule offers Co-Simulation only (the schedule's phase is a discrete state)");
    }
    (void)instanceName;
    (void)instantiationToken;
    (void)loggingOn;
    return NULL;
#else
    return wf3_instantiate(instanceName, instantiationToken, loggingOn, instanceEnvironment, logMessage, 1);
#endif
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage != NULL) {
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       "event mode is not supported: this FMU has no events (hasEventMode = false)");
        }
        return NULL;
    }
    return wf3_instantiate(instanceName, instantiationToken, loggingOn, instanceEnvironment, logMessage, 0);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "Scheduled Execution is not supported");
    }
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    if (instance != NULL) {
        wf_free(WF3_CORE(instance));
        free(instance);
    }
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (instance == NULL) {
        return fmi3Error;
    }
    if (!isfinite(startTime)) {
        wf_logf(WF3_CORE(instance), 1, "start time %g is not finite", startTime);
        return fmi3Error;
    }
    WF3_CORE(instance)->t = startTime;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    return wf_initialize(WF3_CORE(instance)) == 0 ? fmi3OK : fmi3Error;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error;
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    ((wf3_instance *)instance)->terminated = 1;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    wf_reset(WF3_CORE(instance));
    ((wf3_instance *)instance)->terminated = 0;
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues)
{
    size_t i;
    if (instance == NULL) {
        return fmi3Error;
    }
    if (nValues != nValueReferences) {
        wf_logf(WF3_CORE(instance), 1, "fmi3GetFloat64: %u values for %u value references (every variable is a scalar)",
                (unsigned)nValues, (unsigned)nValueReferences);
        return fmi3Error;
    }
    for (i = 0; i < nValueReferences; ++i) {
        if (wf_get(WF3_CORE(instance), valueReferences[i], &values[i]) != 0) {
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues)
{
    size_t i;
    double *old;
    if (instance == NULL) {
        return fmi3Error;
    }
    if (nValues != nValueReferences) {
        wf_logf(WF3_CORE(instance), 1, "fmi3SetFloat64: %u values for %u value references (every variable is a scalar)",
                (unsigned)nValues, (unsigned)nValueReferences);
        return fmi3Error;
    }
    /* all or nothing: each value before the call is kept, and a set that fails puts the
       earlier ones back in reverse order (a variable set twice returns to its first value) */
    old = (double *)malloc((nValueReferences > 0 ? nValueReferences : 1) * sizeof *old);
    if (old == NULL) {
        wf_logf(WF3_CORE(instance), 1, "fmi3SetFloat64: out of memory");
        return fmi3Error;
    }
    for (i = 0; i < nValueReferences; ++i) {
        old[i] = values[i];
        (void)wf_get(WF3_CORE(instance), valueReferences[i], &old[i]);
        if (wf_set(WF3_CORE(instance), valueReferences[i], values[i]) != 0) {
            while (i-- > 0) {
                (void)wf_set(WF3_CORE(instance), valueReferences[i], old[i]);
            }
            free(old);
            return fmi3Error;
        }
    }
    free(old);
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    if (instance == NULL) {
        return fmi3Error;
    }
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    if (!isfinite(time)) {
        wf_logf(WF3_CORE(instance), 1, "time %g is not finite", time);
        return fmi3Error;
    }
    WF3_CORE(instance)->t = time;
    return fmi3OK;
}

static fmi3Status wf3_check_states(fmi3Instance instance, size_t n, const char *what)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    if (!((wf3_instance *)instance)->model_exchange) {
        wf_logf(WF3_CORE(instance), 1, "%s: the instance is a Co-Simulation one", what);
        return fmi3Error;
    }
    if (n != (size_t)WF_N_STATES) {
        wf_logf(WF3_CORE(instance), 1, "%s: %u values, the FMU has %d continuous states", what, (unsigned)n,
                WF_N_STATES);
        return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    if (wf3_check_states(instance, nContinuousStates, "fmi3SetContinuousStates") != fmi3OK) {
        return fmi3Error;
    }
    return wf_set_states(WF3_CORE(instance), continuousStates) == 0 ? fmi3OK : fmi3Error;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    if (wf3_check_states(instance, nContinuousStates, "fmi3GetContinuousStateDerivatives") != fmi3OK) {
        return fmi3Error;
    }
    return wf_derivatives(WF3_CORE(instance), derivatives) == 0 ? fmi3OK : fmi3Error;
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)
{
    (void)eventIndicators;
    if (instance == NULL) {
        return fmi3Error;
    }
    if (nEventIndicators != 0) {
        wf_logf(WF3_CORE(instance), 1, "the FMU has no event indicators");
        return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates)
{
    if (wf3_check_states(instance, nContinuousStates, "fmi3GetContinuousStates") != fmi3OK) {
        return fmi3Error;
    }
    wf_get_states(WF3_CORE(instance), continuousStates);
    return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates)
{
    size_t i;
    if (wf3_check_states(instance, nContinuousStates, "fmi3GetNominalsOfContinuousStates") != fmi3OK) {
        return fmi3Error;
    }
    for (i = 0; i < nContinuousStates; ++i) {
        nominals[i] = 1.0;
    }
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    *nContinuousStates = ((wf3_instance *)instance)->model_exchange ? (size_t)WF_N_STATES : 0;
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    wf_instance *in;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (instance == NULL) {
        return fmi3Error;
    }
    in = WF3_CORE(instance);
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = in->t;
    if (((wf3_instance *)instance)->model_exchange) {
        wf_logf(in, 1, "fmi3DoStep: the instance is a Model Exchange one");
        return fmi3Error;
    }
    if (!in->initialized) {
        wf_logf(in, 1, "fmi3DoStep before fmi3ExitInitializationMode");
        return fmi3Error;
    }
    if (((wf3_instance *)instance)->terminated) {
        wf_logf(in, 1, "fmi3DoStep after fmi3Terminate: reset or free the instance");
        return fmi3Error;
    }
    if (!isfinite(currentCommunicationPoint)) {
        wf_logf(in, 1, "communication point %g is not finite", currentCommunicationPoint);
        return fmi3Error;
    }
    in->t = currentCommunicationPoint;
    if (wf_do_step(in, communicationStepSize) != 0) {
        *lastSuccessfulTime = in->t;
        return fmi3Error;
    }
    *lastSuccessfulTime = in->t;
    return fmi3OK;
}

/* Everything below is part of the FMI 3 interface but not of this FMU (no other variable
   types, no clocks, no FMU state, no directional derivatives): it logs and returns an error. */

fmi3Status fmi3GetFloat32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Float32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetFloat32");
}

fmi3Status fmi3GetInt8(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Int8 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetInt8");
}

fmi3Status fmi3GetUInt8(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt8 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetUInt8");
}

fmi3Status fmi3GetInt16(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Int16 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetInt16");
}

fmi3Status fmi3GetUInt16(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt16 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetUInt16");
}

fmi3Status fmi3GetInt32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Int32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetInt32");
}

fmi3Status fmi3GetUInt32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetUInt32");
}

fmi3Status fmi3GetInt64(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Int64 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetInt64");
}

fmi3Status fmi3GetUInt64(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt64 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetUInt64");
}

fmi3Status fmi3GetBoolean(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Boolean values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetBoolean");
}

fmi3Status fmi3GetString(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3String values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetString");
}

fmi3Status fmi3GetBinary(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    size_t valueSizes[],
    fmi3Binary values[],
    size_t nValues)
{
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetBinary");
}

fmi3Status fmi3GetClock(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Clock values[])
{
    (void)valueReferences; (void)values;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetClock");
}

fmi3Status fmi3SetFloat32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Float32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetFloat32");
}

fmi3Status fmi3SetInt8(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Int8 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetInt8");
}

fmi3Status fmi3SetUInt8(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt8 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetUInt8");
}

fmi3Status fmi3SetInt16(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Int16 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetInt16");
}

fmi3Status fmi3SetUInt16(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt16 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetUInt16");
}

fmi3Status fmi3SetInt32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Int32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetInt32");
}

fmi3Status fmi3SetUInt32(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt32 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetUInt32");
}

fmi3Status fmi3SetInt64(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Int64 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetInt64");
}

fmi3Status fmi3SetUInt64(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt64 values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetUInt64");
}

fmi3Status fmi3SetBoolean(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Boolean values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetBoolean");
}

fmi3Status fmi3SetString(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3String values[],
    size_t nValues)
{
    (void)valueReferences; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetString");
}

fmi3Status fmi3SetBinary(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const size_t valueSizes[],
    const fmi3Binary values[],
    size_t nValues)
{
    (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetBinary");
}

fmi3Status fmi3SetClock(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Clock values[])
{
    (void)valueReferences; (void)values;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetClock");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference, size_t* nDependencies)
{
    (void)valueReference; (void)nDependencies;
    return wf3_unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance,
    fmi3ValueReference dependent,
    size_t elementIndicesOfDependent[],
    fmi3ValueReference independents[],
    size_t elementIndicesOfIndependents[],
    fmi3DependencyKind dependencyKinds[],
    size_t nDependencies)
{
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return wf3_unsupported(instance, "fmi3GetVariableDependencies");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* FMUState)
{
    (void)FMUState;
    return wf3_unsupported(instance, "fmi3GetFMUState");
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    (void)FMUState;
    return wf3_unsupported(instance, "fmi3SetFMUState");
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* FMUState)
{
    (void)FMUState;
    return wf3_unsupported(instance, "fmi3FreeFMUState");
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t* size)
{
    (void)FMUState; (void)size;
    return wf3_unsupported(instance, "fmi3SerializedFMUStateSize");
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size)
{
    (void)FMUState; (void)serializedState; (void)size;
    return wf3_unsupported(instance, "fmi3SerializeFMUState");
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance,
    const fmi3Byte serializedState[],
    size_t size,
    fmi3FMUState* FMUState)
{
    (void)serializedState; (void)size; (void)FMUState;
    return wf3_unsupported(instance, "fmi3DeserializeFMUState");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance,
    const fmi3ValueReference unknowns[],
    size_t nUnknowns,
    const fmi3ValueReference knowns[],
    size_t nKnowns,
    const fmi3Float64 seed[],
    size_t nSeed,
    fmi3Float64 sensitivity[],
    size_t nSensitivity)
{
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity; (void)nSensitivity;
    return wf3_unsupported(instance, "fmi3GetDirectionalDerivative");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance,
    const fmi3ValueReference unknowns[],
    size_t nUnknowns,
    const fmi3ValueReference knowns[],
    size_t nKnowns,
    const fmi3Float64 seed[],
    size_t nSeed,
    fmi3Float64 sensitivity[],
    size_t nSensitivity)
{
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity; (void)nSensitivity;
    return wf3_unsupported(instance, "fmi3GetAdjointDerivative");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return wf3_unsupported(instance, "fmi3EnterConfigurationMode");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    return wf3_unsupported(instance, "fmi3ExitConfigurationMode");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Float64 intervals[],
    fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)intervals; (void)qualifiers;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt64 counters[],
    fmi3UInt64 resolutions[],
    fmi3IntervalQualifier qualifiers[])
{
    (void)valueReferences; (void)counters; (void)resolutions; (void)qualifiers;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3Float64 shifts[])
{
    (void)valueReferences; (void)shifts;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    fmi3UInt64 counters[],
    fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)counters; (void)resolutions;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Float64 intervals[])
{
    (void)valueReferences; (void)intervals;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt64 counters[],
    const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)counters; (void)resolutions;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Float64 shifts[])
{
    (void)valueReferences; (void)shifts;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3UInt64 counters[],
    const fmi3UInt64 resolutions[])
{
    (void)valueReferences; (void)counters; (void)resolutions;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    return wf3_unsupported(instance, "fmi3EvaluateDiscreteStates");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
    const fmi3ValueReference valueReferences[],
    size_t nValueReferences,
    const fmi3Int32 orders[],
    fmi3Float64 values[],
    size_t nValues)
{
    (void)valueReferences; (void)orders; (void)values; (void)nValues;
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return wf3_unsupported(instance, "fmi3GetOutputDerivatives");
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime)
{
    (void)clockReference; (void)activationTime;
    return wf3_unsupported(instance, "fmi3ActivateModelPartition");
}

