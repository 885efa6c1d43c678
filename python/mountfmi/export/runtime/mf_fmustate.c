/*
 * mf_fmustate.c -- Get/Set/Free/Serialize FMU states, version-neutral.
 *
 * A snapshot is a copy of mf_dyn (time, state-machine state, experiment setup,
 * integrator step, counters) and of data[] (x, u, input derivatives, p, state starts).  Caches are not
 * part of it: they are recomputed after a restore.  Restoring also restores the
 * state-machine state, so a snapshot taken before initialization can be used to
 * initialize again, and one taken before an error undoes the error.
 *
 * Serialized form (native byte order; only meant for the same FMU on the same
 * platform), fixed size for a given model:
 *   u32 magic "MFS1" | u32 format version | u64 FNV-1a hash of the GUID |
 *   i32 interface, nx, nu, np | u64 total size |
 *   i32 state, x_from_start, tolerance_defined, stop_time_defined |
 *   f64 time, start_time, stop_time, rtol, h_next, last_successful_time |
 *   u64 n_accepted, n_rejected, n_evals | f64 data[MF_DATA_LEN] | u64 FNV-1a of all before
 * Fields are written one by one (not the struct) so that no padding bytes leak.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "mf_runtime.h"

#define MF_SNAPSHOT_MAGIC 0x4d465353u   /* "MFSS", in memory */
#define MF_SERIAL_MAGIC 0x3153464du     /* "MFS1", in the blob */
#define MF_SERIAL_VERSION 1u
#define HEADER_BYTES (4 + 4 + 8 + 4 * 4 + 8)
#define DYN_BYTES (4 * 4 + 6 * 8 + 3 * 8)

struct mf_snapshot {
    unsigned magic;
    const mf_instance *owner;   /* allocated with the owner's allocator: never mix */
    mf_snapshot *next;          /* the owner's live snapshots: FreeInstance frees them */
    mf_dyn dyn;
    double data[];
};

