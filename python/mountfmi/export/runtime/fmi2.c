/*
 * fmi2.c -- FMI 2.0 glue: Model Exchange and Co-Simulation in one binary.
 *
 * Only FMI 2 specifics live here: function signatures, the state tables of the standard
 * (FMI 2.0.x, CS section 4.2.4 and ME section 3.2.3) as allowed-state masks, the
 * logger adapter and status mapping.  Everything else is in the version-neutral core
 * (mf_runtime.h), to be shared with a later fmi3.c.
 *
 * Every function first checks the instance pointer and the state; any fmi2Error moves
 * the instance to the Error state, where only Reset, FreeInstance, the getters (for
 * debugging) and the FMU-state functions work.  After fmi2Fatal only FreeInstance does.
 */
#include <string.h>

#include "fmi2Functions.h"
#include "mf_runtime.h"

/* ---- allowed states per function (the masks mirror the standard's tables) ---------- */
#define S_INST MF_ST_INSTANTIATED
#define S_INIT MF_ST_INIT
#define S_EVENT MF_ST_EVENT
#define S_CT MF_ST_CONTINUOUS
#define S_DONE MF_ST_STEP_COMPLETE
#define S_BUSY MF_ST_STEP_IN_PROGRESS
#define S_FAILED MF_ST_STEP_FAILED
#define S_CANCELED MF_ST_STEP_CANCELED
#define S_TERM MF_ST_TERMINATED
#define S_ERR MF_ST_ERROR

#define M_ANY_BUT_FATAL (S_INST | S_INIT | S_EVENT | S_CT | S_DONE | S_BUSY | S_FAILED | \
                         S_CANCELED | S_TERM | S_ERR)
#define M_LIFECYCLE (S_INST | S_INIT | S_EVENT | S_CT | S_DONE | S_FAILED | S_CANCELED | \
                     S_TERM | S_ERR)      /* Reset, FMU state functions */
#define M_GET (S_INIT | S_EVENT | S_CT | S_DONE | S_FAILED | S_CANCELED | S_TERM | S_ERR)
#define M_SET_REAL (S_INST | S_INIT | S_EVENT | S_CT | S_DONE)
#define M_SET_OTHER (S_INST | S_INIT | S_EVENT | S_DONE)
#define M_TERMINATE (S_EVENT | S_CT | S_DONE | S_FAILED)
#define M_ME_GET (S_INIT | S_EVENT | S_CT | S_TERM | S_ERR)
#define M_NOMINALS (S_INST | S_EVENT | S_CT | S_TERM | S_ERR)
#define M_IN_DER (S_INST | S_INIT | S_DONE)
#define M_OUT_DER (S_DONE | S_FAILED | S_CANCELED | S_TERM | S_ERR)
#define M_STATUS (S_DONE | S_BUSY | S_FAILED | S_TERM)

enum { BOTH = -1 };   /* interface requirement: BOTH or an mf_interface */

#define ST(s) ((fmi2Status)(s))

static void emit2(const mf_instance *inst, mf_status status, const char *category,
                  const char *message) {
    fmi2CallbackLogger logger = (fmi2CallbackLogger)inst->logger;
    logger((fmi2ComponentEnvironment)inst->logger_env, inst->name, (fmi2Status)status,
           category, message);
}

/* Common prologue: a usable instance, the right interface type, an allowed state. */
static mf_instance *enter(fmi2Component c, const char *fn, int mask, int iface) {
    mf_instance *inst = (mf_instance *)c;
    if (!mf_instance_ok(inst)) return NULL;   /* nobody to log to */
    mf_log(inst, MF_OK, MF_LOG_CALLS, "%s", fn);
    if (inst->dyn.state == MF_ST_FATAL) {
        mf_log(inst, MF_ERROR, MF_LOG_ERROR,
               "%s: not allowed in state Fatal (only fmi2FreeInstance is)", fn);
        return NULL;
    }
    if (iface != BOTH && (int)inst->interface_type != iface) {
        mf_error(inst, "%s: only available for %s instances", fn,
                 iface == MF_MODEL_EXCHANGE ? "Model Exchange" : "Co-Simulation");
        return NULL;
    }
    if (!(inst->dyn.state & mask)) {
        mf_error(inst, "%s: not allowed in state %s (illegal call sequence)", fn,
                 mf_state_name(inst->dyn.state));
        return NULL;
    }
    return inst;
}

