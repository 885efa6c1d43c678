/*
 * mf_runtime.h -- version-neutral core of the MountFMI runtime.
 *
 * Everything here is shared by the FMI 2 glue (fmi2.c) and a later FMI 3 glue: the
 * instance data, logging, variable access and checks, the Co-Simulation integrator and
 * the FMU-state snapshots.  The glue layers only translate FMI types, check the state
 * machine and map status codes; they never touch the model directly.
 *
 * No global mutable state anywhere: all data lives in mf_instance, MF_MODEL is const,
 * so instances are independent across threads.
 */
#ifndef MF_RUNTIME_H
#define MF_RUNTIME_H

#include <stddef.h>
#include "mountfmi_model.h"

/* Every value check (NaN/Inf from the importer or from eval) relies on isfinite(),
   which -ffast-math silently compiles away. */
#ifdef __FAST_MATH__
#error "the MountFMI runtime must not be compiled with -ffast-math (NaN/Inf checks)"
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Every .c file of the runtime is linked into every FMU next to the generated model.c;
   hide the internal symbols so that only the FMI API (and mf_stats) is exported and
   nothing can clash with the importer or another FMU loaded in the same process. */
#if defined(__GNUC__) && !defined(_WIN32)
#define MF_INTERNAL __attribute__((visibility("hidden")))
#define MF_EXPORT __attribute__((visibility("default")))
#elif defined(_WIN32)
#define MF_INTERNAL
#define MF_EXPORT __declspec(dllexport)
#else
#define MF_INTERNAL
#define MF_EXPORT
#endif

/* The runtime must use the MF_MODEL of its own shared library even if an importer
   loads several FMUs with RTLD_GLOBAL: a hidden declaration here makes the linker bind
   every reference locally (ELF uses the most restrictive visibility it sees), without
   touching the contract header or the generated model.c. */
#if defined(__GNUC__) && !defined(_WIN32)
extern const mf_model MF_MODEL __attribute__((visibility("hidden")));
#endif

/* ---- tuning knobs (compile-time, -D to override) ---------------------------------- */

/* atol = rtol * MF_ATOL_SCALE.  States of our mount models are metres with ~1e-2
   amplitudes, so the absolute part must be far below the relative part. */
#ifndef MF_ATOL_SCALE
#define MF_ATOL_SCALE 1e-6
#endif
/* Used when neither SetupExperiment nor MF_MODEL.default_tolerance give a tolerance. */
#ifndef MF_FALLBACK_TOLERANCE
#define MF_FALLBACK_TOLERANCE 1e-8
#endif
/* Below this rtol the error estimate drowns in round-off; clamped (with a warning). */
#ifndef MF_MIN_RTOL
#define MF_MIN_RTOL 1e-14
#endif
/* Internal steps (accepted + rejected) allowed in one doStep before giving up. */
#ifndef MF_MAX_STEPS
#define MF_MAX_STEPS 100000
#endif
/* Smallest internal step relative to max(1, |t|) before the integrator gives up. */
#ifndef MF_HMIN_REL
#define MF_HMIN_REL 1e-14
#endif
/* Consecutive failed model evaluations (non-zero return / non-finite) the integrator
   retries with a smaller step before reporting the failure. */
#ifndef MF_MAX_EVAL_RETRIES
#define MF_MAX_EVAL_RETRIES 5
#endif
/* Relative tolerance used to compare communication points and the stop time. */
#ifndef MF_TIME_RTOL
#define MF_TIME_RTOL 1e-12
#endif

/* ---- status codes: numerically identical to fmi2Status and fmi3Status ------------- */
typedef enum { MF_OK = 0, MF_WARNING = 1, MF_DISCARD = 2, MF_ERROR = 3, MF_FATAL = 4 } mf_status;

typedef enum { MF_MODEL_EXCHANGE = 0, MF_CO_SIMULATION = 1 } mf_interface;

/* ---- state machine: one bit per state so that allowed-state sets are masks --------- */
typedef enum {
    MF_ST_INSTANTIATED    = 1 << 0,
    MF_ST_INIT            = 1 << 1,
    MF_ST_EVENT           = 1 << 2,   /* ME */
    MF_ST_CONTINUOUS      = 1 << 3,   /* ME */
    MF_ST_STEP_COMPLETE   = 1 << 4,   /* CS */
    MF_ST_STEP_IN_PROGRESS = 1 << 5,  /* CS, never entered: doStep is synchronous */
    MF_ST_STEP_FAILED     = 1 << 6,   /* CS, never entered: we return Error, not Discard */
    MF_ST_STEP_CANCELED   = 1 << 7,   /* CS, never entered */
    MF_ST_TERMINATED      = 1 << 8,
    MF_ST_ERROR           = 1 << 9,
    MF_ST_FATAL           = 1 << 10
} mf_state;