static uint64_t fnv1a(const unsigned char *p, size_t n) {
    uint64_t h = 1469598103934665603ull;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

static uint64_t guid_hash(const mf_model *m) {
    return fnv1a((const unsigned char *)m->guid, strlen(m->guid));
}

size_t mf_serialized_size(const mf_instance *inst) {
    return HEADER_BYTES + DYN_BYTES + MF_DATA_LEN(inst->model) * sizeof(double) + 8;
}

/* A state is valid if it is one of this instance's live snapshots; the pointer is only
   compared, never dereferenced before it is found, so a freed or foreign one is refused
   without touching its memory. */
static mf_snapshot *valid_snapshot(mf_instance *inst, const char *fn, const void *state) {
    mf_snapshot *s;
    if (!state) {
        mf_error(inst, "%s: FMUstate is NULL", fn);
        return NULL;
    }
    for (s = inst->snapshots; s; s = s->next)
        if ((const void *)s == state && s->magic == MF_SNAPSHOT_MAGIC && s->owner == inst)
            return s;
    mf_error(inst, "%s: FMUstate was not created by this instance or was already freed", fn);
    return NULL;
}

static mf_snapshot *snapshot_alloc(mf_instance *inst, const char *fn) {
    mf_snapshot *s = (mf_snapshot *)inst->alloc(
        1, sizeof(mf_snapshot) + MF_DATA_LEN(inst->model) * sizeof(double));
    if (!s) {
        mf_error(inst, "%s: out of memory", fn);
        return NULL;
    }
    s->magic = MF_SNAPSHOT_MAGIC;
    s->owner = inst;
    s->next = inst->snapshots;
    inst->snapshots = s;
    return s;
}

static void snapshot_release(mf_instance *inst, mf_snapshot *s) {
    mf_snapshot **p;
    for (p = &inst->snapshots; *p; p = &(*p)->next)
        if (*p == s) {
            *p = s->next;
            break;
        }
    s->magic = 0;
    inst->dealloc(s);
}

void mf_snapshot_free_all(mf_instance *inst) {
    while (inst->snapshots) snapshot_release(inst, inst->snapshots);
}

mf_status mf_snapshot_get(mf_instance *inst, const char *fn, void **state) {
    mf_snapshot *s;
    if (!state) return mf_error(inst, "%s: FMUstate pointer is NULL", fn);
    /* The standard lets the importer pass a previous state back for reuse. */
    s = *state ? valid_snapshot(inst, fn, *state) : snapshot_alloc(inst, fn);
    if (!s) return MF_ERROR;
    s->dyn = inst->dyn;
    memcpy(s->data, inst->data, MF_DATA_LEN(inst->model) * sizeof(double));
    *state = s;
    return MF_OK;
}

mf_status mf_snapshot_set(mf_instance *inst, const char *fn, const void *state) {
    const mf_snapshot *s = valid_snapshot(inst, fn, state);
    if (!s) return MF_ERROR;
    inst->dyn = s->dyn;
    memcpy(inst->data, s->data, MF_DATA_LEN(inst->model) * sizeof(double));
    mf_invalidate(inst);
    return MF_OK;
}

mf_status mf_snapshot_free(mf_instance *inst, const char *fn, void **state) {
    mf_snapshot *s;
    if (!state || !*state) return MF_OK;   /* the standard: a NULL state is ignored */
    s = valid_snapshot(inst, fn, *state);
    if (!s) return MF_ERROR;
    snapshot_release(inst, s);
    *state = NULL;
    return MF_OK;
}

mf_status mf_snapshot_size(mf_instance *inst, const char *fn, const void *state, size_t *size) {
    if (!valid_snapshot(inst, fn, state)) return MF_ERROR;
    if (!size) return mf_error(inst, "%s: size pointer is NULL", fn);
    *size = mf_serialized_size(inst);
    return MF_OK;
}

/* ---- byte cursor ---------------------------------------------------------------------- */
typedef struct {
    unsigned char *w;
    const unsigned char *r;
} cursor;

static void put(cursor *c, const void *v, size_t n) { memcpy(c->w, v, n); c->w += n; }
static void put_u32(cursor *c, uint32_t v) { put(c, &v, 4); }
static void put_i32(cursor *c, int v) { int32_t t = (int32_t)v; put(c, &t, 4); }
static void put_u64(cursor *c, uint64_t v) { put(c, &v, 8); }
static void put_f64(cursor *c, double v) { put(c, &v, 8); }
static void get(cursor *c, void *v, size_t n) { memcpy(v, c->r, n); c->r += n; }
static uint32_t get_u32(cursor *c) { uint32_t v; get(c, &v, 4); return v; }
static int get_i32(cursor *c) { int32_t v; get(c, &v, 4); return (int)v; }
static uint64_t get_u64(cursor *c) { uint64_t v; get(c, &v, 8); return v; }
static double get_f64(cursor *c) { double v; get(c, &v, 8); return v; }

mf_status mf_snapshot_serialize(mf_instance *inst, const char *fn, const void *state, char *buf,
                                size_t size) {
    const mf_model *m = inst->model;
    const mf_snapshot *s = valid_snapshot(inst, fn, state);
    size_t need = mf_serialized_size(inst), i;
    cursor c;
    if (!s) return MF_ERROR;
    if (!buf) return mf_error(inst, "%s: serializedState is NULL", fn);
    if (size < need)
        return mf_error(inst, "%s: buffer of %zu bytes is too small, %zu needed", fn, size, need);
    c.w = (unsigned char *)buf;
    put_u32(&c, MF_SERIAL_MAGIC);
    put_u32(&c, MF_SERIAL_VERSION);
    put_u64(&c, guid_hash(m));
    put_i32(&c, (int)inst->interface_type);
    put_i32(&c, m->nx);
    put_i32(&c, m->nu);
    put_i32(&c, m->np);
    put_u64(&c, (uint64_t)need);
    put_i32(&c, s->dyn.state);
    put_i32(&c, s->dyn.x_from_start);
    put_i32(&c, s->dyn.tolerance_defined);
    put_i32(&c, s->dyn.stop_time_defined);
    put_f64(&c, s->dyn.time);
    put_f64(&c, s->dyn.start_time);
    put_f64(&c, s->dyn.stop_time);
    put_f64(&c, s->dyn.rtol);
    put_f64(&c, s->dyn.h_next);
    put_f64(&c, s->dyn.last_successful_time);
    put_u64(&c, s->dyn.n_accepted);
    put_u64(&c, s->dyn.n_rejected);
    put_u64(&c, s->dyn.n_evals);
    for (i = 0; i < MF_DATA_LEN(m); i++) put_f64(&c, s->data[i]);
    put_u64(&c, fnv1a((const unsigned char *)buf, need - 8));
    return MF_OK;
}

static int state_ok(mf_interface type, int st) {
    const int common = MF_ST_INSTANTIATED | MF_ST_INIT | MF_ST_TERMINATED | MF_ST_ERROR;
    const int me = common | MF_ST_EVENT | MF_ST_CONTINUOUS;
    const int cs = common | MF_ST_STEP_COMPLETE | MF_ST_STEP_FAILED | MF_ST_STEP_CANCELED;
    int allowed = type == MF_MODEL_EXCHANGE ? me : cs;
    return st > 0 && (st & (st - 1)) == 0 && (st & allowed) != 0;   /* exactly one bit */
}

mf_status mf_snapshot_deserialize(mf_instance *inst, const char *fn, const char *buf, size_t size,
                                  void **state) {
    const mf_model *m = inst->model;
    size_t need = mf_serialized_size(inst), i;
    mf_dyn d;
    mf_snapshot *s;
    cursor c;
    uint64_t sum;
    if (!state) return mf_error(inst, "%s: FMUstate pointer is NULL", fn);
    if (!buf) return mf_error(inst, "%s: serializedState is NULL", fn);
    if (size != need)
        return mf_error(inst, "%s: serialized state has %zu bytes, this FMU's states have %zu", fn,
                        size, need);
    c.r = (const unsigned char *)buf;
    if (get_u32(&c) != MF_SERIAL_MAGIC || get_u32(&c) != MF_SERIAL_VERSION)
        return mf_error(inst, "%s: not a serialized MountFMI state (bad magic or version)", fn);
    if (get_u64(&c) != guid_hash(m))
        return mf_error(inst, "%s: serialized state belongs to a different FMU (GUID mismatch)", fn);
    if (get_i32(&c) != (int)inst->interface_type)
        return mf_error(inst, "%s: serialized state is from a %s instance", fn,
                        inst->interface_type == MF_MODEL_EXCHANGE ? "Co-Simulation" : "Model Exchange");
    if (get_i32(&c) != m->nx || get_i32(&c) != m->nu || get_i32(&c) != m->np ||
        get_u64(&c) != (uint64_t)need)
        return mf_error(inst, "%s: serialized state has different sizes (nx, nu, np)", fn);
    memcpy(&sum, buf + need - 8, 8);
    if (sum != fnv1a((const unsigned char *)buf, need - 8))
        return mf_error(inst, "%s: serialized state is corrupted (checksum mismatch)", fn);

    memset(&d, 0, sizeof d);
    d.state = get_i32(&c);
    d.x_from_start = get_i32(&c);
    d.tolerance_defined = get_i32(&c);
    d.stop_time_defined = get_i32(&c);
    d.time = get_f64(&c);
    d.start_time = get_f64(&c);
    d.stop_time = get_f64(&c);
    d.rtol = get_f64(&c);
    d.h_next = get_f64(&c);
    d.last_successful_time = get_f64(&c);
    d.n_accepted = get_u64(&c);
    d.n_rejected = get_u64(&c);
    d.n_evals = get_u64(&c);
    /* The checksum only guards against accidents; still refuse values the runtime would
       never have produced, rather than simulate with them. */
    if (!state_ok(inst->interface_type, d.state) || (d.x_from_start & ~1) ||
        (d.tolerance_defined & ~1) || (d.stop_time_defined & ~1) || !isfinite(d.time) ||
        !isfinite(d.start_time) || !isfinite(d.stop_time) || !(isfinite(d.rtol) && d.rtol > 0) ||
        !(isfinite(d.h_next) && d.h_next >= 0) || !isfinite(d.last_successful_time))
        return mf_error(inst, "%s: serialized state contains invalid values", fn);

    /* Validate data[] in the blob before touching an existing snapshot being reused. */
    {
        const unsigned char *data = c.r;
        const size_t pofs = (size_t)m->nx + 4u * (size_t)m->nu;
        double v;
        for (i = 0; i < MF_DATA_LEN(m); i++) {
            memcpy(&v, data + 8 * i, 8);
            if (!isfinite(v))
                return mf_error(inst, "%s: serialized state contains non-finite values", fn);
        }
        for (i = 0; i < (size_t)m->nx; i++) {   /* xs_set flags */
            memcpy(&v, data + 8 * (pofs + (size_t)m->np + (size_t)m->nx + i), 8);
            if (v != 0.0 && v != 1.0)
                return mf_error(inst, "%s: serialized state contains invalid values", fn);
        }
        for (i = 0; i < (size_t)m->nvars; i++) {
            const mf_variable *var = &m->vars[i];
            if (var->kind != MF_PARAMETER) continue;
            memcpy(&v, data + 8 * (pofs + (size_t)var->index), 8);
            if (v < var->min || v > var->max)
                return mf_error(inst, "%s: serialized state has %s = %g outside [%g, %g]", fn,
                                var->name, v, var->min, var->max);
        }
    }
    s = *state ? valid_snapshot(inst, fn, *state) : snapshot_alloc(inst, fn);
    if (!s) return MF_ERROR;
    for (i = 0; i < MF_DATA_LEN(m); i++) s->data[i] = get_f64(&c);
    s->dyn = d;
    *state = s;
    return MF_OK;
}
