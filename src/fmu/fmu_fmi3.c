/* The FMI 3.0 interface (fmi3.h) over an instance (fmu_inst.h): Co-Simulation;
 * every other function of the standard is present and refuses with a logged
 * reason (fmi3Error). */
#include "fmu/fmi3.h"
#include "fmu/fmu_inst.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Fmi3 {
    LevfInst *in;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
} Fmi3;

static void logger3(void *env, const char *instance, int status, const char *category,
                 const char *message)
{
    (void)instance;
    const Fmi3 *f = env;
    if (f->log)
        f->log(f->env, (fmi3Status)status, category, message);
}

#define IN(i) (((Fmi3 *)(i))->in)
#define NO(i, what) ((fmi3Status)levf_refuse(IN(i), what))

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    return (fmi3Status)levf_set_debug_logging(IN(instance), loggingOn, nCategories, categories);
}

/* Log through a stand-in instance before there is one. */
static void early_log(fmi3InstanceEnvironment env, fmi3LogMessageCallback log, const char *name,
                      const char *what)
{
    Fmi3 f = {NULL, env, log};
    LevfInst tmp = {.log = logger3, .env = &f, .log_on = LEVF_LOG_ALL};
    snprintf(tmp.name, sizeof tmp.name, "%s", name ? name : "levitator");
    levf_refuse(&tmp, what);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    early_log(env, logMessage, instanceName, "fmi3InstantiateModelExchange: Model Exchange");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn, (void)clockUpdate,
        (void)lockPreemption, (void)unlockPreemption;
    early_log(env, logMessage, instanceName, "fmi3InstantiateScheduledExecution: Scheduled Execution");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)visible, (void)earlyReturnAllowed, (void)requiredIntermediateVariables,
        (void)intermediateUpdate;
    if (eventModeUsed || nRequiredIntermediateVariables) {
        early_log(env, logMessage, instanceName,
                  "fmi3InstantiateCoSimulation: event mode and intermediate variables "
                  "(hasEventMode=false, no intermediate update)");
        return NULL;
    }
    Fmi3 *f = calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->env = env;
    f->log = logMessage;
    f->in = levf_new(instanceName, 3, instantiationToken, resourcePath, logger3, f, loggingOn);
    if (!f->in) {
        free(f);
        return NULL;
    }
    return f;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    if (!instance)
        return;
    levf_free(IN(instance));
    free(instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)toleranceDefined, (void)tolerance;
    int rc = levf_setup(IN(instance), startTime, stopTimeDefined, stopTime);
    return (fmi3Status)(rc != LEVF_OK ? rc : levf_enter_init(IN(instance)));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    return (fmi3Status)levf_exit_init(IN(instance));
}
fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    return NO(instance, "fmi3EnterEventMode (hasEventMode=false)");
}
fmi3Status fmi3Terminate(fmi3Instance instance) { return (fmi3Status)levf_terminate(IN(instance)); }
fmi3Status fmi3Reset(fmi3Instance instance) { return (fmi3Status)levf_reset(IN(instance)); }

