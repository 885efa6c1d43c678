/*
 * fmi3.c -- FMI 3.0 glue: Model Exchange and Co-Simulation on the version-neutral core.
 *
 * Compiled only with -DMF_FMI3 (the FMI 3 variant of an FMU is model.c + mf_*.c + this
 * file, see its sources/buildDescription.xml).  Without the define the file is empty, so
 * an FMI 2 build that compiles every .c of the runtime folder stays exactly the FMI 2
 * binary: fmi2.c and fmi3.c never need to be linked together (they could be, the
 * symbol names do not clash).
 *
 * Only FMI 3 specifics live here: signatures, the state machine of the 3.0 standard as
 * allowed-state masks (ME section 3.2, CS section 4.2), array variables in
 * Get/SetFloat64 (nValues = total number of elements, MF_MODEL.array_size), the logger adapter and the features this FMU does not have (clocks,
 * Scheduled Execution, configuration mode, event mode in CS, intermediate update).
 *
 * State mapping onto the core:  Instantiated, InitializationMode, EventMode,
 * ContinuousTimeMode and Terminated are the core's states; CS Step Mode is the core's
 * StepComplete.  Any fmi3Error moves the instance to the Error state (only Reset,
 * FreeInstance, the getters for diagnosis and the FMU-state functions work there).
 *
 * Co-Simulation inputs: FMI 3 has no SetRealInputDerivatives.  Inputs keep the value set
 * before fmi3DoStep for the whole step (zero-order hold); the core's input-derivative
 * Taylor terms stay zero.  (FMI 3 only offers intermediate update for inputs inside a
 * step, which this FMU does not provide: providesIntermediateUpdate = false.)
 */
#ifdef MF_FMI3

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "mf_runtime.h"

/* ---- allowed states per function -------------------------------------------------- */
#define S_INST MF_ST_INSTANTIATED
#define S_INIT MF_ST_INIT
#define S_EVENT MF_ST_EVENT
#define S_CT MF_ST_CONTINUOUS
#define S_STEP MF_ST_STEP_COMPLETE   /* FMI 3 Step Mode */
#define S_TERM MF_ST_TERMINATED
#define S_ERR MF_ST_ERROR

#define M_ANY_BUT_FATAL (S_INST | S_INIT | S_EVENT | S_CT | S_STEP | S_TERM | S_ERR)
#define M_LIFECYCLE M_ANY_BUT_FATAL                /* Reset, FMU state functions */
#define M_GET (S_INIT | S_EVENT | S_CT | S_STEP | S_TERM | S_ERR)
#define M_SET (S_INST | S_INIT | S_EVENT | S_CT | S_STEP)
#define M_TERMINATE (S_EVENT | S_CT | S_STEP)
#define M_ME_GET (S_INIT | S_EVENT | S_CT | S_TERM | S_ERR)
#define M_NOMINALS (S_INST | S_EVENT | S_CT | S_TERM | S_ERR)
#define M_COUNTS (S_INST | S_INIT | S_EVENT | S_CT | S_STEP | S_TERM | S_ERR)
#define M_OUT_DER (S_STEP | S_TERM | S_ERR)

enum { BOTH = -1 };

#define ST(s) ((fmi3Status)(s))

/* The core doubles every '%' for the FMI 2 logger, whose message is a printf format.
   The FMI 3 message is plain text: undo the doubling. */
static void emit3(const mf_instance *inst, mf_status status, const char *category,
                  const char *message) {
    fmi3LogMessageCallback logger = (fmi3LogMessageCallback)inst->logger;
    char plain[2048];
    size_t i = 0;
    const char *p = message;
    for (; *p && i + 1 < sizeof plain; p++) {
        plain[i++] = *p;
        if (p[0] == '%' && p[1] == '%') p++;
    }
    plain[i] = '\0';
    logger((fmi3InstanceEnvironment)inst->logger_env, (fmi3Status)status, category, plain);
}