MF_INTERNAL const char *mf_state_name(int state);

/* ---- log categories ----------------------------------------------------------------- */
enum {
    MF_LOG_EVENTS  = 1 << 0,   /* "logEvents" */
    MF_LOG_WARNING = 1 << 1,   /* "logStatusWarning" */
    MF_LOG_DISCARD = 1 << 2,   /* "logStatusDiscard" */
    MF_LOG_ERROR   = 1 << 3,   /* "logStatusError" (alias "logError") */
    MF_LOG_FATAL   = 1 << 4,   /* "logStatusFatal" */
    MF_LOG_CALLS   = 1 << 5,   /* "logFmiCall": trace of every API call */
    MF_LOG_UNUSED  = 1 << 6,   /* standard categories we accept but never use
                                  (logSingularLinearSystems, logNonlinearSystems, ...) */
    MF_LOG_ALL     = (1 << 7) - 1,
    MF_LOG_FORCE   = 0         /* pseudo category: always forwarded, like errors */
};

struct mf_instance;
/* Glue adapter that forwards one formatted message to the importer's logger. */
typedef void (*mf_emit_fn)(const struct mf_instance *inst, mf_status status,
                           const char *category, const char *message);
typedef void *(*mf_calloc_fn)(size_t nobj, size_t size);
typedef void (*mf_free_fn)(void *obj);
typedef void (*mf_generic_fn)(void);

/* Dynamic state of an instance: exactly what Get/SetFMUstate copy and what gets
   serialized.  The arrays it refers to live in mf_instance.data (see MF_DATA_LEN). */
typedef struct {
    int state;                 /* mf_state */
    int x_from_start;          /* x is still defined by MF_MODEL.start(p) (before ExitInit) */
    int tolerance_defined;
    int stop_time_defined;
    double time;
    double start_time;
    double stop_time;
    double rtol;               /* integrator relative tolerance */
    double h_next;             /* internal step carried to the next doStep; 0 = estimate */
    double last_successful_time;
    unsigned long long n_accepted, n_rejected, n_evals;
} mf_dyn;

/* data[] layout: x[nx] | u[nu] | du[3*nu] (order k at du + (k-1)*nu) | p[np] |
   xs[nx] | xs_set[nx]  (state start values set by the importer, and 0/1 flags) */
#define MF_DATA_LEN(m) (3u * (size_t)(m)->nx + 4u * (size_t)(m)->nu + (size_t)(m)->np)

typedef struct mf_instance {
    unsigned magic;            /* MF_INSTANCE_MAGIC while alive: cheap guard against
                                  foreign pointers and use after FreeInstance */
    const mf_model *model;
    mf_interface interface_type;
    char *name;

    /* importer callbacks (copied: the importer's struct need not outlive the call) */
    mf_emit_fn emit;
    mf_generic_fn logger;      /* importer's logger, cast back by the glue's emit */
    void *logger_env;
    mf_calloc_fn alloc;
    mf_free_fn dealloc;
    int logging_on;
    unsigned log_categories;

    mf_dyn dyn;
    double *data;              /* MF_DATA_LEN doubles, see above */
    double *x, *u, *du, *p;    /* views into data */
    double *xs, *xs_set;       /* start values of states set before ExitInitialization */

    /* caches of eval()/jac() at the current (p, t, x, u); never part of the FMU state */
    int values_valid, jac_valid;
    double *xdot, *y, *w;      /* nx, ny, nw */
    double *dy;                /* ny: dy/dt at fixed x, u, valid with the values when the
                                  model has eval_dydt */
    double *J;                 /* (nx+ny) x (nx+nu), column-major */

    /* scratch (integrator stages, parameter backup, check values) */
    double *work;
    size_t work_len;

    struct mf_snapshot *snapshots;   /* live FMU states (mf_fmustate.c), freed with it */

    /* MF_MODEL.table_file read at instantiation (mf_table.c): t | s | M = s'' at the
       knots | scratch, ntable each; NULL for models without a table.  Never changes. */
    double *table;
    int ntable;
} mf_instance;

#define MF_INSTANCE_MAGIC 0x4d46494eu  /* "MFIN" */

/* ---- instance lifetime (mf_instance.c) ---------------------------------------------- */

