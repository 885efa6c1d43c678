/*
 * mf_vars.c -- variable access, value checks and model evaluation, version-neutral.
 *
 * Value reference == position in MF_MODEL.vars[]; all variables are Real.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "mf_math.h"
#include "mf_runtime.h"

const char *mf_kind_name(mf_kind kind) {
    switch (kind) {
    case MF_PARAMETER: return "parameter";
    case MF_INPUT: return "input";
    case MF_OUTPUT: return "output";
    case MF_STATE: return "state";
    case MF_DERIVATIVE: return "state derivative";
    case MF_LOCAL: return "local variable";
    case MF_TIME: return "independent variable";
    }
    return "variable";
}

const mf_variable *mf_var(mf_instance *inst, const char *fn, unsigned vr) {
    if (vr >= (unsigned)inst->model->nvars) {
        mf_error(inst, "%s: invalid value reference %u (valid: 0..%d)", fn, vr,
                 inst->model->nvars - 1);
        return NULL;
    }
    return &inst->model->vars[vr];
}

const char *mf_name_of(const mf_instance *inst, mf_kind kind, int index) {
    int i;
    for (i = 0; i < inst->model->nvars; i++)
        if (inst->model->vars[i].kind == kind && inst->model->vars[i].index == index)
            return inst->model->vars[i].name;
    return "(unnamed)";
}

/* No NaN or infinity in a[0..n): no element with all exponent bits set.  Integer
   operations without a branch per element (an exponent of 0x7ff carries into the sign
   bit), which the compiler vectorizes: the check runs after every evaluation, on every
   output and local (a line-spectrum source has a hundred). */
static int all_finite(const double *a, int n) {
    uint64_t bad = 0, u;
    int i;
    for (i = 0; i < n; i++) {
        memcpy(&u, &a[i], sizeof u);
        bad |= (u & 0x7ff0000000000000u) + 0x0010000000000000u;
    }
    return (bad >> 63) == 0;
}

void mf_invalidate(mf_instance *inst) {
    inst->values_valid = 0;
    inst->jac_valid = 0;
}

mf_status mf_run_check(mf_instance *inst, const char *fn) {
    const mf_model *m = inst->model;
    double *g = mf_work_check(inst);
    const char *first = NULL;
    int i, nbad = 0;
    if (m->ncheck == 0) return MF_OK;
    if (m->check(inst->p, g) != 0)
        return mf_error(inst, "%s: evaluation of the parameter checks failed", fn);
    for (i = 0; i < m->ncheck; i++) {
        if (!(g[i] > 0)) {   /* also catches NaN */
            const char *msg = m->check_messages && m->check_messages[i]
                                  ? m->check_messages[i] : "parameter condition violated";
            /* every violation gets its own line; the final error repeats the first so
               that importers showing only the last message still say what is wrong */
            mf_log(inst, MF_ERROR, MF_LOG_ERROR, "%s: %s", fn, msg);
            if (!first) first = msg;
            nbad++;
        }
    }
    if (nbad == 1) return mf_error(inst, "%s: parameter condition failed: %s", fn, first);
    if (nbad > 1)
        return mf_error(inst, "%s: %d parameter conditions failed, first: %s", fn, nbad, first);
    return MF_OK;
}

/* After a failed evaluation, the most useful explanation is usually a violated
   parameter condition (e.g. a division by m = 0): report those first. */
static mf_status eval_failed(mf_instance *inst, const char *fn, const char *what, double t) {
    mf_run_check(inst, fn);
    return mf_error(inst, "%s: model evaluation failed at t=%.17g (%s)", fn, t, what);
}

static mf_status ensure_x(mf_instance *inst, const char *fn) {
    const mf_model *m = inst->model;
    int i;
    if (!inst->dyn.x_from_start) return MF_OK;
    if (m->start(inst->p, inst->x) != 0 || !all_finite(inst->x, m->nx))
        return eval_failed(inst, fn, "initial states from the parameters", inst->dyn.time);
    for (i = 0; i < m->nx; i++)
        if (inst->xs_set[i] != 0.0) inst->x[i] = inst->xs[i];
    return MF_OK;
}

