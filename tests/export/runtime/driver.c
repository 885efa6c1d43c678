/*
 * driver.c -- C driver for the sanitizer builds of the runtime (no fmpy, linked directly
 * with testmodel/model.c and the runtime sources).
 *
 *     driver all       normal CS/ME simulation, FMU states, misuse sequences, threads
 *     driver threads   only the two-thread part (for the ThreadSanitizer build)
 *
 * Prints "DRIVER OK <checks>" and exits 0 if every check passed; failures go to stderr.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "mf_runtime.h"   /* white-box: to force the Fatal state */

enum { M, K, D, X0, V0, U, Y, V, X1, X2, DX1, DX2, FS, TIME };
static const char *GUID = "{5f1c2d3e-9a8b-4c7d-8e6f-0a1b2c3d4e5f}";

/* only the main thread touches these */
static int checks, failures;

#define CHECK(cond)                                                              \
    do {                                                                         \
        checks++;                                                                \
        if (!(cond)) {                                                           \
            failures++;                                                          \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                        \
    } while (0)

/* per-instance log sink, passed as componentEnvironment (so threads never share one) */
typedef struct {
    int count, errors;
    char last[1024];
} sink;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    sink *s = (sink *)env;
    (void)name; (void)category;
    if (!s) return;
    s->count++;
    if (status == fmi2Error || status == fmi2Fatal) s->errors++;
    snprintf(s->last, sizeof s->last, "%s", message);
}

/* allocator that can be told to fail at the n-th call (to test the error paths) */
static int fail_at = 0, alloc_calls = 0;
static void *counting_calloc(size_t n, size_t size) {
    if (fail_at && ++alloc_calls == fail_at) return NULL;
    return calloc(n, size);
}

static fmi2CallbackFunctions callbacks(sink *s) {
    fmi2CallbackFunctions cb;
    cb.logger = logger;
    cb.allocateMemory = calloc;
    cb.freeMemory = free;
    cb.stepFinished = NULL;
    cb.componentEnvironment = s;
    return cb;
}

static double analytic_free(double t, double m, double k, double d, double x0) {
    /* m x'' + d x' + k x = 0, x(0) = x0, x'(0) = 0 (underdamped) */
    double w0 = sqrt(k / m), z = d / (2 * sqrt(k * m)), wd = w0 * sqrt(1 - z * z);
    return exp(-z * w0 * t) * (x0 * cos(wd * t) + z * w0 * x0 / wd * sin(wd * t));
}

