/*
 * mf_integrator.c -- Co-Simulation doStep: embedded Dormand-Prince 5(4), version-neutral.
 *
 * Explicit RK is the right tool here: the exported models are small, non-stiff mount
 * dynamics and an embedded pair gives cheap, reliable error control without a linear
 * solver.  Step-size control follows Hairer/Norsett/Wanner (DOPRI5) with Lund
 * stabilization, Hairer's starting-step estimate, FSAL, and the step size carried over
 * between communication steps.  The controller's powers are ctrl_log and ctrl_exp
 * (below), not libm's, whose last bit differs between platforms and would change the
 * steps taken.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "mf_math.h"
#include "mf_runtime.h"

/* ln x and e^p for the step-size factors err^-a facold^b = e^(b ln facold - a ln err):
   one of each a step instead of mf_pow twice, which cost four times as much and sit on
   the step's critical path; relative error < 2e-7 (a step-size factor needs no more); the
   same bits everywhere like mf_math (basic operations and bit copies only).
   ln: x = 2^e m, m in [1/sqrt 2, sqrt 2), ln m = 2 atanh t, t = (m - 1)/(m + 1), to t^7,
   x clamped to [2^-1000, 2^1000] (err may be 0: an exact step);
   exp: e^p = 2^k e^r, |r| <= ln2/2, Taylor to r^6, p clamped to [-600, 600];
   both polynomials by Estrin's scheme (shorter dependency chains than Horner's). */
static const double CTRL_LN2 = 0x1.62e42fefa39efp-1;
static const double CTRL_SHIFT = 0x1.8p52;

static double ctrl_log(double x) {
    uint64_t u;
    int e;
    double m, t, t2;
    if (!(x >= 0x1p-1000)) x = 0x1p-1000;
    if (x > 0x1p1000) x = 0x1p1000;
    memcpy(&u, &x, sizeof u);
    e = (int)((u >> 52) & 0x7ff) - 1023;
    u = (u & 0x000fffffffffffffu) | 0x3ff0000000000000u;
    memcpy(&m, &u, sizeof m);
    if (m > 0x1.6a09e667f3bcdp+0) { m *= 0.5; e++; }
    t = (m - 1.0) / (m + 1.0);
    t2 = t * t;
    return (double)e * CTRL_LN2 +
           2.0 * t * ((1.0 + t2 * (1.0 / 3)) + (t2 * t2) * (1.0 / 5 + t2 * (1.0 / 7)));
}

static double ctrl_exp(double p) {
    uint64_t u;
    double kd, r, r2, two_k;
    if (p < -600.0) p = -600.0;
    if (p > 600.0) p = 600.0;
    kd = p * 0x1.71547652b82fep+0 + CTRL_SHIFT; /* round(p / ln2) in the low bits */
    memcpy(&u, &kd, sizeof u);
    kd -= CTRL_SHIFT;
    r = p - kd * CTRL_LN2;
    r2 = r * r;
    u = (uint64_t)((int64_t)(int32_t)(uint32_t)u + 1023) << 52; /* 2^k, |k| <= 866 */
    memcpy(&two_k, &u, sizeof two_k);
    return two_k * (((1.0 + r) + r2 * (1.0 / 2 + r * (1.0 / 6))) +
                    (r2 * r2) * ((1.0 / 24 + r * (1.0 / 120)) + r2 * (1.0 / 720)));
}

/* Dormand-Prince 5(4) tableau */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                    a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                    a64 = 49.0 / 176, a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                    a75 = -2187.0 / 6784, a76 = 11.0 / 84;
/* difference of the 5th- and 4th-order weights */
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                    e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

/* step-size controller (Hairer's DOPRI5 defaults) */
#define SAFE 0.9
#define FAC_MIN 0.2    /* never shrink below 0.2 h ... */
#define FAC_MAX 10.0   /* ... nor grow beyond 10 h per step */
#define BETA 0.04      /* Lund stabilization */