/* the check of every evaluation's results: xdot, the outputs and the locals finite */
static int values_finite(const mf_instance *inst) {
    const mf_model *m = inst->model;
    return all_finite(inst->xdot, m->nx) && all_finite(inst->y, m->ny) && all_finite(inst->w, m->nw);
}

mf_status mf_update_values(mf_instance *inst, const char *fn) {
    const mf_model *m = inst->model;
    if (inst->values_valid) return MF_OK;
    if (ensure_x(inst, fn) != MF_OK) return MF_ERROR;
    if (mf_table_fill(inst, inst->dyn.time, inst->u, inst->du) != 0)
        return eval_failed(inst, fn, "table argument", inst->dyn.time);
    if ((m->eval_dydt ? m->eval_dydt(inst->p, inst->dyn.time, inst->x, inst->u, inst->xdot,
                                     inst->y, inst->w, inst->dy)
                      : m->eval(inst->p, inst->dyn.time, inst->x, inst->u, inst->xdot, inst->y,
                                inst->w)) != 0)
        return eval_failed(inst, fn, "eval() returned an error", inst->dyn.time);
    if (!values_finite(inst))
        return eval_failed(inst, fn, "non-finite result", inst->dyn.time);
    inst->values_valid = 1;
    return MF_OK;
}

/* The values at the current (t, x, u) taken from an evaluation made there already (the
   last stage of a doStep, mf_integrator.c: xdot in inst->xdot, y and w in place), with
   the checks mf_update_values makes; a non-finite result is evaluated again there, which
   reports it. */
mf_status mf_adopt_values(mf_instance *inst, const char *fn) {
    if (!values_finite(inst))
        return mf_update_values(inst, fn);
    inst->values_valid = 1;
    return MF_OK;
}

mf_status mf_update_jacobian(mf_instance *inst, const char *fn) {
    const mf_model *m = inst->model;
    int n = (m->nx + m->ny) * (m->nx + m->nu);
    if (inst->jac_valid) return MF_OK;
    if (!m->jac) return mf_error(inst, "%s: the model provides no Jacobian", fn);
    if (mf_update_values(inst, fn) != MF_OK) return MF_ERROR;
    if (m->jac(inst->p, inst->dyn.time, inst->x, inst->u, inst->J) != 0)
        return eval_failed(inst, fn, "jac() returned an error", inst->dyn.time);
    if (!all_finite(inst->J, n)) return eval_failed(inst, fn, "non-finite Jacobian", inst->dyn.time);
    inst->jac_valid = 1;
    return MF_OK;
}

static int needs_values(mf_kind k) {
    return k == MF_OUTPUT || k == MF_STATE || k == MF_DERIVATIVE || k == MF_LOCAL;
}

mf_status mf_get_real(mf_instance *inst, const char *fn, const unsigned vr[], size_t nvr,
                      double value[]) {
    size_t i;
    int need = 0;
    if (nvr == 0) return MF_OK;
    if (!vr || !value) return mf_error(inst, "%s: vr[] or value[] is NULL with nvr = %zu", fn, nvr);
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = mf_var(inst, fn, vr[i]);
        if (!v) return MF_ERROR;
        need |= needs_values(v->kind);
    }
    if (need && mf_update_values(inst, fn) != MF_OK) return MF_ERROR;
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = &inst->model->vars[vr[i]];
        switch (v->kind) {
        case MF_PARAMETER: value[i] = inst->p[v->index]; break;
        case MF_INPUT: value[i] = inst->u[v->index]; break;
        case MF_OUTPUT: value[i] = inst->y[v->index]; break;
        case MF_STATE: value[i] = inst->x[v->index]; break;
        case MF_DERIVATIVE: value[i] = inst->xdot[v->index]; break;
        case MF_LOCAL: value[i] = inst->w[v->index]; break;
        case MF_TIME: value[i] = inst->dyn.time; break;
        }
    }
    return MF_OK;
}

/* The causality/variability rules of the FMI 2.0 state tables (identical in FMI 3 for
   these kinds).  Returns NULL if setting v is allowed now, else the reason. */
