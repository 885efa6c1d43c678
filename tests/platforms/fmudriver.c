/*
 * fmudriver.c -- a minimal FMI 2 / FMI 3 importer that prints every number it gets back
 * as the 64 bits of its IEEE double, so that runs of the same FMU on different platforms
 * (native Linux, Windows under Wine, aarch64 Linux under qemu-user) can be compared as text.
 *
 *     fmudriver JOBFILE
 *
 * The job file is written by tests/platforms/test_platform_run.py from each
 * modelDescription.xml; every number in it is a 16-digit hex IEEE bit pattern, so the
 * driver computes no input signal itself (no sin(), whose bits differ between C libraries).
 * One job (one FMU binary) is a block of lines, executed at "run":
 *
 *     fmu NAME                        label of the output block
 *     version 2|3                     FMI version of the binary
 *     library PATH                    the shared library (rest of the line)
 *     token TOKEN                     FMI 2 GUID / FMI 3 instantiationToken
 *     resources LOCATION              optional: fmuResourceLocation (FMI 2, a file: URI) or
 *                                     resourcePath (FMI 3); NULL without (rest of the line)
 *     tolerance HEX                   passed as defined tolerance, start time = grid[0]
 *     parameters|inputs|outputs|states|derivatives N VR...   value references
 *     parametervalues M               FMI 3 arrays: the parameters' M values (default N)
 *     inputorder K                    CS: input derivatives of order 1..K per step (FMI 2)
 *     outputorder K                   CS: output derivatives of order 1..K (K <= 1)
 *     jacobian N K...                 grid points at which directional derivatives are printed
 *     snapshot K R                    CS: FMU state taken at grid point K, R steps replayed
 *     grid N                          N steps: N + 1 lines "p T U.. DU.. DDU.." follow
 *     run
 *
 * Per job it runs Co-Simulation (set inputs and their derivatives, doStep, read outputs and
 * output derivatives; an FMU-state round trip, plain and through serialization, must
 * replay bit for bit) and Model Exchange (the driver integrates with Heun's method: set
 * time, inputs, states; get derivatives and outputs).  Output: one labelled line per value
 * group, e.g. "cs 12 y 3ff0000000000000 ...".  Any FMI status other than OK prints a
 * FAIL line with the logger's last message; the exit code is then 1.
 *
 * Built with the FMUs' own zig: -O2 -std=c99 -ffp-contract=off (the driver's own Heun
 * arithmetic must not be fused into multiply-adds on ARM either).
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
#else
#include <dlfcn.h>
#endif

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#define MAXV 512     /* variables per group (BaseRandom: 390 parameters) */
#define MAXP 4096    /* parameters with the calculated ones, and their values (BaseRoad: 919) */
#define MAXJAC 16    /* Jacobian points */
#define MAXREPLAY 64 /* replayed steps */

/* ---- the FMI functions used, loaded by name -------------------------------------------- */
#define FMI2_FUNCTIONS(X) X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment) \
    X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode) X(fmi2Terminate)        \
    X(fmi2GetReal) X(fmi2SetReal) X(fmi2GetFMUstate) X(fmi2SetFMUstate)                 \
    X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate)           \
    X(fmi2DeSerializeFMUstate) X(fmi2GetDirectionalDerivative) X(fmi2NewDiscreteStates)  \
    X(fmi2EnterContinuousTimeMode) X(fmi2CompletedIntegratorStep) X(fmi2SetTime)         \
    X(fmi2SetContinuousStates) X(fmi2GetDerivatives) X(fmi2GetContinuousStates)          \
    X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives) X(fmi2DoStep)
#define FMI3_FUNCTIONS(X) X(fmi3InstantiateCoSimulation) X(fmi3InstantiateModelExchange)    \
    X(fmi3FreeInstance) X(fmi3EnterInitializationMode) X(fmi3ExitInitializationMode)        \
    X(fmi3Terminate) X(fmi3GetFloat64) X(fmi3SetFloat64) X(fmi3GetFMUState)                 \
    X(fmi3SetFMUState) X(fmi3FreeFMUState) X(fmi3SerializedFMUStateSize)                    \
    X(fmi3SerializeFMUState) X(fmi3DeserializeFMUState) X(fmi3GetDirectionalDerivative)     \
    X(fmi3UpdateDiscreteStates) X(fmi3EnterContinuousTimeMode) X(fmi3CompletedIntegratorStep) \
    X(fmi3SetTime) X(fmi3SetContinuousStates) X(fmi3GetContinuousStateDerivatives)          \
    X(fmi3GetContinuousStates) X(fmi3GetOutputDerivatives) X(fmi3DoStep)

