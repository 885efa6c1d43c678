/* The master's fixed-step loop in C: a small interpreter of the operation list that
 * mountfmi.cosim.master compiles from its own Python stepping code (Master._macro).
 *
 * Why: a communication step of the stitched quarter car is ~14 FMI calls and a few
 * dozen float copies; through ctypes each call costs 1.5-3.5 us of Python, the FMUs'
 * own work ~2-4 us.  This loop runs the same operations, in the same order, with the
 * same floating-point expressions (compiled with -ffp-contract=off), so its results
 * are bitwise those of the Python loop; it knows nothing of FMI beyond the signatures
 * of six fmi2 functions.  Errors stop the loop and report the step and operation; the
 * Python side turns that into CosimError with the FMU's log message.
 *
 * Operation layout: MF_OP_WIDTH 64-bit words [code, tsel, p1 .. p6]; tsel says which
 * time a failing call is reported at (0: t_k, 1: t_k+1).
 */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define MF_OP_WIDTH 8

enum {
    OP_MEMMOVE = 0, OP_COPY = 1, OP_EXT = 2, OP_DIFF = 3, OP_LIN = 4, OP_POLY2 = 5,
    OP_POLY3 = 6, OP_DOSTEP = 7, OP_SET = 8, OP_SID = 9, OP_GET = 10, OP_GOD = 11,
    OP_INVH = 12, OP_REC = 13,
    /* FMI 3.0 entry points (different argument lists; FMI 3 has no input derivatives) */
    OP_DOSTEP3 = 14, OP_SET3 = 15, OP_GET3 = 16, OP_GOD3 = 17,
    /* step means for FMUs that hold their inputs over a step */
    OP_MEAN2 = 18, OP_EXTRAP2 = 19, OP_TMEAN = 20
};

typedef int (*do_step_t)(void *, double, double, int);
typedef int (*set_real_t)(void *, const unsigned int *, size_t, const double *);
typedef int (*get_real_t)(void *, const unsigned int *, size_t, double *);
typedef int (*set_rid_t)(void *, const unsigned int *, size_t, const int *, const double *);
typedef int (*get_rod_t)(void *, const unsigned int *, size_t, const int *, double *);
typedef int (*do_step3_t)(void *, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*set_f64_t)(void *, const unsigned int *, size_t, const double *, size_t);
typedef int (*get_f64_t)(void *, const unsigned int *, size_t, double *, size_t);
typedef int (*get_od3_t)(void *, const unsigned int *, size_t, const int *, double *, size_t);

#define P(i) ((void *)(uintptr_t)op[(i) + 1])
#define D(i) ((double *)(uintptr_t)op[(i) + 1])