size_t mf_integrator_work_len(const mf_model *m) {
    /* k1..k7, x at the start of the doStep, new x, stage x, u(t), and the inputs with
       their derivatives at the start of the doStep (restored if the step fails) */
    return 10u * (size_t)m->nx + 5u * (size_t)m->nu;
}

typedef struct {
    mf_instance *inst;
    double t0;          /* communication point: the Taylor expansion point of the inputs */
    double *k[7], *x0, *yn, *yt, *ut;
    double *y, *w;      /* where rhs() puts the outputs and locals too (NULL: nowhere) */
} rk_ctx;

/* xdot at t0 + tau with inputs following the Taylor polynomial of the derivatives set
   for this step (orders not set are 0).  Returns non-zero if the model fails. */
static int rhs(rk_ctx *c, double tau, const double *x, double *out) {
    mf_instance *inst = c->inst;
    const mf_model *m = inst->model;
    const double *d1 = inst->du, *d2 = d1 + m->nu, *d3 = d2 + m->nu;
    int i;
    for (i = 0; i < m->nu; i++)
        c->ut[i] = inst->u[i] + tau * (d1[i] + tau * (d2[i] / 2.0 + tau * d3[i] / 6.0));
    if (mf_table_fill(inst, c->t0 + tau, c->ut, NULL) != 0) return 1;
    inst->dyn.n_evals++;
    if (m->eval(inst->p, c->t0 + tau, x, c->ut, out, c->y, c->w) != 0) return 1;
    for (i = 0; i < m->nx; i++)
        if (!isfinite(out[i])) return 1;
    return 0;
}

static double rms_scaled(const double *v, const double *x, int n, double atol, double rtol) {
    double s = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        double q = v[i] / (atol + rtol * fabs(x[i]));
        s += q * q;
    }
    return n > 0 ? sqrt(s / n) : 0.0;
}

/* Hairer's starting step (HINIT, order 5): an explicit Euler probe of the curvature. */
static double initial_step(rk_ctx *c, int nx, double H, double atol, double rtol) {
    const double *x = c->inst->x, *f0 = c->k[0];
    double *f1 = c->k[1];
    double d0 = rms_scaled(x, x, nx, atol, rtol), d1 = rms_scaled(f0, x, nx, atol, rtol);
    double h0, h1, d2, dm;
    int i;
    h0 = (d0 < 1e-10 || d1 < 1e-10) ? 1e-6 : 0.01 * d0 / d1;
    if (h0 > H) h0 = H;
    for (i = 0; i < nx; i++) c->yt[i] = x[i] + h0 * f0[i];
    if (rhs(c, h0, c->yt, f1) != 0) return h0 * 1e-2;  /* the main loop handles failures */
    for (i = 0; i < nx; i++) c->yn[i] = f1[i] - f0[i];
    d2 = rms_scaled(c->yn, x, nx, atol, rtol) / h0;
    dm = d1 > d2 ? d1 : d2;
    h1 = dm <= 1e-15 ? (h0 * 1e-3 > 1e-6 ? h0 * 1e-3 : 1e-6) : mf_pow(0.01 / dm, 1.0 / 5.0);
    h0 = 100.0 * h0 < h1 ? 100.0 * h0 : h1;
    return h0 < H ? h0 : H;
}

/* *at_end: whether the last evaluation (the error estimate's stage of the last step, at
   t0 + H, the new states and the inputs there) also put the outputs and locals in place
   and xdot in inst->xdot: the values at the new communication point, which doStep then
   need not evaluate again.  Not for models whose evaluation differs there (explicit time
   in the outputs: eval_dydt; tables: their spline derivatives). */