static const char *set_refused(const mf_instance *inst, const mf_variable *v) {
    int s = inst->dyn.state;
    switch (v->kind) {
    case MF_PARAMETER:
        if (s & (MF_ST_INSTANTIATED | MF_ST_INIT)) return NULL;
        if (v->tunable && (s & (MF_ST_STEP_COMPLETE | MF_ST_EVENT))) return NULL;
        /* ME: a tunable parameter change is an external event, so only in Event Mode. */
        return v->tunable ? "tunable parameters can only be set in Instantiated, "
                            "InitializationMode, StepComplete or EventMode"
                          : "fixed parameters can only be set before initialization ends";
    case MF_INPUT:
        return NULL;   /* the glue's state mask already restricts SetReal itself */
    case MF_STATE:
        /* A state with a fixed start is declared initial="exact", which FMI 2 makes
           settable until initialization ends; it then overrides start(p). */
        if (s & (MF_ST_INSTANTIATED | MF_ST_INIT)) return NULL;
        return inst->interface_type == MF_MODEL_EXCHANGE
                   ? "after initialization states are set with SetContinuousStates, not SetReal"
                   : "after initialization states are computed by the FMU and cannot be set";
    case MF_OUTPUT: return "outputs are computed by the FMU and cannot be set";
    case MF_DERIVATIVE: return "state derivatives are computed by the FMU and cannot be set";
    case MF_LOCAL: return "local variables are computed by the FMU and cannot be set";
    case MF_TIME: return "time cannot be set with SetReal";
    }
    return "unknown variable kind";
}

mf_status mf_set_real(mf_instance *inst, const char *fn, const unsigned vr[], size_t nvr,
                      const double value[]) {
    const mf_model *m = inst->model;
    double *pbackup = mf_work_pbackup(inst);
    mf_status status = MF_OK;
    int param_changed = 0;
    size_t i;
    if (nvr == 0) return MF_OK;
    if (!vr || !value) return mf_error(inst, "%s: vr[] or value[] is NULL with nvr = %zu", fn, nvr);

    /* Validate everything first so that a rejected call changes nothing. */
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = mf_var(inst, fn, vr[i]);
        const char *why;
        if (!v) return MF_ERROR;
        why = set_refused(inst, v);
        if (why)
            return mf_error(inst, "%s: cannot set %s \"%s\" (vr %u) in state %s: %s", fn,
                            mf_kind_name(v->kind), v->name, vr[i],
                            mf_state_name(inst->dyn.state), why);
        if (!isfinite(value[i]))
            return mf_error(inst, "%s: value %g for \"%s\" (vr %u) is not finite", fn,
                            value[i], v->name, vr[i]);
        if (value[i] < v->min || value[i] > v->max) {
            if (v->kind != MF_INPUT)
                return mf_error(inst, "%s: %s = %.17g is outside its bounds [%g, %g]", fn,
                                v->name, value[i], v->min, v->max);
            /* Inputs: the importer violates the declared range, but rejecting a slightly
               off coupling value would kill a co-simulation; accept and warn. */
            mf_log(inst, MF_WARNING, MF_LOG_WARNING,
                   "%s: input %s = %.17g is outside its bounds [%g, %g]", fn, v->name,
                   value[i], v->min, v->max);
            status = MF_WARNING;
        }
    }

    memcpy(pbackup, inst->p, (size_t)m->np * sizeof(double));
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = &m->vars[vr[i]];
        if (v->kind == MF_PARAMETER) {
            if (inst->p[v->index] != value[i]) param_changed = 1;
            inst->p[v->index] = value[i];
        } else if (v->kind == MF_STATE) {   /* only before ExitInitialization, see above */
            inst->xs[v->index] = value[i];
            inst->xs_set[v->index] = 1.0;
        } else { /* MF_INPUT */
            int k;
            inst->u[v->index] = value[i];
            /* A new value without derivatives means zero-order hold from here on. */
            for (k = 0; k < 3; k++) inst->du[k * m->nu + v->index] = 0.0;
        }
    }
    mf_invalidate(inst);

    /* Before ExitInitializationMode the checks run there; afterwards every parameter
       change must be checked at once, since the simulation continues with it. */
    if (param_changed && !(inst->dyn.state & (MF_ST_INSTANTIATED | MF_ST_INIT))) {
        if (mf_run_check(inst, fn) != MF_OK) {
            memcpy(inst->p, pbackup, (size_t)m->np * sizeof(double));
            mf_invalidate(inst);
            return MF_ERROR;
        }
    }
    return status;
}