#define ENTER(fn, mask, iface)                          \
    mf_instance *inst = enter(c, fn, (mask), (iface));  \
    if (!inst) return fmi2Error

/* ---- common functions ------------------------------------------------------------------ */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    unsigned bits = 0;
    size_t i;
    mf_status status = MF_OK;
    ENTER("fmi2SetDebugLogging", M_ANY_BUT_FATAL, BOTH);
    if (!loggingOn) {
        inst->logging_on = 0;
        inst->log_categories = 0;
        return fmi2OK;
    }
    if (nCategories > 0 && !categories)
        return ST(mf_error(inst, "fmi2SetDebugLogging: categories[] is NULL with nCategories = %zu",
                           nCategories));
    for (i = 0; i < nCategories; i++) {
        unsigned b = mf_log_category(categories[i]);
        if (!b) {
            mf_log(inst, MF_WARNING, MF_LOG_FORCE,
                   "fmi2SetDebugLogging: unknown log category \"%s\" ignored",
                   categories[i] ? categories[i] : "(null)");
            status = MF_WARNING;
        }
        bits |= b;
    }
    inst->logging_on = 1;
    inst->log_categories = nCategories == 0 ? MF_LOG_ALL : bits;
    return ST(status);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    mf_instance *inst;
    (void)visible;
    if (!functions) return NULL;  /* not even a logger to complain to */
    inst = mf_instance_new(
        "fmi2Instantiate", instanceName,
        (mf_interface)fmuType,   /* same numbering; invalid values are reported inside */
        fmuGUID, emit2, (mf_generic_fn)functions->logger, functions->componentEnvironment,
        functions->allocateMemory, functions->freeMemory, loggingOn);
    /* only models with a table read resources/ (a file: URI in FMI 2) */
    if (inst && mf_table_load(inst, "fmi2Instantiate", fmuResourceLocation, 1) != MF_OK) {
        mf_instance_free(inst);
        return NULL;
    }
    return (fmi2Component)inst;
}