fmi3Status fmi3GetFloat64(fmi3Instance instance, fmi3VRs vr, size_t nvr, fmi3Float64 values[],
                          size_t nValues)
{
    if (nValues != nvr)
        return NO(instance, "fmi3GetFloat64 with nValues != nValueReferences (no arrays)");
    return (fmi3Status)levf_get_real(IN(instance), vr, nvr, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, fmi3VRs vr, size_t nvr, const fmi3Float64 values[],
                          size_t nValues)
{
    if (nValues != nvr)
        return NO(instance, "fmi3SetFloat64 with nValues != nValueReferences (no arrays)");
    return (fmi3Status)levf_set_real(IN(instance), vr, nvr, values);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, fmi3VRs vr, size_t nvr, fmi3Boolean values[],
                          size_t nValues)
{
    if (nValues != nvr)
        return NO(instance, "fmi3GetBoolean with nValues != nValueReferences (no arrays)");
    return (fmi3Status)levf_get_bool(IN(instance), vr, nvr, values);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, fmi3VRs vr, size_t nvr, const fmi3Boolean values[],
                          size_t nValues)
{
    (void)vr, (void)values, (void)nValues;
    return nvr ? NO(instance, "fmi3SetBoolean (the Booleans are outputs)") : fmi3OK;
}

/* the types the FMU declares no variable of: fine with no value references */
#define NONE_OF(T)                                                                              \
    fmi3Status fmi3Get##T(fmi3Instance instance, fmi3VRs vr, size_t nvr, fmi3##T values[],      \
                          size_t nValues)                                                       \
    {                                                                                           \
        (void)vr, (void)values, (void)nValues;                                                  \
        return nvr ? NO(instance, "fmi3Get" #T " (no " #T " variables)") : fmi3OK;              \
    }                                                                                           \
    fmi3Status fmi3Set##T(fmi3Instance instance, fmi3VRs vr, size_t nvr, const fmi3##T values[], \
                          size_t nValues)                                                       \
    {                                                                                           \
        (void)vr, (void)values, (void)nValues;                                                  \
        return nvr ? NO(instance, "fmi3Set" #T " (no " #T " variables)") : fmi3OK;              \
    }
NONE_OF(Float32)
NONE_OF(Int8)
NONE_OF(UInt8)
NONE_OF(Int16)
NONE_OF(UInt16)
NONE_OF(Int32)
NONE_OF(UInt32)
NONE_OF(Int64)
NONE_OF(UInt64)
NONE_OF(String)

fmi3Status fmi3GetBinary(fmi3Instance instance, fmi3VRs vr, size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues)
{
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return nvr ? NO(instance, "fmi3GetBinary (no Binary variables)") : fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, fmi3VRs vr, size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues)
{
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return nvr ? NO(instance, "fmi3SetBinary (no Binary variables)") : fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance instance, fmi3VRs vr, size_t nvr, fmi3Clock values[])
{
    (void)vr, (void)values;
    return nvr ? NO(instance, "fmi3GetClock (no clocks)") : fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance instance, fmi3VRs vr, size_t nvr, const fmi3Clock values[])
{
    (void)vr, (void)values;
    return nvr ? NO(instance, "fmi3SetClock (no clocks)") : fmi3OK;
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference vr,
                                               size_t *nDependencies)
{
    (void)vr, (void)nDependencies;
    return NO(instance, "fmi3GetNumberOfVariableDependencies (dependencies are not declared)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    (void)dependent, (void)elementIndicesOfDependent, (void)independents,
        (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies;
    return NO(instance, "fmi3GetVariableDependencies (dependencies are not declared)");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    LevfSaved *s = *FMUState;
    int rc = levf_state_get(IN(instance), &s);
    *FMUState = s;
    return (fmi3Status)rc;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    return (fmi3Status)levf_state_set(IN(instance), FMUState);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    (void)instance;
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    (void)instance;
    *size = ((const LevfSaved *)FMUState)->size;
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    const LevfSaved *s = FMUState;
    if (size < s->size)
        return NO(instance, "fmi3SerializeFMUState into a buffer smaller than "
                            "fmi3SerializedFMUStateSize");
    memcpy(serializedState, s->data, s->size);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    LevfSaved *s = NULL;
    int rc = levf_state_deserialize(IN(instance), serializedState, size, &s);
    if (rc == LEVF_OK) {
        free(*FMUState);
        *FMUState = s;
    }
    return (fmi3Status)rc;
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, fmi3VRs unknowns, size_t nUnknowns,
                                        fmi3VRs knowns, size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    return NO(instance, "fmi3GetDirectionalDerivative (providesDirectionalDerivatives=false)");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, fmi3VRs unknowns, size_t nUnknowns,
                                    fmi3VRs knowns, size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    return NO(instance, "fmi3GetAdjointDerivative (providesAdjointDerivatives=false)");
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return NO(instance, "fmi3EnterConfigurationMode (no structural parameters)");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    return NO(instance, "fmi3ExitConfigurationMode (no structural parameters)");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    return NO(instance, "fmi3GetIntervalDecimal (no clocks)");
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    return NO(instance, "fmi3GetIntervalFraction (no clocks)");
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, fmi3VRs vr, size_t nvr, fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return NO(instance, "fmi3GetShiftDecimal (no clocks)");
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return NO(instance, "fmi3GetShiftFraction (no clocks)");
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                  const fmi3Float64 intervals[])
{
    (void)vr, (void)nvr, (void)intervals;
    return NO(instance, "fmi3SetIntervalDecimal (no clocks)");
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return NO(instance, "fmi3SetIntervalFraction (no clocks)");
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, fmi3VRs vr, size_t nvr, const fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return NO(instance, "fmi3SetShiftDecimal (no clocks)");
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return NO(instance, "fmi3SetShiftFraction (no clocks)");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    return NO(instance, "fmi3EvaluateDiscreteStates (hasEventMode=false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate, (void)terminateSimulation, (void)nominalsOfContinuousStatesChanged,
        (void)valuesOfContinuousStatesChanged, (void)nextEventTimeDefined, (void)nextEventTime;
    return NO(instance, "fmi3UpdateDiscreteStates (hasEventMode=false)");
}

/* Model Exchange: present, refused (a Co-Simulation FMU only) */
#define ME "Model Exchange (this FMU is Co-Simulation only)"
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    return NO(instance, "fmi3EnterContinuousTimeMode: " ME);
}
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return NO(instance, "fmi3CompletedIntegratorStep: " ME);
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    (void)time;
    return NO(instance, "fmi3SetTime: " ME);
}
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates, (void)nContinuousStates;
    return NO(instance, "fmi3SetContinuousStates: " ME);
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    (void)derivatives, (void)nContinuousStates;
    return NO(instance, "fmi3GetContinuousStateDerivatives: " ME);
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators)
{
    (void)eventIndicators, (void)nEventIndicators;
    return NO(instance, "fmi3GetEventIndicators: " ME);
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates, (void)nContinuousStates;
    return NO(instance, "fmi3GetContinuousStates: " ME);
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates)
{
    (void)nominals, (void)nContinuousStates;
    return NO(instance, "fmi3GetNominalsOfContinuousStates: " ME);
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    (void)nEventIndicators;
    return NO(instance, "fmi3GetNumberOfEventIndicators: " ME);
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    (void)nContinuousStates;
    return NO(instance, "fmi3GetNumberOfContinuousStates: " ME);
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return NO(instance, "fmi3EnterStepMode (hasEventMode=false: step mode follows initialization)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, fmi3VRs vr, size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
{
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return NO(instance, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    bool term;
    double last;
    int rc = levf_do_step(IN(instance), currentCommunicationPoint, communicationStepSize, &term, &last);
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = term || rc >= LEVF_ERROR;
    *lastSuccessfulTime = last;
    /* a step cut short at the stop time: Discard, terminateSimulation, lastSuccessfulTime */
    return (fmi3Status)rc;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference, (void)activationTime;
    return NO(instance, "fmi3ActivateModelPartition: Scheduled Execution");
}