static mf_instance *enter(fmi3Instance c, const char *fn, int mask, int iface) {
    mf_instance *inst = (mf_instance *)c;
    if (!mf_instance_ok(inst)) return NULL;
    mf_log(inst, MF_OK, MF_LOG_CALLS, "%s", fn);
    if (inst->dyn.state == MF_ST_FATAL) {
        mf_log(inst, MF_ERROR, MF_LOG_ERROR,
               "%s: not allowed in state Fatal (only fmi3FreeInstance is)", fn);
        return NULL;
    }
    if (iface != BOTH && (int)inst->interface_type != iface) {
        mf_error(inst, "%s: only available for %s instances", fn,
                 iface == MF_MODEL_EXCHANGE ? "Model Exchange" : "Co-Simulation");
        return NULL;
    }
    if (!(inst->dyn.state & mask)) {
        mf_error(inst, "%s: not allowed in state %s (illegal call sequence)", fn,
                 inst->dyn.state == MF_ST_STEP_COMPLETE ? "StepMode"
                                                        : mf_state_name(inst->dyn.state));
        return NULL;
    }
    return inst;
}

#define ENTER(fn, mask, iface)                          \
    mf_instance *inst = enter(c, fn, (mask), (iface));  \
    if (!inst) return fmi3Error

/* Without array variables the number of values equals the number of value references;
   an FMI 3 importer passes both.  (Models with arrays: expand_arrays below.) */
static mf_status check_scalar(mf_instance *inst, const char *fn, size_t nvr, size_t nvalues) {
    if (nvr != nvalues)
        return mf_error(inst, "%s: nValues = %zu but nValueReferences = %zu (every variable of "
                        "this FMU is a scalar)", fn, nvalues, nvr);
    return MF_OK;
}

/* Every variable is a Float64: any value reference passed to another type is an error. */
static mf_status wrong_type(mf_instance *inst, const char *fn, const char *type,
                            const fmi3ValueReference vr[], size_t nvr) {
    const mf_variable *v;
    if (nvr == 0) return MF_OK;
    if (!vr) return mf_error(inst, "%s: valueReferences is NULL with nValueReferences = %zu", fn, nvr);
    v = mf_var(inst, fn, vr[0]);
    if (!v) return MF_ERROR;
    return mf_error(inst, "%s: \"%s\" (vr %u) is a Float64 variable, not %s (this FMU has only "
                    "Float64 variables)", fn, v->name, vr[0], type);
}

static fmi3Status unsupported(mf_instance *inst, const char *fn, const char *why) {
    return ST(mf_error(inst, "%s: not supported: %s", fn, why));
}

/* ---- inquire version, logging ---------------------------------------------------------- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    unsigned bits = 0;
    size_t i;
    mf_status status = MF_OK;
    ENTER("fmi3SetDebugLogging", M_ANY_BUT_FATAL, BOTH);
    if (!loggingOn) {
        inst->logging_on = 0;
        inst->log_categories = 0;
        return fmi3OK;
    }
    if (nCategories > 0 && !categories)
        return ST(mf_error(inst, "fmi3SetDebugLogging: categories[] is NULL with nCategories = %zu",
                           nCategories));
    for (i = 0; i < nCategories; i++) {
        unsigned b = mf_log_category(categories[i]);
        if (!b) {
            mf_log(inst, MF_WARNING, MF_LOG_FORCE,
                   "fmi3SetDebugLogging: unknown log category \"%s\" ignored",
                   categories[i] ? categories[i] : "(null)");
            status = MF_WARNING;
        }
        bits |= b;
    }
    inst->logging_on = 1;
    inst->log_categories = nCategories == 0 ? MF_LOG_ALL : bits;
    return ST(status);
}

/* ---- creation and destruction ------------------------------------------------------------ */

/* FMI 3 has no memory callbacks: the instance is allocated with calloc/free. */
static fmi3Instance instantiate(const char *fn, fmi3String instanceName, mf_interface type,
                                fmi3String token, fmi3Boolean loggingOn,
                                fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
                                fmi3String resourcePath) {
    mf_instance *inst = mf_instance_new(fn, instanceName, type, token, emit3,
                                        (mf_generic_fn)logMessage, env, calloc, free,
                                        loggingOn ? 1 : 0);
    /* only models with a table read resources/ (a native path in FMI 3) */
    if (inst && mf_table_load(inst, fn, resourcePath, 0) != MF_OK) {
        mf_instance_free(inst);
        return NULL;
    }
    return (fmi3Instance)inst;
}