void fmi2FreeInstance(fmi2Component c) {
    mf_instance *inst = (mf_instance *)c;
    if (!mf_instance_ok(inst)) return;
    mf_log(inst, MF_OK, MF_LOG_CALLS, "fmi2FreeInstance");
    mf_instance_free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    ENTER("fmi2SetupExperiment", S_INST, BOTH);
    return ST(mf_setup_experiment(inst, "fmi2SetupExperiment", toleranceDefined, tolerance,
                                  startTime, stopTimeDefined, stopTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ENTER("fmi2EnterInitializationMode", S_INST, BOTH);
    inst->dyn.state = MF_ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    ENTER("fmi2ExitInitializationMode", S_INIT, BOTH);
    if (mf_exit_initialization(inst, "fmi2ExitInitializationMode") != MF_OK) return fmi2Error;
    inst->dyn.state = inst->interface_type == MF_MODEL_EXCHANGE ? MF_ST_EVENT : MF_ST_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ENTER("fmi2Terminate", M_TERMINATE, BOTH);
    inst->dyn.state = MF_ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    ENTER("fmi2Reset", M_LIFECYCLE, BOTH);
    mf_instance_reset(inst);
    return fmi2OK;
}

/* ---- getting and setting values --------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    ENTER("fmi2GetReal", M_GET, BOTH);
    return ST(mf_get_real(inst, "fmi2GetReal", vr, nvr, value));
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    ENTER("fmi2GetInteger", M_GET, BOTH);
    return ST(mf_not_real_type(inst, "fmi2GetInteger", "Integer", vr, nvr, value));
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    ENTER("fmi2GetBoolean", M_GET, BOTH);
    return ST(mf_not_real_type(inst, "fmi2GetBoolean", "Boolean", vr, nvr, value));
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    ENTER("fmi2GetString", M_GET, BOTH);
    return ST(mf_not_real_type(inst, "fmi2GetString", "String", vr, nvr, value));
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    ENTER("fmi2SetReal", M_SET_REAL, BOTH);
    return ST(mf_set_real(inst, "fmi2SetReal", vr, nvr, value));
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    ENTER("fmi2SetInteger", M_SET_OTHER, BOTH);
    return ST(mf_not_real_type(inst, "fmi2SetInteger", "Integer", vr, nvr, value));
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    ENTER("fmi2SetBoolean", M_SET_OTHER, BOTH);
    return ST(mf_not_real_type(inst, "fmi2SetBoolean", "Boolean", vr, nvr, value));
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    ENTER("fmi2SetString", M_SET_OTHER, BOTH);
    return ST(mf_not_real_type(inst, "fmi2SetString", "String", vr, nvr, value));
}

/* ---- FMU state ------------------------------------------------------------------------- */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    ENTER("fmi2GetFMUstate", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_get(inst, "fmi2GetFMUstate", FMUstate));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    ENTER("fmi2SetFMUstate", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_set(inst, "fmi2SetFMUstate", FMUstate));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    ENTER("fmi2FreeFMUstate", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_free(inst, "fmi2FreeFMUstate", FMUstate));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    ENTER("fmi2SerializedFMUstateSize", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_size(inst, "fmi2SerializedFMUstateSize", FMUstate, size));
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    ENTER("fmi2SerializeFMUstate", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_serialize(inst, "fmi2SerializeFMUstate", FMUstate, serializedState, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    ENTER("fmi2DeSerializeFMUstate", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_deserialize(inst, "fmi2DeSerializeFMUstate", serializedState, size,
                                      FMUstate));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    ENTER("fmi2GetDirectionalDerivative", M_GET, BOTH);
    return ST(mf_directional_derivative(inst, "fmi2GetDirectionalDerivative", vUnknown_ref,
                                        nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown));
}

/* ---- Model Exchange -------------------------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    ENTER("fmi2EnterEventMode", S_EVENT | S_CT, MF_MODEL_EXCHANGE);
    inst->dyn.state = MF_ST_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    ENTER("fmi2NewDiscreteStates", S_EVENT, MF_MODEL_EXCHANGE);
    if (!eventInfo) return ST(mf_error(inst, "fmi2NewDiscreteStates: eventInfo is NULL"));
    /* Pure ODE without discrete states or time events: the iteration converges at once. */
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    ENTER("fmi2EnterContinuousTimeMode", S_EVENT, MF_MODEL_EXCHANGE);
    inst->dyn.state = MF_ST_CONTINUOUS;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    ENTER("fmi2CompletedIntegratorStep", S_CT, MF_MODEL_EXCHANGE);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation)
        return ST(mf_error(inst, "fmi2CompletedIntegratorStep: NULL output argument"));
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    ENTER("fmi2SetTime", S_EVENT | S_CT, MF_MODEL_EXCHANGE);
    return ST(mf_set_time(inst, "fmi2SetTime", time));
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    ENTER("fmi2SetContinuousStates", S_CT, MF_MODEL_EXCHANGE);
    return ST(mf_set_states(inst, "fmi2SetContinuousStates", x, nx));
}

/* Also allowed in InitializationMode (unlike the 2.0 table): the derivatives are
   readable there through fmi2GetReal anyway, so refusing them here would only be
   inconsistent. */
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    ENTER("fmi2GetDerivatives", M_ME_GET, MF_MODEL_EXCHANGE);
    return ST(mf_get_derivatives(inst, "fmi2GetDerivatives", derivatives, nx));
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    ENTER("fmi2GetEventIndicators", M_ME_GET, MF_MODEL_EXCHANGE);
    (void)eventIndicators;
    if (ni != 0)
        return ST(mf_error(inst, "fmi2GetEventIndicators: ni = %zu but the model has no event "
                           "indicators", ni));
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    ENTER("fmi2GetContinuousStates", M_ME_GET, MF_MODEL_EXCHANGE);
    return ST(mf_get_states(inst, "fmi2GetContinuousStates", x, nx));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    size_t i;
    ENTER("fmi2GetNominalsOfContinuousStates", M_NOMINALS, MF_MODEL_EXCHANGE);
    if (nx != (size_t)inst->model->nx)
        return ST(mf_error(inst, "fmi2GetNominalsOfContinuousStates: nx = %zu but the model has "
                           "%d states", nx, inst->model->nx));
    if (nx > 0 && !x_nominal)
        return ST(mf_error(inst, "fmi2GetNominalsOfContinuousStates: x_nominal is NULL"));
    for (i = 0; i < nx; i++) x_nominal[i] = 1.0;
    return fmi2OK;
}