/* Validates MF_MODEL, allocates and sets start values (state Instantiated).  Errors are
   reported through emit(tmp) with a temporary instance that only carries the logger, so
   the caller gets NULL and a message. */
MF_INTERNAL mf_instance *mf_instance_new(const char *fn, const char *instance_name,
                                         mf_interface type, const char *guid,
                                         mf_emit_fn emit, mf_generic_fn logger,
                                         void *logger_env, mf_calloc_fn alloc,
                                         mf_free_fn dealloc, int logging_on);
MF_INTERNAL void mf_instance_free(mf_instance *inst);
/* Back to the state right after instantiation (start values, no experiment setup). */
MF_INTERNAL void mf_instance_reset(mf_instance *inst);
/* Non-NULL and alive. */
MF_INTERNAL int mf_instance_ok(const void *c);
/* Disjoint regions of work[] so that nested users (set_real -> run_check) never clash. */
MF_INTERNAL double *mf_work_integrator(mf_instance *inst);  /* mf_integrator_work_len */
MF_INTERNAL double *mf_work_pbackup(mf_instance *inst);     /* np */
MF_INTERNAL double *mf_work_check(mf_instance *inst);       /* ncheck */
MF_INTERNAL double *mf_work_fd(mf_instance *inst);          /* 2 * ny */

/* Extra export (not FMI): benchmark counters of the CS integrator.
   out3 = {accepted steps, rejected steps, eval() calls by the integrator}.
   Returns 0 on success, -1 for an invalid instance or NULL out3. */
MF_EXPORT int mf_stats(void *instance, double *out3);

/* ---- logging (mf_log.c) -------------------------------------------------------------- */

#if defined(__MINGW32__)
/* MinGW reads format(printf) as the Microsoft printf (no %zu, %lld); the runtime's
   formatting goes through vsnprintf of the Universal C Runtime, which is C99-conforming. */
#define MF_PRINTF(a, b) __attribute__((format(gnu_printf, a, b)))
#elif defined(__GNUC__)
#define MF_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define MF_PRINTF(a, b)
#endif

/* Formats and forwards a message.  Errors, fatals and MF_LOG_FORCE messages are always
   forwarded (an importer cannot diagnose a failed call otherwise, and FMUs commonly
   report errors even with logging off); everything else only when debug logging is on
   and its category is enabled. */
MF_INTERNAL void mf_log(const mf_instance *inst, mf_status status, unsigned category,
                        const char *fmt, ...) MF_PRINTF(4, 5);
/* Logs the error, moves the instance to the Error state (unless it is Fatal) and returns
   MF_ERROR, so every failing path is `return mf_error(...)`. */
MF_INTERNAL mf_status mf_error(mf_instance *inst, const char *fmt, ...) MF_PRINTF(2, 3);
MF_INTERNAL mf_status mf_fatal(mf_instance *inst, const char *fmt, ...) MF_PRINTF(2, 3);
MF_INTERNAL int mf_log_enabled(const mf_instance *inst, unsigned category);
/* Maps a category name to its bit, 0 if unknown. */
MF_INTERNAL unsigned mf_log_category(const char *name);
MF_INTERNAL const char *mf_log_category_name(unsigned category);

/* ---- variables, checks, evaluation (mf_vars.c) --------------------------------------- */

MF_INTERNAL const char *mf_kind_name(mf_kind kind);
/* The variable with value reference vr, or NULL (and an error naming vr) if invalid. */
MF_INTERNAL const mf_variable *mf_var(mf_instance *inst, const char *fn, unsigned vr);
/* Name of the variable of a kind/index, for messages ("x[3]" style if not declared). */
MF_INTERNAL const char *mf_name_of(const mf_instance *inst, mf_kind kind, int index);

MF_INTERNAL void mf_invalidate(mf_instance *inst);
/* Makes x (from start(p) while x_from_start), xdot, y, w valid at the current point. */
MF_INTERNAL mf_status mf_update_values(mf_instance *inst, const char *fn);
MF_INTERNAL mf_status mf_adopt_values(mf_instance *inst, const char *fn);
MF_INTERNAL mf_status mf_update_jacobian(mf_instance *inst, const char *fn);
/* Runs MF_MODEL.check; logs every violated condition. */
MF_INTERNAL mf_status mf_run_check(mf_instance *inst, const char *fn);

MF_INTERNAL mf_status mf_get_real(mf_instance *inst, const char *fn, const unsigned vr[],
                                  size_t nvr, double value[]);