static fmi2Component cs_ready(const fmi2CallbackFunctions *cb, double stop, double x0, double k) {
    fmi2ValueReference vr[2] = {X0, K};
    fmi2Real val[2];
    fmi2Component c = fmi2Instantiate("cs", fmi2CoSimulation, GUID, "", cb, fmi2False, fmi2False);
    val[0] = x0;
    val[1] = k;
    CHECK(c != NULL);
    if (!c) return NULL;
    CHECK(fmi2SetupExperiment(c, fmi2True, 1e-10, 0.0, stop > 0, stop) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2SetReal(c, vr, 2, val) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    return c;
}

static void normal_cs(void) {
    sink s = {0, 0, ""};
    fmi2CallbackFunctions cb = callbacks(&s);
    fmi2Component c = cs_ready(&cb, 10.0, 0.01, 4.0);
    fmi2ValueReference vy = Y, vu = U;
    fmi2FMUstate st = NULL, st2 = NULL;
    double y, maxerr = 0, y_a, y_b, stats[3];
    size_t size = 0;
    fmi2Byte *blob;
    int i;
    fmi2Real t;
    if (!c) return;
    for (i = 0; i < 1000; i++) {
        CHECK(fmi2DoStep(c, i * 0.01, 0.01, fmi2True) == fmi2OK);
        CHECK(fmi2GetReal(c, &vy, 1, &y) == fmi2OK);
        maxerr = fmax(maxerr, fabs(y - analytic_free((i + 1) * 0.01, 1, 4, 0.4, 0.01)));
        if (i == 499) CHECK(fmi2GetFMUstate(c, &st) == fmi2OK);
    }
    CHECK(maxerr < 1e-10);
    CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && fabs(t - 10.0) < 1e-12);
    CHECK(mf_stats(c, stats) == 0 && stats[0] >= 1000 && stats[2] > stats[0]);
    CHECK(fmi2DoStep(c, 10.0, 0.01, fmi2True) == fmi2Error);   /* past stopTime */
    CHECK(s.errors == 1 && strstr(s.last, "stopTime") != NULL);
    /* FMU states survive the error state and undo it */
    CHECK(fmi2SetFMUstate(c, st) == fmi2OK);
    CHECK(fmi2DoStep(c, 5.0, 0.5, fmi2True) == fmi2OK);
    CHECK(fmi2GetReal(c, &vy, 1, &y_a) == fmi2OK);
    CHECK(fmi2SerializedFMUstateSize(c, st, &size) == fmi2OK && size > 0);
    blob = (fmi2Byte *)malloc(size);
    CHECK(fmi2SerializeFMUstate(c, st, blob, size) == fmi2OK);
    CHECK(fmi2DeSerializeFMUstate(c, blob, size, &st2) == fmi2OK);
    CHECK(fmi2DeSerializeFMUstate(c, blob, size, &st2) == fmi2OK);   /* reuse in place */
    CHECK(fmi2GetFMUstate(c, &st) == fmi2OK);                          /* reuse in place */
    CHECK(fmi2SetFMUstate(c, st2) == fmi2OK);
    CHECK(fmi2DoStep(c, 5.0, 0.5, fmi2True) == fmi2OK);
    CHECK(fmi2GetReal(c, &vy, 1, &y_b) == fmi2OK);
    CHECK(y_a == y_b);
    /* garbage of the right size */
    memset(blob, 0x5a, size);
    CHECK(fmi2DeSerializeFMUstate(c, blob, size, &st2) == fmi2Error);
    CHECK(fmi2FreeFMUstate(c, &st2) == fmi2OK && st2 == NULL);   /* still allowed in Error */
    CHECK(fmi2FreeFMUstate(c, &st) == fmi2OK && st == NULL);
    CHECK(fmi2FreeFMUstate(c, &st) == fmi2OK);                   /* NULL state: ignored */
    free(blob);
    /* a freed state passed again is refused without touching its memory (AddressSanitizer
       reports any read of it); states the importer never frees are freed with the
       instance (LeakSanitizer reports them otherwise) */
    CHECK(fmi2Reset(c) == fmi2OK);
    {
        fmi2FMUstate kept1 = NULL, kept2 = NULL, freed = NULL, stale;
        size_t n = 0;
        fmi2Byte *b;
        CHECK(fmi2GetFMUstate(c, &freed) == fmi2OK);
        stale = freed;
        CHECK(fmi2FreeFMUstate(c, &freed) == fmi2OK && freed == NULL);
        CHECK(fmi2SetFMUstate(c, stale) == fmi2Error);
        CHECK(fmi2Reset(c) == fmi2OK);
        CHECK(fmi2GetFMUstate(c, &kept1) == fmi2OK);
        CHECK(fmi2SerializedFMUstateSize(c, kept1, &n) == fmi2OK);
        b = (fmi2Byte *)malloc(n);
        CHECK(fmi2SerializeFMUstate(c, kept1, b, n) == fmi2OK);
        CHECK(fmi2DeSerializeFMUstate(c, b, n, &kept2) == fmi2OK);
        free(b);
        /* kept1 and kept2 are left to fmi2FreeInstance at the end of this test */
    }
    /* input derivatives path */
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    for (i = 0; i < 100; i++) {
        fmi2ValueReference vrs[3] = {U, U, U};
        fmi2Integer ord[3] = {1, 2, 3};
        fmi2Real tt = i * 0.05, u = 0.04 * sin(3 * tt);
        fmi2Real der[3] = {0.12 * cos(3 * tt), -0.36 * sin(3 * tt), -1.08 * cos(3 * tt)};
        fmi2Integer o1 = 1;
        fmi2Real dy;
        CHECK(fmi2SetReal(c, &vu, 1, &u) == fmi2OK);
        CHECK(fmi2SetRealInputDerivatives(c, vrs, 3, ord, der) == fmi2OK);
        CHECK(fmi2DoStep(c, tt, 0.05, fmi2True) == fmi2OK);
        CHECK(fmi2GetRealOutputDerivatives(c, &vy, 1, &o1, &dy) == fmi2OK && isfinite(dy));
    }
    CHECK(fmi2Terminate(c) == fmi2OK);
    fmi2FreeInstance(c);
}

