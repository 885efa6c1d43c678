/*
 * Hand-written test model for the MountFMI runtime: a damped oscillator with a force
 * input, written exactly as the exporter would generate it.
 *
 *     m x1'' + d x1' + k x1 = u,   x1(0) = x0, x1'(0) = v0
 *     states x1, x2 = x1';  outputs y = x1, v = x2;  local F_spring = k x1
 *
 * k is tunable (to test parameter changes during simulation), everything else fixed.
 * eval() fails (returns 1) when |x1| > 1 m, as generated code does for a Modelica
 * assert on a variable (here: the travel of the mount), to test the failure paths.
 */
#include <math.h>
#include "mountfmi_model.h"

enum { P_M, P_K, P_D, P_X0, P_V0 };

static const mf_variable vars[] = {
    /* name        kind           index start  min        max       tunable */
    {"m",         MF_PARAMETER,  P_M,  1.0,  0.0,       INFINITY, 0},   /* vr 0 */
    {"k",         MF_PARAMETER,  P_K,  4.0,  0.0,       INFINITY, 1},   /* vr 1 */
    {"d",         MF_PARAMETER,  P_D,  0.4,  0.0,       INFINITY, 0},   /* vr 2 */
    {"x0",        MF_PARAMETER,  P_X0, 0.0,  -INFINITY, INFINITY, 0},   /* vr 3 */
    {"v0",        MF_PARAMETER,  P_V0, 0.0,  -INFINITY, INFINITY, 0},   /* vr 4 */
    {"u",         MF_INPUT,      0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 5 */
    {"y",         MF_OUTPUT,     0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 6 */
    {"v",         MF_OUTPUT,     1,    0.0,  -INFINITY, INFINITY, 0},   /* vr 7 */
    {"x1",        MF_STATE,      0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 8 */
    {"x2",        MF_STATE,      1,    0.0,  -INFINITY, INFINITY, 0},   /* vr 9 */
    {"der(x1)",   MF_DERIVATIVE, 0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 10 */
    {"der(x2)",   MF_DERIVATIVE, 1,    0.0,  -INFINITY, INFINITY, 0},   /* vr 11 */
    {"F_spring",  MF_LOCAL,      0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 12 */
    {"time",      MF_TIME,       0,    0.0,  -INFINITY, INFINITY, 0},   /* vr 13 */
};

static int eval(const double *p, double t, const double *x, const double *u,
                double *xdot, double *y, double *w) {
    (void)t;
    if (!(fabs(x[0]) <= 1.0)) return 1;   /* assert(abs(x1) <= 1, "travel exceeded") */
    if (xdot) {
        xdot[0] = x[1];
        xdot[1] = (u[0] - p[P_K] * x[0] - p[P_D] * x[1]) / p[P_M];
    }
    if (y) {
        y[0] = x[0];
        y[1] = x[1];
    }
    if (w) w[0] = p[P_K] * x[0];
    return 0;
}

/* rows: der(x1), der(x2), y, v;  columns: x1, x2, u;  column-major */
static int jac(const double *p, double t, const double *x, const double *u, double *J) {
    (void)t; (void)x; (void)u;
    J[0] = 0.0;             J[1] = -p[P_K] / p[P_M]; J[2] = 1.0;  J[3] = 0.0;   /* d/dx1 */
    J[4] = 1.0;             J[5] = -p[P_D] / p[P_M]; J[6] = 0.0;  J[7] = 1.0;   /* d/dx2 */
    J[8] = 0.0;             J[9] = 1.0 / p[P_M];     J[10] = 0.0; J[11] = 0.0;  /* d/du  */
    return 0;
}

static const char *const check_messages[] = {
    "m > 0 violated: the mass m must be positive",
    "k > 0 violated: the stiffness k must be positive",
};

static int check(const double *p, double *g) {
    g[0] = p[P_M];
    g[1] = p[P_K];
    return 0;
}

static int start(const double *p, double *x0) {
    x0[0] = p[P_X0];
    x0[1] = p[P_V0];
    return 0;
}

const mf_model MF_MODEL = {
    "mf_testmodel",
    "{5f1c2d3e-9a8b-4c7d-8e6f-0a1b2c3d4e5f}",
    2, 1, 2, 5, 1,          /* nx, nu, ny, np, nw */
    (int)(sizeof vars / sizeof vars[0]),
    vars,
    eval,
    jac,
    2, check, check_messages,
    start,
    0.0, 10.0, 1e-8, 0.01,
    0,                     /* no dydt (NULL): the runtime differences in time */
    0,                     /* no eval_dydt (NULL) */
    0,                     /* no array variables (NULL) */
    0, 0, 0,               /* no table */
};