/* Run the ops for one block; returns 0, or the failing status with *fail_op set. */
static int run_ops(const uint64_t *ops, long nops, double t, double t1, double h,
                   double *inv_h, const double *ev1, double *rec_row, long *fail_op)
{
    long i;
    int st = 0;
    for (i = 0; i < nops; i++) {
        const uint64_t *op = ops + i * MF_OP_WIDTH;
        switch ((int)op[0]) {
        case OP_MEMMOVE:
            memmove(P(1), P(2), (size_t)op[4]);
            break;
        case OP_COPY:
            *D(1) = *D(2);
            break;
        case OP_EXT:
            *D(1) = ev1[op[3]];
            break;
        case OP_DIFF:
            *D(1) = (*D(2) - *D(3)) * *inv_h;
            break;
        case OP_LIN:
            *D(1) = (*D(2) - *D(3)) / h;
            break;
        case OP_POLY2: {  /* quadratic through y0, d0 (at t) and y1 (at t + h) */
            double *r = D(1), y1 = *D(2), y0 = *D(3), d0 = *D(4);
            double big = y1 - y0 - d0 * h;
            r[0] = d0;
            r[1] = 2.0 * big / (h * h);
            break;
        }
        case OP_POLY3: {  /* cubic Hermite through y0, d0, y1, d1 */
            double *r = D(1), y1 = *D(2), y0 = *D(3), d0 = *D(4), d1 = *D(5);
            double big = y1 - y0 - d0 * h;
            double small = d1 - d0;
            double b = (6.0 * small * h - 12.0 * big) / (h * h * h);
            r[0] = d0;
            r[1] = small / h - 0.5 * b * h;
            r[2] = b;
            break;
        }
        case OP_DOSTEP:
            st = ((do_step_t)P(1))(P(2), t, h, (int)op[4]);
            break;
        case OP_SET:
            st = ((set_real_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                    (const double *)P(5));
            break;
        case OP_SID:
            st = ((set_rid_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                   (const int *)P(5), (const double *)P(6));
            break;
        case OP_GET:
            st = ((get_real_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                    (double *)P(5));
            break;
        case OP_GOD:
            st = ((get_rod_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                   (const int *)P(5), (double *)P(6));
            break;
        case OP_DOSTEP3: {  /* the step's event/early-return outputs are not used */
            bool event = false, terminate = false, early = false;
            double last = 0.0;
            st = ((do_step3_t)P(1))(P(2), t, h, op[4] != 0, &event, &terminate, &early, &last);
            break;
        }
        case OP_SET3:
            st = ((set_f64_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                   (const double *)P(5), (size_t)op[5]);
            break;
        case OP_GET3:
            st = ((get_f64_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                   (double *)P(5), (size_t)op[5]);
            break;
        case OP_GOD3:
            st = ((get_od3_t)P(1))(P(2), (const unsigned int *)P(3), (size_t)op[5],
                                   (const int *)P(5), (double *)P(6), (size_t)op[5]);
            break;
        case OP_MEAN2:    /* (y(t_k+1) + y(t_k)) / 2 */
            *D(1) = 0.5 * (*D(2) + *D(3));
            break;
        case OP_EXTRAP2: {  /* y_k + (y_k - y_k-1) / 2, then y_k-1 = y_k */
            double y = *D(2);
            *D(1) = y + 0.5 * (y - *D(3));
            *D(3) = y;
            break;
        }
        case OP_TMEAN: {  /* mean over [t, t + h] of the cubic Taylor polynomial */
            const double *d = D(2);
            *D(1) = d[0] + h * (0.5 * d[1] + h * (d[2] / 6.0 + h * d[3] / 24.0));
            break;
        }
        case OP_INVH:
            *inv_h = 1.0 / h;
            break;
        case OP_REC:
            rec_row[op[2]] = *D(2);
            break;
        default:
            *fail_op = i;
            return -1;
        }
        if (st > 1) {
            *fail_op = i;
            return st;
        }
        (void)t1;
    }
    return 0;
}

/* Steps k_begin .. k_end-1 of a fixed-step run t_k = t0 + k h (t_n = stop).
 * The step passed to the FMUs is t_k+1 - t_k (the master's grid), or h itself when
 * const_h (the experiment's single-FMU driver).
 * ev: the external-signal table, row j for t_(ev_base + j); rec_out: rows of width
 * rec_width written for every step whose k + 1 is a multiple of `every` or n.
 * Returns 0, or the failing FMI status (-1: a corrupt operation) with fail_k, fail_op. */
int mf_kernel_run(const uint64_t *ops, long nops, const uint64_t *rec_ops, long nrec_ops,
                  double t0, double h, double stop, long k_begin, long k_end, long n,
                  long every, int const_h, const double *ev, long ev_base, long ev_cols,
                  double *rec_out, long rec_width, long *n_rec, double *inv_h,
                  long *fail_k, long *fail_op)
{
    long k;
    for (k = k_begin; k < k_end; k++) {
        double t = t0 + (double)k * h;
        double t1 = (k + 1 == n) ? stop : t0 + (double)(k + 1) * h;
        double hk = const_h ? h : t1 - t;
        const double *ev1 = ev ? ev + (k + 1 - ev_base) * ev_cols : NULL;
        int st = run_ops(ops, nops, t, t1, hk, inv_h, ev1, NULL, fail_op);
        if (st != 0) {
            *fail_k = k;
            return st;
        }
        if ((k + 1) % every == 0 || k + 1 == n) {
            double *row = rec_out + (*n_rec) * rec_width;
            st = run_ops(rec_ops, nrec_ops, t, t1, hk, inv_h, ev1, row, fail_op);
            if (st != 0) {
                *fail_k = k;
                *fail_op += nops;  /* record ops are numbered after the step ops */
                return st;
            }
            (*n_rec)++;
        }
    }
    return 0;
}

int mf_kernel_version(void) { return 5; }