mf_status mf_not_real_type(mf_instance *inst, const char *fn, const char *type,
                           const unsigned vr[], size_t nvr, const void *value) {
    const mf_variable *v;
    if (nvr == 0) return MF_OK;
    if (!vr || !value) return mf_error(inst, "%s: vr[] or value[] is NULL with nvr = %zu", fn, nvr);
    v = mf_var(inst, fn, vr[0]);
    if (!v) return MF_ERROR;
    return mf_error(inst, "%s: \"%s\" (vr %u) is a Real variable, not %s (this FMU has only Real variables)",
                    fn, v->name, vr[0], type);
}

mf_status mf_directional_derivative(mf_instance *inst, const char *fn, const unsigned unknown[],
                                    size_t nunknown, const unsigned known[], size_t nknown,
                                    const double dknown[], double dunknown[]) {
    const mf_model *m = inst->model;
    int nrows = m->nx + m->ny;
    size_t i, j;
    if ((nunknown > 0 && (!unknown || !dunknown)) || (nknown > 0 && (!known || !dknown)))
        return mf_error(inst, "%s: NULL array with a non-zero length", fn);
    for (i = 0; i < nunknown; i++) {
        const mf_variable *v = mf_var(inst, fn, unknown[i]);
        if (!v) return MF_ERROR;
        if (v->kind != MF_OUTPUT && v->kind != MF_DERIVATIVE)
            return mf_error(inst, "%s: unknown \"%s\" (vr %u) is a %s; only outputs and state "
                            "derivatives are supported", fn, v->name, unknown[i], mf_kind_name(v->kind));
    }
    for (j = 0; j < nknown; j++) {
        const mf_variable *v = mf_var(inst, fn, known[j]);
        if (!v) return MF_ERROR;
        if (v->kind != MF_STATE && v->kind != MF_INPUT)
            return mf_error(inst, "%s: known \"%s\" (vr %u) is a %s; only states and inputs are "
                            "supported", fn, v->name, known[j], mf_kind_name(v->kind));
        if (!isfinite(dknown[j]))
            return mf_error(inst, "%s: seed for \"%s\" (vr %u) is not finite", fn, v->name, known[j]);
    }
    if (nunknown == 0) return MF_OK;
    if (mf_update_jacobian(inst, fn) != MF_OK) return MF_ERROR;
    for (i = 0; i < nunknown; i++) {
        const mf_variable *v = &m->vars[unknown[i]];
        int row = v->kind == MF_DERIVATIVE ? v->index : m->nx + v->index;
        double s = 0.0;
        for (j = 0; j < nknown; j++) {
            const mf_variable *k = &m->vars[known[j]];
            int col = k->kind == MF_STATE ? k->index : m->nx + k->index;
            s += inst->J[row + (size_t)col * (size_t)nrows] * dknown[j];
        }
        dunknown[i] = s;
    }
    return MF_OK;
}

mf_status mf_set_input_derivatives(mf_instance *inst, const char *fn, const unsigned vr[],
                                   size_t nvr, const int order[], const double value[]) {
    const mf_model *m = inst->model;
    size_t i;
    if (nvr == 0) return MF_OK;
    if (!vr || !order || !value)
        return mf_error(inst, "%s: vr[], order[] or value[] is NULL with nvr = %zu", fn, nvr);
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = mf_var(inst, fn, vr[i]);
        if (!v) return MF_ERROR;
        if (v->kind != MF_INPUT)
            return mf_error(inst, "%s: \"%s\" (vr %u) is a %s, not an input", fn, v->name, vr[i],
                            mf_kind_name(v->kind));
        if (order[i] < 1 || order[i] > 3)
            return mf_error(inst, "%s: derivative order %d of \"%s\" is not supported (1..3)", fn,
                            order[i], v->name);
        if (!isfinite(value[i]))
            return mf_error(inst, "%s: derivative of order %d for \"%s\" (vr %u) is not finite",
                            fn, order[i], v->name, vr[i]);
    }
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = &m->vars[vr[i]];
        inst->du[(order[i] - 1) * m->nu + v->index] = value[i];
    }
    /* Outputs are evaluated with the input values as set, so nothing is invalidated. */
    return MF_OK;
}