static mf_status integrate(mf_instance *inst, const char *fn, double t0, double H, int *at_end) {
    const mf_model *m = inst->model;
    const int values_at_end = m->eval_dydt == NULL && m->table_file == NULL;
    const int nx = m->nx;
    const double rtol = inst->dyn.rtol, atol = rtol * MF_ATOL_SCALE;
    double *w = mf_work_integrator(inst);
    const double lfloor = ctrl_log(1e-4);   /* facold's floor, ln 1e-4 */
    double tau = 0.0, h, lfacold = lfloor, carry;
    int i, j, reject = 0, nsteps = 0, nfail = 0, eval_rejected = 0;
    rk_ctx c;

    c.inst = inst;
    c.t0 = t0;
    for (j = 0; j < 7; j++) c.k[j] = w + (size_t)j * nx;
    c.x0 = w + 7u * nx;
    c.yn = w + 8u * nx;
    c.yt = w + 9u * nx;
    c.ut = w + 10u * nx;
    c.y = c.w = NULL;
    *at_end = 0;
    memcpy(c.x0, inst->x, (size_t)nx * sizeof(double));

    /* The first stage is recomputed at every communication point (not reused from the
       previous step) because the importer may have changed the inputs in between. */
    if (rhs(&c, 0.0, inst->x, c.k[0]) != 0) {
        mf_run_check(inst, fn);
        return mf_error(inst, "%s: model evaluation failed at t=%.17g", fn, t0);
    }
    h = inst->dyn.h_next > 0 ? inst->dyn.h_next : initial_step(&c, nx, H, atol, rtol);
    {   /* A legal sliver of a communication step (a float-rounding remainder such as
           1e-16) carries a step estimate of its own size; never start below the minimum,
           or the next ordinary doStep would be refused. */
        const double hmin0 = MF_HMIN_REL * (fabs(t0) > 1.0 ? fabs(t0) : 1.0);
        if (h < hmin0) h = hmin0;
    }
    if (h > H) h = H;
    carry = h;

    while (tau < H) {
        const double t = t0 + tau;
        const double hmin = MF_HMIN_REL * (fabs(t) > 1.0 ? fabs(t) : 1.0);
        double hh = h, tend, err, lerr, hnew;
        double *x = inst->x, **k = c.k;
        int last = 0, failed;

        if (nsteps >= MF_MAX_STEPS)
            return mf_error(inst, "%s: more than %d internal steps between t=%.17g and t=%.17g "
                            "(stopped at t=%.17g, step %g); the model may be stiff or the "
                            "tolerance too tight", fn, MF_MAX_STEPS, t0, t0 + H, t, h);
        /* Land exactly on t0 + H; stretch by up to 1% rather than leave a sliver step. */
        if (tau + 1.01 * hh >= H) {
            hh = H - tau;
            last = 1;
        }
        if (hh < hmin && !last) {
            if (eval_rejected) {   /* shrinking was caused by the model failing */
                mf_run_check(inst, fn);
                return mf_error(inst, "%s: model evaluation failed at t=%.17g (no step down to "
                                "the minimum %g succeeds)", fn, t, hmin);
            }
            return mf_error(inst, "%s: step size %g below the minimum %g at t=%.17g", fn, hh,
                            hmin, t);
        }
        nsteps++;
        tend = last ? H : tau + hh;

        for (i = 0; i < nx; i++) c.yt[i] = x[i] + hh * a21 * k[0][i];
        failed = rhs(&c, tau + c2 * hh, c.yt, k[1]);
        if (!failed) {
            for (i = 0; i < nx; i++) c.yt[i] = x[i] + hh * (a31 * k[0][i] + a32 * k[1][i]);
            failed = rhs(&c, tau + c3 * hh, c.yt, k[2]);
        }
        if (!failed) {
            for (i = 0; i < nx; i++)
                c.yt[i] = x[i] + hh * (a41 * k[0][i] + a42 * k[1][i] + a43 * k[2][i]);
            failed = rhs(&c, tau + c4 * hh, c.yt, k[3]);
        }
        if (!failed) {
            for (i = 0; i < nx; i++)
                c.yt[i] = x[i] + hh * (a51 * k[0][i] + a52 * k[1][i] + a53 * k[2][i] + a54 * k[3][i]);
            failed = rhs(&c, tau + c5 * hh, c.yt, k[4]);
        }
        if (!failed) {
            for (i = 0; i < nx; i++)
                c.yt[i] = x[i] + hh * (a61 * k[0][i] + a62 * k[1][i] + a63 * k[2][i] +
                                       a64 * k[3][i] + a65 * k[4][i]);
            failed = rhs(&c, tend, c.yt, k[5]);
        }
        if (!failed) {
            for (i = 0; i < nx; i++)
                c.yn[i] = x[i] + hh * (a71 * k[0][i] + a73 * k[2][i] + a74 * k[3][i] +
                                       a75 * k[4][i] + a76 * k[5][i]);
            if (last && values_at_end) c.y = inst->y, c.w = inst->w;
            failed = rhs(&c, tend, c.yn, k[6]);
            c.y = c.w = NULL;
        }
        if (failed) {
            /* A too-large trial step can leave the model's domain (e.g. a negative gap):
               retry smaller a few times before blaming the model. */
            if (++nfail > MF_MAX_EVAL_RETRIES) {
                mf_run_check(inst, fn);
                return mf_error(inst, "%s: model evaluation failed at t=%.17g (step %g)", fn, t, hh);
            }
            inst->dyn.n_rejected++;
            reject = 1;
            eval_rejected = 1;
            h = 0.25 * hh;
            continue;
        }
        nfail = 0;

        err = 0.0;
        for (i = 0; i < nx; i++) {
            double e = hh * (e1 * k[0][i] + e3 * k[2][i] + e4 * k[3][i] + e5 * k[4][i] +
                             e6 * k[5][i] + e7 * k[6][i]);
            double ax = fabs(x[i]), ay = fabs(c.yn[i]);
            double q = e / (atol + rtol * (ax > ay ? ax : ay));
            err += q * q;
        }
        err = sqrt(err / nx);
        if (!isfinite(err)) err = 1e10;   /* treat like a huge error: shrink */

        lerr = ctrl_log(err);
        if (err <= 1.0) {   /* err^(0.2 - 0.75 BETA) / facold^BETA / SAFE */
            double fac = ctrl_exp((0.2 - BETA * 0.75) * lerr - BETA * lfacold) / SAFE;
            double *tmp;
            if (fac < 1.0 / FAC_MAX) fac = 1.0 / FAC_MAX;
            if (fac > 1.0 / FAC_MIN) fac = 1.0 / FAC_MIN;
            hnew = hh / fac;
            lfacold = err > 1e-4 ? lerr : lfloor;
            if (reject && hnew > hh) hnew = hh;   /* no growth right after a rejection */
            reject = 0;
            memcpy(x, c.yn, (size_t)nx * sizeof(double));
            tmp = k[0]; k[0] = k[6]; k[6] = tmp;  /* FSAL: f(t_new, x_new) is the next k1 */
            tau = tend;
            inst->dyn.n_accepted++;
            *at_end = last && values_at_end;
            /* A last step shortened to hit t0 + H says nothing against the step that was
               planned, so carry the larger of the planned and the proposed step. */
            carry = (last && hh < h && h > hnew) ? h : hnew;
            h = hnew;
        } else {
            double fac = ctrl_exp((0.2 - BETA * 0.75) * lerr) / SAFE;
            if (fac > 1.0 / FAC_MIN) fac = 1.0 / FAC_MIN;
            hnew = hh / fac;
            reject = 1;
            eval_rejected = 0;
            inst->dyn.n_rejected++;
            h = hnew;
        }
    }
    inst->dyn.h_next = carry;
    if (*at_end) memcpy(inst->xdot, c.k[0], (size_t)nx * sizeof(double));  /* FSAL's k7 */
    return MF_OK;
}