/* A message before (or instead of) an instance exists. */
static void log_without_instance(fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
                                 const char *message) {
    if (logMessage) logMessage(env, fmi3Error, "logStatusError", message);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)visible;
    return instantiate("fmi3InstantiateModelExchange", instanceName, MF_MODEL_EXCHANGE,
                       instantiationToken, loggingOn, instanceEnvironment, logMessage,
                       resourcePath);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible,
                                         fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)visible;
    (void)earlyReturnAllowed;      /* never returns early: mightReturnEarlyFromDoStep = false */
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;      /* never called: providesIntermediateUpdate = false */
    if (eventModeUsed) {
        log_without_instance(instanceEnvironment, logMessage,
                             "fmi3InstantiateCoSimulation: eventModeUsed = true, but this FMU "
                             "has no Event Mode in Co-Simulation (hasEventMode = false)");
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0) {
        log_without_instance(instanceEnvironment, logMessage,
                             "fmi3InstantiateCoSimulation: requiredIntermediateVariables given, "
                             "but this FMU provides no intermediate update");
        return NULL;
    }
    return instantiate("fmi3InstantiateCoSimulation", instanceName, MF_CO_SIMULATION,
                       instantiationToken, loggingOn, instanceEnvironment, logMessage,
                       resourcePath);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible;
    (void)loggingOn; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    log_without_instance(instanceEnvironment, logMessage,
                         "fmi3InstantiateScheduledExecution: this FMU provides Model Exchange "
                         "and Co-Simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance c) {
    mf_instance *inst = (mf_instance *)c;
    if (!mf_instance_ok(inst)) return;
    mf_log(inst, MF_OK, MF_LOG_CALLS, "fmi3FreeInstance");
    mf_instance_free(inst);
}

/* ---- initialization, termination, reset ----------------------------------------------------- */

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    mf_status s;
    ENTER("fmi3EnterInitializationMode", S_INST, BOTH);
    s = mf_setup_experiment(inst, "fmi3EnterInitializationMode", toleranceDefined ? 1 : 0,
                            tolerance, startTime, stopTimeDefined ? 1 : 0, stopTime);
    if (s > MF_WARNING) return ST(s);
    inst->dyn.state = MF_ST_INIT;
    return ST(s);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    ENTER("fmi3ExitInitializationMode", S_INIT, BOTH);
    if (mf_exit_initialization(inst, "fmi3ExitInitializationMode") != MF_OK) return fmi3Error;
    /* ME continues in Event Mode; CS without event mode directly in Step Mode. */
    inst->dyn.state = inst->interface_type == MF_MODEL_EXCHANGE ? MF_ST_EVENT : MF_ST_STEP_COMPLETE;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance c) {
    ENTER("fmi3EnterEventMode", S_EVENT | S_CT, MF_MODEL_EXCHANGE);
    inst->dyn.state = MF_ST_EVENT;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    ENTER("fmi3Terminate", M_TERMINATE, BOTH);
    inst->dyn.state = MF_ST_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c) {
    ENTER("fmi3Reset", M_LIFECYCLE, BOTH);
    mf_instance_reset(inst);
    return fmi3OK;
}

/* ---- getting and setting values ---------------------------------------------------------- */

/* Length of a variable's name without its element subscript: "f[1]" -> 1. */
static int base_len(const char *name) {
    const char *b = strchr(name, '[');
    return b ? (int)(b - name) : (int)strlen(name);
}

/* Models with array variables: the value references of vr[] expanded to their elements
   (the standard's serialization: the values of every vr one after the other, an array's
   elements in row-major order), into buf or, when more than nbuf, a calloc'ed array the
   caller frees.  nValues must be the total number of elements. */
static mf_status expand_arrays(mf_instance *inst, const char *fn, const fmi3ValueReference vr[],
                               size_t nvr, size_t nvalues, unsigned *buf, size_t nbuf,
                               unsigned **out) {
    const mf_model *m = inst->model;
    size_t i, total = 0;
    unsigned *ev;
    if (nvr > 0 && !vr)
        return mf_error(inst, "%s: valueReferences is NULL with nValueReferences = %zu", fn, nvr);
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = mf_var(inst, fn, vr[i]);
        if (!v) return MF_ERROR;
        if (m->array_size[vr[i]] == 0)
            return mf_error(inst, "%s: vr %u is not a variable of this FMU (it is the element "
                            "%s of an array variable, whose value reference is that of its "
                            "first element)", fn, vr[i], v->name);
        total += (size_t)m->array_size[vr[i]];
    }
    if (total != nvalues) {
        for (i = 0; i < nvr; i++)
            if (m->array_size[vr[i]] > 1) break;
        if (i < nvr) {
            const mf_variable *v = &m->vars[vr[i]];
            return mf_error(inst, "%s: nValues = %zu but the %zu value references have %zu "
                            "values (\"%.*s\", vr %u, is an array of %d)", fn, nvalues, nvr,
                            total, base_len(v->name), v->name, vr[i], m->array_size[vr[i]]);
        }
        return mf_error(inst, "%s: nValues = %zu but nValueReferences = %zu (these variables "
                        "are scalars)", fn, nvalues, nvr);
    }
    ev = total <= nbuf ? buf : (unsigned *)calloc(total, sizeof(unsigned));
    if (!ev) return mf_error(inst, "%s: out of memory", fn);
    for (i = 0, total = 0; i < nvr; i++) {
        int k;
        for (k = 0; k < m->array_size[vr[i]]; k++) ev[total++] = vr[i] + (unsigned)k;
    }
    *out = ev;
    return MF_OK;
}