mf_status mf_get_output_derivatives(mf_instance *inst, const char *fn, const unsigned vr[],
                                    size_t nvr, const int order[], double value[]) {
    const mf_model *m = inst->model;
    int nrows = m->nx + m->ny;
    double *yp = mf_work_fd(inst), *ym = yp + m->ny;
    const double *explicit_dt = NULL;  /* dy/dt|explicit when the model gives it */
    double t = inst->dyn.time, dt = 0.0;
    size_t i;
    int j;
    if (nvr == 0) return MF_OK;
    if (!vr || !order || !value)
        return mf_error(inst, "%s: vr[], order[] or value[] is NULL with nvr = %zu", fn, nvr);
    for (i = 0; i < nvr; i++) {
        const mf_variable *v = mf_var(inst, fn, vr[i]);
        if (!v) return MF_ERROR;
        if (v->kind != MF_OUTPUT)
            return mf_error(inst, "%s: \"%s\" (vr %u) is a %s, not an output", fn, v->name, vr[i],
                            mf_kind_name(v->kind));
        if (order[i] != 1)
            return mf_error(inst, "%s: derivative order %d of \"%s\" is not supported "
                            "(maxOutputDerivativeOrder = 1)", fn, order[i], v->name);
    }
    if (mf_update_jacobian(inst, fn) != MF_OK) return MF_ERROR;  /* and the values */
    /* dy/dt = Jyx xdot + Jyu udot + dy/dt|explicit.  The Jacobian does not contain the
       explicit time dependence (sources inside the model): the model's dydt gives it
       exactly (0 for models without explicit time; sources compute it with the values);
       a model without dydt gets a central difference in t (yp - ym over 2 dt). */
    if (m->eval_dydt) {
        if (!all_finite(inst->dy, m->ny))
            return eval_failed(inst, fn, "output time derivative", t);
        explicit_dt = inst->dy;
    } else if (m->dydt) {
        if (m->dydt(inst->p, t, inst->x, inst->u, yp) != 0 || !all_finite(yp, m->ny))
            return eval_failed(inst, fn, "output time derivative", t);
        explicit_dt = yp;
    } else {
        dt = mf_cbrt(DBL_EPSILON) * (fabs(t) > 1.0 ? fabs(t) : 1.0);
        if (m->eval(inst->p, t + dt, inst->x, inst->u, NULL, yp, NULL) != 0 ||
            m->eval(inst->p, t - dt, inst->x, inst->u, NULL, ym, NULL) != 0 ||
            !all_finite(yp, m->ny) || !all_finite(ym, m->ny))
            return eval_failed(inst, fn, "output time derivative", t);
    }
    for (i = 0; i < nvr; i++) {
        int k = m->vars[vr[i]].index, row = m->nx + k;
        double s = explicit_dt ? explicit_dt[k] : (yp[k] - ym[k]) / (2.0 * dt);
        for (j = 0; j < m->nx; j++) s += inst->J[row + (size_t)j * (size_t)nrows] * inst->xdot[j];
        for (j = 0; j < m->nu; j++)
            s += inst->J[row + (size_t)(m->nx + j) * (size_t)nrows] * inst->du[j];
        value[i] = s;
    }
    return MF_OK;
}

int mf_time_close(double a, double b) {
    double scale = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    if (scale < 1.0) scale = 1.0;
    return fabs(a - b) <= MF_TIME_RTOL * scale;
}

