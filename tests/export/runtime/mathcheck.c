/*
 * mathcheck.c -- test driver of the runtime's deterministic math (mf_math.c).
 *
 *   mathcheck ARGFILE     evaluates every mf_ function on the arguments of ARGFILE (one
 *                         16-hex-digit IEEE bit pattern per line): the one-argument
 *                         functions on every value, the two-argument ones (pow, atan2)
 *                         on consecutive pairs (x0 y0 x1 y1 ...).  Prints one line
 *                         "NAME HEXBITS" per result, functions in table order.
 *   mathcheck --bench N   nanoseconds per call of each mf_ function and of libm's
 *                         (best of 5 runs of N calls on typical arguments).
 *
 * Built with -DMATHCHECK_LIB as a shared library it exports mc_eval() instead (for the
 * accuracy tests through ctypes).  Hex bits are formatted and parsed here: printf("%a")
 * and strtod differ between C runtimes.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

#include "mf_math.h"

typedef double (*fn1)(double);
typedef double (*fn2)(double, double);

/* the two results of mf_sincos, as one-argument functions (must be mf_sin's and mf_cos's bits) */
static double sincos_sin(double x) { double s, c; mf_sincos(x, &s, &c); return s; }
static double sincos_cos(double x) { double s, c; mf_sincos(x, &s, &c); return c; }
/* the four results of mf_sincos2 with x in either lane beside a phase-like 1.25 (both
   lanes on the branch-free path when x is in 2^-26 .. 2^30, else each on mf_sincos's) */
static double sincos2_sin0(double x) { double s, c, t, d; mf_sincos2(x, 1.25, &s, &c, &t, &d); return s; }
static double sincos2_cos0(double x) { double s, c, t, d; mf_sincos2(x, 1.25, &s, &c, &t, &d); return c; }
static double sincos2_sin1(double x) { double s, c, t, d; mf_sincos2(1.25, x, &s, &c, &t, &d); return t; }
static double sincos2_cos1(double x) { double s, c, t, d; mf_sincos2(1.25, x, &s, &c, &t, &d); return d; }

static const struct {
    const char *name;
    fn1 f1;
    fn2 f2;
    fn1 ref1;
    fn2 ref2;
    double lo, hi; /* benchmark argument range (x; y of pow and atan2 in [-lo2, lo2]) */
} FUNCS[] = {
    {"sin", mf_sin, 0, sin, 0, -10.0, 10.0},
    {"cos", mf_cos, 0, cos, 0, -10.0, 10.0},
    {"tan", mf_tan, 0, tan, 0, -10.0, 10.0},
    {"asin", mf_asin, 0, asin, 0, -1.0, 1.0},
    {"acos", mf_acos, 0, acos, 0, -1.0, 1.0},
    {"atan", mf_atan, 0, atan, 0, -10.0, 10.0},
    {"atan2", 0, mf_atan2, 0, atan2, -10.0, 10.0},
    {"sinh", mf_sinh, 0, sinh, 0, -20.0, 20.0},
    {"cosh", mf_cosh, 0, cosh, 0, -20.0, 20.0},
    {"tanh", mf_tanh, 0, tanh, 0, -5.0, 5.0},
    {"exp", mf_exp, 0, exp, 0, -700.0, 700.0},
    {"expm1", mf_expm1, 0, expm1, 0, -5.0, 5.0},
    {"log", mf_ln, 0, log, 0, 1e-3, 1e3},
    {"log1p", mf_log1p, 0, log1p, 0, -0.9, 10.0},
    {"log10", mf_log10, 0, log10, 0, 1e-3, 1e3},
    {"pow", 0, mf_pow, 0, pow, 0.1, 10.0},
    {"cbrt", mf_cbrt, 0, cbrt, 0, -1e3, 1e3},
    {"sincos.sin", sincos_sin, 0, sin, 0, -10.0, 10.0},
    {"sincos.cos", sincos_cos, 0, cos, 0, -10.0, 10.0},
    {"sincos2.sin0", sincos2_sin0, 0, sin, 0, -10.0, 10.0},
    {"sincos2.cos0", sincos2_cos0, 0, cos, 0, -10.0, 10.0},
    {"sincos2.sin1", sincos2_sin1, 0, sin, 0, -10.0, 10.0},
    {"sincos2.cos1", sincos2_cos1, 0, cos, 0, -10.0, 10.0},
};
#define NFUNCS ((int)(sizeof FUNCS / sizeof FUNCS[0]))

#ifdef MATHCHECK_LIB

#if defined(__GNUC__) && !defined(_WIN32)
#define MC_EXPORT __attribute__((visibility("default")))
#elif defined(_WIN32)
#define MC_EXPORT __declspec(dllexport)
#else
#define MC_EXPORT
#endif

static int find(const char *name)
{
    int i;
    for (i = 0; i < NFUNCS; i++)
        if (strcmp(FUNCS[i].name, name) == 0)
            return i;
    return -1;
}

/* out[i] = f(x[i]) or f(x[i], y[i]); returns -1 for an unknown name */
MC_EXPORT int mc_eval(const char *name, long n, const double *x, const double *y, double *out)
{
    int k = find(name);
    long i;
    if (k < 0)
        return -1;
    for (i = 0; i < n; i++)
        out[i] = FUNCS[k].f1 ? FUNCS[k].f1(x[i]) : FUNCS[k].f2(x[i], y[i]);
    return 0;
}