/* The inputs follow the Taylor polynomial of their derivatives through the step (rhs()
   above); at the end of the step they are re-expanded at the new time: the value is the
   one the integrator used at t0 + h (the same expression as rhs(), so bit for bit) and
   the derivatives are those of the same polynomial there.  Inputs without derivatives
   are left untouched (u + h * 0 would turn -0.0 into +0.0). */
static void advance_inputs(mf_instance *inst, double h) {
    const mf_model *m = inst->model;
    double *u = inst->u, *d1 = inst->du, *d2 = d1 + m->nu, *d3 = d2 + m->nu;
    int i;
    for (i = 0; i < m->nu; i++) {
        if (d1[i] == 0.0 && d2[i] == 0.0 && d3[i] == 0.0) continue;
        u[i] = u[i] + h * (d1[i] + h * (d2[i] / 2.0 + h * d3[i] / 6.0));
        d1[i] = d1[i] + h * (d2[i] + h * d3[i] / 2.0);
        d2[i] = d2[i] + h * d3[i];
    }
}

mf_status mf_do_step(mf_instance *inst, const char *fn, double cp, double h) {
    const mf_model *m = inst->model;
    double t = inst->dyn.time;
    double *x0 = mf_work_integrator(inst) + 7u * (size_t)m->nx;
    double *ut = mf_work_integrator(inst) + 10u * (size_t)m->nx;  /* the last rhs() inputs */
    double *u0 = ut + m->nu;
    int at_end = 0;
    if (!isfinite(h) || !(h > 0))
        return mf_error(inst, "%s: communicationStepSize %g must be positive and finite", fn, h);
    if (!isfinite(cp) || !mf_time_close(cp, t))
        return mf_error(inst, "%s: currentCommunicationPoint %.17g is not the current time %.17g",
                        fn, cp, t);
    if (inst->dyn.stop_time_defined) {
        double stop = inst->dyn.stop_time;
        if (cp + h > stop + MF_TIME_RTOL * (fabs(stop) > 1.0 ? fabs(stop) : 1.0))
            return mf_error(inst, "%s: step from %.17g to %.17g ends after stopTime %.17g", fn,
                            cp, cp + h, stop);
    }
    if (m->nx > 0) {
        if (integrate(inst, fn, cp, h, &at_end) != MF_OK) {
            /* Leave the instance at the last communication point, which is what
               fmi2LastSuccessfulTime reports; the failure time is in the message. */
            memcpy(inst->x, x0, (size_t)m->nx * sizeof(double));
            mf_invalidate(inst);
            return MF_ERROR;
        }
    }
    /* The new time is the importer's cp + h, so its own time bookkeeping matches ours. */
    inst->dyn.time = cp + h;
    /* Outputs at the new time use the inputs the FMU integrated with, i.e. extrapolated
       to t + h by the input derivatives (FMI 2 fmi2SetRealInputDerivatives), until the
       importer sets new ones: an importer that steps every FMU and then reads the outputs
       (plain Jacobi) gets outputs consistent with the states, so its coupling is of the
       extrapolation's order (second order with first derivatives) instead of first. */
    if (m->nu > 0) {
        memcpy(u0, inst->u, 4u * (size_t)m->nu * sizeof(double));
        advance_inputs(inst, h);
    }
    mf_invalidate(inst);
    /* the values at the new point: those of the last stage when it was evaluated with
       exactly these inputs (advance_inputs gives the same bits as rhs(), but keeps an
       input without derivatives as it is, -0.0 included), else evaluated now */
    if ((at_end && memcmp(ut, inst->u, (size_t)m->nu * sizeof(double)) == 0
             ? mf_adopt_values(inst, fn) : mf_update_values(inst, fn)) != MF_OK) {
        if (m->nx > 0) memcpy(inst->x, x0, (size_t)m->nx * sizeof(double));
        if (m->nu > 0) memcpy(inst->u, u0, 4u * (size_t)m->nu * sizeof(double));
        inst->dyn.time = t;
        mf_invalidate(inst);
        return MF_ERROR;
    }
    inst->dyn.last_successful_time = inst->dyn.time;
    return MF_OK;
}
