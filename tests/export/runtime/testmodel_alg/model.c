/*
 * Hand-written test model without states: y = A sin(omega t) + u.
 * Checks that the runtime handles nx = 0 (doStep only advances time) and the explicit
 * time dependence in fmi2GetRealOutputDerivatives.
 */
#include <math.h>
#include <stddef.h>
#include "mountfmi_model.h"

static const mf_variable vars[] = {
    {"A",     MF_PARAMETER, 0, 2.0, -INFINITY, INFINITY, 1},   /* vr 0 */
    {"omega", MF_PARAMETER, 1, 3.0, -INFINITY, INFINITY, 0},   /* vr 1 */
    {"u",     MF_INPUT,     0, 0.0, -INFINITY, INFINITY, 0},   /* vr 2 */
    {"y",     MF_OUTPUT,    0, 0.0, -INFINITY, INFINITY, 0},   /* vr 3 */
};

static int eval(const double *p, double t, const double *x, const double *u,
                double *xdot, double *y, double *w) {
    (void)x; (void)xdot; (void)w;
    if (y) y[0] = p[0] * sin(p[1] * t) + u[0];
    return 0;
}

static int jac(const double *p, double t, const double *x, const double *u, double *J) {
    (void)p; (void)t; (void)x; (void)u;
    J[0] = 1.0;   /* dy/du */
    return 0;
}

static int start(const double *p, double *x0) {
    (void)p; (void)x0;
    return 0;
}

const mf_model MF_MODEL = {
    "mf_testalg",
    "{0b7e6a52-3c1d-4f5e-9a8b-7c6d5e4f3a2b}",
    0, 1, 1, 2, 0,
    (int)(sizeof vars / sizeof vars[0]),
    vars,
    eval,
    jac,
    0, NULL, NULL,
    start,
    0.0, 1.0, 0.0, 0.01,   /* default_tolerance 0 -> runtime fallback 1e-8 */
    0,                     /* no dydt (NULL): the runtime differences in time */
    0,                     /* no eval_dydt (NULL) */
    0,                     /* no array variables (NULL) */
    0, 0, 0,               /* no table */
};