static void normal_me(void) {
    sink s = {0, 0, ""};
    fmi2CallbackFunctions cb = callbacks(&s);
    fmi2Component c = fmi2Instantiate("me", fmi2ModelExchange, GUID, "", &cb, fmi2False, fmi2True);
    fmi2EventInfo ev;
    fmi2Real x[2], dx[2], nom[2], J[4], seed = 1.0;
    fmi2ValueReference vx0 = X0, unk[2] = {DX1, DX2}, kn = X1;
    fmi2Boolean enter, term;
    fmi2Real x0 = 0.01, h = 1e-3, t = 0;
    int i;
    CHECK(c != NULL);
    if (!c) return;
    CHECK(fmi2SetDebugLogging(c, fmi2True, 0, NULL) == fmi2OK);
    CHECK(fmi2SetupExperiment(c, fmi2False, 0, 0.0, fmi2False, 0) == fmi2OK);
    CHECK(fmi2GetNominalsOfContinuousStates(c, nom, 2) == fmi2OK && nom[0] == 1.0);
    {   /* a state start value set before initialization overrides start(p) */
        fmi2ValueReference vx2 = X2;
        fmi2Real v0 = 0.0;
        CHECK(fmi2SetReal(c, &vx2, 1, &v0) == fmi2OK);
    }
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2SetReal(c, &vx0, 1, &x0) == fmi2OK);
    CHECK(fmi2GetContinuousStates(c, x, 2) == fmi2OK && x[0] == 0.01 && x[1] == 0.0);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(fmi2NewDiscreteStates(c, &ev) == fmi2OK && !ev.newDiscreteStatesNeeded);
    CHECK(fmi2EnterContinuousTimeMode(c) == fmi2OK);
    CHECK(fmi2GetEventIndicators(c, NULL, 0) == fmi2OK);
    for (i = 0; i < 1000; i++) {   /* Heun: enough to exercise the calls */
        fmi2Real k1[2], xp[2];
        CHECK(fmi2GetDerivatives(c, k1, 2) == fmi2OK);
        xp[0] = x[0] + h * k1[0];
        xp[1] = x[1] + h * k1[1];
        CHECK(fmi2SetTime(c, t + h) == fmi2OK);
        CHECK(fmi2SetContinuousStates(c, xp, 2) == fmi2OK);
        CHECK(fmi2GetDerivatives(c, dx, 2) == fmi2OK);
        x[0] += h / 2 * (k1[0] + dx[0]);
        x[1] += h / 2 * (k1[1] + dx[1]);
        t += h;
        CHECK(fmi2SetContinuousStates(c, x, 2) == fmi2OK);
        CHECK(fmi2CompletedIntegratorStep(c, fmi2True, &enter, &term) == fmi2OK && !enter);
    }
    CHECK(fabs(x[0] - analytic_free(1.0, 1, 4, 0.4, 0.01)) < 1e-7);
    CHECK(fmi2GetDirectionalDerivative(c, unk, 2, &kn, 1, &seed, J) == fmi2OK);
    CHECK(J[0] == 0.0 && J[1] == -4.0);
    CHECK(fmi2EnterEventMode(c) == fmi2OK);
    CHECK(fmi2Terminate(c) == fmi2OK);
    CHECK(s.count > 0 && s.errors == 0);   /* debug logging on: calls were traced */
    fmi2FreeInstance(c);
}

/* Runs one misuse and checks that it fails with an error message. */
#define MISUSE(sink_, call)                                                   \
    do {                                                                      \
        int before_ = (sink_).errors;                                         \
        CHECK((call) == fmi2Error);                                           \
        CHECK((sink_).errors > before_);                                      \
    } while (0)