/* ---- Co-Simulation --------------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    ENTER("fmi2SetRealInputDerivatives", M_IN_DER, MF_CO_SIMULATION);
    return ST(mf_set_input_derivatives(inst, "fmi2SetRealInputDerivatives", vr, nvr, order, value));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    ENTER("fmi2GetRealOutputDerivatives", M_OUT_DER, MF_CO_SIMULATION);
    return ST(mf_get_output_derivatives(inst, "fmi2GetRealOutputDerivatives", vr, nvr, order, value));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    ENTER("fmi2DoStep", S_DONE, MF_CO_SIMULATION);
    (void)noSetFMUStatePriorToCurrentPoint;
    return ST(mf_do_step(inst, "fmi2DoStep", currentCommunicationPoint, communicationStepSize));
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    ENTER("fmi2CancelStep", M_ANY_BUT_FATAL, MF_CO_SIMULATION);
    return ST(mf_error(inst, "fmi2CancelStep: not supported: fmi2DoStep is synchronous and never "
                       "returns fmi2Pending (state %s)", mf_state_name(inst->dyn.state)));
}

/* The only status information this FMU has: the last successful time, and that it never
   asks to terminate.  Everything else is fmi2Discard, as the standard prescribes for
   status kinds a slave cannot provide. */
static fmi2Status status_unavailable(mf_instance *inst, const char *fn, fmi2StatusKind s) {
    if (s != fmi2DoStepStatus && s != fmi2PendingStatus && s != fmi2LastSuccessfulTime &&
        s != fmi2Terminated)
        return ST(mf_error(inst, "%s: unknown status kind %d", fn, (int)s));
    mf_log(inst, MF_DISCARD, MF_LOG_DISCARD, "%s: status kind %d is not available from this FMU",
           fn, (int)s);
    return fmi2Discard;
}

#define STATUS_PROLOGUE(fn)                                                         \
    ENTER(fn, M_STATUS, MF_CO_SIMULATION);                                          \
    if (!value) return ST(mf_error(inst, "%s: value pointer is NULL", fn))

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    STATUS_PROLOGUE("fmi2GetStatus");
    return status_unavailable(inst, "fmi2GetStatus", s);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    STATUS_PROLOGUE("fmi2GetRealStatus");
    if (s == fmi2LastSuccessfulTime) {
        *value = inst->dyn.last_successful_time;
        return fmi2OK;
    }
    return status_unavailable(inst, "fmi2GetRealStatus", s);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    STATUS_PROLOGUE("fmi2GetIntegerStatus");
    return status_unavailable(inst, "fmi2GetIntegerStatus", s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    STATUS_PROLOGUE("fmi2GetBooleanStatus");
    if (s == fmi2Terminated) {
        *value = fmi2False;
        return fmi2OK;
    }
    return status_unavailable(inst, "fmi2GetBooleanStatus", s);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    STATUS_PROLOGUE("fmi2GetStringStatus");
    return status_unavailable(inst, "fmi2GetStringStatus", s);
}