/* Sets values atomically (all or nothing) with the causality/variability/state rules,
   finiteness and bounds checks, and re-checks the parameters if they change after
   initialization. */
MF_INTERNAL mf_status mf_set_real(mf_instance *inst, const char *fn, const unsigned vr[],
                                  size_t nvr, const double value[]);
/* Any vr passed to a non-Real accessor is an error (all variables are Real). */
MF_INTERNAL mf_status mf_not_real_type(mf_instance *inst, const char *fn, const char *type,
                                       const unsigned vr[], size_t nvr, const void *value);
MF_INTERNAL mf_status mf_directional_derivative(mf_instance *inst, const char *fn,
                                                const unsigned unknown[], size_t nu,
                                                const unsigned known[], size_t nk,
                                                const double dknown[], double dunknown[]);
MF_INTERNAL mf_status mf_set_input_derivatives(mf_instance *inst, const char *fn,
                                               const unsigned vr[], size_t nvr,
                                               const int order[], const double value[]);
MF_INTERNAL mf_status mf_get_output_derivatives(mf_instance *inst, const char *fn,
                                                const unsigned vr[], size_t nvr,
                                                const int order[], double value[]);

/* Experiment setup and initialization shared by all FMI versions. */
MF_INTERNAL mf_status mf_setup_experiment(mf_instance *inst, const char *fn, int tol_defined,
                                          double tol, double start, int stop_defined,
                                          double stop);
MF_INTERNAL mf_status mf_exit_initialization(mf_instance *inst, const char *fn);
MF_INTERNAL int mf_time_close(double a, double b);

/* ME access (mf_vars.c) */
MF_INTERNAL mf_status mf_set_time(mf_instance *inst, const char *fn, double t);
MF_INTERNAL mf_status mf_set_states(mf_instance *inst, const char *fn, const double x[], size_t nx);
MF_INTERNAL mf_status mf_get_states(mf_instance *inst, const char *fn, double x[], size_t nx);
MF_INTERNAL mf_status mf_get_derivatives(mf_instance *inst, const char *fn, double dx[], size_t nx);

/* ---- Co-Simulation integrator (mf_integrator.c) -------------------------------------- */

/* Checks the communication point and step, integrates from the current time to
   currentCommunicationPoint + h and leaves the outputs valid at the new time. */
MF_INTERNAL mf_status mf_do_step(mf_instance *inst, const char *fn, double current_point,
                                 double h);
/* Scratch doubles the integrator needs (part of work[]). */
MF_INTERNAL size_t mf_integrator_work_len(const mf_model *m);

/* ---- base-motion table (mf_table.c) -------------------------------------------------- */

/* Reads and fits MF_MODEL.table_file from the resource folder `where` (a file: URI when
   is_uri, FMI 2; a native path, FMI 3); MF_OK at once for models without a table.  Errors
   name the file and the line. */
MF_INTERNAL mf_status mf_table_load(mf_instance *inst, const char *fn, const char *where,
                                    int is_uri);
/* Writes the spline at the model's argument for time t into the hidden inputs of u and,
   when du1 is not NULL, their time derivatives into du1.  0 on success (always for
   models without a table). */
MF_INTERNAL int mf_table_fill(const mf_instance *inst, double t, double *u, double *du1);

/* ---- FMU state snapshots (mf_fmustate.c) --------------------------------------------- */

typedef struct mf_snapshot mf_snapshot;
MF_INTERNAL mf_status mf_snapshot_get(mf_instance *inst, const char *fn, void **state);
MF_INTERNAL mf_status mf_snapshot_set(mf_instance *inst, const char *fn, const void *state);
MF_INTERNAL mf_status mf_snapshot_free(mf_instance *inst, const char *fn, void **state);
/* Frees every snapshot the importer did not free (FreeInstance). */
MF_INTERNAL void mf_snapshot_free_all(mf_instance *inst);
MF_INTERNAL size_t mf_serialized_size(const mf_instance *inst);
MF_INTERNAL mf_status mf_snapshot_size(mf_instance *inst, const char *fn, const void *state,
                                       size_t *size);
MF_INTERNAL mf_status mf_snapshot_serialize(mf_instance *inst, const char *fn, const void *state,
                                            char *buf, size_t size);
MF_INTERNAL mf_status mf_snapshot_deserialize(mf_instance *inst, const char *fn, const char *buf,
                                              size_t size, void **state);

#ifdef __cplusplus
}
#endif

#endif /* MF_RUNTIME_H */