static void misuse(void) {
    sink s = {0, 0, ""};
    fmi2CallbackFunctions cb = callbacks(&s);
    fmi2ValueReference vy = Y, vm = M, vu = U, vk = K, bad = 999, vrs2[2] = {M, K};
    fmi2Real one = 1.0, zero = 0.0, nan_ = NAN, out2[2];
    fmi2Integer ival = 0, ord4 = 4, ord2 = 2;
    fmi2Boolean bval = 0;
    fmi2String sval = "x";
    fmi2FMUstate st = NULL;
    fmi2Byte junk[16] = {0};
    fmi2Component c;
    int k;

    /* no instance at all: error without crash, nothing to log to */
    CHECK(fmi2DoStep(NULL, 0, 0.1, fmi2True) == fmi2Error);
    CHECK(fmi2GetReal(NULL, &vy, 1, out2) == fmi2Error);
    fmi2FreeInstance(NULL);
    CHECK(fmi2Instantiate("x", fmi2CoSimulation, GUID, "", NULL, 0, 0) == NULL);
    CHECK(fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", "", &cb, 0, 0) == NULL);
    CHECK(strstr(s.last, "GUID mismatch") != NULL);
    CHECK(fmi2Instantiate("", fmi2CoSimulation, GUID, "", &cb, 0, 0) == NULL);
    CHECK(fmi2Instantiate("x", (fmi2Type)5, GUID, "", &cb, 0, 0) == NULL);

    {   /* no memory callbacks at all: the runtime falls back to calloc/free */
        fmi2CallbackFunctions cb0 = cb;
        cb0.allocateMemory = NULL;
        cb0.freeMemory = NULL;
        c = fmi2Instantiate("nomem", fmi2CoSimulation, GUID, "", &cb0, 0, 0);
        CHECK(c != NULL);
        CHECK(fmi2GetFMUstate(c, &st) == fmi2OK && fmi2FreeFMUstate(c, &st) == fmi2OK);
        fmi2FreeInstance(c);
    }
    /* out-of-memory at every allocation of Instantiate: NULL, no leak */
    for (k = 1; k <= 3; k++) {
        fmi2CallbackFunctions cb2 = cb;
        cb2.allocateMemory = counting_calloc;
        fail_at = k;
        alloc_calls = 0;
        CHECK(fmi2Instantiate("oom", fmi2CoSimulation, GUID, "", &cb2, 0, 0) == NULL);
        fail_at = 0;
    }

    c = fmi2Instantiate("bad", fmi2CoSimulation, GUID, "", &cb, 0, 0);
    CHECK(c != NULL);
    if (!c) return;
    MISUSE(s, fmi2DoStep(c, 0, 0.1, fmi2True));                   /* before init */
    CHECK(strstr(s.last, "fmi2DoStep") && strstr(s.last, "Instantiated"));
    MISUSE(s, fmi2DoStep(c, 0, 0.1, fmi2True));                   /* now in Error */
    CHECK(strstr(s.last, "state Error") != NULL);
    CHECK(fmi2Reset(c) == fmi2OK);
    MISUSE(s, fmi2SetReal(c, &vm, 1, &nan_));
    CHECK(fmi2Reset(c) == fmi2OK);
    {
        fmi2Real neg = -1.0;
        MISUSE(s, fmi2SetReal(c, &vm, 1, &neg));                  /* below min */
    }
    CHECK(fmi2Reset(c) == fmi2OK);
    MISUSE(s, fmi2SetReal(c, &bad, 1, &one));
    CHECK(strstr(s.last, "999") != NULL);
    CHECK(fmi2Reset(c) == fmi2OK);
    MISUSE(s, fmi2SetReal(c, vrs2, 2, NULL));
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2SetReal(c, &vm, 1, &zero) == fmi2OK);
    MISUSE(s, fmi2ExitInitializationMode(c));                     /* m = 0 */
    CHECK(strstr(s.last, "m > 0") != NULL);
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2SetupExperiment(c, fmi2True, 1e-8, 0, fmi2True, 1.0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(fmi2SetReal(c, &vk, 1, &one) == fmi2OK);                /* tunable */

#define RESTART()                                                                \
    do {                                                                         \
        CHECK(fmi2Reset(c) == fmi2OK);                                           \
        CHECK(fmi2SetupExperiment(c, fmi2True, 1e-8, 0, fmi2True, 1.0) == fmi2OK); \
        CHECK(fmi2EnterInitializationMode(c) == fmi2OK);                         \
        CHECK(fmi2ExitInitializationMode(c) == fmi2OK);                          \
    } while (0)

    MISUSE(s, fmi2SetReal(c, &vy, 1, &one));           RESTART();
    MISUSE(s, fmi2SetReal(c, &vm, 1, &one));           RESTART();
    MISUSE(s, fmi2SetReal(c, &vk, 1, &zero));          RESTART();   /* k > 0 */
    MISUSE(s, fmi2SetReal(c, &vu, 1, &nan_));          RESTART();
    MISUSE(s, fmi2DoStep(c, 0, -0.1, fmi2True));       RESTART();
    MISUSE(s, fmi2DoStep(c, 0, nan_, fmi2True));       RESTART();
    MISUSE(s, fmi2DoStep(c, 0.3, 0.1, fmi2True));      RESTART();
    MISUSE(s, fmi2DoStep(c, 0, 1.5, fmi2True));        RESTART();
    MISUSE(s, fmi2GetReal(c, &bad, 1, out2));          RESTART();
    MISUSE(s, fmi2GetReal(c, NULL, 2, out2));          RESTART();
    MISUSE(s, fmi2GetInteger(c, &vm, 1, &ival));       RESTART();
    MISUSE(s, fmi2SetBoolean(c, &vu, 1, &bval));       RESTART();
    MISUSE(s, fmi2SetString(c, &vu, 1, &sval));        RESTART();
    MISUSE(s, fmi2SetRealInputDerivatives(c, &vu, 1, &ord4, &one)); RESTART();
    MISUSE(s, fmi2GetRealOutputDerivatives(c, &vy, 1, &ord2, out2)); RESTART();
    MISUSE(s, fmi2CancelStep(c));                      RESTART();
    MISUSE(s, fmi2SetTime(c, 1.0));                    RESTART();
    MISUSE(s, fmi2DeSerializeFMUstate(c, junk, sizeof junk, &st)); RESTART();
    MISUSE(s, fmi2SetFMUstate(c, (fmi2FMUstate)junk)); RESTART();
    MISUSE(s, fmi2GetFMUstate(c, NULL));               RESTART();
    MISUSE(s, fmi2ExitInitializationMode(c));          RESTART();
    {
        fmi2Real big = 1000.0;   /* drives x1 past the model's travel assert */
        CHECK(fmi2SetReal(c, &vu, 1, &big) == fmi2OK);
        MISUSE(s, fmi2DoStep(c, 0, 1.0, fmi2True));
        CHECK(strstr(s.last, "model evaluation failed") != NULL);
        RESTART();
    }
    CHECK(fmi2GetInteger(c, NULL, 0, NULL) == fmi2OK);   /* nvr = 0 is fine */
    CHECK(fmi2DoStep(c, 0, 0.5, fmi2True) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.5, 0.5, fmi2True) == fmi2OK);   /* exactly to stopTime */

    /* Fatal (white-box: no model can trigger it): only FreeInstance works */
    ((mf_instance *)c)->dyn.state = MF_ST_FATAL;
    MISUSE(s, fmi2Reset(c));
    MISUSE(s, fmi2GetReal(c, &vy, 1, out2));
    MISUSE(s, fmi2DoStep(c, 1.0, 0.1, fmi2True));
    CHECK(((mf_instance *)c)->dyn.state == MF_ST_FATAL);
    fmi2FreeInstance(c);
}

