/*
 * mf_instance.c -- creation, reset and destruction of instances, version-neutral.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mf_runtime.h"

/* Validates the generated model once per instantiation: a broken MF_MODEL must be
   reported to the importer, not turned into out-of-bounds accesses later. */
static int model_invalid(const mf_instance *tmp, const char *fn, const mf_model *m) {
    int i;
    if (m->nx < 0 || m->nu < 0 || m->ny < 0 || m->np < 0 || m->nw < 0 || m->nvars < 0 ||
        (m->nvars > 0 && !m->vars) || !m->eval || !m->start || m->ncheck < 0 ||
        (m->ncheck > 0 && !m->check) || !m->guid ||
        (m->table_file && (!m->table_arg || m->table_u < 0 || m->table_u + 3 > m->nu))) {
        mf_log(tmp, MF_ERROR, MF_LOG_ERROR, "%s: MF_MODEL is inconsistent (sizes or functions)", fn);
        return 1;
    }
    for (i = 0; i < m->nvars; i++) {
        const mf_variable *v = &m->vars[i];
        int n = -1;
        switch (v->kind) {
        case MF_PARAMETER: n = m->np; break;
        case MF_INPUT: n = m->nu; break;
        case MF_OUTPUT: n = m->ny; break;
        case MF_STATE: n = m->nx; break;
        case MF_DERIVATIVE: n = m->nx; break;
        case MF_LOCAL: n = m->nw; break;
        case MF_TIME: n = 1; break;
        }
        if (!v->name || n < 0 || (v->kind != MF_TIME && (v->index < 0 || v->index >= n))) {
            mf_log(tmp, MF_ERROR, MF_LOG_ERROR, "%s: MF_MODEL.vars[%d] has an invalid kind or index", fn, i);
            return 1;
        }
        if ((v->kind == MF_PARAMETER || v->kind == MF_INPUT) &&
            (!isfinite(v->start) || v->start < v->min || v->start > v->max)) {
            mf_log(tmp, MF_ERROR, MF_LOG_ERROR,
                   "%s: start value %g of %s is not finite or outside [%g, %g]", fn,
                   v->start, v->name, v->min, v->max);
            return 1;
        }
    }
    return 0;
}

static size_t jac_len(const mf_model *m) {
    return (size_t)(m->nx + m->ny) * (size_t)(m->nx + m->nu);
}

static size_t work_len(const mf_model *m) {
    return mf_integrator_work_len(m) + (size_t)m->np + (size_t)m->ncheck + 2u * (size_t)m->ny;
}

double *mf_work_integrator(mf_instance *inst) { return inst->work; }
double *mf_work_pbackup(mf_instance *inst) {
    return inst->work + mf_integrator_work_len(inst->model);
}
double *mf_work_check(mf_instance *inst) { return mf_work_pbackup(inst) + inst->model->np; }
double *mf_work_fd(mf_instance *inst) { return mf_work_check(inst) + inst->model->ncheck; }

int mf_instance_ok(const void *c) {
    return c != NULL && ((const mf_instance *)c)->magic == MF_INSTANCE_MAGIC;
}