#else /* the program */

static double from_bits(uint64_t u)
{
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static uint64_t to_bits(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

static int hexval(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* the bit patterns of a file, or NULL */
static uint64_t *read_args(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    uint64_t *v = NULL, cur = 0;
    long cap = 0, len = 0;
    int c, digits = 0;
    if (!f)
        return NULL;
    for (;;) {
        c = fgetc(f);
        if (c != EOF && hexval(c) >= 0) {
            cur = (cur << 4) | (uint64_t)hexval(c);
            digits++;
            continue;
        }
        if (digits) {
            if (digits != 16) {
                fclose(f);
                free(v);
                return NULL;
            }
            if (len == cap) {
                uint64_t *nv;
                cap = cap ? 2 * cap : 1024;
                nv = (uint64_t *)realloc(v, (size_t)cap * sizeof *v);
                if (!nv) {
                    fclose(f);
                    free(v);
                    return NULL;
                }
                v = nv;
            }
            v[len++] = cur;
            cur = 0;
            digits = 0;
        }
        if (c == EOF)
            break;
    }
    fclose(f);
    *n = len;
    return v ? v : (uint64_t *)malloc(sizeof *v);
}

static void put_result(const char *name, double r)
{
    static const char HEX[] = "0123456789abcdef";
    char line[64];
    uint64_t u = to_bits(r);
    size_t k = strlen(name);
    int i;
    memcpy(line, name, k);
    line[k++] = ' ';
    for (i = 15; i >= 0; i--)
        line[k++] = HEX[(u >> (4 * i)) & 15u];
    line[k++] = '\n';
    fwrite(line, 1, k, stdout);
}

static int check(const char *path)
{
    long n = 0, i;
    int k;
    uint64_t *v = read_args(path, &n);
    if (!v) {
        fprintf(stderr, "mathcheck: cannot read %s (16 hex digits per value)\n", path);
        return 2;
    }
    for (k = 0; k < NFUNCS; k++) {
        if (FUNCS[k].f1) {
            for (i = 0; i < n; i++)
                put_result(FUNCS[k].name, FUNCS[k].f1(from_bits(v[i])));
        } else {
            for (i = 0; i + 1 < n; i += 2)
                put_result(FUNCS[k].name, FUNCS[k].f2(from_bits(v[i]), from_bits(v[i + 1])));
        }
    }
    free(v);
    return fflush(stdout) == 0 ? 0 : 2;
}

/* deterministic arguments in [lo, hi] (log-uniform for log and log10) */
static void fill(double *a, long n, double lo, double hi, int logscale, uint64_t seed)
{
    long i;
    for (i = 0; i < n; i++) {
        double u;
        seed = seed * 6364136223846793005u + 1442695040888963407u;
        u = (double)(seed >> 11) * 0x1p-53;
        a[i] = logscale ? lo * pow(hi / lo, u) : lo + (hi - lo) * u;
    }
}

static double seconds(void) { return (double)clock() / (double)CLOCKS_PER_SEC; }

static int bench(long n)
{
    double *x = (double *)malloc((size_t)n * sizeof *x), *y = (double *)malloc((size_t)n * sizeof *y);
    volatile double sink = 0.0;
    int k, pass;
    if (!x || !y)
        return 2;
    for (k = 0; k < NFUNCS; k++) {
        double t[2] = {0.0, 0.0};
        int logscale = strcmp(FUNCS[k].name, "log") == 0 || strcmp(FUNCS[k].name, "log10") == 0;
        fill(x, n, FUNCS[k].lo, FUNCS[k].hi, logscale, 1u + (uint64_t)k);
        fill(y, n, -50.0, 50.0, 0, 1000u + (uint64_t)k);
        if (strcmp(FUNCS[k].name, "atan2") == 0)
            fill(y, n, -10.0, 10.0, 0, 2000u);
        for (pass = 0; pass < 10; pass++) { /* even: mf_, odd: libm; best of 5 */
            double acc = 0.0, t0 = seconds(), dt;
            long i;
            if (FUNCS[k].f1) {
                fn1 f = (pass & 1) ? FUNCS[k].ref1 : FUNCS[k].f1;
                for (i = 0; i < n; i++)
                    acc += f(x[i]);
            } else {
                fn2 f = (pass & 1) ? FUNCS[k].ref2 : FUNCS[k].f2;
                for (i = 0; i < n; i++)
                    acc += f(x[i], y[i]);
            }
            dt = seconds() - t0;
            if (pass < 2 || dt < t[pass & 1])
                t[pass & 1] = dt;
            sink = sink + acc;
        }
        printf("%s %.2f %.2f\n", FUNCS[k].name, 1e9 * t[0] / (double)n, 1e9 * t[1] / (double)n);
    }
    free(x);
    free(y);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--bench") == 0)
        return bench(atol(argv[2]));
    if (argc == 2)
        return check(argv[1]);
    fprintf(stderr, "usage: mathcheck ARGFILE | mathcheck --bench N\n");
    return 2;
}

#endif