/* ---- two threads, two instances ------------------------------------------------------ */
typedef struct {
    double k, x0;
    double y[2000];
    int ok;
} job;

static void *run_job(void *arg) {
    job *j = (job *)arg;
    sink s = {0, 0, ""};
    fmi2CallbackFunctions cb = callbacks(&s);
    fmi2ValueReference vr[2] = {X0, K}, vy = Y;
    fmi2Real val[2];
    fmi2Component c = fmi2Instantiate("thread", fmi2CoSimulation, GUID, "", &cb, 0, 0);
    int i;
    val[0] = j->x0;
    val[1] = j->k;
    j->ok = c != NULL &&
            fmi2SetupExperiment(c, fmi2True, 1e-10, 0.0, fmi2False, 0) == fmi2OK &&
            fmi2EnterInitializationMode(c) == fmi2OK && fmi2SetReal(c, vr, 2, val) == fmi2OK &&
            fmi2ExitInitializationMode(c) == fmi2OK;
    for (i = 0; j->ok && i < 2000; i++)
        j->ok = fmi2DoStep(c, i * 0.01, 0.01, fmi2True) == fmi2OK &&
                fmi2GetReal(c, &vy, 1, &j->y[i]) == fmi2OK;
    fmi2FreeInstance(c);
    return NULL;
}

static void threads(void) {
    static job seq[2], par[2];   /* static: too large for small thread stacks */
    pthread_t th[2];
    int i;
    for (i = 0; i < 2; i++) {
        seq[i].k = par[i].k = i ? 9.0 : 4.0;
        seq[i].x0 = par[i].x0 = i ? -0.02 : 0.01;
        run_job(&seq[i]);
    }
    for (i = 0; i < 2; i++) CHECK(pthread_create(&th[i], NULL, run_job, &par[i]) == 0);
    for (i = 0; i < 2; i++) CHECK(pthread_join(th[i], NULL) == 0);
    for (i = 0; i < 2; i++) {
        CHECK(seq[i].ok && par[i].ok);
        CHECK(memcmp(seq[i].y, par[i].y, sizeof seq[i].y) == 0);
    }
    CHECK(memcmp(par[0].y, par[1].y, sizeof par[0].y) != 0);   /* really independent */
}

int main(int argc, char **argv) {
    const char *mode = argc > 1 ? argv[1] : "all";
    if (strcmp(mode, "all") == 0) {
        normal_cs();
        normal_me();
        misuse();
    }
    threads();
    if (failures) {
        fprintf(stderr, "DRIVER FAILED %d of %d checks\n", failures, checks);
        return 1;
    }
    printf("DRIVER OK %d\n", checks);
    return 0;
}
