/*
 * mountfmi_model.h -- the contract between one generated model and the shared FMI runtime.
 *
 * The exporter writes one `model.c` per FMU that defines `MF_MODEL` (below); the runtime
 * (fmi2.c, and later fmi3.c) implements every FMI function on top of it and knows nothing
 * of the physics.  This is the split of the Modelica Reference-FMUs (model.c vs. the FMI
 * glue): adding an FMI version touches the runtime only, never the generated code.
 *
 * The model is an explicit ODE after index reduction and causalization:
 *     xdot = f(p, t, x, u)      y = g(p, t, x, u)      w = h(p, t, x, u)
 * p parameters, x continuous states, u real inputs, y real outputs, w every other
 * calculated variable (locals, calculated parameters) exposed for inspection.
 */
#ifndef MOUNTFMI_MODEL_H
#define MOUNTFMI_MODEL_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    MF_PARAMETER = 0,   /* causality parameter, variability fixed or tunable, index into p */
    MF_INPUT = 1,       /* causality input, continuous, index into u */
    MF_OUTPUT = 2,      /* causality output, continuous, index into y */
    MF_STATE = 3,       /* causality local, continuous state, index into x */
    MF_DERIVATIVE = 4,  /* causality local, der(x[index]) */
    MF_LOCAL = 5,       /* causality local or calculatedParameter, index into w */
    MF_TIME = 6         /* independent variable (index unused) */
} mf_kind;

typedef struct {
    const char *name;   /* Modelica name, e.g. "M" or "mount.s_rel" */
    mf_kind kind;
    int index;          /* index into the array of its kind */
    double start;       /* start value (parameters, inputs, states) */
    double min, max;    /* declared bounds; -INFINITY / INFINITY when not declared */
    int tunable;        /* parameters only: may change during simulation */
} mf_variable;

typedef struct {
    const char *model_identifier;   /* file name of the shared library, no suffix */
    const char *guid;               /* must equal modelDescription's guid */
    int nx, nu, ny, np, nw;
    int nvars;                      /* value reference == position in vars[] */
    const mf_variable *vars;

    /* Evaluate the model.  Any of xdot, y, w may be NULL.  Returns 0 on success. */
    int (*eval)(const double *p, double t, const double *x, const double *u,
                double *xdot, double *y, double *w);

    /* Dense Jacobian of [xdot; y] with respect to [x; u], column-major,
       (nx + ny) rows by (nx + nu) columns.  Returns 0 on success. */
    int (*jac)(const double *p, double t, const double *x, const double *u, double *J);

    /* Validity conditions on the parameters (Modelica asserts on parameters, and the
       pivots of the symbolic solution that must not vanish).  Writes ncheck values;
       g[i] > 0 means condition i holds.  check_messages[i] says what failed in words
       that name the variables, e.g. "M > 0 violated: the body mass must be positive". */
    int ncheck;
    int (*check)(const double *p, double *g);
    const char *const *check_messages;

    /* Initial states from the parameters (start values, possibly parameter-dependent). */
    int (*start)(const double *p, double *x0);

    /* Default experiment (from the Modelica `experiment` annotation). */
    double default_start_time, default_stop_time, default_tolerance, default_step;

    /* Explicit time dependence of the outputs, dy/dt at fixed x and u (ny values; zeros
       for models without `time` in their outputs): the exact term of the output
       derivatives.  May be NULL (hand-written models): the runtime then takes a central
       difference in t.  Returns 0 on success. */
    int (*dydt)(const double *p, double t, const double *x, const double *u, double *dy);

    /* eval() and dydt() in one pass with their common subexpressions shared (any output
       may be NULL), or NULL: models whose outputs have explicit time (sources) get it, and
       the runtime's values cache then holds dy/dt too, so output derivatives cost no
       second evaluation.  Returns 0 on success. */
    int (*eval_dydt)(const double *p, double t, const double *x, const double *u,
                     double *xdot, double *y, double *w, double *dy);

    /* FMI 3 array variables (Modelica arrays, flattened to consecutive scalars of vars[]):
       array_size[vr] = number of elements of the array variable whose first element is vr,
       1 for a scalar, 0 for a further element (no value reference of its own in FMI 3).
       NULL (FMI 2, and models without arrays): every variable is a scalar. */
    const int *array_size;

    /* A base-motion table (MountFMI.FMUs.BaseTable), NULL/0/NULL for every other model:
       the runtime reads resources/<table_file> (rows "time, displacement") at
       instantiation and, before every evaluation at (p, t), writes the natural cubic
       spline's s, s', s'' at tau = arg[0] (table_arg(p, t, arg); arg[1] = dtau/dt) into
       the hidden inputs u[table_u .. table_u + 2] (no variables of the FMU) and their
       time derivatives into the first input derivatives (mf_table.c). */
    const char *table_file;
    int table_u;
    int (*table_arg)(const double *p, double t, double *arg);
} mf_model;

extern const mf_model MF_MODEL;

#ifdef __cplusplus
}
#endif

#endif /* MOUNTFMI_MODEL_H */