#define FIELD(f) f##TYPE *f;
typedef struct {
    int version;
    void *lib, *inst;
    FMI2_FUNCTIONS(FIELD)
    FMI3_FUNCTIONS(FIELD)
} Fmu;

typedef struct {
    char name[256], library[2048], token[256], resources[2048];
    int version, np, npv, nu, ny, nx, nxd, inorder, outorder, njac, jac[MAXJAC], snap, replay, n, rows;
    unsigned pvr[MAXP], uvr[MAXV], yvr[MAXV], xvr[MAXV], dxvr[MAXV];
    double tol, *grid;   /* (n + 1) rows of 1 + 3 nu: t, u, du, ddu */
} Job;

#define T(j, k) ((j)->grid[(size_t)(k) * (1 + 3 * (j)->nu)])
#define U(j, k, d) (&(j)->grid[(size_t)(k) * (1 + 3 * (j)->nu) + 1 + (d) * (j)->nu])

/* ---- diagnostics ------------------------------------------------------------------------- */
static const char *g_fn = "";    /* FMI function called last */
static char g_msg[2048] = "";   /* the logger's last message */
static const char *g_job = "", *g_mode = "";
static int g_step = -1;

/* Every call records its name and clears the last message, for fail(). */
#define FMI(F, ...) (g_fn = #F, g_msg[0] = '\0', (int)f->F(__VA_ARGS__))
/* In the helpers: pass a non-OK status up.  In run_cs/run_me: report it, return 1. */
#define TRY(x) do { int s_ = (x); if (s_ != 0) return s_; } while (0)
#define CK(x) do { int s_ = (x); if (s_ != 0) return fail(s_); } while (0)

static int fail(int status) {
    static const char *names[] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
    printf("FAIL %s %s step %d: %s returned %s; last log message: %s\n", g_job, g_mode, g_step,
           g_fn, status >= 0 && status <= 5 ? names[status] : "?", g_msg[0] ? g_msg : "(none)");
    fflush(stdout);
    return 1;
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                    fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env; (void)name; (void)status; (void)category;
    va_start(ap, message);
    vsnprintf(g_msg, sizeof g_msg, message, ap);   /* FMI 2: message is a printf format */
    va_end(ap);
}

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message) {
    (void)env; (void)status; (void)category;
    snprintf(g_msg, sizeof g_msg, "%s", message);
}

/* ---- exact output: the bits, formatted here (printf's %a differs between C libraries) --- */
static void put_values(const char *mode, int k, const char *what, const double *v, int n) {
    int i, d;
    printf("%s %d %s", mode, k, what);
    for (i = 0; i < n; i++) {
        unsigned long long b;
        char s[18];
        memcpy(&b, &v[i], sizeof b);
        s[0] = ' ';
        for (d = 16; d >= 1; d--, b >>= 4) s[d] = "0123456789abcdef"[b & 15u];
        s[17] = '\0';
        fputs(s, stdout);
    }
    putchar('\n');
}

/* ---- loading ----------------------------------------------------------------------------- */
static void *sym(void *lib, const char *name) {
#ifdef _WIN32
    return (void *)GetProcAddress((HMODULE)lib, name);
#else
    return dlsym(lib, name);
#endif
}