mf_instance *mf_instance_new(const char *fn, const char *instance_name, mf_interface type,
                             const char *guid, mf_emit_fn emit, mf_generic_fn logger,
                             void *logger_env, mf_calloc_fn alloc, mf_free_fn dealloc,
                             int logging_on) {
    const mf_model *m = &MF_MODEL;
    mf_instance tmp, *inst;
    size_t nname, ndata;

    /* A stack instance that only knows how to log, for errors before allocation. */
    memset(&tmp, 0, sizeof tmp);
    tmp.emit = emit;
    tmp.logger = logger;
    tmp.logger_env = logger_env;
    tmp.name = (char *)(instance_name ? instance_name : "?");
    tmp.model = m;

    /* The importer's allocator is used when given.  Both NULL is accepted (the exporter
       declares canNotUseMemoryManagementFunctions, so importers may omit them); only
       one of them means the importer is confused about who frees what. */
    if (!alloc && !dealloc) {
        alloc = calloc;
        dealloc = free;
    } else if (!alloc || !dealloc) {
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR,
               "%s: allocateMemory and freeMemory must both be given or both be NULL", fn);
        return NULL;
    }
    if (!instance_name || !instance_name[0]) {
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR, "%s: instanceName must be a non-empty string", fn);
        return NULL;
    }
    if (type != MF_MODEL_EXCHANGE && type != MF_CO_SIMULATION) {
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR, "%s: unknown interface type %d", fn, (int)type);
        return NULL;
    }
    if (!guid || !m->guid || strcmp(guid, m->guid) != 0) {
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR,
               "%s: GUID mismatch: the FMU has \"%s\" but the importer passed \"%s\"", fn,
               m->guid ? m->guid : "", guid ? guid : "(null)");
        return NULL;
    }
    if (model_invalid(&tmp, fn, m)) return NULL;

    inst = (mf_instance *)alloc(1, sizeof(mf_instance));
    if (!inst) {
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR, "%s: out of memory", fn);
        return NULL;
    }
    nname = strlen(instance_name) + 1;
    ndata = MF_DATA_LEN(m) + (size_t)m->nx + 2 * (size_t)m->ny + (size_t)m->nw + jac_len(m) + work_len(m);
    inst->name = (char *)alloc(nname, 1);
    inst->data = (double *)alloc(ndata > 0 ? ndata : 1, sizeof(double));
    if (!inst->name || !inst->data) {
        if (inst->name) dealloc(inst->name);
        if (inst->data) dealloc(inst->data);
        dealloc(inst);
        mf_log(&tmp, MF_ERROR, MF_LOG_ERROR, "%s: out of memory", fn);
        return NULL;
    }
    memcpy(inst->name, instance_name, nname);
    inst->magic = MF_INSTANCE_MAGIC;
    inst->snapshots = NULL;
    inst->table = NULL;
    inst->ntable = 0;
    inst->model = m;
    inst->interface_type = type;
    inst->emit = emit;
    inst->logger = logger;
    inst->logger_env = logger_env;
    inst->alloc = alloc;
    inst->dealloc = dealloc;
    inst->logging_on = logging_on ? 1 : 0;
    inst->log_categories = logging_on ? MF_LOG_ALL : 0;

    inst->x = inst->data;
    inst->u = inst->x + m->nx;
    inst->du = inst->u + m->nu;
    inst->p = inst->du + 3 * m->nu;
    inst->xs = inst->p + m->np;
    inst->xs_set = inst->xs + m->nx;
    inst->xdot = inst->xs_set + m->nx;
    inst->y = inst->xdot + m->nx;
    inst->w = inst->y + m->ny;
    inst->dy = inst->w + m->nw;
    inst->J = inst->dy + m->ny;
    inst->work = inst->J + jac_len(m);
    inst->work_len = work_len(m);

    mf_instance_reset(inst);
    return inst;
}

void mf_instance_reset(mf_instance *inst) {
    const mf_model *m = inst->model;
    int i;
    memset(&inst->dyn, 0, sizeof inst->dyn);
    memset(inst->data, 0, MF_DATA_LEN(m) * sizeof(double));
    for (i = 0; i < m->nvars; i++) {
        const mf_variable *v = &m->vars[i];
        if (v->kind == MF_PARAMETER) inst->p[v->index] = v->start;
        else if (v->kind == MF_INPUT) inst->u[v->index] = v->start;
    }
    inst->dyn.state = MF_ST_INSTANTIATED;
    inst->dyn.x_from_start = 1;
    inst->dyn.time = m->default_start_time;
    inst->dyn.start_time = m->default_start_time;
    inst->dyn.stop_time = m->default_stop_time;
    inst->dyn.rtol = m->default_tolerance > 0 ? m->default_tolerance : MF_FALLBACK_TOLERANCE;
    inst->dyn.last_successful_time = inst->dyn.time;
    mf_invalidate(inst);
}

void mf_instance_free(mf_instance *inst) {
    mf_free_fn dealloc;
    if (!mf_instance_ok(inst)) return;
    dealloc = inst->dealloc;
    mf_snapshot_free_all(inst);   /* the standard: FreeInstance frees everything */
    inst->magic = 0;   /* best effort against a stale pointer; no substitute for the
                          importer not using an instance after FreeInstance */
    if (inst->table) dealloc(inst->table);
    dealloc(inst->data);
    dealloc(inst->name);
    dealloc(inst);
}

int mf_stats(void *instance, double *out3) {
    mf_instance *inst = (mf_instance *)instance;
    if (!mf_instance_ok(inst) || !out3) return -1;
    out3[0] = (double)inst->dyn.n_accepted;
    out3[1] = (double)inst->dyn.n_rejected;
    out3[2] = (double)inst->dyn.n_evals;
    return 0;
}