mf_status mf_setup_experiment(mf_instance *inst, const char *fn, int tol_defined, double tol,
                              double start, int stop_defined, double stop) {
    const mf_model *m = inst->model;
    mf_status status = MF_OK;
    double rtol;
    if (tol_defined && !(isfinite(tol) && tol > 0))
        return mf_error(inst, "%s: tolerance %g must be positive and finite", fn, tol);
    if (!isfinite(start)) return mf_error(inst, "%s: startTime %g is not finite", fn, start);
    if (stop_defined && !(isfinite(stop) && stop >= start))
        return mf_error(inst, "%s: stopTime %g must be finite and >= startTime %g", fn, stop, start);
    rtol = tol_defined ? tol : (m->default_tolerance > 0 ? m->default_tolerance : MF_FALLBACK_TOLERANCE);
    if (rtol < MF_MIN_RTOL) {
        mf_log(inst, MF_WARNING, MF_LOG_WARNING,
               "%s: tolerance %g is below the round-off limit, using %g", fn, rtol, MF_MIN_RTOL);
        rtol = MF_MIN_RTOL;
        status = MF_WARNING;
    }
    inst->dyn.tolerance_defined = tol_defined ? 1 : 0;
    inst->dyn.rtol = rtol;
    inst->dyn.start_time = start;
    inst->dyn.time = start;
    inst->dyn.last_successful_time = start;
    inst->dyn.stop_time_defined = stop_defined ? 1 : 0;
    inst->dyn.stop_time = stop_defined ? stop : m->default_stop_time;
    mf_invalidate(inst);
    return status;
}

mf_status mf_exit_initialization(mf_instance *inst, const char *fn) {
    /* Parameter conditions first: their messages explain failures better than a
       division by zero inside eval(). */
    if (mf_run_check(inst, fn) != MF_OK) return MF_ERROR;
    mf_invalidate(inst);
    if (mf_update_values(inst, fn) != MF_OK) return MF_ERROR;
    inst->dyn.x_from_start = 0;   /* from now on x is integrated / set, not derived */
    inst->dyn.h_next = 0.0;
    inst->dyn.last_successful_time = inst->dyn.time;
    return MF_OK;
}

mf_status mf_set_time(mf_instance *inst, const char *fn, double t) {
    if (!isfinite(t)) return mf_error(inst, "%s: time %g is not finite", fn, t);
    inst->dyn.time = t;
    mf_invalidate(inst);
    return MF_OK;
}

static mf_status check_nx(mf_instance *inst, const char *fn, const void *a, size_t n) {
    if (n != (size_t)inst->model->nx)
        return mf_error(inst, "%s: nx = %zu but the model has %d states", fn, n, inst->model->nx);
    if (n > 0 && !a) return mf_error(inst, "%s: array is NULL with nx = %zu", fn, n);
    return MF_OK;
}

mf_status mf_set_states(mf_instance *inst, const char *fn, const double x[], size_t nx) {
    size_t i;
    if (check_nx(inst, fn, x, nx) != MF_OK) return MF_ERROR;
    for (i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return mf_error(inst, "%s: value %g for state \"%s\" is not finite", fn, x[i],
                            mf_name_of(inst, MF_STATE, (int)i));
    if (nx > 0) memcpy(inst->x, x, nx * sizeof(double));
    mf_invalidate(inst);
    return MF_OK;
}

mf_status mf_get_states(mf_instance *inst, const char *fn, double x[], size_t nx) {
    if (check_nx(inst, fn, x, nx) != MF_OK) return MF_ERROR;
    if (ensure_x(inst, fn) != MF_OK) return MF_ERROR;
    if (nx > 0) memcpy(x, inst->x, nx * sizeof(double));
    return MF_OK;
}

mf_status mf_get_derivatives(mf_instance *inst, const char *fn, double dx[], size_t nx) {
    if (check_nx(inst, fn, dx, nx) != MF_OK) return MF_ERROR;
    if (mf_update_values(inst, fn) != MF_OK) return MF_ERROR;
    if (nx > 0) memcpy(dx, inst->xdot, nx * sizeof(double));
    return MF_OK;
}