static int load(Fmu *f, const Job *j) {
    memset(f, 0, sizeof *f);
    f->version = j->version;
    g_fn = "load";
#ifdef _WIN32
    f->lib = (void *)LoadLibraryA(j->library);
    if (!f->lib) snprintf(g_msg, sizeof g_msg, "LoadLibrary(%s) failed: error %lu", j->library,
                          (unsigned long)GetLastError());
#else
    f->lib = dlopen(j->library, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) snprintf(g_msg, sizeof g_msg, "%s", dlerror());
#endif
    if (!f->lib) return 3;
#define LOAD(F) if (!(f->F = (F##TYPE *)sym(f->lib, #F))) { \
        snprintf(g_msg, sizeof g_msg, "%s is not exported", #F); return 3; }
    if (j->version == 2) { FMI2_FUNCTIONS(LOAD) } else { FMI3_FUNCTIONS(LOAD) }
    return 0;
}

static void unload(Fmu *f) {
#ifdef _WIN32
    FreeLibrary((HMODULE)f->lib);
#else
    dlclose(f->lib);
#endif
}

/* ---- one call per FMI operation, for both versions --------------------------------------- */
static int instantiate(Fmu *f, const Job *j, int cs) {
    /* The callbacks must outlive the instance; resources only for FMUs that read them
       (the table source), NULL otherwise. */
    static const fmi2CallbackFunctions cb = {logger2, calloc, free, NULL, NULL};
    const char *res = j->resources[0] ? j->resources : NULL;
    g_fn = f->version == 2 ? "fmi2Instantiate" : cs ? "fmi3InstantiateCoSimulation"
                                                    : "fmi3InstantiateModelExchange";
    g_msg[0] = '\0';
    if (f->version == 2)
        f->inst = f->fmi2Instantiate(j->name, cs ? fmi2CoSimulation : fmi2ModelExchange,
                                     j->token, res, &cb, fmi2False, fmi2False);
    else if (cs)
        f->inst = f->fmi3InstantiateCoSimulation(j->name, j->token, res, fmi3False, fmi3False,
                                                 fmi3False, fmi3False, NULL, 0, NULL, logger3, NULL);
    else
        f->inst = f->fmi3InstantiateModelExchange(j->name, j->token, res, fmi3False, fmi3False,
                                                  NULL, logger3);
    return f->inst ? 0 : 3;
}

/* Through initialization; ME then iterates the (trivial) event mode and enters
   Continuous-Time Mode, CS is in Step Mode. */
static int initialize(Fmu *f, const Job *j, int cs) {
    double t0 = T(j, 0);
    if (f->version == 2) {
        fmi2EventInfo ev;
        TRY(FMI(fmi2SetupExperiment, f->inst, fmi2True, j->tol, t0, fmi2False, 0.0));
        TRY(FMI(fmi2EnterInitializationMode, f->inst));
        TRY(FMI(fmi2ExitInitializationMode, f->inst));
        if (cs) return 0;
        do TRY(FMI(fmi2NewDiscreteStates, f->inst, &ev));
        while (ev.newDiscreteStatesNeeded && !ev.terminateSimulation);
        return FMI(fmi2EnterContinuousTimeMode, f->inst);
    } else {
        fmi3Boolean update, term, nominals, values, defined;
        fmi3Float64 next;
        TRY(FMI(fmi3EnterInitializationMode, f->inst, fmi3True, j->tol, t0, fmi3False, 0.0));
        TRY(FMI(fmi3ExitInitializationMode, f->inst));
        if (cs) return 0;
        do TRY(FMI(fmi3UpdateDiscreteStates, f->inst, &update, &term, &nominals, &values,
                  &defined, &next));
        while (update && !term);
        return FMI(fmi3EnterContinuousTimeMode, f->inst);
    }
}

static int get(Fmu *f, const unsigned *vr, int n, double *v) {
    return f->version == 2 ? FMI(fmi2GetReal, f->inst, vr, (size_t)n, v)
                           : FMI(fmi3GetFloat64, f->inst, vr, (size_t)n, v, (size_t)n);
}

static int set(Fmu *f, const unsigned *vr, int n, const double *v) {
    return f->version == 2 ? FMI(fmi2SetReal, f->inst, vr, (size_t)n, v)
                           : FMI(fmi3SetFloat64, f->inst, vr, (size_t)n, v, (size_t)n);
}

/* sensitivity of unknowns (nun) to each known in turn: column-major nun x nkn */
static int jacobian(Fmu *f, const unsigned *un, int nun, const unsigned *kn, int nkn, double *out) {
    const double one = 1.0;
    int c;
    for (c = 0; c < nkn; c++) {
        if (f->version == 2)
            TRY(FMI(fmi2GetDirectionalDerivative, f->inst, un, (size_t)nun, &kn[c], 1, &one,
                   &out[c * nun]));
        else
            TRY(FMI(fmi3GetDirectionalDerivative, f->inst, un, (size_t)nun, &kn[c], 1, &one, 1,
                   &out[c * nun], (size_t)nun));
    }
    return 0;
}

static int get_fmu_state(Fmu *f, void **s) {
    return f->version == 2 ? FMI(fmi2GetFMUstate, f->inst, s) : FMI(fmi3GetFMUState, f->inst, s);
}

static int set_fmu_state(Fmu *f, void *s) {
    return f->version == 2 ? FMI(fmi2SetFMUstate, f->inst, s) : FMI(fmi3SetFMUState, f->inst, s);
}

static int free_fmu_state(Fmu *f, void **s) {
    return f->version == 2 ? FMI(fmi2FreeFMUstate, f->inst, s) : FMI(fmi3FreeFMUState, f->inst, s);
}

/* *copy = deserialize(serialize(s)) */
static int copy_fmu_state(Fmu *f, void *s, void **copy) {
    size_t size = 0;
    char *buf;
    int st;
    if (f->version == 2) TRY(FMI(fmi2SerializedFMUstateSize, f->inst, s, &size));
    else TRY(FMI(fmi3SerializedFMUStateSize, f->inst, s, &size));
    if (!(buf = (char *)malloc(size ? size : 1))) return 3;
    st = f->version == 2 ? FMI(fmi2SerializeFMUstate, f->inst, s, buf, size)
                         : FMI(fmi3SerializeFMUState, f->inst, s, (fmi3Byte *)buf, size);
    if (st == 0)
        st = f->version == 2 ? FMI(fmi2DeSerializeFMUstate, f->inst, buf, size, copy)
                             : FMI(fmi3DeserializeFMUState, f->inst, (fmi3Byte *)buf, size, copy);
    free(buf);
    return st;
}

static int terminate(Fmu *f) {
    return f->version == 2 ? FMI(fmi2Terminate, f->inst) : FMI(fmi3Terminate, f->inst);
}

/* Allowed in every state, also after an error. */
static void free_instance(Fmu *f) {
    if (!f->inst) return;
    if (f->version == 2) f->fmi2FreeInstance(f->inst);
    else f->fmi3FreeInstance(f->inst);
    f->inst = NULL;
}

/* ---- Co-Simulation ---------------------------------------------------------------------- */

/* One communication step from grid point k to k + 1, with the inputs of grid point k. */
static int cs_step(Fmu *f, const Job *j, int k, double *y, double *dy) {
    int i, o, order[MAXV];
    double t = T(j, k), h = T(j, k + 1) - T(j, k);
    g_step = k;
    if (j->nu > 0) {
        TRY(set(f, j->uvr, j->nu, U(j, k, 0)));   /* also clears earlier input derivatives */
        for (o = 1; o <= j->inorder && f->version == 2; o++) {   /* FMI 3 has none */
            for (i = 0; i < j->nu; i++) order[i] = o;
            TRY(FMI(fmi2SetRealInputDerivatives, f->inst, j->uvr, (size_t)j->nu, order, U(j, k, o)));
        }
    }
    if (f->version == 2) TRY(FMI(fmi2DoStep, f->inst, t, h, fmi2False));
    else {
        fmi3Boolean event, term, early;
        fmi3Float64 last;
        TRY(FMI(fmi3DoStep, f->inst, t, h, fmi3False, &event, &term, &early, &last));
    }
    TRY(get(f, j->yvr, j->ny, y));
    if (j->outorder < 1) return 0;
    for (i = 0; i < j->ny; i++) order[i] = 1;
    if (f->version == 2)
        return FMI(fmi2GetRealOutputDerivatives, f->inst, j->yvr, (size_t)j->ny, order, dy);
    return FMI(fmi3GetOutputDerivatives, f->inst, j->yvr, (size_t)j->ny, order, dy, (size_t)j->ny);
}

static int is_jac_point(const Job *j, int k) {
    int i;
    for (i = 0; i < j->njac; i++) if (j->jac[i] == k) return 1;
    return 0;
}

/* From FMU state s, steps snap .. snap + replay - 1 must give the recorded outputs again. */
static int replay(Fmu *f, const Job *j, void *s, const double *rec, const char *how) {
    double y[MAXV], dy[MAXV] = {0};
    int k, m = j->ny;
    CK(set_fmu_state(f, s));
    for (k = j->snap; k < j->snap + j->replay; k++) {
        const double *r = rec + (size_t)(k - j->snap) * 2 * m;
        CK(cs_step(f, j, k, y, dy));
        if (memcmp(y, r, m * sizeof(double)) || memcmp(dy, r + m, m * sizeof(double))) {
            printf("FAIL %s cs step %d: outputs after the FMU state was restored (%s) differ "
                   "from the first run\n", j->name, k, how);
            return 1;
        }
    }
    return 0;
}

static int run_cs(Fmu *f, const Job *j) {
    static double rec[MAXREPLAY * 2 * MAXV];
    static double J[2 * MAXV * MAXV];
    static double p[MAXP];
    double y[MAXV], dy[MAXV] = {0};
    unsigned kn[2 * MAXV];   /* knowns: inputs, then states */
    void *s = NULL, *copy = NULL;
    int k, nkn = j->nu + j->nx, last = j->snap + j->replay - 1;
    g_mode = "cs";
    g_step = -1;
    memcpy(kn, j->uvr, j->nu * sizeof(unsigned));
    memcpy(kn + j->nu, j->xvr, j->nx * sizeof(unsigned));
    CK(instantiate(f, j, 1));
    CK(initialize(f, j, 1));
    if (j->npv && f->version == 3)   /* array variables: nValues = their elements */
        CK(FMI(fmi3GetFloat64, f->inst, j->pvr, (size_t)j->np, p, (size_t)j->npv));
    else
        CK(get(f, j->pvr, j->np, p));
    put_values("cs", 0, "p", p, j->npv ? j->npv : j->np);
    CK(get(f, j->yvr, j->ny, y));
    put_values("cs", 0, "y", y, j->ny);
    for (k = 0; k < j->n; k++) {
        if (k == j->snap) CK(get_fmu_state(f, &s));
        CK(cs_step(f, j, k, y, dy));
        put_values("cs", k + 1, "y", y, j->ny);
        if (j->outorder >= 1) put_values("cs", k + 1, "dy", dy, j->ny);
        if (is_jac_point(j, k + 1)) {
            CK(jacobian(f, j->yvr, j->ny, kn, nkn, J));
            put_values("cs", k + 1, "J", J, j->ny * nkn);
        }
        if (k >= j->snap && k <= last) {
            memcpy(rec + (size_t)(k - j->snap) * 2 * j->ny, y, j->ny * sizeof(double));
            memcpy(rec + (size_t)(k - j->snap) * 2 * j->ny + j->ny, dy, j->ny * sizeof(double));
        }
        if (k == last) {   /* back to grid point snap twice; afterwards on from k + 1 */
            if (replay(f, j, s, rec, "as taken")) return 1;
            CK(copy_fmu_state(f, s, &copy));
            if (replay(f, j, copy, rec, "serialized and deserialized")) return 1;
            CK(free_fmu_state(f, &s));
            CK(free_fmu_state(f, &copy));
            printf("cs %d replay %d steps from %d identical\n", k + 1, j->replay, j->snap);
        }
    }
    CK(terminate(f));
    free_instance(f);
    return 0;
}

/* ---- Model Exchange: Heun's method (explicit trapezoidal rule) in the driver ----------- */

/* dx = f(t_k, x, u_k) */
static int me_eval(Fmu *f, const Job *j, int k, const double *x, double *dx) {
    if (f->version == 2) TRY(FMI(fmi2SetTime, f->inst, T(j, k)));
    else TRY(FMI(fmi3SetTime, f->inst, T(j, k)));
    if (j->nu > 0) TRY(set(f, j->uvr, j->nu, U(j, k, 0)));
    if (f->version == 2) {
        TRY(FMI(fmi2SetContinuousStates, f->inst, x, (size_t)j->nx));
        return FMI(fmi2GetDerivatives, f->inst, dx, (size_t)j->nx);
    }
    TRY(FMI(fmi3SetContinuousStates, f->inst, x, (size_t)j->nx));
    return FMI(fmi3GetContinuousStateDerivatives, f->inst, dx, (size_t)j->nx);
}

static int run_me(Fmu *f, const Job *j) {
    static double J[4 * MAXV * MAXV];
    double x[MAXV], xt[MAXV], k1[MAXV], k2[MAXV], y[MAXV];
    unsigned un[2 * MAXV], kn[2 * MAXV];   /* unknowns: derivatives, outputs; knowns: states, inputs */
    int i, k, nun = j->nx + j->ny, nkn = j->nx + j->nu;
    g_mode = "me";
    g_step = -1;
    memcpy(un, j->dxvr, j->nx * sizeof(unsigned));
    memcpy(un + j->nx, j->yvr, j->ny * sizeof(unsigned));
    memcpy(kn, j->xvr, j->nx * sizeof(unsigned));
    memcpy(kn + j->nx, j->uvr, j->nu * sizeof(unsigned));
    CK(instantiate(f, j, 0));
    CK(initialize(f, j, 0));
    if (f->version == 2) CK(FMI(fmi2GetContinuousStates, f->inst, x, (size_t)j->nx));
    else CK(FMI(fmi3GetContinuousStates, f->inst, x, (size_t)j->nx));
    for (k = 0; k <= j->n; k++) {
        double h;
        g_step = k;
        CK(me_eval(f, j, k, x, k1));
        CK(get(f, j->yvr, j->ny, y));
        put_values("me", k, "x", x, j->nx);
        put_values("me", k, "dx", k1, j->nx);
        put_values("me", k, "y", y, j->ny);
        if (is_jac_point(j, k)) {
            CK(jacobian(f, un, nun, kn, nkn, J));
            put_values("me", k, "J", J, nun * nkn);
        }
        if (k == j->n) break;
        h = T(j, k + 1) - T(j, k);
        for (i = 0; i < j->nx; i++) xt[i] = x[i] + h * k1[i];
        CK(me_eval(f, j, k + 1, xt, k2));
        for (i = 0; i < j->nx; i++) x[i] = x[i] + 0.5 * h * (k1[i] + k2[i]);
        if (f->version == 2) {
            fmi2Boolean event, term;
            CK(FMI(fmi2CompletedIntegratorStep, f->inst, fmi2True, &event, &term));
        } else {
            fmi3Boolean event, term;
            CK(FMI(fmi3CompletedIntegratorStep, f->inst, fmi3True, &event, &term));
        }
    }
    CK(terminate(f));
    free_instance(f);
    return 0;
}

/* ---- job file ----------------------------------------------------------------------------- */
static double hexval(const char *s) {
    unsigned long long b = strtoull(s, NULL, 16);
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

/* One line of the job file: 1 at "run", -1 if malformed, else 0. */
static int parse(Job *j, char *line) {
    static const char *groups[] = {"parameters", "inputs", "outputs", "states", "derivatives"};
    unsigned *vrs[] = {j->pvr, j->uvr, j->yvr, j->xvr, j->dxvr};
    int *counts[] = {&j->np, &j->nu, &j->ny, &j->nx, &j->nxd};
    static char *tok[1 + MAXP];   /* MAXP > 3 MAXV: an input or jacobian row fits too */
    char *key = strtok(line, " \t\r\n"), *rest;
    int g, i, n = 0;
    if (!key || key[0] == '#') return 0;
    if (!strcmp(key, "run")) return 1;
    if (!(rest = strtok(NULL, "\r\n"))) return -1;   /* the rest of the line */
    if (!strcmp(key, "fmu")) {
        free(j->grid);
        memset(j, 0, sizeof *j);
        snprintf(j->name, sizeof j->name, "%s", rest);
        return 0;
    }
    if (!strcmp(key, "library")) return snprintf(j->library, sizeof j->library, "%s", rest) < 0;
    if (!strcmp(key, "token")) return snprintf(j->token, sizeof j->token, "%s", rest) < 0;
    if (!strcmp(key, "resources"))
        return snprintf(j->resources, sizeof j->resources, "%s", rest) < 0;
    for (tok[0] = strtok(rest, " \t"); tok[n] && ++n < 1 + MAXP;) tok[n] = strtok(NULL, " \t");
    if (n == 0) return -1;
    for (g = 0; g < 5; g++) {
        if (strcmp(key, groups[g])) continue;
        *counts[g] = atoi(tok[0]);
        if (*counts[g] < 0 || *counts[g] > (g == 0 ? MAXP : MAXV) || n != *counts[g] + 1)
            return -1;
        for (i = 0; i < *counts[g]; i++) vrs[g][i] = (unsigned)strtoul(tok[i + 1], NULL, 10);
        return 0;
    }
    if (!strcmp(key, "version")) j->version = atoi(tok[0]);
    else if (!strcmp(key, "tolerance")) j->tol = hexval(tok[0]);
    else if (!strcmp(key, "parametervalues")) {
        j->npv = atoi(tok[0]);
        return j->npv < 0 || j->npv > MAXP ? -1 : 0;
    }
    else if (!strcmp(key, "inputorder")) j->inorder = atoi(tok[0]);
    else if (!strcmp(key, "outputorder")) j->outorder = atoi(tok[0]);
    else if (!strcmp(key, "snapshot") && n == 2) {
        j->snap = atoi(tok[0]);
        j->replay = atoi(tok[1]);
        return j->replay < 1 || j->replay > MAXREPLAY ? -1 : 0;
    } else if (!strcmp(key, "jacobian")) {
        j->njac = atoi(tok[0]);
        if (j->njac < 0 || j->njac > MAXJAC || n != j->njac + 1) return -1;
        for (i = 0; i < j->njac; i++) j->jac[i] = atoi(tok[i + 1]);
    } else if (!strcmp(key, "grid")) {   /* after "inputs" */
        j->n = atoi(tok[0]);
        if (j->n < 1 || !(j->grid = (double *)calloc((size_t)(j->n + 1) * (1 + 3 * j->nu),
                                                     sizeof(double))))
            return -1;
    } else if (!strcmp(key, "p")) {
        if (!j->grid || j->rows > j->n || n != 1 + 3 * j->nu) return -1;
        for (i = 0; i < n; i++) j->grid[(size_t)j->rows * n + i] = hexval(tok[i]);
        j->rows++;
    } else return -1;
    return 0;
}

static int run_job(Job *j) {
    Fmu fmu;
    int bad;
    g_job = j->name;
    g_mode = "load";
    g_step = -1;
    g_msg[0] = '\0';
    printf("fmu %s fmi%d\n", j->name, j->version);
    if (j->rows != j->n + 1 || j->nxd != j->nx || j->snap + j->replay > j->n ||
        (j->version != 2 && j->version != 3)) {
        printf("FAIL %s: incomplete job\n", j->name);
        return 1;
    }
    if (load(&fmu, j)) return fail(3);
    bad = run_cs(&fmu, j);
    free_instance(&fmu);   /* after a failure: clean up and go on with ME */
    bad |= run_me(&fmu, j);
    free_instance(&fmu);
    unload(&fmu);
    printf("end %s\n", j->name);
    fflush(stdout);
    return bad;
}

int main(int argc, char **argv) {
    static char line[1 << 16];
    static Job job;
    FILE *in;
    int bad = 0, lineno = 0;
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY);   /* "\n", not "\r\n": the text is compared */
#endif
    if (argc != 2 || !(in = fopen(argv[1], "r"))) {
        fprintf(stderr, "usage: fmudriver JOBFILE\n");
        return 2;
    }
    while (fgets(line, sizeof line, in)) {
        int r;
        lineno++;
        r = parse(&job, line);
        if (r < 0) {
            printf("FAIL job file line %d (%s) is malformed\n", lineno, job.name);
            return 1;
        }
        if (r == 1) bad |= run_job(&job);
    }
    fclose(in);
    free(job.grid);
    return bad;
}