#define EXPAND_BUF 64

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues) {
    unsigned buf[EXPAND_BUF], *ev = NULL;
    mf_status s;
    ENTER("fmi3GetFloat64", M_GET, BOTH);
    if (!inst->model->array_size) {
        if (check_scalar(inst, "fmi3GetFloat64", nvr, nValues) != MF_OK) return fmi3Error;
        return ST(mf_get_real(inst, "fmi3GetFloat64", vr, nvr, values));
    }
    if (expand_arrays(inst, "fmi3GetFloat64", vr, nvr, nValues, buf, EXPAND_BUF, &ev) != MF_OK)
        return fmi3Error;
    s = mf_get_real(inst, "fmi3GetFloat64", ev, nValues, values);
    if (ev != buf) free(ev);
    return ST(s);
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    unsigned buf[EXPAND_BUF], *ev = NULL;
    mf_status s;
    ENTER("fmi3SetFloat64", M_SET, BOTH);
    if (!inst->model->array_size) {
        if (check_scalar(inst, "fmi3SetFloat64", nvr, nValues) != MF_OK) return fmi3Error;
        return ST(mf_set_real(inst, "fmi3SetFloat64", vr, nvr, values));
    }
    if (expand_arrays(inst, "fmi3SetFloat64", vr, nvr, nValues, buf, EXPAND_BUF, &ev) != MF_OK)
        return fmi3Error;
    s = mf_set_real(inst, "fmi3SetFloat64", ev, nValues, values);
    if (ev != buf) free(ev);
    return ST(s);
}

