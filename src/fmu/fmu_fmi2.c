/* The FMI 2.0 Co-Simulation interface (fmi2.h) over an instance (fmu_inst.h). */
#include "fmu/fmi2.h"
#include "fmu/fmu_inst.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Fmi2 {
    LevfInst *in;
    fmi2CallbackFunctions cb;
    bool terminated;
    fmi2Real last_ok;
} Fmi2;

static void logger2(void *env, const char *instance, int status, const char *category,
                 const char *message)
{
    const Fmi2 *f = env;
    if (f->cb.logger)
        f->cb.logger(f->cb.componentEnvironment, instance, (fmi2Status)status, category, "%s",
                     message);
}

#define IN(c) (((Fmi2 *)(c))->in)

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)visible;
    Fmi2 *f = calloc(1, sizeof *f);
    if (!f)
        return NULL;
    if (functions)
        f->cb = *functions;
    /* a stand-in instance to log through until the real one exists */
    LevfInst tmp = {.log = logger2, .env = f, .log_on = LEVF_LOG_ALL};
    snprintf(tmp.name, sizeof tmp.name, "%s", instanceName ? instanceName : "levitator");
    if (fmuType != fmi2CoSimulation) {
        levf_refuse(&tmp, "fmi2Instantiate: Model Exchange");
        free(f);
        return NULL;
    }
    char res[4096];
    if (fmuResourceLocation && levf_uri_path(fmuResourceLocation, res, sizeof res) != 0) {
        levf_logf(&tmp, LEVF_ERROR, LEVF_LOG_ERROR,
                  "fmi2Instantiate: resource location \"%s\" is not a file: URI",
                  fmuResourceLocation);
        free(f);
        return NULL;
    }
    f->in = levf_new(instanceName, 2, fmuGUID, fmuResourceLocation ? res : NULL, logger2, f,
                     loggingOn);
    if (!f->in) {
        free(f);
        return NULL;
    }
    return f;
}

void fmi2FreeInstance(fmi2Component c)
{
    if (!c)
        return;
    levf_free(IN(c));
    free(c);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return (fmi2Status)levf_set_debug_logging(IN(c), loggingOn, nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined, (void)tolerance;   /* fixed steps: no tolerance to honour */
    ((Fmi2 *)c)->last_ok = startTime;
    return (fmi2Status)levf_setup(IN(c), startTime, stopTimeDefined, stopTime);
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return (fmi2Status)levf_enter_init(IN(c)); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return (fmi2Status)levf_exit_init(IN(c)); }
fmi2Status fmi2Terminate(fmi2Component c) { return (fmi2Status)levf_terminate(IN(c)); }

fmi2Status fmi2Reset(fmi2Component c)
{
    ((Fmi2 *)c)->terminated = false;
    return (fmi2Status)levf_reset(IN(c));
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    return (fmi2Status)levf_get_real(IN(c), vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    (void)vr, (void)value;
    return nvr ? (fmi2Status)levf_refuse(IN(c), "fmi2GetInteger (no Integer variables)") : fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    for (size_t i = 0; i < nvr; i++) {
        bool b;
        int rc = levf_get_bool(IN(c), &vr[i], 1, &b);
        if (rc != LEVF_OK)
            return (fmi2Status)rc;
        value[i] = b ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)vr, (void)value;
    return nvr ? (fmi2Status)levf_refuse(IN(c), "fmi2GetString (no String variables)") : fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return (fmi2Status)levf_set_real(IN(c), vr, nvr, value);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    (void)vr, (void)value;
    return nvr ? (fmi2Status)levf_refuse(IN(c), "fmi2SetInteger (no Integer variables)") : fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    (void)vr, (void)value;
    return nvr ? (fmi2Status)levf_refuse(IN(c), "fmi2SetBoolean (the Booleans are outputs)") : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)vr, (void)value;
    return nvr ? (fmi2Status)levf_refuse(IN(c), "fmi2SetString (no String variables)") : fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    LevfSaved *s = *FMUstate;
    int rc = levf_state_get(IN(c), &s);
    *FMUstate = s;
    return (fmi2Status)rc;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    int rc = levf_state_set(IN(c), FMUstate);
    if (rc == LEVF_OK)
        ((Fmi2 *)c)->terminated = IN(c)->run.phase == LEVF_TERMINATED;
    return (fmi2Status)rc;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    (void)c;
    free(*FMUstate);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    (void)c;
    *size = ((const LevfSaved *)FMUstate)->size;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    const LevfSaved *s = FMUstate;
    if (size < s->size)
        return (fmi2Status)levf_refuse(IN(c), "fmi2SerializeFMUstate into a buffer smaller than "
                                              "fmi2SerializedFMUstateSize");
    memcpy(serializedState, s->data, s->size);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    LevfSaved *s = NULL;
    int rc = levf_state_deserialize(IN(c), serializedState, size, &s);
    if (rc == LEVF_OK) {
        free(*FMUstate);
        *FMUstate = s;
    }
    return (fmi2Status)rc;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return (fmi2Status)levf_refuse(IN(c), "fmi2GetDirectionalDerivative "
                                          "(providesDirectionalDerivative=false)");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return (fmi2Status)levf_refuse(IN(c), "fmi2SetRealInputDerivatives "
                                          "(canInterpolateInputs=false: inputs are held)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return (fmi2Status)levf_refuse(IN(c), "fmi2GetRealOutputDerivatives "
                                          "(maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    Fmi2 *f = c;
    bool term;
    double last;
    int rc = levf_do_step(f->in, currentCommunicationPoint, communicationStepSize, &term, &last);
    f->last_ok = last;
    f->terminated = term;
    return (fmi2Status)rc;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return (fmi2Status)levf_refuse(IN(c), "fmi2CancelStep (doStep never returns fmi2Pending)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (s == fmi2DoStepStatus) {
        *value = ((Fmi2 *)c)->terminated ? fmi2Discard : fmi2OK;
        return fmi2OK;
    }
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (s == fmi2LastSuccessfulTime) {
        *value = ((Fmi2 *)c)->last_ok;
        return fmi2OK;
    }
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    if (s == fmi2Terminated) {
        *value = ((Fmi2 *)c)->terminated ? fmi2True : fmi2False;
        return fmi2OK;
    }
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)c, (void)s;
    *value = "";
    return fmi2Discard;
}