/* The other types: no variable of this FMU has them. */
#define WRONG_GET(NAME, TYPE, TYPENAME)                                                  \
    fmi3Status NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,           \
                    TYPE values[], size_t nValues) {                                     \
        ENTER(#NAME, M_GET, BOTH);                                                       \
        (void)values; (void)nValues;                                                     \
        return ST(wrong_type(inst, #NAME, TYPENAME, vr, nvr));                           \
    }
#define WRONG_SET(NAME, TYPE, TYPENAME)                                                  \
    fmi3Status NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,           \
                    const TYPE values[], size_t nValues) {                               \
        ENTER(#NAME, M_SET, BOTH);                                                       \
        (void)values; (void)nValues;                                                     \
        return ST(wrong_type(inst, #NAME, TYPENAME, vr, nvr));                           \
    }

WRONG_GET(fmi3GetFloat32, fmi3Float32, "Float32")
WRONG_GET(fmi3GetInt8, fmi3Int8, "Int8")
WRONG_GET(fmi3GetUInt8, fmi3UInt8, "UInt8")
WRONG_GET(fmi3GetInt16, fmi3Int16, "Int16")
WRONG_GET(fmi3GetUInt16, fmi3UInt16, "UInt16")
WRONG_GET(fmi3GetInt32, fmi3Int32, "Int32")
WRONG_GET(fmi3GetUInt32, fmi3UInt32, "UInt32")
WRONG_GET(fmi3GetInt64, fmi3Int64, "Int64")
WRONG_GET(fmi3GetUInt64, fmi3UInt64, "UInt64")
WRONG_GET(fmi3GetBoolean, fmi3Boolean, "Boolean")
WRONG_GET(fmi3GetString, fmi3String, "String")
WRONG_SET(fmi3SetFloat32, fmi3Float32, "Float32")
WRONG_SET(fmi3SetInt8, fmi3Int8, "Int8")
WRONG_SET(fmi3SetUInt8, fmi3UInt8, "UInt8")
WRONG_SET(fmi3SetInt16, fmi3Int16, "Int16")
WRONG_SET(fmi3SetUInt16, fmi3UInt16, "UInt16")
WRONG_SET(fmi3SetInt32, fmi3Int32, "Int32")
WRONG_SET(fmi3SetUInt32, fmi3UInt32, "UInt32")
WRONG_SET(fmi3SetInt64, fmi3Int64, "Int64")
WRONG_SET(fmi3SetUInt64, fmi3UInt64, "UInt64")
WRONG_SET(fmi3SetBoolean, fmi3Boolean, "Boolean")
WRONG_SET(fmi3SetString, fmi3String, "String")

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    ENTER("fmi3GetBinary", M_GET, BOTH);
    (void)valueSizes; (void)values; (void)nValues;
    return ST(wrong_type(inst, "fmi3GetBinary", "Binary", vr, nvr));
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    ENTER("fmi3SetBinary", M_SET, BOTH);
    (void)valueSizes; (void)values; (void)nValues;
    return ST(wrong_type(inst, "fmi3SetBinary", "Binary", vr, nvr));
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[]) {
    ENTER("fmi3GetClock", M_GET, BOTH);
    (void)values;
    return ST(wrong_type(inst, "fmi3GetClock", "Clock", vr, nvr));
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[]) {
    ENTER("fmi3SetClock", M_SET, BOTH);
    (void)values;
    return ST(wrong_type(inst, "fmi3SetClock", "Clock", vr, nvr));
}

/* ---- variable dependencies (only the modelDescription's, no per-element API) ---------- */

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    ENTER("fmi3GetNumberOfVariableDependencies", M_ANY_BUT_FATAL, BOTH);
    (void)valueReference; (void)nDependencies;
    return unsupported(inst, "fmi3GetNumberOfVariableDependencies",
                       "providesPerElementDependencies = false; all variables are scalars and "
                       "their dependencies are in the modelDescription's ModelStructure");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies) {
    ENTER("fmi3GetVariableDependencies", M_ANY_BUT_FATAL, BOTH);
    (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return unsupported(inst, "fmi3GetVariableDependencies",
                       "providesPerElementDependencies = false; all variables are scalars and "
                       "their dependencies are in the modelDescription's ModelStructure");
}

/* ---- FMU state ---------------------------------------------------------------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *FMUState) {
    ENTER("fmi3GetFMUState", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_get(inst, "fmi3GetFMUState", FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState) {
    ENTER("fmi3SetFMUState", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_set(inst, "fmi3SetFMUState", FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *FMUState) {
    ENTER("fmi3FreeFMUState", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_free(inst, "fmi3FreeFMUState", FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t *size) {
    ENTER("fmi3SerializedFMUStateSize", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_size(inst, "fmi3SerializedFMUStateSize", FMUState, size));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    ENTER("fmi3SerializeFMUState", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_serialize(inst, "fmi3SerializeFMUState", FMUState,
                                    (char *)serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    ENTER("fmi3DeserializeFMUState", M_LIFECYCLE, BOTH);
    return ST(mf_snapshot_deserialize(inst, "fmi3DeserializeFMUState",
                                      (const char *)serializedState, size, FMUState));
}

/* ---- partial derivatives ---------------------------------------------------------------- */

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
    const char *fn = "fmi3GetDirectionalDerivative";
    ENTER("fmi3GetDirectionalDerivative", M_GET, BOTH);
    if (nSeed != nKnowns || nSensitivity != nUnknowns)
        return ST(mf_error(inst, "%s: nSeed = %zu, nSensitivity = %zu must equal nKnowns = %zu, "
                           "nUnknowns = %zu (every variable is a scalar)", fn, nSeed, nSensitivity,
                           nKnowns, nUnknowns));
    return ST(mf_directional_derivative(inst, fn, unknowns, nUnknowns, knowns, nKnowns, seed,
                                        sensitivity));
}

/* sensitivity[j] = sum_i seed[i] d unknown_i / d known_j, from one Jacobian entry at a
   time (the Jacobian is computed once and cached by the core). */
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
    const char *fn = "fmi3GetAdjointDerivative";
    size_t i, j;
    const double one = 1.0;
    ENTER("fmi3GetAdjointDerivative", M_GET, BOTH);
    if (nSeed != nUnknowns || nSensitivity != nKnowns)
        return ST(mf_error(inst, "%s: nSeed = %zu, nSensitivity = %zu must equal nUnknowns = %zu, "
                           "nKnowns = %zu (every variable is a scalar)", fn, nSeed, nSensitivity,
                           nUnknowns, nKnowns));
    if ((nUnknowns > 0 && (!unknowns || !seed)) || (nKnowns > 0 && (!knowns || !sensitivity)))
        return ST(mf_error(inst, "%s: NULL array with a non-zero length", fn));
    for (i = 0; i < nUnknowns; i++)
        if (!isfinite(seed[i]))
            return ST(mf_error(inst, "%s: seed[%zu] is not finite", fn, i));
    for (j = 0; j < nKnowns; j++) {
        double s = 0.0;
        for (i = 0; i < nUnknowns; i++) {
            double d;
            if (mf_directional_derivative(inst, fn, &unknowns[i], 1, &knowns[j], 1, &one, &d) != MF_OK)
                return fmi3Error;
            s += seed[i] * d;
        }
        sensitivity[j] = s;
    }
    return fmi3OK;
}

/* ---- configuration mode, clocks: this FMU has neither ------------------------------------ */

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
    ENTER("fmi3EnterConfigurationMode", M_ANY_BUT_FATAL, BOTH);
    return unsupported(inst, "fmi3EnterConfigurationMode", "the FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
    ENTER("fmi3ExitConfigurationMode", M_ANY_BUT_FATAL, BOTH);
    return unsupported(inst, "fmi3ExitConfigurationMode", "the FMU has no structural parameters");
}

#define NO_CLOCKS(fn) unsupported(inst, fn, "the FMU has no clocks")

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    ENTER("fmi3GetIntervalDecimal", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    return NO_CLOCKS("fmi3GetIntervalDecimal");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
    ENTER("fmi3GetIntervalFraction", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    return NO_CLOCKS("fmi3GetIntervalFraction");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Float64 shifts[]) {
    ENTER("fmi3GetShiftDecimal", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)shifts;
    return NO_CLOCKS("fmi3GetShiftDecimal");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    ENTER("fmi3GetShiftFraction", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return NO_CLOCKS("fmi3GetShiftFraction");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    ENTER("fmi3SetIntervalDecimal", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)intervals;
    return NO_CLOCKS("fmi3SetIntervalDecimal");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    ENTER("fmi3SetIntervalFraction", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return NO_CLOCKS("fmi3SetIntervalFraction");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    ENTER("fmi3SetShiftDecimal", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)shifts;
    return NO_CLOCKS("fmi3SetShiftDecimal");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    ENTER("fmi3SetShiftFraction", M_ANY_BUT_FATAL, BOTH);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return NO_CLOCKS("fmi3SetShiftFraction");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) {
    ENTER("fmi3EvaluateDiscreteStates", M_ANY_BUT_FATAL, BOTH);
    return unsupported(inst, "fmi3EvaluateDiscreteStates",
                       "providesEvaluateDiscreteStates = false (the model has no discrete states)");
}

/* Pure ODE without discrete states or time events: the event iteration converges at once. */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime) {
    ENTER("fmi3UpdateDiscreteStates", S_EVENT, BOTH);
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged ||
        !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime)
        return ST(mf_error(inst, "fmi3UpdateDiscreteStates: NULL output argument"));
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return fmi3OK;
}

/* ---- Model Exchange ---------------------------------------------------------------------- */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) {
    ENTER("fmi3EnterContinuousTimeMode", S_EVENT, MF_MODEL_EXCHANGE);
    inst->dyn.state = MF_ST_CONTINUOUS;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    ENTER("fmi3CompletedIntegratorStep", S_CT, MF_MODEL_EXCHANGE);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation)
        return ST(mf_error(inst, "fmi3CompletedIntegratorStep: NULL output argument"));
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) {
    ENTER("fmi3SetTime", S_EVENT | S_CT, MF_MODEL_EXCHANGE);
    return ST(mf_set_time(inst, "fmi3SetTime", time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    ENTER("fmi3SetContinuousStates", S_EVENT | S_CT, MF_MODEL_EXCHANGE);
    return ST(mf_set_states(inst, "fmi3SetContinuousStates", continuousStates, nContinuousStates));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    ENTER("fmi3GetContinuousStateDerivatives", M_ME_GET, MF_MODEL_EXCHANGE);
    return ST(mf_get_derivatives(inst, "fmi3GetContinuousStateDerivatives", derivatives,
                                 nContinuousStates));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
    ENTER("fmi3GetEventIndicators", M_ME_GET, MF_MODEL_EXCHANGE);
    (void)eventIndicators;
    if (nEventIndicators != 0)
        return ST(mf_error(inst, "fmi3GetEventIndicators: nEventIndicators = %zu but the model "
                           "has no event indicators", nEventIndicators));
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    ENTER("fmi3GetContinuousStates", M_ME_GET, MF_MODEL_EXCHANGE);
    return ST(mf_get_states(inst, "fmi3GetContinuousStates", continuousStates, nContinuousStates));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    size_t i;
    ENTER("fmi3GetNominalsOfContinuousStates", M_NOMINALS, MF_MODEL_EXCHANGE);
    if (nContinuousStates != (size_t)inst->model->nx)
        return ST(mf_error(inst, "fmi3GetNominalsOfContinuousStates: nContinuousStates = %zu but "
                           "the model has %d states", nContinuousStates, inst->model->nx));
    if (nContinuousStates > 0 && !nominals)
        return ST(mf_error(inst, "fmi3GetNominalsOfContinuousStates: nominals is NULL"));
    for (i = 0; i < nContinuousStates; i++) nominals[i] = 1.0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *nEventIndicators) {
    ENTER("fmi3GetNumberOfEventIndicators", M_COUNTS, BOTH);
    if (!nEventIndicators)
        return ST(mf_error(inst, "fmi3GetNumberOfEventIndicators: NULL output argument"));
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *nContinuousStates) {
    ENTER("fmi3GetNumberOfContinuousStates", M_COUNTS, BOTH);
    if (!nContinuousStates)
        return ST(mf_error(inst, "fmi3GetNumberOfContinuousStates: NULL output argument"));
    *nContinuousStates = (size_t)inst->model->nx;
    return fmi3OK;
}

/* ---- Co-Simulation ------------------------------------------------------------------------ */

fmi3Status fmi3EnterStepMode(fmi3Instance c) {
    /* Only reachable from Event Mode, which a CS instance of this FMU never enters
       (hasEventMode = false): ExitInitializationMode leads to Step Mode directly. */
    ENTER("fmi3EnterStepMode", S_EVENT, MF_CO_SIMULATION);
    inst->dyn.state = MF_ST_STEP_COMPLETE;
    return fmi3OK;
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    int order_buf[64];
    const int *ord = order_buf;
    size_t i;
    ENTER("fmi3GetOutputDerivatives", M_OUT_DER, MF_CO_SIMULATION);
    if (check_scalar(inst, "fmi3GetOutputDerivatives", nvr, nValues) != MF_OK) return fmi3Error;
    if (nvr > 0 && !orders)
        return ST(mf_error(inst, "fmi3GetOutputDerivatives: orders is NULL with nValueReferences = %zu",
                           nvr));
    /* fmi3Int32 is int on every platform we build for; copy otherwise. */
    if (sizeof(fmi3Int32) == sizeof(int)) {
        ord = (const int *)(const void *)orders;
    } else {
        if (nvr > sizeof order_buf / sizeof order_buf[0])
            return ST(mf_error(inst, "fmi3GetOutputDerivatives: too many value references"));
        for (i = 0; i < nvr; i++) order_buf[i] = (int)orders[i];
    }
    return ST(mf_get_output_derivatives(inst, "fmi3GetOutputDerivatives", vr, nvr, ord, values));
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    mf_status s;
    ENTER("fmi3DoStep", S_STEP, MF_CO_SIMULATION);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return ST(mf_error(inst, "fmi3DoStep: NULL output argument"));
    s = mf_do_step(inst, "fmi3DoStep", currentCommunicationPoint, communicationStepSize);
    /* The model has no events, never asks to terminate and never returns early; on an
       error the instance stays at the last communication point, which is reported. */
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = inst->dyn.last_successful_time;
    return ST(s);
}

/* ---- Scheduled Execution -------------------------------------------------------------------- */

fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    ENTER("fmi3ActivateModelPartition", M_ANY_BUT_FATAL, BOTH);
    (void)clockReference; (void)activationTime;
    return unsupported(inst, "fmi3ActivateModelPartition", "the FMU has no Scheduled Execution");
}

#else /* !MF_FMI3 */

/* ISO C forbids an empty translation unit. */
typedef int mf_fmi3_glue_not_compiled;

#endif /* MF_FMI3 */
