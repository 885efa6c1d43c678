/*
 * mf_math.c -- deterministic elementary functions for the MountFMI runtime.
 *
 * Why: an FMU must give the same bits on every platform it is built for (x86_64 and
 * aarch64 Linux, x86_64 Windows, x86_64 and arm64 macOS).  The IEEE basic operations
 * (+ - * / sqrt) are correctly rounded everywhere, but libm's transcendental functions
 * are not: glibc, the Windows CRT and Apple's libm return different last bits.  These
 * functions use only basic operations on doubles, integer operations, bit copies
 * through memcpy and sqrt(), so every compiler and C runtime computes the same bits,
 * provided that
 *   - doubles are evaluated in double (FLT_EVAL_METHOD 0: SSE2 or ARM, not x87),
 *   - a*b+c is not contracted to a fused multiply-add (-ffp-contract=off; the pragmas
 *     below say so to clang and gcc as well),
 *   - the rounding mode is the default round-to-nearest-even,
 *   - no -ffast-math (refused below).
 *
 * Method (written from the textbook algorithms; all constants were computed with
 * mpmath and are checked against it by tests/export/runtime/test_mf_math.py):
 *   - double-double ("dd") arithmetic: error-free sums (Knuth) and products (Dekker's
 *     splitting), so that the kernels carry 60-100 bits and the result is rounded once.
 *   - exp: x = (128 k + j) ln2/128 + r, |r| <= ln2/256, ln2/128 in three pieces;
 *     e^x = 2^k 2^(j/128) e^r with a dd table of 2^(j/128) and the Taylor series of e^r.
 *     Subnormal results are rounded once on the 2^-1074 grid.
 *   - log: x = 2^e m, m in [0.7057, 1.4115) split into 256 intervals by its bits; per
 *     interval ih ~ 1/m with 9 bits and c = 1/ih, so that r = m ih - 1 is an exact sum
 *     of two doubles; log x = e ln2 - log ih + log1p(r) with the Taylor series of
 *     log1p.  The dd result (relative error < 2^-67) also feeds pow.
 *   - pow: exp(y log x) with both in dd, all C99 Annex F special cases.
 *   - sin/cos/tan: x = n pi/2 + r, |r| <= pi/4, r in dd.  Below 2^30 Cody-Waite with
 *     pi/2 in three 53-bit pieces and exact products; from 2^30 up a Payne-Hanek
 *     reduction with 1216 bits of 2/pi in integer arithmetic, so the result is as
 *     accurate for every finite x.  Kernels: r = c + d with c = j/64 (a dd table of sin c
 *     and cos c), |d| <= 1/128, the addition formulas with two exact products and short
 *     Taylor polynomials of d; one kernel gives both sin r and cos r.
 *   - atan: v in [0, 1] (1/x above 1, y/x for atan2, in dd), atan(c + h) by its Taylor
 *     series at the nearest c = j/32, |h| <= 0.0162 (tabulated, a0 and a1 in dd).
 *   - asin/acos: the same with asin's Taylor series for |x| <= 1/2, above it
 *     asin x = pi/2 - 2 asin(sqrt((1 - x)/2)) with the square root in dd.
 *   - expm1, log1p, log10, tanh: from the dd kernels above; cosh and sinh from e^x and
 *     e^-x of one shared reduction (sinh: its series below 1/8).
 *   - cbrt: Newton's iteration, then one correction with the exact residual.
 * Measured against mpmath (see the README of this folder): every function is within
 * 1 ulp for all finite arguments, within 0.51 ulp on the test arguments (nearly
 * correctly rounded).
 *
 * Compile with -ffp-contract=off (the exporter does).  The pragmas below keep gcc from
 * contracting under any flags and clang under its default (-ffp-contract=on); clang's
 * -ffp-contract=fast overrides every pragma and changes the last bits.
 *
 * NaN results: a NaN argument is returned quieted (its payload kept); an invalid
 * operation (log(-1), sin(inf), ...) returns the positive quiet NaN 0x7ff8000000000000
 * (x86 and ARM would produce NaNs of different signs themselves).
 *
 * All data is static const (no writable data, no state): thread-safe and reentrant.
 */
#include <stdint.h>
#include <string.h>
#include <float.h>
#include <math.h> /* sqrt only: correctly rounded on every IEEE platform */

#include "mf_math.h"

#ifdef __FAST_MATH__
#error "mf_math.c must not be compiled with -ffast-math"
#endif
#if defined(FLT_EVAL_METHOD) && (FLT_EVAL_METHOD == 1 || FLT_EVAL_METHOD == 2)
#error "mf_math.c needs double evaluated in double (FLT_EVAL_METHOD 0: SSE2, not x87)"
#endif

/* No fused multiply-add contraction (see above). */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#elif defined(_MSC_VER)
#pragma fp_contract(off)
#endif

/* The small helpers are forced inline: the double-double kernels call them often. */
#if defined(__GNUC__)
#define MF_INLINE static inline __attribute__((always_inline))
#else
#define MF_INLINE static inline
#endif

/* ---- bits ------------------------------------------------------------------------- */

#define MF_SIGN 0x8000000000000000u
#define MF_ABS 0x7fffffffffffffffu
#define MF_EXPBITS 0x7ff0000000000000u
#define MF_MANT 0x000fffffffffffffu
#define MF_ONE 0x3ff0000000000000u
#define MF_QUIET 0x0008000000000000u

MF_INLINE double bits2d(uint64_t u)
{
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

MF_INLINE uint64_t d2bits(double d)
{
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

MF_INLINE double absd(double x) { return bits2d(d2bits(x) & MF_ABS); }
MF_INLINE int is_nan(double x) { return (d2bits(x) & MF_ABS) > MF_EXPBITS; }
MF_INLINE int is_neg(double x) { return (d2bits(x) & MF_SIGN) != 0; }  /* sign bit, -0 too */
MF_INLINE double quiet(double x) { return bits2d(d2bits(x) | MF_QUIET); }
MF_INLINE double nan_result(void) { return bits2d(0x7ff8000000000000u); }
MF_INLINE double inf_result(void) { return bits2d(MF_EXPBITS); }
/* branch-free sign flips and selections by bit masks (trig's quadrant logic: a branch on
   the quadrant or a sign mispredicts half the time); mask is 0 or all ones */
MF_INLINE uint64_t mask_of(int cond) { return (uint64_t)0 - (uint64_t)(cond != 0); }
MF_INLINE double flip_if(double x, uint64_t mask) { return bits2d(d2bits(x) ^ (mask & MF_SIGN)); }
MF_INLINE double pick(uint64_t mask, double a, double b) /* mask ? a : b */
{
    return bits2d((d2bits(a) & mask) | (d2bits(b) & ~mask));
}

/* 2^k for -1022 <= k <= 1023 */
MF_INLINE double pow2i(int k) { return bits2d((uint64_t)(k + 1023) << 52); }

/* x * 2^n; exact whenever the result is a normal number */
static double scale2(double x, int n)
{
    if (n > 1023) {
        x *= 0x1p1023;
        n -= 1023;
    }
    if (n < -1022) {
        x *= 0x1p-1022;
        n += 1022;
    }
    return x * pow2i(n);
}

/* floor(log2 x) for finite x > 0 */
static int exponent_of(double x)
{
    int e = (int)(d2bits(x) >> 52) & 0x7ff;
    if (e == 0)
        return (int)((d2bits(x * 0x1p54) >> 52) & 0x7ff) - 1023 - 54;
    return e - 1023;
}

/* ---- double-double arithmetic --------------------------------------------------- */

typedef struct {
    double hi, lo;
} mf_dd;

MF_INLINE mf_dd dd_make(double hi, double lo)
{
    mf_dd r;
    r.hi = hi;
    r.lo = lo;
    return r;
}

/* s + e == a + b exactly (Knuth) */
MF_INLINE mf_dd two_sum(double a, double b)
{
    double s = a + b;
    double bb = s - a;
    return dd_make(s, (a - (s - bb)) + (b - bb));
}

/* the same for |a| >= |b| (Dekker) */
MF_INLINE mf_dd fast_two_sum(double a, double b)
{
    double s = a + b;
    return dd_make(s, b - (s - a));
}

/* p + e == a * b exactly (Dekker; |a|, |b| < 2^995, no underflow) */
MF_INLINE mf_dd two_prod(double a, double b)
{
    double p = a * b;
    double ta = 134217729.0 * a, tb = 134217729.0 * b; /* 2^27 + 1 */
    double ah = ta - (ta - a), bh = tb - (tb - b);
    double al = a - ah, bl = b - bh;
    return dd_make(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl);
}

MF_INLINE mf_dd dd_neg(mf_dd a) { return dd_make(-a.hi, -a.lo); }

MF_INLINE mf_dd dd_add(mf_dd a, mf_dd b)
{
    mf_dd s = two_sum(a.hi, b.hi);
    s.lo += a.lo + b.lo;
    return two_sum(s.hi, s.lo);
}

/* a / b given ib within a few ulp of 1/b.hi: q1 = a.hi ib is corrected with the exact
   residual */
MF_INLINE mf_dd dd_div_r(mf_dd a, mf_dd b, double ib)
{
    double q1 = a.hi * ib;
    mf_dd p = two_prod(q1, b.hi);
    double rem = (((a.hi - p.hi) - p.lo) + a.lo) - q1 * b.lo;
    return fast_two_sum(q1, rem * ib);
}

MF_INLINE mf_dd dd_div(mf_dd a, mf_dd b) { return dd_div_r(a, b, 1.0 / b.hi); }

MF_INLINE double dd_round(mf_dd a) { return a.hi + a.lo; }

/* ---- constants (computed with mpmath, see test_mf_math.py) ---------------------------- */

/* 1.5 * 2^52: (x + SHIFT) - SHIFT rounds |x| < 2^51 to an integer */
static const double SHIFT = 0x1.8p52;
static const double PIO4 = 0x1.921fb54442d18p-1;
/* 128/ln2; ln2/128 = EXP_L1 + EXP_L2 + EXP_L3 (EXP_L1 with 29 bits) */
static const double EXP_INV_LN2_128 = 0x1.71547652b82fep+7;
static const double EXP_L1 = 0x1.62e42ff000000p-8;
static const double EXP_L2 = -0x1.718432a1b0e26p-42;
static const double EXP_L3 = -0x1.9ff0342542fc3p-97;
/* 2^(j/128), j = 0..127, hi and lo */
static const double EXP_T[128][2] = {
    {0x1.0000000000000p+0, 0.0},
    {0x1.0163da9fb3335p+0, 0x1.b61299ab8cdb7p-54},
    {0x1.02c9a3e778061p+0, -0x1.19083535b085dp-56},
    {0x1.04315e86e7f85p+0, -0x1.0a31c1977c96ep-54},
    {0x1.059b0d3158574p+0, 0x1.d73e2a475b465p-55},
    {0x1.0706b29ddf6dep+0, -0x1.c91dfe2b13c27p-55},
    {0x1.0874518759bc8p+0, 0x1.186be4bb284ffp-57},
    {0x1.09e3ecac6f383p+0, 0x1.1487818316136p-54},
    {0x1.0b5586cf9890fp+0, 0x1.8a62e4adc610bp-54},
    {0x1.0cc922b7247f7p+0, 0x1.01edc16e24f71p-54},
    {0x1.0e3ec32d3d1a2p+0, 0x1.03a1727c57b53p-59},
    {0x1.0fb66affed31bp+0, -0x1.b9bedc44ebd7bp-57},
    {0x1.11301d0125b51p+0, -0x1.6c51039449b3ap-54},
    {0x1.12abdc06c31ccp+0, -0x1.1b514b36ca5c7p-58},
    {0x1.1429aaea92de0p+0, -0x1.32fbf9af1369ep-54},
    {0x1.15a98c8a58e51p+0, 0x1.2406ab9eeab0ap-55},
    {0x1.172b83c7d517bp+0, -0x1.19041b9d78a76p-55},
    {0x1.18af9388c8deap+0, -0x1.11023d1970f6cp-54},
    {0x1.1a35beb6fcb75p+0, 0x1.e5b4c7b4968e4p-55},
    {0x1.1bbe084045cd4p+0, -0x1.95386352ef607p-54},
    {0x1.1d4873168b9aap+0, 0x1.e016e00a2643cp-54},
    {0x1.1ed5022fcd91dp+0, -0x1.1df98027bb78cp-54},
    {0x1.2063b88628cd6p+0, 0x1.dc775814a8495p-55},
    {0x1.21f49917ddc96p+0, 0x1.2a97e9494a5eep-55},
    {0x1.2387a6e756238p+0, 0x1.9b07eb6c70573p-54},
    {0x1.251ce4fb2a63fp+0, 0x1.ac155bef4f4a4p-55},
    {0x1.26b4565e27cddp+0, 0x1.2bd339940e9d9p-55},
    {0x1.284dfe1f56381p+0, -0x1.a4c3a8c3f0d7ep-54},
    {0x1.29e9df51fdee1p+0, 0x1.612e8afad1255p-55},
    {0x1.2b87fd0dad990p+0, -0x1.10adcd6381aa4p-59},
    {0x1.2d285a6e4030bp+0, 0x1.0024754db41d5p-54},
    {0x1.2ecafa93e2f56p+0, 0x1.1ca0f45d52383p-56},
    {0x1.306fe0a31b715p+0, 0x1.6f46ad23182e4p-55},
    {0x1.32170fc4cd831p+0, 0x1.a9ce78e18047cp-55},
    {0x1.33c08b26416ffp+0, 0x1.32721843659a6p-54},
    {0x1.356c55f929ff1p+0, -0x1.b5cee5c4e4628p-55},
    {0x1.371a7373aa9cbp+0, -0x1.63aeabf42eae2p-54},
    {0x1.38cae6d05d866p+0, -0x1.e958d3c9904bdp-54},
    {0x1.3a7db34e59ff7p+0, -0x1.5e436d661f5e3p-56},
    {0x1.3c32dc313a8e5p+0, -0x1.efff8375d29c3p-54},
    {0x1.3dea64c123422p+0, 0x1.ada0911f09ebcp-55},
    {0x1.3fa4504ac801cp+0, -0x1.7d023f956f9f3p-54},
    {0x1.4160a21f72e2ap+0, -0x1.ef3691c309278p-58},
    {0x1.431f5d950a897p+0, -0x1.1c7dde35f7999p-55},
    {0x1.44e086061892dp+0, 0x1.89b7a04ef80d0p-59},
    {0x1.46a41ed1d0057p+0, 0x1.c944bd1648a76p-54},
    {0x1.486a2b5c13cd0p+0, 0x1.3c1a3b69062f0p-56},
    {0x1.4a32af0d7d3dep+0, 0x1.9cb62f3d1be56p-54},
    {0x1.4bfdad5362a27p+0, 0x1.d4397afec42e2p-56},
    {0x1.4dcb299fddd0dp+0, 0x1.8ecdbbc6a7833p-54},
    {0x1.4f9b2769d2ca7p+0, -0x1.4b309d25957e3p-54},
    {0x1.516daa2cf6642p+0, -0x1.f768569bd93efp-55},
    {0x1.5342b569d4f82p+0, -0x1.07abe1db13cadp-55},
    {0x1.551a4ca5d920fp+0, -0x1.d689cefede59bp-55},
    {0x1.56f4736b527dap+0, 0x1.9bb2c011d93adp-54},
    {0x1.58d12d497c7fdp+0, 0x1.295e15b9a1de8p-55},
    {0x1.5ab07dd485429p+0, 0x1.6324c054647adp-54},
    {0x1.5c9268a5946b7p+0, 0x1.c4b1b816986a2p-60},
    {0x1.5e76f15ad2148p+0, 0x1.ba6f93080e65ep-54},
    {0x1.605e1b976dc09p+0, -0x1.3e2429b56de47p-54},
    {0x1.6247eb03a5585p+0, -0x1.383c17e40b497p-54},
    {0x1.6434634ccc320p+0, -0x1.c483c759d8933p-55},
    {0x1.6623882552225p+0, -0x1.bb60987591c34p-54},
    {0x1.68155d44ca973p+0, 0x1.038ae44f73e65p-57},
    {0x1.6a09e667f3bcdp+0, -0x1.bdd3413b26456p-54},
    {0x1.6c012750bdabfp+0, -0x1.2895667ff0b0dp-56},
    {0x1.6dfb23c651a2fp+0, -0x1.bbe3a683c88abp-57},
    {0x1.6ff7df9519484p+0, -0x1.83c0f25860ef6p-55},
    {0x1.71f75e8ec5f74p+0, -0x1.16e4786887a99p-55},
    {0x1.73f9a48a58174p+0, -0x1.0a8d96c65d53cp-54},
    {0x1.75feb564267c9p+0, -0x1.0245957316dd3p-54},
    {0x1.780694fde5d3fp+0, 0x1.866b80a02162dp-54},
    {0x1.7a11473eb0187p+0, -0x1.41577ee04992fp-55},
    {0x1.7c1ed0130c132p+0, 0x1.f124cd1164dd6p-54},
    {0x1.7e2f336cf4e62p+0, 0x1.05d02ba15797ep-56},
    {0x1.80427543e1a12p+0, -0x1.27c86626d972bp-54},
    {0x1.82589994cce13p+0, -0x1.d4c1dd41532d8p-54},
    {0x1.8471a4623c7adp+0, -0x1.8d684a341cdfbp-55},
    {0x1.868d99b4492edp+0, -0x1.fc6f89bd4f6bap-54},
    {0x1.88ac7d98a6699p+0, 0x1.994c2f37cb53ap-54},
    {0x1.8ace5422aa0dbp+0, 0x1.6e9f156864b27p-54},
    {0x1.8cf3216b5448cp+0, -0x1.0d55e32e9e3aap-56},
    {0x1.8f1ae99157736p+0, 0x1.5cc13a2e3976cp-55},
    {0x1.9145b0b91ffc6p+0, -0x1.dd6792e582524p-54},
    {0x1.93737b0cdc5e5p+0, -0x1.75fc781b57ebcp-57},
    {0x1.95a44cbc8520fp+0, -0x1.64b7c96a5f039p-56},
    {0x1.97d829fde4e50p+0, -0x1.d185b7c1b85d1p-54},
    {0x1.9a0f170ca07bap+0, -0x1.173bd91cee632p-54},
    {0x1.9c49182a3f090p+0, 0x1.c7c46b071f2bep-56},
    {0x1.9e86319e32323p+0, 0x1.824ca78e64c6ep-56},
    {0x1.a0c667b5de565p+0, -0x1.359495d1cd533p-54},
    {0x1.a309bec4a2d33p+0, 0x1.6305c7ddc36abp-54},
    {0x1.a5503b23e255dp+0, -0x1.d2f6edb8d41e1p-54},
    {0x1.a799e1330b358p+0, 0x1.bcb7ecac563c7p-54},
    {0x1.a9e6b5579fdbfp+0, 0x1.0fac90ef7fd31p-54},
    {0x1.ac36bbfd3f37ap+0, -0x1.f9234cae76cd0p-55},
    {0x1.ae89f995ad3adp+0, 0x1.7a1cd345dcc81p-54},
    {0x1.b0e07298db666p+0, -0x1.bdef54c80e425p-54},
    {0x1.b33a2b84f15fbp+0, -0x1.2805e3084d708p-57},
    {0x1.b59728de5593ap+0, -0x1.c71dfbbba6de3p-54},
    {0x1.b7f76f2fb5e47p+0, -0x1.5584f7e54ac3bp-56},
    {0x1.ba5b030a1064ap+0, -0x1.efcd30e54292ep-54},
    {0x1.bcc1e904bc1d2p+0, 0x1.23dd07a2d9e84p-55},
    {0x1.bf2c25bd71e09p+0, -0x1.efdca3f6b9c73p-54},
    {0x1.c199bdd85529cp+0, 0x1.11065895048ddp-55},
    {0x1.c40ab5fffd07ap+0, 0x1.b4537e083c60ap-54},
    {0x1.c67f12e57d14bp+0, 0x1.2884dff483cadp-54},
    {0x1.c8f6d9406e7b5p+0, 0x1.1acbc48805c44p-56},
    {0x1.cb720dcef9069p+0, 0x1.503cbd1e949dbp-56},
    {0x1.cdf0b555dc3fap+0, -0x1.dd83b53829d72p-55},
    {0x1.d072d4a07897cp+0, -0x1.cbc3743797a9cp-54},
    {0x1.d2f87080d89f2p+0, -0x1.d487b719d8578p-54},
    {0x1.d5818dcfba487p+0, 0x1.2ed02d75b3707p-55},
    {0x1.d80e316c98398p+0, -0x1.11ec18beddfe8p-54},
    {0x1.da9e603db3285p+0, 0x1.c2300696db532p-54},
    {0x1.dd321f301b460p+0, 0x1.2da5778f018c3p-54},
    {0x1.dfc97337b9b5fp+0, -0x1.1a5cd4f184b5cp-54},
    {0x1.e264614f5a129p+0, -0x1.7b627817a1496p-54},
    {0x1.e502ee78b3ff6p+0, 0x1.39e8980a9cc8fp-55},
    {0x1.e7a51fbc74c83p+0, 0x1.2d522ca0c8de2p-54},
    {0x1.ea4afa2a490dap+0, -0x1.e9c23179c2893p-54},
    {0x1.ecf482d8e67f1p+0, -0x1.c93f3b411ad8cp-54},
    {0x1.efa1bee615a27p+0, 0x1.dc7f486a4b6b0p-54},
    {0x1.f252b376bba97p+0, 0x1.3a1a5bf0d8e43p-54},
    {0x1.f50765b6e4540p+0, 0x1.9d3e12dd8a18bp-54},
    {0x1.f7bfdad9cbe14p+0, -0x1.dbb12d006350ap-54},
    {0x1.fa7c1819e90d8p+0, 0x1.74853f3a5931ep-55},
    {0x1.fd3c22b8f71f1p+0, 0x1.2eb74966579e7p-57},
};
/* ln2 = LN2_HI42 (42 bits) + LN2_LO42 = LN2_HI + LN2_LO; 1/ln10 in dd */
static const double LN2_HI42 = 0x1.62e42fefa3800p-1;
static const double LN2_LO42 = 0x1.ef35793c76730p-45;
static const double LN2_HI = 0x1.62e42fefa39efp-1;
static const double LN2_LO = 0x1.abc9e3b39803fp-56;
static const double INV_LN10_HI = 0x1.bcb7b1526e50ep-2;
static const double INV_LN10_LO = 0x1.95355baaafad3p-57;
/* per interval of log_kernel: c, ih, c ih - 1 (exact), -log(ih) hi and lo */
static const double LOG_T[256][5] = {
    {0x1.6a13cd1537290p-1, 0x1.6a00000000000p+0, -0x1.8000000000000p-55, -0x1.62c82f2b9c795p-2, -0x1.7b7af915300e5p-57},
    {0x1.6b1490aa31a3dp-1, 0x1.6900000000000p+0, 0x1.4000000000000p-59, -0x1.5ff3070a793d4p-2, 0x1.bc60efafc6f6ep-57},
    {0x1.6c16c16c16c17p-1, 0x1.6800000000000p+0, 0x1.6000000000000p-55, -0x1.5d1bdbf5809cap-2, -0x1.4236383dc7fe1p-56},
    {0x1.6d1a62681c861p-1, 0x1.6700000000000p+0, 0x1.c000000000000p-59, -0x1.5a42ab0f4cfe2p-2, 0x1.8ebcb7dee9a3dp-56},
    {0x1.6e1f76b4337c7p-1, 0x1.6600000000000p+0, 0x1.2800000000000p-55, -0x1.5767717455a6cp-2, -0x1.526adb283660cp-56},
    {0x1.6f26016f26017p-1, 0x1.6500000000000p+0, 0x1.3000000000000p-57, -0x1.548a2c3add263p-2, 0x1.819cf7e308ddbp-57},
    {0x1.702e05c0b8170p-1, 0x1.6400000000000p+0, -0x1.0000000000000p-55, -0x1.51aad872df82dp-2, -0x1.3927ac19f55e3p-59},
    {0x1.713786d9c7c09p-1, 0x1.6300000000000p+0, 0x1.ec00000000000p-55, -0x1.4ec973260026ap-2, 0x1.42a87d977dc5ep-56},
    {0x1.724287f46debcp-1, 0x1.6200000000000p+0, -0x1.0000000000000p-58, -0x1.4be5f957778a1p-2, 0x1.259b35b04813dp-57},
    {0x1.734f0c541fe8dp-1, 0x1.6100000000000p+0, 0x1.b400000000000p-55, -0x1.49006804009d1p-2, 0x1.9ffc341f177dcp-57},
    {0x1.734f0c541fe8dp-1, 0x1.6100000000000p+0, 0x1.b400000000000p-55, -0x1.49006804009d1p-2, 0x1.9ffc341f177dcp-57},
    {0x1.745d1745d1746p-1, 0x1.6000000000000p+0, 0x1.0000000000000p-55, -0x1.4618bc21c5ec2p-2, -0x1.f42decdeccf1dp-56},
    {0x1.756cac201756dp-1, 0x1.5f00000000000p+0, 0x1.cc00000000000p-55, -0x1.432ef2a04e814p-2, 0x1.29931715ac903p-56},
    {0x1.767dce434a9b1p-1, 0x1.5e00000000000p+0, -0x1.0000000000000p-60, -0x1.404308686a7e4p-2, 0x1.0bcfb6082ce6dp-56},
    {0x1.77908119ac60dp-1, 0x1.5d00000000000p+0, -0x1.1c00000000000p-55, -0x1.3d54fa5c1f710p-2, 0x1.e3265c6a1c98dp-56},
    {0x1.78a4c8178a4c8p-1, 0x1.5c00000000000p+0, -0x1.0000000000000p-56, -0x1.3a64c556945eap-2, 0x1.c68651945f97cp-57},
    {0x1.79baa6bb6398bp-1, 0x1.5b00000000000p+0, -0x1.2e00000000000p-54, -0x1.3772662bfd85bp-2, 0x1.b5629d8117de7p-59},
    {0x1.7ad2208e0ecc3p-1, 0x1.5a00000000000p+0, -0x1.c800000000000p-55, -0x1.347dd9a987d55p-2, 0x1.4dd4c580919f8p-57},
    {0x1.7beb3922e017cp-1, 0x1.5900000000000p+0, 0x1.c000000000000p-57, -0x1.31871c9544185p-2, 0x1.51acc4c09b379p-60},
    {0x1.7d05f417d05f4p-1, 0x1.5800000000000p+0, -0x1.0000000000000p-56, -0x1.2e8e2bae11d31p-2, 0x1.8f4cdb95ebdf9p-56},
    {0x1.7e225515a4f1dp-1, 0x1.5700000000000p+0, -0x1.2800000000000p-56, -0x1.2b9303ab89d25p-2, 0x1.896b5fd852ad4p-56},
    {0x1.7f405fd017f40p-1, 0x1.5600000000000p+0, -0x1.0000000000000p-54, -0x1.2895a13de86a3p-2, -0x1.7ad24c13f040ep-56},
    {0x1.8060180601806p-1, 0x1.5500000000000p+0, -0x1.0000000000000p-60, -0x1.2596010df763ap-2, 0x1.0f76c57075e9ep-58},
    {0x1.8060180601806p-1, 0x1.5500000000000p+0, -0x1.0000000000000p-60, -0x1.2596010df763ap-2, 0x1.0f76c57075e9ep-58},
    {0x1.8181818181818p-1, 0x1.5400000000000p+0, -0x1.0000000000000p-56, -0x1.22941fbcf7966p-2, 0x1.76f5eb09628afp-56},
    {0x1.82a4a0182a4a0p-1, 0x1.5300000000000p+0, -0x1.0000000000000p-56, -0x1.1f8ff9e48a2f3p-2, 0x1.c9fdf9a0c4b07p-56},
    {0x1.83c977ab2beddp-1, 0x1.5200000000000p+0, -0x1.b000000000000p-56, -0x1.1c898c16999fbp-2, 0x1.0e5c62aff1c44p-60},
    {0x1.84f00c2780614p-1, 0x1.5100000000000p+0, 0x1.5000000000000p-55, -0x1.1980d2dd4236fp-2, -0x1.9d3d1b0e4d147p-56},
    {0x1.8618618618618p-1, 0x1.5000000000000p+0, -0x1.0000000000000p-54, -0x1.1675cababa60ep-2, -0x1.ce63eab883717p-61},
    {0x1.87427bcc092b9p-1, 0x1.4f00000000000p+0, 0x1.7000000000000p-57, -0x1.136870293a8b0p-2, -0x1.7b66298edd24ap-56},
    {0x1.87427bcc092b9p-1, 0x1.4f00000000000p+0, 0x1.7000000000000p-57, -0x1.136870293a8b0p-2, -0x1.7b66298edd24ap-56},
    {0x1.886e5f0abb04ap-1, 0x1.4e00000000000p+0, 0x1.1800000000000p-54, -0x1.1058bf9ae4ad5p-2, -0x1.89fa0ab4cb31dp-58},
    {0x1.899c0f601899cp-1, 0x1.4d00000000000p+0, -0x1.4000000000000p-57, -0x1.0d46b579ab74bp-2, -0x1.03ec81c3cbd92p-57},
    {0x1.8acb90f6bf3aap-1, 0x1.4c00000000000p+0, 0x1.e000000000000p-55, -0x1.0a324e27390e3p-2, -0x1.7dcfde8061c03p-56},
    {0x1.8bfce8062ff3ap-1, 0x1.4b00000000000p+0, -0x1.0000000000000p-60, -0x1.071b85fcd590dp-2, -0x1.d1707f97bde80p-58},
    {0x1.8d3018d3018d3p-1, 0x1.4a00000000000p+0, -0x1.0000000000000p-60, -0x1.0402594b4d041p-2, 0x1.28ec217a5022dp-57},
    {0x1.8e6527af1373fp-1, 0x1.4900000000000p+0, -0x1.2000000000000p-58, -0x1.00e6c45ad501dp-2, 0x1.cb9568ff6feadp-57},
    {0x1.8e6527af1373fp-1, 0x1.4900000000000p+0, -0x1.2000000000000p-58, -0x1.00e6c45ad501dp-2, 0x1.cb9568ff6feadp-57},
    {0x1.8f9c18f9c18fap-1, 0x1.4800000000000p+0, 0x1.4000000000000p-55, -0x1.fb9186d5e3e2bp-3, 0x1.caaae64f21acbp-57},
    {0x1.90d4f120190d5p-1, 0x1.4700000000000p+0, 0x1.3000000000000p-57, -0x1.f550a564b7b37p-3, -0x1.c5f6dfd018c37p-61},
    {0x1.920fb49d0e229p-1, 0x1.4600000000000p+0, 0x1.b000000000000p-56, -0x1.ef0adcbdc5936p-3, -0x1.48637950dc20dp-57},
    {0x1.934c67f9b2ce6p-1, 0x1.4500000000000p+0, -0x1.0000000000000p-60, -0x1.e8c0252aa5a60p-3, 0x1.6e03a39bfc89bp-59},
    {0x1.934c67f9b2ce6p-1, 0x1.4500000000000p+0, -0x1.0000000000000p-60, -0x1.e8c0252aa5a60p-3, 0x1.6e03a39bfc89bp-59},
    {0x1.948b0fcd6e9e0p-1, 0x1.4400000000000p+0, -0x1.0000000000000p-54, -0x1.e27076e2af2e6p-3, 0x1.61578001e0162p-59},
    {0x1.95cbb0be377aep-1, 0x1.4300000000000p+0, 0x1.1400000000000p-54, -0x1.dc1bca0abec7dp-3, -0x1.834c51998b6fcp-57},
    {0x1.970e4f80cb872p-1, 0x1.4200000000000p+0, -0x1.3800000000000p-54, -0x1.d5c216b4fbb91p-3, -0x1.6e443597e4d40p-57},
    {0x1.9852f0d8ec0ffp-1, 0x1.4100000000000p+0, -0x1.0400000000000p-55, -0x1.cf6354e09c5dcp-3, -0x1.239a07d55b695p-57},
    {0x1.9852f0d8ec0ffp-1, 0x1.4100000000000p+0, -0x1.0400000000000p-55, -0x1.cf6354e09c5dcp-3, -0x1.239a07d55b695p-57},
    {0x1.999999999999ap-1, 0x1.4000000000000p+0, 0x1.0000000000000p-54, -0x1.c8ff7c79a9a22p-3, 0x1.4f689f8434012p-57},
    {0x1.9ae24ea5510dap-1, 0x1.3f00000000000p+0, -0x1.6800000000000p-55, -0x1.c2968558c18c1p-3, 0x1.73dee38a3fb6bp-57},
    {0x1.9c2d14ee4a102p-1, 0x1.3e00000000000p+0, 0x1.f000000000000p-55, -0x1.bc286742d8cd6p-3, -0x1.4fce744870f55p-58},
    {0x1.9d79f176b682dp-1, 0x1.3d00000000000p+0, -0x1.1c00000000000p-55, -0x1.b5b519e8fb5a4p-3, -0x1.ba27fdc19e1a0p-57},
    {0x1.9d79f176b682dp-1, 0x1.3d00000000000p+0, -0x1.1c00000000000p-55, -0x1.b5b519e8fb5a4p-3, -0x1.ba27fdc19e1a0p-57},
    {0x1.9ec8e951033d9p-1, 0x1.3c00000000000p+0, -0x1.2000000000000p-56, -0x1.af3c94e80bff3p-3, 0x1.398cff3641985p-58},
    {0x1.a01a01a01a01ap-1, 0x1.3b00000000000p+0, -0x1.0000000000000p-60, -0x1.a8becfc882f19p-3, 0x1.e8c37918c39ebp-58},
    {0x1.a16d3f97a4b02p-1, 0x1.3a00000000000p+0, 0x1.d000000000000p-55, -0x1.a23bc1fe2b563p-3, -0x1.93711b07a998cp-59},
    {0x1.a16d3f97a4b02p-1, 0x1.3a00000000000p+0, 0x1.d000000000000p-55, -0x1.a23bc1fe2b563p-3, -0x1.93711b07a998cp-59},
    {0x1.a2c2a87c51ca0p-1, 0x1.3900000000000p+0, -0x1.8000000000000p-55, -0x1.9bb362e7dfb83p-3, -0x1.575e31f003e0cp-57},
    {0x1.a41a41a41a41ap-1, 0x1.3800000000000p+0, -0x1.4000000000000p-55, -0x1.9525a9cf456b4p-3, -0x1.d904c1d4e2e26p-57},
    {0x1.a574107688a4ap-1, 0x1.3700000000000p+0, -0x1.a000000000000p-57, -0x1.8e928de886d41p-3, 0x1.569d851a56770p-57},
    {0x1.a574107688a4ap-1, 0x1.3700000000000p+0, -0x1.a000000000000p-57, -0x1.8e928de886d41p-3, 0x1.569d851a56770p-57},
    {0x1.a6d01a6d01a6dp-1, 0x1.3600000000000p+0, -0x1.0000000000000p-60, -0x1.87fa06520c911p-3, 0x1.bf7fdbfa08d9ap-57},
    {0x1.a82e65130e159p-1, 0x1.3500000000000p+0, 0x1.b400000000000p-55, -0x1.815c0a14357ebp-3, 0x1.4be48073a0564p-58},
    {0x1.a82e65130e159p-1, 0x1.3500000000000p+0, 0x1.b400000000000p-55, -0x1.815c0a14357ebp-3, 0x1.4be48073a0564p-58},
    {0x1.a98ef606a63bep-1, 0x1.3400000000000p+0, 0x1.3000000000000p-54, -0x1.7ab890210d909p-3, -0x1.be36b2d6a0608p-59},
    {0x1.aaf1d2f87ebfdp-1, 0x1.3300000000000p+0, 0x1.9c00000000000p-55, -0x1.740f8f54037a5p-3, 0x1.b264062a84cdbp-58},
    {0x1.ac5701ac5701bp-1, 0x1.3200000000000p+0, 0x1.1800000000000p-55, -0x1.6d60fe719d21dp-3, 0x1.caae268ecd179p-57},
    {0x1.ac5701ac5701bp-1, 0x1.3200000000000p+0, 0x1.1800000000000p-55, -0x1.6d60fe719d21dp-3, 0x1.caae268ecd179p-57},
    {0x1.adbe87f94905ep-1, 0x1.3100000000000p+0, -0x1.0000000000000p-60, -0x1.66acd4272ad51p-3, 0x1.0900e4e1ea8b2p-58},
    {0x1.af286bca1af28p-1, 0x1.3000000000000p+0, -0x1.0000000000000p-54, -0x1.5ff3070a793d4p-3, 0x1.bc60efafc6f6ep-58},
    {0x1.af286bca1af28p-1, 0x1.3000000000000p+0, -0x1.0000000000000p-54, -0x1.5ff3070a793d4p-3, 0x1.bc60efafc6f6ep-58},
    {0x1.b094b31d922a4p-1, 0x1.2f00000000000p+0, 0x1.c000000000000p-57, -0x1.59338d9982086p-3, 0x1.65d22aa8ad7cfp-58},
    {0x1.b2036406c80d9p-1, 0x1.2e00000000000p+0, -0x1.0000000000000p-60, -0x1.526e5e3a1b438p-3, 0x1.746ff8a470d3ap-57},
    {0x1.b37484ad806cep-1, 0x1.2d00000000000p+0, 0x1.b000000000000p-56, -0x1.4ba36f39a55e5p-3, -0x1.68981bcc36756p-57},
    {0x1.b37484ad806cep-1, 0x1.2d00000000000p+0, 0x1.b000000000000p-56, -0x1.4ba36f39a55e5p-3, -0x1.68981bcc36756p-57},
    {0x1.b4e81b4e81b4fp-1, 0x1.2c00000000000p+0, 0x1.2800000000000p-54, -0x1.44d2b6ccb7d1ep-3, -0x1.9f4f6543e1f88p-57},
    {0x1.b65e2e3beee05p-1, 0x1.2b00000000000p+0, -0x1.4800000000000p-56, -0x1.3dfc2b0ecc62ap-3, 0x1.ab3a8e7d81017p-58},
    {0x1.b65e2e3beee05p-1, 0x1.2b00000000000p+0, -0x1.4800000000000p-56, -0x1.3dfc2b0ecc62ap-3, 0x1.ab3a8e7d81017p-58},
    {0x1.b7d6c3dda338bp-1, 0x1.2a00000000000p+0, -0x1.9000000000000p-56, -0x1.371fc201e8f74p-3, -0x1.de6cb62af18a0p-58},
    {0x1.b951e2b18ff23p-1, 0x1.2900000000000p+0, -0x1.9400000000000p-55, -0x1.303d718e47fd3p-3, 0x1.6b9c7d96091fap-63},
    {0x1.b951e2b18ff23p-1, 0x1.2900000000000p+0, -0x1.9400000000000p-55, -0x1.303d718e47fd3p-3, 0x1.6b9c7d96091fap-63},
    {0x1.bacf914c1bad0p-1, 0x1.2800000000000p+0, 0x1.0000000000000p-54, -0x1.29552f81ff523p-3, -0x1.301771c407dbfp-57},
    {0x1.bc4fd65883e7bp-1, 0x1.2700000000000p+0, -0x1.0c00000000000p-55, -0x1.2266f190a5acbp-3, -0x1.f547bf1809e88p-57},
    {0x1.bc4fd65883e7bp-1, 0x1.2700000000000p+0, -0x1.0c00000000000p-55, -0x1.2266f190a5acbp-3, -0x1.f547bf1809e88p-57},
    {0x1.bdd2b899406f7p-1, 0x1.2600000000000p+0, -0x1.5800000000000p-55, -0x1.1b72ad52f67a0p-3, -0x1.483023472cd74p-58},
    {0x1.bf583ee868d8bp-1, 0x1.2500000000000p+0, 0x1.7000000000000p-57, -0x1.14785846742acp-3, -0x1.a28813e3a7f07p-57},
    {0x1.bf583ee868d8bp-1, 0x1.2500000000000p+0, 0x1.7000000000000p-57, -0x1.14785846742acp-3, -0x1.a28813e3a7f07p-57},
    {0x1.c0e070381c0e0p-1, 0x1.2400000000000p+0, -0x1.0000000000000p-54, -0x1.0d77e7cd08e59p-3, -0x1.9a5dc5e9030acp-57},
    {0x1.c26b5392ea01cp-1, 0x1.2300000000000p+0, -0x1.6000000000000p-56, -0x1.0671512ca596ep-3, -0x1.50c647eb86499p-58},
    {0x1.c26b5392ea01cp-1, 0x1.2300000000000p+0, -0x1.6000000000000p-56, -0x1.0671512ca596ep-3, -0x1.50c647eb86499p-58},
    {0x1.c3f8f01c3f8f0p-1, 0x1.2200000000000p+0, -0x1.0000000000000p-56, -0x1.fec9131dbeabbp-4, 0x1.5746b9981b36cp-58},
    {0x1.c5894d10d4986p-1, 0x1.2100000000000p+0, 0x1.1800000000000p-55, -0x1.f0a30c01162a6p-4, -0x1.85f325c5bbacdp-58},
    {0x1.c5894d10d4986p-1, 0x1.2100000000000p+0, 0x1.1800000000000p-55, -0x1.f0a30c01162a6p-4, -0x1.85f325c5bbacdp-58},
    {0x1.c71c71c71c71cp-1, 0x1.2000000000000p+0, -0x1.0000000000000p-54, -0x1.e27076e2af2e6p-4, 0x1.61578001e0162p-60},
    {0x1.c71c71c71c71cp-1, 0x1.2000000000000p+0, -0x1.0000000000000p-54, -0x1.e27076e2af2e6p-4, 0x1.61578001e0162p-60},
    {0x1.c8b265afb8a42p-1, 0x1.1f00000000000p+0, -0x1.0000000000000p-60, -0x1.d4313d66cb35dp-4, -0x1.790dd951d90fap-58},
    {0x1.ca4b3055ee191p-1, 0x1.1e00000000000p+0, -0x1.0000000000000p-60, -0x1.c5e548f5bc743p-4, -0x1.5d617ef8161b1p-60},
    {0x1.ca4b3055ee191p-1, 0x1.1e00000000000p+0, -0x1.0000000000000p-60, -0x1.c5e548f5bc743p-4, -0x1.5d617ef8161b1p-60},
    {0x1.cbe6d9601cbe7p-1, 0x1.1d00000000000p+0, 0x1.5800000000000p-56, -0x1.b78c82bb0eda1p-4, -0x1.0878cf0327e21p-61},
    {0x1.cd85689039b0bp-1, 0x1.1c00000000000p+0, 0x1.a000000000000p-56, -0x1.a926d3a4ad563p-4, -0x1.942f48aa70ea9p-58},
    {0x1.cd85689039b0bp-1, 0x1.1c00000000000p+0, 0x1.a000000000000p-56, -0x1.a926d3a4ad563p-4, -0x1.942f48aa70ea9p-58},
    {0x1.cf26e5c44bfc6p-1, 0x1.1b00000000000p+0, -0x1.e000000000000p-57, -0x1.9ab42462033adp-4, 0x1.2099e1c184e8ep-59},
    {0x1.cf26e5c44bfc6p-1, 0x1.1b00000000000p+0, -0x1.e000000000000p-57, -0x1.9ab42462033adp-4, 0x1.2099e1c184e8ep-59},
    {0x1.d0cb58f6ec074p-1, 0x1.1a00000000000p+0, -0x1.c000000000000p-56, -0x1.8c345d6319b21p-4, 0x1.4a697ab3424a9p-61},
    {0x1.d272ca3fc5b1ap-1, 0x1.1900000000000p+0, -0x1.d800000000000p-55, -0x1.7da766d7b12cdp-4, 0x1.eeedfcdd94131p-58},
    {0x1.d272ca3fc5b1ap-1, 0x1.1900000000000p+0, -0x1.d800000000000p-55, -0x1.7da766d7b12cdp-4, 0x1.eeedfcdd94131p-58},
    {0x1.d41d41d41d41dp-1, 0x1.1800000000000p+0, -0x1.2000000000000p-55, -0x1.6f0d28ae56b4cp-4, 0x1.906d99184b992p-58},
    {0x1.d41d41d41d41dp-1, 0x1.1800000000000p+0, -0x1.2000000000000p-55, -0x1.6f0d28ae56b4cp-4, 0x1.906d99184b992p-58},
    {0x1.d5cac807572b2p-1, 0x1.1700000000000p+0, -0x1.0000000000000p-60, -0x1.60658a93750c4p-4, 0x1.388458ec21b6ap-58},
    {0x1.d77b654b82c34p-1, 0x1.1600000000000p+0, 0x1.e000000000000p-55, -0x1.51b073f06183fp-4, -0x1.a49e39a1a8be4p-58},
    {0x1.d77b654b82c34p-1, 0x1.1600000000000p+0, 0x1.e000000000000p-55, -0x1.51b073f06183fp-4, -0x1.a49e39a1a8be4p-58},
    {0x1.d92f2231e7f8ap-1, 0x1.1500000000000p+0, 0x1.4800000000000p-55, -0x1.42edcbea646f0p-4, -0x1.ddd4f935996c9p-59},
    {0x1.d92f2231e7f8ap-1, 0x1.1500000000000p+0, 0x1.4800000000000p-55, -0x1.42edcbea646f0p-4, -0x1.ddd4f935996c9p-59},
    {0x1.dae6076b981dbp-1, 0x1.1400000000000p+0, 0x1.c000000000000p-57, -0x1.341d7961bd1d1p-4, 0x1.b599f227becbbp-58},
    {0x1.dca01dca01dcap-1, 0x1.1300000000000p+0, -0x1.0000000000000p-60, -0x1.253f62f0a1417p-4, 0x1.c125963fc4cfdp-62},
    {0x1.dca01dca01dcap-1, 0x1.1300000000000p+0, -0x1.0000000000000p-60, -0x1.253f62f0a1417p-4, 0x1.c125963fc4cfdp-62},
    {0x1.de5d6e3f8868ap-1, 0x1.1200000000000p+0, -0x1.3000000000000p-55, -0x1.16536eea37ae1p-4, 0x1.79da3e8c22cdap-60},
    {0x1.de5d6e3f8868ap-1, 0x1.1200000000000p+0, -0x1.3000000000000p-55, -0x1.16536eea37ae1p-4, 0x1.79da3e8c22cdap-60},
    {0x1.e01e01e01e01ep-1, 0x1.1100000000000p+0, -0x1.0000000000000p-60, -0x1.075983598e471p-4, -0x1.80da5333c45b8p-59},
    {0x1.e01e01e01e01ep-1, 0x1.1100000000000p+0, -0x1.0000000000000p-60, -0x1.075983598e471p-4, -0x1.80da5333c45b8p-59},
    {0x1.e1e1e1e1e1e1ep-1, 0x1.1000000000000p+0, -0x1.0000000000000p-56, -0x1.f0a30c01162a6p-5, -0x1.85f325c5bbacdp-59},
    {0x1.e3a9179dc1a73p-1, 0x1.0f00000000000p+0, -0x1.0c00000000000p-55, -0x1.d276b8adb0b52p-5, -0x1.1e3c53257fd47p-61},
    {0x1.e3a9179dc1a73p-1, 0x1.0f00000000000p+0, -0x1.0c00000000000p-55, -0x1.d276b8adb0b52p-5, -0x1.1e3c53257fd47p-61},
    {0x1.e573ac901e574p-1, 0x1.0e00000000000p+0, 0x1.6000000000000p-55, -0x1.b42dd711971bfp-5, 0x1.eb9759c130499p-60},
    {0x1.e573ac901e574p-1, 0x1.0e00000000000p+0, 0x1.6000000000000p-55, -0x1.b42dd711971bfp-5, 0x1.eb9759c130499p-60},
    {0x1.e741aa59750e4p-1, 0x1.0d00000000000p+0, -0x1.b000000000000p-55, -0x1.95c830ec8e3ebp-5, -0x1.f5a0e80520bf2p-59},
    {0x1.e741aa59750e4p-1, 0x1.0d00000000000p+0, -0x1.b000000000000p-55, -0x1.95c830ec8e3ebp-5, -0x1.f5a0e80520bf2p-59},
    {0x1.e9131abf0b767p-1, 0x1.0c00000000000p+0, -0x1.6000000000000p-56, -0x1.77458f632dcfcp-5, -0x1.18d3ca87b9296p-59},
    {0x1.e9131abf0b767p-1, 0x1.0c00000000000p+0, -0x1.6000000000000p-56, -0x1.77458f632dcfcp-5, -0x1.18d3ca87b9296p-59},
    {0x1.eae807aba01ebp-1, 0x1.0b00000000000p+0, 0x1.9000000000000p-57, -0x1.58a5bafc8e4d5p-5, 0x1.ce55c2b4e2b72p-59},
    {0x1.ecc07b301ecc0p-1, 0x1.0a00000000000p+0, -0x1.0000000000000p-54, -0x1.39e87b9febd60p-5, 0x1.5bfa937f551bbp-59},
    {0x1.ecc07b301ecc0p-1, 0x1.0a00000000000p+0, -0x1.0000000000000p-54, -0x1.39e87b9febd60p-5, 0x1.5bfa937f551bbp-59},
    {0x1.ee9c7f8458e02p-1, 0x1.0900000000000p+0, 0x1.2000000000000p-57, -0x1.1b0d98923d980p-5, 0x1.e9ae889bac481p-60},
    {0x1.ee9c7f8458e02p-1, 0x1.0900000000000p+0, 0x1.2000000000000p-57, -0x1.1b0d98923d980p-5, 0x1.e9ae889bac481p-60},
    {0x1.f07c1f07c1f08p-1, 0x1.0800000000000p+0, 0x1.0000000000000p-55, -0x1.f829b0e783300p-6, -0x1.33e3f04f1ef23p-60},
    {0x1.f07c1f07c1f08p-1, 0x1.0800000000000p+0, 0x1.0000000000000p-55, -0x1.f829b0e783300p-6, -0x1.33e3f04f1ef23p-60},
    {0x1.f25f644230ab5p-1, 0x1.0700000000000p+0, -0x1.a000000000000p-58, -0x1.b9fc027af9198p-6, 0x1.0ae69229dc868p-64},
    {0x1.f25f644230ab5p-1, 0x1.0700000000000p+0, -0x1.a000000000000p-58, -0x1.b9fc027af9198p-6, 0x1.0ae69229dc868p-64},
    {0x1.f44659e4a4271p-1, 0x1.0600000000000p+0, -0x1.6800000000000p-55, -0x1.7b91b07d5b11bp-6, 0x1.5b602ace3a510p-60},
    {0x1.f44659e4a4271p-1, 0x1.0600000000000p+0, -0x1.6800000000000p-55, -0x1.7b91b07d5b11bp-6, 0x1.5b602ace3a510p-60},
    {0x1.f6310aca0dbb5p-1, 0x1.0500000000000p+0, -0x1.dc00000000000p-55, -0x1.3cea44346a575p-6, 0x1.0cb5a902b3a1cp-62},
    {0x1.f6310aca0dbb5p-1, 0x1.0500000000000p+0, -0x1.dc00000000000p-55, -0x1.3cea44346a575p-6, 0x1.0cb5a902b3a1cp-62},
    {0x1.f81f81f81f820p-1, 0x1.0400000000000p+0, 0x1.0000000000000p-54, -0x1.fc0a8b0fc03e4p-7, 0x1.83092c59642a1p-62},
    {0x1.f81f81f81f820p-1, 0x1.0400000000000p+0, 0x1.0000000000000p-54, -0x1.fc0a8b0fc03e4p-7, 0x1.83092c59642a1p-62},
    {0x1.fa11caa01fa12p-1, 0x1.0300000000000p+0, 0x1.b000000000000p-56, -0x1.7dc475f810a77p-7, 0x1.16d7687d3df21p-62},
    {0x1.fa11caa01fa12p-1, 0x1.0300000000000p+0, 0x1.b000000000000p-56, -0x1.7dc475f810a77p-7, 0x1.16d7687d3df21p-62},
    {0x1.fc07f01fc07f0p-1, 0x1.0200000000000p+0, -0x1.0000000000000p-56, -0x1.fe02a6b106789p-8, 0x1.e44b7e3711ebfp-67},
    {0x1.fc07f01fc07f0p-1, 0x1.0200000000000p+0, -0x1.0000000000000p-56, -0x1.fe02a6b106789p-8, 0x1.e44b7e3711ebfp-67},
    {0x1.fe01fe01fe020p-1, 0x1.0100000000000p+0, 0x1.0000000000000p-56, -0x1.ff00aa2b10bc0p-9, -0x1.2821ad5a6d353p-63},
    {0x1.fe01fe01fe020p-1, 0x1.0100000000000p+0, 0x1.0000000000000p-56, -0x1.ff00aa2b10bc0p-9, -0x1.2821ad5a6d353p-63},
    {0x1.0000000000000p+0, 0x1.0000000000000p+0, 0.0, 0.0, 0.0},
    {0x1.0101010101010p+0, 0x1.fe00000000000p-1, -0x1.0000000000000p-56, 0x1.0080559588b35p-8, 0x1.f96638cf63677p-62},
    {0x1.0204081020408p+0, 0x1.fc00000000000p-1, -0x1.0000000000000p-56, 0x1.010157588de71p-7, 0x1.46662d417ced0p-62},
    {0x1.03091b51f5e1ap+0, 0x1.fa00000000000p-1, -0x1.3800000000000p-54, 0x1.82448a388a2aap-7, 0x1.04b16137f09a0p-62},
    {0x1.0410410410410p+0, 0x1.f800000000000p-1, -0x1.0000000000000p-54, 0x1.0205658935847p-6, 0x1.27c8e8416e71fp-60},
    {0x1.04949cc1664c5p+0, 0x1.f700000000000p-1, -0x1.da00000000000p-54, 0x1.228fb1fea2e28p-6, -0x1.cd7b66e01c26dp-61},
    {0x1.059eea0727586p+0, 0x1.f500000000000p-1, -0x1.8400000000000p-54, 0x1.63d6178690bd6p-6, -0x1.8ed4d357c9c97p-64},
    {0x1.06ab59c7912fbp+0, 0x1.f300000000000p-1, -0x1.7e00000000000p-54, 0x1.a55f548c5c43fp-6, 0x1.ec1a5f86d41f9p-62},
    {0x1.07b9f29b8eae2p+0, 0x1.f100000000000p-1, 0x1.8400000000000p-54, 0x1.e72bf2813ce51p-6, 0x1.75b44595cab18p-60},
    {0x1.08cabb37565e2p+0, 0x1.ef00000000000p-1, -0x1.0000000000000p-60, 0x1.149e3e4005a8dp-5, -0x1.53482d1f9d7d7p-61},
    {0x1.09ddba6af8360p+0, 0x1.ed00000000000p-1, -0x1.0000000000000p-56, 0x1.35c8bfaa1306bp-5, -0x1.50830a65543a4p-63},
    {0x1.0af2f722eecb5p+0, 0x1.eb00000000000p-1, -0x1.b200000000000p-54, 0x1.5715c4c03ceefp-5, -0x1.bbf88ec501b56p-61},
    {0x1.0c0a7868b4171p+0, 0x1.e900000000000p-1, 0x1.b200000000000p-54, 0x1.788595a3577bap-5, 0x1.e5ef898b67923p-59},
    {0x1.0c9714fbcda3bp+0, 0x1.e800000000000p-1, 0x1.e000000000000p-55, 0x1.894aa149fb343p-5, 0x1.a8be97660a23dp-60},
    {0x1.0db20a88f4696p+0, 0x1.e600000000000p-1, 0x1.8800000000000p-54, 0x1.aaef2d0fb10fcp-5, 0x1.a353bb42e0addp-61},
    {0x1.0ecf56be69c90p+0, 0x1.e400000000000p-1, 0x1.0000000000000p-55, 0x1.ccb73cdddb2ccp-5, -0x1.e48fb0500efd4p-59},
    {0x1.0fef010fef011p+0, 0x1.e200000000000p-1, 0x1.0000000000000p-60, 0x1.eea31c006b87cp-5, -0x1.3e4fc93b7b66cp-59},
    {0x1.1111111111111p+0, 0x1.e000000000000p-1, -0x1.0000000000000p-56, 0x1.08598b59e3a07p-4, -0x1.dd7009902bf32p-58},
    {0x1.11a3019a74826p+0, 0x1.df00000000000p-1, -0x1.cc00000000000p-54, 0x1.10e45b3cae831p-4, -0x1.a4a128d192686p-58},
    {0x1.12c8b89edc0acp+0, 0x1.dd00000000000p-1, 0x1.f000000000000p-55, 0x1.2207b5c78549ep-4, -0x1.cc0fbce104eaap-58},
    {0x1.13f0e8d344724p+0, 0x1.db00000000000p-1, -0x1.a000000000000p-56, 0x1.333d7f8183f4bp-4, 0x1.a92afc8ef70b1p-58},
    {0x1.151b9a3fdd5c9p+0, 0x1.d900000000000p-1, 0x1.8400000000000p-55, 0x1.4485e03dbdfadp-4, 0x1.1ba349aadbc6ep-58},
    {0x1.15b1e5f75270dp+0, 0x1.d800000000000p-1, -0x1.0000000000000p-58, 0x1.4d3115d207eacp-4, 0x1.769f42c7842ccp-58},
    {0x1.16e0689427379p+0, 0x1.d600000000000p-1, 0x1.3000000000000p-56, 0x1.5e95a4d9791cbp-4, 0x1.f38745c5c450ap-58},
    {0x1.1811811811812p+0, 0x1.d400000000000p-1, 0x1.d000000000000p-54, 0x1.700d30aeac0e1p-4, -0x1.72566212cdd05p-61},
    {0x1.18ab083902bdbp+0, 0x1.d300000000000p-1, 0x1.0200000000000p-54, 0x1.78d02263d82d3p-4, 0x1.abca5b4fdb880p-58},
    {0x1.19e0119e0119ep+0, 0x1.d100000000000p-1, -0x1.0000000000000p-60, 0x1.8a6477a91dc29p-4, -0x1.fa83214904842p-59},
    {0x1.1b17c67f2bae3p+0, 0x1.cf00000000000p-1, 0x1.1a00000000000p-54, 0x1.9c0c32d4d2548p-4, 0x1.fb0be3ccc1532p-59},
    {0x1.1bb4a4046ed29p+0, 0x1.ce00000000000p-1, -0x1.0000000000000p-60, 0x1.a4e7640b1bc38p-4, -0x1.5b5ca203e4259p-58},
    {0x1.1cf06ada2811dp+0, 0x1.cc00000000000p-1, 0x1.c000000000000p-57, 0x1.b6ac88dad5b1cp-4, -0x1.0057eed1ca59fp-59},
    {0x1.1d8f5672e4abdp+0, 0x1.cb00000000000p-1, 0x1.be00000000000p-54, 0x1.bf968769fca11p-4, -0x1.cdc9f6f5f38c7p-59},
    {0x1.1ecf43c7fb84cp+0, 0x1.c900000000000p-1, -0x1.5000000000000p-55, 0x1.d179788219364p-4, 0x1.9daf7df76ad2ap-59},
    {0x1.2012012012012p+0, 0x1.c700000000000p-1, -0x1.0000000000000p-60, 0x1.e3707ee30487bp-4, 0x1.09ccecd579d99p-58},
    {0x1.20b470c67c0d9p+0, 0x1.c600000000000p-1, 0x1.ac00000000000p-54, 0x1.ec739830a1120p-4, -0x1.a2bf991780d3fp-59},
    {0x1.21fb78121fb78p+0, 0x1.c400000000000p-1, -0x1.0000000000000p-56, 0x1.fe89139dbd566p-4, -0x1.ac9f4215f9393p-58},
    {0x1.22a0122a0122ap+0, 0x1.c300000000000p-1, -0x1.0000000000000p-60, 0x1.03cdc0a51ec0dp-3, 0x1.39e2d3f8b7d10p-57},
    {0x1.23eb79717605bp+0, 0x1.c100000000000p-1, -0x1.9400000000000p-55, 0x1.0ce7ecdccc28dp-3, -0x1.692a0055dc959p-57},
    {0x1.2492492492492p+0, 0x1.c000000000000p-1, -0x1.0000000000000p-54, 0x1.1178e8227e47cp-3, -0x1.0e63a5f01c691p-58},
    {0x1.25e22708092f1p+0, 0x1.be00000000000p-1, -0x1.1000000000000p-56, 0x1.1aa2b7e23f72ap-3, -0x1.c6ef1d9b2ef7ep-59},
    {0x1.268b37cd60127p+0, 0x1.bd00000000000p-1, 0x1.9600000000000p-54, 0x1.1f3b925f25d41p-3, 0x1.62c9ef939ac5dp-59},
    {0x1.27dfa38a1ce4dp+0, 0x1.bb00000000000p-1, -0x1.8200000000000p-54, 0x1.28753bc11aba5p-3, -0x1.6394d9fa33311p-57},
    {0x1.288b01288b013p+0, 0x1.ba00000000000p-1, 0x1.9c00000000000p-54, 0x1.2d1610c86813ap-3, -0x1.499a3f25af95fp-58},
    {0x1.29e4129e4129ep+0, 0x1.b800000000000p-1, -0x1.c000000000000p-55, 0x1.365fcb0159016p-3, 0x1.7d411a5b944adp-58},
    {0x1.2a91c92f3c105p+0, 0x1.b700000000000p-1, -0x1.b400000000000p-55, 0x1.3b08b6757f2a9p-3, 0x1.70d6cdf05266cp-60},
    {0x1.2bef98e5a3711p+0, 0x1.b500000000000p-1, 0x1.4000000000000p-59, 0x1.4462b9dc9b3dcp-3, -0x1.629c46c186385p-58},
    {0x1.2c9fb4d812ca0p+0, 0x1.b400000000000p-1, 0x1.0000000000000p-54, 0x1.4913d8333b561p-3, -0x1.0d5604930f135p-58},
    {0x1.2e025c04b8097p+0, 0x1.b200000000000p-1, -0x1.0000000000000p-60, 0x1.527e5e4a1b58dp-3, -0x1.71a9682395bfdp-61},
    {0x1.2eb4ea1fed14bp+0, 0x1.b100000000000p-1, -0x1.2800000000000p-56, 0x1.5737cc9018cddp-3, 0x1.4f4d710fec38ep-57},
    {0x1.301c82ac40260p+0, 0x1.af00000000000p-1, -0x1.8000000000000p-55, 0x1.60b3100b09476p-3, -0x1.5b2623e05016bp-58},
    {0x1.30d190130d190p+0, 0x1.ae00000000000p-1, -0x1.0000000000000p-56, 0x1.6574ebe8c133ap-3, -0x1.d34f0f4621bedp-60},
    {0x1.3187758e9ebb6p+0, 0x1.ad00000000000p-1, -0x1.0000000000000p-60, 0x1.6a399dabbd383p-3, 0x1.96332bd4b341fp-57},
    {0x1.32f5ced6a1dfap+0, 0x1.ab00000000000p-1, -0x1.0000000000000p-60, 0x1.73cb9074fd14dp-3, -0x1.521a000b4cf01p-57},
    {0x1.33ae45b57bcb2p+0, 0x1.aa00000000000p-1, 0x1.a000000000000p-56, 0x1.7898d85444c73p-3, 0x1.ef8f6ebcfb201p-58},
    {0x1.3521cfb2b78c1p+0, 0x1.a800000000000p-1, -0x1.6000000000000p-55, 0x1.823c16551a3c2p-3, -0x1.1232ce70be781p-57},
    {0x1.35dce5f9f2af8p+0, 0x1.a700000000000p-1, -0x1.c000000000000p-56, 0x1.871213750e994p-3, 0x1.d685f35eea2a0p-57},
    {0x1.3698df3de0748p+0, 0x1.a600000000000p-1, 0x1.6000000000000p-54, 0x1.8beafeb38fe8cp-3, 0x1.55aa8b6997a40p-58},
    {0x1.3813813813814p+0, 0x1.a400000000000p-1, 0x1.a000000000000p-54, 0x1.95a5adcf7017fp-3, 0x1.142c507fb7a3dp-58},
    {0x1.38d22d366088ep+0, 0x1.a300000000000p-1, 0x1.a800000000000p-55, 0x1.9a8778debaa38p-3, 0x1.f47dfd871f87fp-57},
    {0x1.3991c2c187f63p+0, 0x1.a200000000000p-1, -0x1.6800000000000p-55, 0x1.9f6c407089664p-3, 0x1.35a19605e67efp-59},
    {0x1.3b13b13b13b14p+0, 0x1.a000000000000p-1, 0x1.0000000000000p-54, 0x1.a93ed3c8ad9e3p-3, 0x1.bcafa9de97203p-57},
    {0x1.3bd60d9232955p+0, 0x1.9f00000000000p-1, 0x1.9600000000000p-54, 0x1.ae2ca6f672bd4p-3, 0x1.ab5ca9eaa088ap-57},
    {0x1.3c995a47babe7p+0, 0x1.9e00000000000p-1, -0x1.b800000000000p-55, 0x1.b31d8575bce3dp-3, -0x1.6353ab386a94dp-57},
    {0x1.3e22cbce4a902p+0, 0x1.9c00000000000p-1, -0x1.9000000000000p-54, 0x1.bd087383bd8adp-3, 0x1.dd355f6a516d7p-60},
    {0x1.3ee8f42a5af07p+0, 0x1.9b00000000000p-1, 0x1.e800000000000p-56, 0x1.c2028ab17f9b4p-3, 0x1.f11aa3853a5f1p-57},
    {0x1.3fb013fb013fbp+0, 0x1.9a00000000000p-1, -0x1.0000000000000p-60, 0x1.c6ffbc6f00f71p-3, -0x1.8e58b2c57a4a5p-57},
    {0x1.40782d10e6566p+0, 0x1.9900000000000p-1, -0x1.4000000000000p-58, 0x1.cc000c9db3c52p-3, 0x1.53d154280394fp-57},
    {0x1.420b5265e5951p+0, 0x1.9700000000000p-1, -0x1.c800000000000p-56, 0x1.d60a17f903515p-3, -0x1.c0df841a71b7ap-57},
    {0x1.42d6625d51f87p+0, 0x1.9600000000000p-1, 0x1.a000000000000p-57, 0x1.db13db0d48940p-3, 0x1.aa11d49f96cb9p-58},
    {0x1.43a2730abee4dp+0, 0x1.9500000000000p-1, -0x1.7800000000000p-56, 0x1.e020cc6235ab5p-3, 0x1.fea48dd7b81d1p-58},
    {0x1.446f86562d9fbp+0, 0x1.9400000000000p-1, 0x1.c000000000000p-57, 0x1.e530effe71012p-3, 0x1.2276041f43042p-59},
    {0x1.460cbc7f5cf9ap+0, 0x1.9200000000000p-1, -0x1.6000000000000p-56, 0x1.ef5ade4dcffe6p-3, -0x1.08ab2ddc708a0p-58},
    {0x1.46dce34596066p+0, 0x1.9100000000000p-1, -0x1.d000000000000p-56, 0x1.f474b134df229p-3, -0x1.27c77ded76aadp-58},
    {0x1.47ae147ae147bp+0, 0x1.9000000000000p-1, 0x1.8000000000000p-56, 0x1.f991c6cb3b379p-3, 0x1.f665066f980a2p-57},
    {0x1.4880522014880p+0, 0x1.8f00000000000p-1, -0x1.0000000000000p-54, 0x1.feb2233ea07cdp-3, 0x1.8de00938b4c40p-61},
    {0x1.4a27fad76014ap+0, 0x1.8d00000000000p-1, -0x1.f000000000000p-56, 0x1.047e60cde83b8p-2, -0x1.0779634061cbcp-56},
    {0x1.4afd6a052bf5bp+0, 0x1.8c00000000000p-1, 0x1.8800000000000p-54, 0x1.07138604d5862p-2, 0x1.cdb16ed4e9138p-56},
    {0x1.4bd3edda68fe1p+0, 0x1.8b00000000000p-1, 0x1.5800000000000p-56, 0x1.09aa572e6c6d4p-2, 0x1.43c2e68684d53p-57},
    {0x1.4cab88725af6ep+0, 0x1.8a00000000000p-1, -0x1.6800000000000p-54, 0x1.0c42d676162e3p-2, 0x1.162c79d5d11eep-58},
    {0x1.4d843bedc2c4cp+0, 0x1.8900000000000p-1, 0x1.5800000000000p-54, 0x1.0edd060b78081p-2, -0x1.92b49ef282b09p-57},
    {0x1.4f38f62dd4c9bp+0, 0x1.8700000000000p-1, 0x1.7a00000000000p-54, 0x1.14167ef367783p-2, 0x1.e0936abd4fa6ep-62},
    {0x1.5015015015015p+0, 0x1.8600000000000p-1, -0x1.0000000000000p-60, 0x1.16b5ccbacfb73p-2, 0x1.66fbd28b40935p-56},
    {0x1.50f22e111c4c5p+0, 0x1.8500000000000p-1, -0x1.4e00000000000p-54, 0x1.1956d3b9bc2fap-2, 0x1.7b9d68d50a15dp-56},
    {0x1.51d07eae2f815p+0, 0x1.8400000000000p-1, -0x1.6000000000000p-56, 0x1.1bf99635a6b95p-2, -0x1.12aeb84249223p-57},
    {0x1.52aff56a8054bp+0, 0x1.8300000000000p-1, 0x1.8400000000000p-55, 0x1.1e9e1678899f4p-2, 0x1.512c3749a1e4ep-56},
    {0x1.5390948f40febp+0, 0x1.8200000000000p-1, 0x1.5800000000000p-55, 0x1.214456d0eb8d4p-2, 0x1.f7ae91aeba60ap-57},
    {0x1.54725e6bb82fep+0, 0x1.8100000000000p-1, -0x1.0000000000000p-60, 0x1.23ec5991eba49p-2, 0x1.bb75d1addf870p-60},
    {0x1.56397ba7c52e2p+0, 0x1.7f00000000000p-1, 0x1.e000000000000p-57, 0x1.2941afb186b7cp-2, -0x1.856e61c515740p-57},
    {0x1.571ed3c506b3ap+0, 0x1.7e00000000000p-1, 0x1.1800000000000p-54, 0x1.2bef07cdc9354p-2, -0x1.82dad7fd86088p-56},
    {0x1.5805601580560p+0, 0x1.7d00000000000p-1, -0x1.0000000000000p-56, 0x1.2e9e2bce12286p-2, 0x1.8251a3b83d97ap-62},
    {0x1.58ed2308158edp+0, 0x1.7c00000000000p-1, -0x1.a000000000000p-56, 0x1.314f1e1d35ce4p-2, -0x1.3d69909e5c3dcp-56},
    {0x1.59d61f123ccaap+0, 0x1.7b00000000000p-1, -0x1.4800000000000p-55, 0x1.3401e12aecba1p-2, -0x1.cd55b8a4746c0p-58},
    {0x1.5ac056b015ac0p+0, 0x1.7a00000000000p-1, -0x1.0000000000000p-54, 0x1.36b6776be1117p-2, -0x1.324f0e883858ep-58},
    {0x1.5babcc647fa91p+0, 0x1.7900000000000p-1, -0x1.dc00000000000p-55, 0x1.396ce359bbf54p-2, -0x1.ce2b31b31e8b0p-58},
    {0x1.5c9882b931057p+0, 0x1.7800000000000p-1, -0x1.c000000000000p-56, 0x1.3c25277333184p-2, -0x1.2ad27e50a8ec6p-56},
    {0x1.5d867c3ece2a5p+0, 0x1.7700000000000p-1, -0x1.3400000000000p-55, 0x1.3edf463c1683ep-2, 0x1.83d680d3c1084p-56},
    {0x1.5e75bb8d015e7p+0, 0x1.7600000000000p-1, -0x1.0c00000000000p-54, 0x1.419b423d5e8c7p-2, 0x1.0dbb243827392p-57},
    {0x1.5f66434292dfcp+0, 0x1.7500000000000p-1, 0x1.6000000000000p-56, 0x1.44591e0539f49p-2, -0x1.2b125247b0fa5p-56},
    {0x1.614b36831ae94p+0, 0x1.7300000000000p-1, 0x1.f000000000000p-55, 0x1.49da7f3bcc41fp-2, -0x1.9964a168ccacap-57},
    {0x1.623fa77016240p+0, 0x1.7200000000000p-1, 0x1.0000000000000p-54, 0x1.4c9e09e172c3cp-2, -0x1.123615b147a5dp-58},
    {0x1.63356b88ac0dep+0, 0x1.7100000000000p-1, -0x1.0000000000000p-60, 0x1.4f637ebba9810p-2, -0x1.58cb3124b9245p-56},
    {0x1.642c8590b2164p+0, 0x1.7000000000000p-1, -0x1.0000000000000p-55, 0x1.522ae0738a3d8p-2, -0x1.8f7e9b38a6979p-57},
    {0x1.6524f853b4aa3p+0, 0x1.6f00000000000p-1, -0x1.4c00000000000p-55, 0x1.54f431b7be1a9p-2, -0x1.aacfdbbdab914p-56},
    {0x1.661ec6a5122f9p+0, 0x1.6e00000000000p-1, -0x1.0000000000000p-60, 0x1.57bf753c8d1fbp-2, -0x1.0908d15f88b63p-57},
    {0x1.6719f3601671ap+0, 0x1.6d00000000000p-1, 0x1.2000000000000p-57, 0x1.5a8cadbbedfa1p-2, -0x1.e6c2bdfb3e037p-58},
    {0x1.6816816816817p+0, 0x1.6c00000000000p-1, 0x1.6800000000000p-54, 0x1.5d5bddf595f30p-2, -0x1.6541148cbb8a2p-56},
    {0x1.691473a88d0c0p+0, 0x1.6b00000000000p-1, 0x1.0000000000000p-55, 0x1.602d08af091ecp-2, -0x1.6e8920c09b73fp-58},
};
/* 2/pi; pi/2 = PIO2_1 + PIO2_2 + PIO2_3 (53 bits each); pi, 1/6, 1/24 in dd */
static const double TWO_OVER_PI = 0x1.45f306dc9c883p-1;
static const double PIO2_1 = 0x1.921fb54442d18p+0;
static const double PIO2_2 = 0x1.1a62633145c07p-54;
static const double PIO2_3 = -0x1.f1976b7ed8fbcp-110;
static const double PI_HI = 0x1.921fb54442d18p+1;
static const double PI_LO = 0x1.1a62633145c07p-53;
/* 64 zero bits, then the first 1216 fraction bits of 2/pi (0.101000101111...) */
static const uint32_t TWO_OVER_PI_BITS[40] = {
    0x00000000u, 0x00000000u, 0xa2f9836eu, 0x4e441529u, 0xfc2757d1u, 0xf534ddc0u,
    0xdb629599u, 0x3c439041u, 0xfe5163abu, 0xdebbc561u, 0xb7246e3au, 0x424dd2e0u,
    0x06492eeau, 0x09d1921cu, 0xfe1deb1cu, 0xb129a73eu, 0xe88235f5u, 0x2ebb4484u,
    0xe99c7026u, 0xb45f7e41u, 0x3991d639u, 0x835339f4u, 0x9c845f8bu, 0xbdf9283bu,
    0x1ff897ffu, 0xde05980fu, 0xef2f118bu, 0x5a0a6d1fu, 0x6d367ecfu, 0x27cb09b7u,
    0x4f463f66u, 0x9e5fea2du, 0x7527bac7u, 0xebe5f17bu, 0x3d0739f7u, 0x8a5292eau,
    0x6bfb5fb1u, 0x1f8d5d08u, 0x56033046u, 0xfc7b6babu,
};
/* Taylor coefficients of atan at c = j/32, j = 0..32: a0 hi, a0 lo, a1 hi, a1 lo, a2 .. a11 */
static const double ATAN_T[33][14] = {
    {0.0, 0.0, 0x1.0000000000000p+0, 0.0, 0.0, -0x1.5555555555555p-2, 0.0,
     0x1.999999999999ap-3, 0.0, -0x1.2492492492492p-3, 0.0, 0x1.c71c71c71c71cp-4, 0.0, -0x1.745d1745d1746p-4},
    {0x1.ffd55bba97625p-6, -0x1.5ec431444912cp-60, 0x1.ff801ff801ff8p-1, 0x1.ff801ff801ff8p-61, -0x1.ff005fe009fd0p-6, -0x1.535694c03bea0p-2, 0x1.fd81bf106dd29p-6,
     0x1.93a0945cb009fp-3, -0x1.fb5a9137ef3f6p-6, -0x1.1ca138b1f15e5p-3, 0x1.f88c52a3243fcp-6, 0x1.b3531eb58605ap-4, -0x1.f518e2cc41b0ap-6, -0x1.5cb7623d6be95p-4},
    {0x1.ff55bb72cfdeap-5, -0x1.c934d86d23f1dp-60, 0x1.fe01fe01fe020p-1, -0x1.fe01fe01fe020p-57, -0x1.fc05f809f40dfp-5, -0x1.4d69303ba878bp-2, 0x1.f61bc46d4b167p-5,
     0x1.82084cab634d0p-3, -0x1.eda84feb05beap-5, -0x1.057e3669247d6p-3, 0x1.e2c2b10d370ecp-5, 0x1.7a77ef4ff3f8fp-4, -0x1.d5879be0af0e6p-5, -0x1.19e08bda4081ap-4},
    {0x1.7ee182602f10fp-4, -0x1.cfb654c0c3d98p-58, 0x1.fb8a096acfaccp-1, -0x1.2962e18495af3p-55, -0x1.7956846635c89p-4, -0x1.43b8f2037b997p-2, 0x1.6f8857900c4eep-4,
     0x1.65c1f4409ba0ep-3, -0x1.61b651d176e0cp-4, -0x1.c24738ad65152p-4, 0x1.5033f7bc246c1p-4, 0x1.239e96db30b46p-4, -0x1.3b66af01bca60p-4, -0x1.6e739fc46cb43p-5},
    {0x1.fd5ba9aac2f6ep-4, -0x1.cd37686760c17p-59, 0x1.f81f81f81f820p-1, -0x1.f81f81f81f820p-55, -0x1.f05e09d0dc11bp-4, -0x1.368c3aa76e1d7p-2, 0x1.d9b16b391c2e3p-4,
     0x1.4048994488c86p-3, -0x1.ba55da98401c8p-4, -0x1.652e4e5127e64p-4, 0x1.93943442e53aep-4, 0x1.7275386286f75p-5, -0x1.66ee6cd9fe96fp-4, -0x1.1398adddc4296p-6},
    {0x1.3d6eee8c6626cp-3, 0x1.61a3b0ce9281bp-57, 0x1.f3cc435b0713cp-1, 0x1.1d0a7e69ea094p-55, -0x1.30eddb7d169f0p-3, -0x1.264053fd62b3cp-2, 0x1.1b795e8e57ee3p-3,
     0x1.1381bbe93b8e5p-3, -0x1.fd07f394e1bf7p-4, -0x1.f634c37bb5315p-5, 0x1.b7b30e501e57bp-4, 0x1.1dae120503792p-6, -0x1.6afc07ec85d9bp-4, 0x1.5cf7fdd8fb793p-7},
    {0x1.7b97b4bce5b02p-3, 0x1.347b0b4f881cap-58, 0x1.ee9c7f8458e02p-1, -0x1.163807ba71fe1p-57, -0x1.665c226d69eebp-3, -0x1.1344bb737e8f3p-2, 0x1.42aca8b929b0bp-3,
     0x1.c32d8f683981cp-4, -0x1.13e9ad22d5eccp-3, -0x1.17f3ed35c8c33p-5, 0x1.bc2ee2a73307ep-4, -0x1.2ee042bddc834p-7, -0x1.4aef3c93c1534p-4, 0x1.15d2688d29055p-5},
    {0x1.b90d7529260a2p-3, 0x1.17b10d2e0e5abp-61, 0x1.e89e6b5ccf172p-1, 0x1.20357153be26ap-55, -0x1.980467f79bfd6p-3, -0x1.fc2b8650d32f4p-3, 0x1.61d22d625e475p-3,
     0x1.599799e54f300p-4, -0x1.1d3b0365c2b85p-3, -0x1.f6cc90afb6b97p-8, 0x1.a3c9c28035c12p-4, -0x1.08f0d8331488ap-5, -0x1.0eb751c5fcd04p-4, 0x1.9c610d0ffeb12p-5},
    {0x1.f5b75f92c80ddp-3, 0x1.8ab6e3cf7afbdp-57, 0x1.e1e1e1e1e1e1ep-1, 0x1.e1e1e1e1e1e1ep-57, -0x1.c5894d10d4986p-3, -0x1.ce6de0253d27ep-3, 0x1.78a3a08d88b02p-3,
     0x1.dd5f26a622b44p-5, -0x1.1b1faecd7c4e0p-3, 0x1.0fc3e1fc8b549p-6, 0x1.73ba725728acfp-4, -0x1.9a753eeba051fp-5, -0x1.81f0251c71d2ap-5, 0x1.e12e8a40eddc5p-5},
    {0x1.18bf5a30bf178p-2, 0x1.30ca4748b1bf9p-57, 0x1.da7801da7801ep-1, -0x1.61ff8961ff896p-55, -0x1.eea659814cb11p-3, -0x1.9e5aef76f9fa1p-3, 0x1.872ffdf090624p-3,
     0x1.0d08b83fe02bcp-5, -0x1.0ee4231b98637p-3, 0x1.320e65b309f28p-5, 0x1.32c0e755cbc43p-4, -0x1.f8dca5dea1ddbp-5, -0x1.b3f437b8c43d8p-6, 0x1.e6159543de1c2p-5},
    {0x1.362773707ebccp-2, -0x1.963a544b672d8p-57, 0x1.d272ca3fc5b1ap-1, 0x1.ae01d272ca3fcp-55, -0x1.0997e8aec9d8ep-2, -0x1.6cf6666d5c0ffp-3, 0x1.8dd1e8f2617b5p-3,
     0x1.2483b33966883p-7, -0x1.f495d2b05b16bp-4, 0x1.b9096074fdeafp-5, 0x1.d05719c4605c9p-5, -0x1.11c35280318fdp-4, -0x1.ceb9120a724bep-8, 0x1.b60f6fd14274cp-5},
    {0x1.530ad9951cd4ap-2, -0x1.2566480884082p-57, 0x1.c9e4b91ff8d87p-1, -0x1.723ff1b0da370p-56, -0x1.1988d432f5908p-2, -0x1.3b3493403e07cp-3, 0x1.8d22997d0e938p-3,
     -0x1.a3464c2fe9cdep-7, -0x1.beb3fefb6f244p-4, 0x1.0ce5a39e67c0bp-4, 0x1.35eab93b4fb73p-5, -0x1.0fbaef4d86f78p-4, 0x1.3bfddd37ba6b1p-7, 0x1.61811650e994bp-5},
    {0x1.6f61941e4def1p-2, -0x1.c63aae6f6e918p-56, 0x1.c0e070381c0e0p-1, 0x1.c0e070381c0e0p-55, -0x1.2726dd135c174p-2, -0x1.09f37b38cc8cfp-3, 0x1.85eacd7da413cp-3,
     -0x1.04d6980fcc815p-5, -0x1.8054c1df326f9p-4, 0x1.2a47e082bda60p-4, 0x1.446397091d5a4p-6, -0x1.f5961e072e48cp-5, 0x1.6e2448b00bbfdp-6, 0x1.f4b8bee96ffadp-6},
    {0x1.8b24d394a1b25p-2, 0x1.b6d0ba3748fa8p-56, 0x1.b77861d9cdc98p-1, -0x1.2e22c345bd7a8p-57, -0x1.327cb9d57b8f5p-2, -0x1.b3ebc8761b154p-4, 0x1.7913279f68c54p-3,
     -0x1.888285872d73cp-5, -0x1.3d7cd567be750p-4, 0x1.361c00a24fc71p-4, 0x1.e4b7a46aa98b6p-9, -0x1.b0d643bad3a76p-5, 0x1.f5beada74e507p-6, 0x1.21d654dfd55a7p-6},
    {0x1.a64eec3cc23fdp-2, -0x1.24dec1b50b7ffp-56, 0x1.adbe87f94905ep-1, 0x1.adbe87f94905ep-61, -0x1.3b9d8eab54af9p-2, -0x1.57c09645a7f9ep-4, 0x1.67953180938f2p-3,
     -0x1.f2d8bff0ea012p-5, -0x1.f388166c7250cp-5, 0x1.32c44c95ff694p-4, -0x1.3f3f025d7ff49p-7, -0x1.5c6d1b848e1d1p-5, 0x1.1be53ebc410dcp-5, 0x1.8dd96f500e877p-8},
    {0x1.c0db4c94ec9f0p-2, -0x1.cc1ce70934c34p-56, 0x1.a3c4268881898p-1, 0x1.f907fe5c3bd97p-55, -0x1.42a378d38076dp-2, -0x1.006f45a36f1bdp-4, 0x1.526def7221a2ap-3,
     -0x1.220d267b0229ap-4, -0x1.7056dc74d0c66p-5, 0x1.2330d0ff472e2p-4, -0x1.4a5e99cb74216p-6, -0x1.02821992b9e1fp-5, 0x1.1f2a84fa0a7c8p-5, -0x1.b3fe8c8764f6ap-9},
    {0x1.dac670561bb4fp-2, 0x1.a2b7f222f65e2p-56, 0x1.999999999999ap-1, -0x1.999999999999ap-55, -0x1.47ae147ae147bp-2, -0x1.5d867c3ece2a5p-5, 0x1.3a92a30553261p-3,
     -0x1.3ec460ed80a18p-4, -0x1.ec21b514d88d8p-6, 0x1.0a849f929a833p-4, -0x1.c2f8b88dfb80cp-6, -0x1.56a498245bf09p-6, 0x1.0ba9908c71945p-5, -0x1.4a1a76eff2a30p-7},
    {0x1.f40dd0b541418p-2, -0x1.a3992dc382a23p-57, 0x1.8f4e2f2efd135p-1, -0x1.4c3c0d4218911p-56, -0x1.4ae10df24b2d1p-2, -0x1.8d31fd7365f3fp-6, 0x1.20e80b7567664p-3,
     -0x1.5092724d80dddp-4, -0x1.100881b0516abp-6, 0x1.d797e4a356567p-5, -0x1.065f8e14758edp-5, -0x1.7338f73d2f6bbp-7, 0x1.d1d2295d62336p-6, -0x1.d0efba5dbee09p-7},
    {0x1.0657e94db30d0p-1, -0x1.d5b495f6349e6p-56, 0x1.84f00c2780614p-1, -0x1.fe7b0ff3d87fap-56, -0x1.4c62cb562c625p-2, -0x1.e6495b3a4bcb7p-8, 0x1.063c2f78c0dc4p-3,
     -0x1.58b78459eb443p-4, -0x1.41c831386e6b4p-8, 0x1.938d6944ff706p-5, -0x1.16d9966ad4037p-5, -0x1.a9b1a01fc736ap-9, 0x1.7bd993ed938c9p-6, -0x1.06093f9b3e121p-6},
    {0x1.1255d9bfbd2a9p-1, -0x1.2bdaee1c0ee35p-58, 0x1.7a8c1b5b1ffa1p-1, 0x1.73e4a4e005ea3p-55, -0x1.4c5b37fead5b8p-2, 0x1.fcb3101e4c970p-8, 0x1.d6850f983ecf1p-4,
     -0x1.5896c532f49b6p-4, 0x1.432e2eaefcf7fp-8, 0x1.4d8efe1db38f0p-5, -0x1.16a6a7c5c9defp-5, 0x1.9a7427b6fe5d0p-9, 0x1.21176c5fd4aeep-6, -0x1.05c74b2b8733ap-6},
    {0x1.1e00babdefeb4p-1, -0x1.928df287a668fp-58, 0x1.702e05c0b8170p-1, 0x1.702e05c0b8170p-56, -0x1.4af2b78215a76p-2, 0x1.5d0b7e9e4a9d0p-6, 0x1.a1247ca629942p-4,
     -0x1.519e1100385b4p-4, 0x1.a759232616ed8p-7, 0x1.09494cda1223ap-5, -0x1.09bb9a5a5c251p-5, 0x1.ff915f489d8bap-8, 0x1.948ec86fd3040p-7, -0x1.e1149706d612cp-7},
    {0x1.2958e59308e31p-1, -0x1.09e73b0c6c087p-56, 0x1.65e032538713cp-1, -0x1.0139242c09163p-57, -0x1.485142f6d4575p-2, 0x1.104979386fd1dp-5, 0x1.6d4c43fc6c180p-4,
     -0x1.4532a7ca4cfd0p-4, 0x1.3991d90eb1d30p-6, 0x1.92de946163051p-6, -0x1.e7c762de874ffp-6, 0x1.65806fc0c1cb2p-7, 0x1.f4ac3b1bed19fp-8, -0x1.9d3bc247759c4p-7},
    {0x1.345f01cce37bbp-1, 0x1.1021137c71102p-55, 0x1.5babcc647fa91p-1, 0x1.4339b8056eaf3p-55, -0x1.449db094286d0p-2, 0x1.655caac4cf102p-5, 0x1.3bbbd2933dd9cp-4,
     -0x1.34a2f9636afc9p-4, 0x1.84d71a2400f6fp-6, 0x1.1f9acfcc53cabp-6, -0x1.b0ff09ec31ef1p-6, 0x1.9eee3b1615b05p-7, 0x1.e70ef159fe3f0p-9, -0x1.4de1f6d3fe18cp-7},
    {0x1.3f13fb89e96f4p-1, 0x1.ecf8b492644f0p-56, 0x1.5198cf0ab6f99p-1, 0x1.1b8755e1ffabap-56, -0x1.3ffd23da059f4p-2, 0x1.ae63f4c5d36dcp-5, 0x1.0d00c1b178adap-4,
     -0x1.211d261093929p-4, 0x1.b874b30c5dd59p-6, 0x1.75a50b0b899edp-7, -0x1.74c2b9c404912p-6, 0x1.b4803d3249a4dp-7, 0x1.4e5e3e11efa33p-11, -0x1.fafc209ce4eeap-8},
    {0x1.4978fa3269ee1p-1, 0x1.2419a87f2a458p-56, 0x1.47ae147ae147bp-1, -0x1.eb851eb851eb8p-57, -0x1.3a92a30553261p-2, 0x1.ec21b514d88d8p-5, 0x1.c2f8b88dfb80cp-5,
     -0x1.0ba9908c71945p-4, 0x1.d7b0c3d79f13fp-6, 0x1.95393357dfc67p-8, -0x1.378223aa97829p-6, 0x1.aec90a8b90db0p-7, -0x1.a9b62ef307e0dp-10, -0x1.664465569f4b2p-8},
    {0x1.538f57b89061fp-1, -0x1.1bb74abda520cp-55, 0x1.3df1682b78014p-1, -0x1.074bea43ff610p-56, -0x1.347ecdb5be2e4p-2, 0x1.0fb5da3a11be4p-4, 0x1.72d3716778170p-5,
     -0x1.ea517d4cdbd49p-5, 0x1.e5e106bc61b6fp-6, 0x1.ee0afd0517524p-10, -0x1.f90384f2ec799p-7, 0x1.95bc2a9aaa5bbp-7, -0x1.9db547a33f95fp-9, -0x1.cba7bc4797fa6p-9},
    {0x1.5d58987169b18p-1, 0x1.0028e4bc5e7cap-57, 0x1.34679ace01346p-1, 0x1.e6b3804d19e6bp-55, -0x1.2ddfb03913da2p-2, 0x1.2491307b46905p-4, 0x1.29c7e4b96b773p-5,
     -0x1.bca781f071f44p-5, 0x1.e63cec4b7b7c4p-6, -0x1.9529a125f35b0p-10, -0x1.8bf43ed369b2bp-7, 0x1.703bac97185cdp-7, -0x1.0b2d44f8f2b6ep-8, -0x1.f4d84d0fe47e4p-10},
    {0x1.66d663923e087p-1, -0x1.6ea6febe8bbbap-56, 0x1.2b14974aea886p-1, 0x1.68ffda9d6d16ap-55, -0x1.26d0aed65571ep-2, 0x1.3514c8be1339fp-4, 0x1.cfb0b300f8f9bp-6,
     -0x1.8f7ccf34b004fp-5, 0x1.dbbe51bd3bde0p-6, -0x1.126379bf7dcebp-8, -0x1.2a84ea146e5b2p-7, 0x1.43e5e05f2718ep-7, -0x1.27b2a6e3d62b3p-8, -0x1.64f7f3c0c1933p-11},
    {0x1.700a7c5784634p-1, -0x1.8c34d25aadef6p-56, 0x1.21fb78121fb78p-1, 0x1.21fb78121fb78p-57, -0x1.1f6a8499e4889p-2, 0x1.41b15e5decb17p-4, 0x1.59bc940a374b5p-6,
     -0x1.63b54400d3c9ap-5, 0x1.c90e857717232p-6, -0x1.91f786bfa704ep-8, -0x1.abfbc643da6ddp-8, 0x1.15112a418ed31p-7, -0x1.2c6398bf559bfp-8, 0x1.bc33da0e1a7acp-13},
    {0x1.78f6bbd5d315ep-1, 0x1.406a089803740p-55, 0x1.191e9c35424cap-1, -0x1.fa3c1f4be863fp-55, -0x1.17c35177d9a85p-2, 0x1.4ad44144fffaep-4, 0x1.e2516fb2b5523p-7,
     -0x1.39f90aa1cc641p-5, 0x1.b07d185304289p-6, -0x1.ea930756fd193p-8, -0x1.1d352e2a9a0dep-8, 0x1.cdcb1886fc912p-8, -0x1.2054c036bffbap-8, 0x1.ab36cae16ccfdp-11},
    {0x1.819d0b7158a4dp-1, -0x1.bf76229d3b917p-56, 0x1.107fbbe011080p-1, -0x1.107fbbe011080p-55, -0x1.0feeb40894fcdp-2, 0x1.50e5afb9125f7p-4, 0x1.2a7c2843ba55ap-7,
     -0x1.12bd24b4ae875p-5, 0x1.93fe0f3b1b1eep-6, -0x1.1156dd4c2083bp-7, -0x1.4f63b0c35aa9cp-9, 0x1.770d0e5d0462fp-8, -0x1.097172647f464p-8, 0x1.35f7b3aae063cp-10},
    {0x1.89ff5ff57f1f8p-1, -0x1.55b9a5e177a1bp-55, 0x1.081ffbdf80108p-1, 0x1.ffbdf80108200p-57, -0x1.07fdeba010928p-2, 0x1.5447b0136e69fp-4, 0x1.149fc55103947p-8,
     -0x1.dc97bfbe9a2eep-6, 0x1.752d4b08adda9p-6, -0x1.202e8b540d106p-7, -0x1.25de5859de3e9p-10, 0x1.2886c4afd9f21p-8, -0x1.d8d6f1ff313bcp-9, 0x1.66a66fcf52c00p-10},
    {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55, 0x1.0000000000000p-1, 0.0, -0x1.0000000000000p-2, 0x1.5555555555555p-4, 0.0,
     -0x1.999999999999ap-6, 0x1.5555555555555p-6, -0x1.2492492492492p-7, 0.0, 0x1.c71c71c71c71cp-9, -0x1.999999999999ap-9, 0x1.745d1745d1746p-10},
};
/* Taylor coefficients of asin at c = j/32, j = 0..16: a0 hi, a0 lo, a1 hi, a1 lo, a2 .. a12 */
static const double ASIN_T[17][15] = {
    {0.0, 0.0, 0x1.0000000000000p+0, 0.0, 0.0, 0x1.5555555555555p-3, 0.0,
     0x1.3333333333333p-4, 0.0, 0x1.6db6db6db6db7p-5, 0.0, 0x1.f1c71c71c71c7p-6, 0.0, 0x1.6e8ba2e8ba2e9p-6, 0.0},
    {0x1.000aabde0b9c8p-5, 0x1.d6d94551be3e9p-61, 0x1.0020060140461p+0, -0x1.e3194a6d70f37p-59, 0x1.00601e08c276bp-6, 0x1.56d61da71d91fp-3, 0x1.8190f57651b41p-7,
     0x1.36f709ca192f4p-4, 0x1.428fecb2dd781p-7, 0x1.7685ae5c79889p-5, 0x1.1bb69af2382f9p-7, 0x1.02d481ce8a302p-5, 0x1.01010a0716062p-7, 0x1.84807218f7137p-6, 0x1.dad93b8d255efp-8},
    {0x1.002abde953619p-4, 0x1.182e2dc6ddeedp-58, 0x1.00806050463f4p+0, -0x1.828b6295ee621p-54, 0x1.0181e23278b7fp-5, 0x1.5b61e9ddafe71p-3, 0x1.864f6db9edae1p-6,
     0x1.427119fb2aadbp-4, 0x1.4a5f258b28dc2p-6, 0x1.91a6dfa5adec1p-5, 0x1.271ec0e36e2b1p-6, 0x1.21d9766133866p-5, 0x1.10854fcf70322p-6, 0x1.ca14140dabc64p-6, 0x1.019044be0df5ep-6},
    {0x1.809092913e52ep-4, 0x1.cf6b1f9befb16p-60, 0x1.0121e99650547p+0, -0x1.ef574385b7b2ap-54, 0x1.851e62bfa7b80p-5, 0x1.631588e23b648p-3, 0x1.2ac723cfd763cp-5,
     0x1.5630c74c11239p-4, 0x1.01db090c55949p-5, 0x1.c14e6b9bd36ddp-5, 0x1.d89487c1a54c1p-6, 0x1.59bca8c47580ap-5, 0x1.c237b966a1ebfp-6, 0x1.259efd730488ap-5, 0x1.b94c078870f77p-6},
    {0x1.00abe0c129e1ep-3, 0x1.7ceb0ee49d42ap-60, 0x1.02061446ffa9ap+0, -0x1.3e4dd7a0f0c8dp-54, 0x1.061e8e8103b88p-4, 0x1.6e228e2a0d52fp-3, 0x1.99fc94d904350p-5,
     0x1.7331fb4c6e147p-4, 0x1.6b89bd1c4ff93p-5, 0x1.04ba61ae9f4bbp-4, 0x1.5903c0422cd36p-5, 0x1.b188268022b34p-5, 0x1.56d36fb5ede68p-5, 0x1.8f7f9c3842511p-5, 0x1.609dd529d0c8dp-5},
    {0x1.41510cb011423p-3, -0x1.15d675180eda8p-58, 0x1.032ef3f5dc32cp+0, 0x1.b9f313919470ap-57, 0x1.4c163be9c863ep-4, 0x1.7cd1cbdad651ap-3, 0x1.09f2314e3cd56p-4,
     0x1.9af235aa4669dp-4, 0x1.e839f4c62cc13p-5, 0x1.382baffe36223p-4, 0x1.e434955f7ffe2p-5, 0x1.1a6430f94de15p-4, 0x1.fab719c5e1232p-5, 0x1.1b3c453fd0fb2p-4, 0x1.14204aa42f6ddp-4},
    {0x1.82494ed0e78fcp-3, -0x1.443c2697a7d2fp-57, 0x1.049f4b0cadb3bp+0, 0x1.bb890653e497cp-54, 0x1.952d8a70fd76cp-4, 0x1.8f871364b45f7p-3, 0x1.4e153e6ec33c2p-4,
     0x1.cf91aa6f3828bp-4, 0x1.3fcca03287c26p-4, 0x1.7fa5ed07e4435p-4, 0x1.4e3a70e328fa4p-4, 0x1.7adc07fb4de3bp-4, 0x1.737ecb87d061cp-4, 0x1.9dd75e2d5bc25p-4, 0x1.b06e1c54803d4p-4},
    {0x1.c3a6f13aae84bp-3, -0x1.7739d10fe8bc1p-57, 0x1.065a9d98132e6p+0, -0x1.549771762b513p-54, 0x1.e231717821274p-4, 0x1.a6c69045eb07ep-3, 0x1.9ba2404c9cc04p-4,
     0x1.0a0269f0229f8p-3, 0x1.9de9c0e525a3dp-4, 0x1.e206b6dd81823p-4, 0x1.cb6a80d04ce9fp-4, 0x1.0438fb4962617p-3, 0x1.1130d85b2e99fp-3, 0x1.35a8a4d1a14afp-3, 0x1.55dcd5ae2f1b2p-3},
    {0x1.02be9ce0b87cdp-2, 0x1.e5d09da2e0f04p-58, 0x1.08654a2d4f6dbp+0, -0x1.fcd7aa9a877b8p-54, 0x1.1a05a47498fd8p-3, 0x1.c33c3a5427fc0p-3, 0x1.f55f5d410ffb9p-4,
     0x1.362eb5f045f67p-3, 0x1.0aaf844bee781p-3, 0x1.34b1f9c970a7cp-3, 0x1.3ca358067b593p-3, 0x1.6cd161309b906p-3, 0x1.958f5873b2e02p-3, 0x1.d959eaaf40a20p-3, 0x1.124fac7838951p-2},
    {0x1.23f0523c5dc2bp-2, 0x1.4fc2674a3d6b2p-59, 0x1.0ac4aa5195bf3p+0, -0x1.138c42820d226p-54, 0x1.45e49457b8d60p-3, 0x1.e5c6183ac4587p-3, 0x1.2f693e7e09901p-3,
     0x1.6f1adb5c8ae8ap-3, 0x1.57e4eb1106519p-3, 0x1.92541faf106e5p-3, 0x1.b7bc3ff02093bp-3, 0x1.04942168d6689p-2, 0x1.311234218efdcp-2, 0x1.714b68aa335d5p-2, 0x1.c0575434ecfd8p-2},
    {0x1.457393b90e2aap-2, 0x1.b1f64d329fe98p-56, 0x1.0d7f3c53851c3p+0, -0x1.95634658de958p-59, 0x1.755446452737bp-3, 0x1.07c130faff1d6p-2, 0x1.6e451a9f5f5c3p-3,
     0x1.b8a7ae2299f55p-3, 0x1.bd659333127ffp-3, 0x1.0a89831af219ep-2, 0x1.34a8081c9b80bp-2, 0x1.7b2e694968063p-2, 0x1.d27beff51f52ep-2, 0x1.263d5dac7afb5p-1, 0x1.76261afffdf37p-1},
    {0x1.675441329986ep-2, 0x1.d027ed2bb2edap-56, 0x1.109cd94386664p+0, -0x1.825e2e62128bcp-54, 0x1.a9120cbe5685ep-3, 0x1.20f18b0be2ac0p-2, 0x1.ba42a20e8ba32p-3,
     0x1.0c2059c61b8f2p-2, 0x1.2284782be1355p-2, 0x1.66f1d7d122428p-2, 0x1.b728803f36897p-2, 0x1.192a3fc3f438dp-1, 0x1.6b64035f0ec1fp-1, 0x1.df7523c7935c8p-1, 0x1.3fa0e08a8f3fep+0},
    {0x1.899f4edc962d3p-2, 0x1.3e919701b7c6dp-60, 0x1.1426fac0654dbp+0, -0x1.094cdd1bdfbc0p-54, 0x1.e202df90fb4b1p-3, 0x1.3f64af08aaa6ap-2, 0x1.0bb20b9b6a221p-2,
     0x1.4ac896e03961dp-2, 0x1.7ea574d1b4122p-2, 0x1.eb800c9c5d2ecp-2, 0x1.3d60fa4e04a35p-1, 0x1.a96f67c4bf48ap-1, 0x1.211bf811bfb6cp+0, 0x1.902d1d416d3d7p+0, 0x1.1839c344591ddp+1},
    {0x1.ac62fec0b2a92p-2, 0x1.cb9f9a052f11fp-56, 0x1.182915c92f066p+0, -0x1.96040f1fedc7dp-56, 0x1.109fbef7deb6ep-2, 0x1.64562d09aa292p-2, 0x1.458e6f03ee033p-2,
     0x1.9dce487781efcp-2, 0x1.fdf49fcf1ed2fp-2, 0x1.56733ba605254p-1, 0x1.d311d218ee5b6p-1, 0x1.48f0395474708p+0, 0x1.d6f88978ccc8fp+0, 0x1.56f357e84ad00p+1, 0x1.f9ab72ab183bep+1},
    {0x1.cfaf27460fe9fp-2, -0x1.8bf75f355f723p-57, 0x1.1cb111f0a37bcp+0, -0x1.86634f69e42e2p-55, 0x1.341278d2eebedp-2, 0x1.91687471015e6p-2, 0x1.8e7b9b5b3dd4fp-2,
     0x1.069e7e5d35ba5p-1, 0x1.588e5aa2f5378p-1, 0x1.e647c0e02135ap-1, 0x1.5ebde54c356bdp+0, 0x1.0476db8c324ffp+1, 0x1.89ce27faee3c7p+1, 0x1.2e9ddf9740d1ap+2, 0x1.d703c652272fdp+2},
    {0x1.f3958aecddef4p-2, -0x1.fc135930a7786p-58, 0x1.21cfe78a9e62ap+0, 0x1.be6debdf33777p-55, 0x1.5c35b665d4687p-2, 0x1.c8cda1320fcb1p-2, 0x1.ebc9642da3280p-2,
     0x1.52886c9a5ab93p-1, 0x1.d9225c6a3ecbep-1, 0x1.607458864a77dp+0, 0x1.0d7d27ade5071p+1, 0x1.a788247809bdcp+1, 0x1.53128bfc834bbp+2, 0x1.13d87157e1fcdp+3, 0x1.c69ad25c31db3p+3},
    {0x1.0c152382d7366p-1, -0x1.ee6913347c2a6p-55, 0x1.279a74590331cp+0, 0x1.34863e0792bedp-54, 0x1.8a2345cc04426p-2, 0x1.06c22e8802d6ep-1, 0x1.328d364958a56p-1,
     0x1.bbc51b62dcf93p-1, 0x1.4ae18feda4c2cp+0, 0x1.055e46aa8225bp+1, 0x1.a8f48424a8f02p+1, 0x1.62ab812d94297p+2, 0x1.2db5b187f835ep+3, 0x1.04c45b416caeap+4, 0x1.c89b5a1b57f3ep+4},
};
/* 3pi/4 rounded (atan2(inf, -inf)) */
static const double PI3O4_HI = 0x1.2d97c7f3321d2p+1;
/* 1/n!, n = 2..7 (Taylor coefficients of e^r) */
static const double EXP_C[6] = {
    0x1.0000000000000p-1, 0x1.5555555555555p-3, 0x1.5555555555555p-5,
    0x1.1111111111111p-7, 0x1.6c16c16c16c17p-10, 0x1.a01a01a01a01ap-13,
};
/* (-1)^i/(i+3), i = 0..6: log1p(r) = r - r^2/2 + r^3 (c0 + c1 r + ...) */
static const double LOG1P_C[7] = {
    0x1.5555555555555p-2, -0x1.0000000000000p-2, 0x1.999999999999ap-3,
    -0x1.5555555555555p-3, 0x1.2492492492492p-3, -0x1.0000000000000p-3,
    0x1.c71c71c71c71cp-4,
};
/* sin(j/64), cos(j/64) in dd, j = 0..50 (|r| <= pi/4 + 1e-16 < 50.5/64) */
static const double SINCOS_T[51][4] = {
    {0x0.0p+0, 0x0.0p+0, 0x1.0000000000000p+0, 0x0.0p+0},
    {0x1.fffaaaaeeeed5p-7, -0x1.2ab639a9f0776p-63, 0x1.fff000155549fp-1, 0x1.28a28a03a5ef3p-55},
    {0x1.ffeaaaeeee86fp-6, -0x1.cd406fb224ae2p-60, 0x1.ffc00155527d3p-1, -0x1.3b54492d89b5bp-55},
    {0x1.7fdc01032fba9p-5, -0x1.599bdf46e997ap-59, 0x1.ff7006bfdf99fp-1, -0x1.8b3b560648d5fp-56},
    {0x1.ffaaaeeed4edbp-5, -0x1.2d16d32684b69p-59, 0x1.ff0015549f4d3p-1, 0x1.328387b99426fp-55},
    {0x1.3facb12d1755bp-4, -0x1.921915299468bp-58, 0x1.fe7034129ef6fp-1, -0x1.cbf4337c96f97p-57},
    {0x1.7f701032550e4p-4, 0x1.afc2d1800501ap-60, 0x1.fdc06bf7e6b9bp-1, 0x1.31902b535f8dbp-55},
    {0x1.bf1b78568391dp-4, 0x1.e91841dea4cc8p-58, 0x1.fcf0c800e99b1p-1, 0x1.ea3d786d186acp-57},
    {0x1.feaaeee86ee36p-4, -0x1.afcb2bcc6f03bp-59, 0x1.fc015527d5bd3p-1, 0x1.b68f35094efb8p-55},
    {0x1.1f0d3d7afceafp-3, -0x1.6ef95099769a5p-57, 0x1.faf22263c4bd3p-1, -0x1.52ace133a2769p-58},
    {0x1.3eb312c5d66cbp-3, 0x1.47d666b66cb91p-57, 0x1.f9c340a7cc428p-1, 0x1.c5b6b063b7462p-55},
    {0x1.5e44fcfa126f3p-3, -0x1.6f443063f89b6p-57, 0x1.f874c2e1eecf6p-1, -0x1.c6514e1332b16p-55},
    {0x1.7dc102fbaf2b5p-3, 0x1.5ab50e23c97c3p-59, 0x1.f706bdf9ece1cp-1, -0x1.698c80c36dcb4p-55},
    {0x1.9d252d0cec312p-3, 0x1.9c43d80b1137dp-58, 0x1.f57948cff6797p-1, 0x1.e3a0d3e03b1d4p-57},
    {0x1.bc6f84edc6199p-3, 0x1.9c1a56a7b0cabp-57, 0x1.f3cc7c3b3d16ep-1, -0x1.21a3ad28a3494p-57},
    {0x1.db9e15fb5a5d0p-3, -0x1.32e20d6cc6fc2p-57, 0x1.f20073086649fp-1, 0x1.b940416c1984bp-56},
    {0x1.faaeed4f31577p-3, -0x1.15d88508e32b8p-57, 0x1.f01549f7deea1p-1, 0x1.d3c1e99e5cafdp-55},
    {0x1.0cd00cef36436p-2, -0x1.9fb0a0c93e2b4p-56, 0x1.ee0b1fbc0f11cp-1, -0x1.bfd2380bbc3b1p-59},
    {0x1.1c37d64c6b876p-2, 0x1.46076fe0dcff4p-56, 0x1.ebe214f76efa8p-1, -0x1.02f9f12ba543ep-55},
    {0x1.2b8ddc43eb49fp-2, 0x1.1553899f2d807p-57, 0x1.e99a4c3a7cd83p-1, -0x1.2264b1bc53ce8p-55},
    {0x1.3ad129769d3d8p-2, 0x1.03d550487839ap-63, 0x1.e733ea0193d40p-1, -0x1.6428b3546ce13p-55},
    {0x1.4a00c9b0f3d20p-2, 0x1.823ba6bb08eadp-56, 0x1.e4af14b2a449cp-1, -0x1.68ca02e8a6833p-55},
    {0x1.591bc9fa2f597p-2, 0x1.7c74bac3fe0cbp-57, 0x1.e20bf49acd6c1p-1, -0x1.660aec7ef636bp-58},
    {0x1.682138a38d7f7p-2, -0x1.d889202444aadp-56, 0x1.df4ab3ebd875ep-1, -0x1.e2d8a7e6736c4p-55},
    {0x1.7710255764214p-2, -0x1.6ead7314bb6cep-57, 0x1.dc6b7eb995912p-1, 0x1.4b364776dcd35p-58},
    {0x1.85e7a12826949p-2, 0x1.8a40e9b5face0p-56, 0x1.d96e82f71a9dcp-1, 0x1.ff61bd5d2039dp-55},
    {0x1.94a6be9f546c5p-2, -0x1.69ce13e683f58p-56, 0x1.d653f073e4040p-1, -0x1.76236434bec37p-55},
    {0x1.a34c91cc50ccap-2, -0x1.a310e3b50cecdp-58, 0x1.d31bf8d8d7c06p-1, 0x1.e60dd3089cbddp-56},
    {0x1.b1d8305321617p-2, -0x1.ae242cb99f519p-56, 0x1.cfc6cfa52ad9fp-1, 0x1.8b5b5508f2a0dp-55},
    {0x1.c048b17b140a3p-2, 0x1.19fe6757e9fa7p-57, 0x1.cc54aa2b2972ep-1, 0x1.4ee162ba83a98p-57},
    {0x1.ce9d2e3d4a51fp-2, -0x1.2fc8a12dae298p-57, 0x1.c8c5bf8ce1a84p-1, 0x1.ab3d1a1590123p-56},
    {0x1.dcd4c15329c9ap-2, 0x1.0d4c6e171fd9ap-56, 0x1.c51a48b8b175ep-1, -0x1.1bbb43b9aa880p-57},
    {0x1.eaee8744b05f0p-2, -0x1.789b43c9b027dp-58, 0x1.c1528065b7d50p-1, -0x1.892111312e828p-55},
    {0x1.f8e99e76abc97p-2, 0x1.9d950af2d00a3p-58, 0x1.bd6ea310294f5p-1, 0x1.31bbcc88c109dp-56},
    {0x1.0362939c69955p-1, -0x1.2d8cd78397b01p-55, 0x1.b96eeef58840ep-1, 0x1.45a3cc78fade0p-58},
    {0x1.0a4021e9e1001p-1, -0x1.6f643a13914f6p-55, 0x1.b553a410c104ep-1, 0x1.8ff7947027a15p-58},
    {0x1.110d0c4b69c3bp-1, 0x1.d918998809981p-55, 0x1.b11d04162a4c6p-1, 0x1.1dd561efbc0c2p-56},
    {0x1.17c8e5f2eedb0p-1, 0x1.35e57102e2488p-57, 0x1.accb526f69de5p-1, 0x1.8fb6a8dd6b6ccp-55},
    {0x1.1e7343236574cp-1, 0x1.22a3fa4f41d5ap-56, 0x1.a85ed4373e02dp-1, 0x1.9be06385ec792p-57},
    {0x1.250bb93788bbbp-1, 0x1.ea3d02457bccep-56, 0x1.a3d7d0352bdcfp-1, -0x1.68dbaeca19669p-55},
    {0x1.2b91dea88421ep-1, -0x1.fa371db216ab0p-55, 0x1.9f368ed912f85p-1, -0x1.1d200c5791606p-55},
    {0x1.32054b148bc4fp-1, 0x1.f6b42095a135bp-55, 0x1.9a7b5a36a6514p-1, 0x1.722cfcc9fa7a9p-55},
    {0x1.386597456282bp-1, -0x1.10fada93b07a8p-56, 0x1.95a67e00cb1fdp-1, -0x1.0befda21f862dp-55},
    {0x1.3eb25d36cd53ap-1, -0x1.be570e1570fc0p-58, 0x1.90b84784ddaf7p-1, -0x1.0feb10ab93b87p-56},
    {0x1.44eb381cf386bp-1, -0x1.3ed6c1e6a5505p-55, 0x1.8bb105a5dc900p-1, 0x1.863e03e9474c1p-55},
    {0x1.4b0fc46aab761p-1, 0x1.0da05738cc59cp-61, 0x1.869108d77a6c6p-1, 0x1.338ffe2bfe9ddp-56},
    {0x1.511f9fd7b351cp-1, -0x1.5c0e861c48831p-55, 0x1.8158a31916d5dp-1, -0x1.de8b90b8228dep-57},
    {0x1.571a6966d59b3p-1, 0x1.c843b4d0fb197p-58, 0x1.7c0827f09e54fp-1, -0x1.c73d6d72aee68p-57},
    {0x1.5cffc16bf8f0dp-1, 0x1.96cb370eb578ap-55, 0x1.769fec655211fp-1, -0x1.827d5cf8c68c5p-57},
    {0x1.62cf49921ac79p-1, -0x1.edd9855b6241ap-55, 0x1.712046fa77678p-1, 0x1.425b0a5029c81p-55},
    {0x1.6888a4e134b2fp-1, -0x1.6b7d37644d5e6p-55, 0x1.6b898fa9efb5dp-1, 0x1.15ac786ccf4b2p-56},
};
/* -1/3!, 1/5!, -1/7!: sin(d) - d = d^3 (c0 + c1 d^2 + c2 d^4), |d| <= 1/128 */
static const double SINCOS_S[3] = {-0x1.5555555555555p-3, 0x1.1111111111111p-7, -0x1.a01a01a01a01ap-13};
/* 1/2!, -1/4!, 1/6!, -1/8!: 1 - cos(d) = d^2 (c0 + c1 d^2 + c2 d^4 + c3 d^6) */
static const double SINCOS_C[4] = {0x1.0000000000000p-1, -0x1.5555555555555p-5, 0x1.6c16c16c16c17p-10, -0x1.a01a01a01a01ap-16};
/* 1/(2i+3)!, i = 0..5: sinh(x) = x + x^3 (c0 + c1 x^2 + ...) */
static const double SINH_C[6] = {
    0x1.5555555555555p-3, 0x1.1111111111111p-7, 0x1.a01a01a01a01ap-13,
    0x1.71de3a556c734p-19, 0x1.ae64567f544e4p-26, 0x1.6124613a86d09p-33,
};
/* 2^(1/3), 2^(2/3) rounded: starting values of cbrt's Newton iteration */
static const double CBRT2 = 0x1.428a2f98d728bp+0;
static const double CBRT4 = 0x1.965fea53d6e3dp+0;

/* ---- exp ---------------------------------------------------------------------------- */

/* e^(xh + xl) = 2^k (hi + lo), hi + lo in [0.99, 2), relative error < 2^-68.
   |xh| <= 746, |xl| <= 2^-40. */
static mf_dd exp_kernel(double xh, double xl, int *k)
{
    double fn = (xh * EXP_INV_LN2_128 + SHIFT) - SHIFT; /* round(x 128/ln2) */
    int n = (int)fn;
    int j = (int)((unsigned)n & 127u);
    /* r = x - fn ln2/128: fn*EXP_L1 is exact (29-bit constant, |fn| < 2^18) and so is
       the subtraction (Sterbenz) */
    double r1 = xh - fn * EXP_L1;
    mf_dd r = two_sum(r1, -(fn * EXP_L2));
    double rh, rl, r2, q, low, th, tl;
    mf_dd a, s;
    r.lo += xl - fn * EXP_L3; /* |r.lo| < 2^-42: e^r = e^rh (1 + rl) to 2^-85 */
    rh = r.hi;
    rl = r.lo;
    /* e^r - 1 = rh + low, |r| < 0.0028 */
    r2 = rh * rh;
    q = r2 * ((EXP_C[0] + rh * EXP_C[1]) +
              r2 * ((EXP_C[2] + rh * EXP_C[3]) + r2 * (EXP_C[4] + rh * EXP_C[5]))); /* Estrin */
    low = rl + rh * rl + q;
    /* 2^(j/128) e^r = T + T rh + T low */
    th = EXP_T[j][0];
    tl = EXP_T[j][1];
    a = two_prod(th, rh);
    s = fast_two_sum(th, a.hi);
    s.lo += a.lo + th * low + tl + tl * (rh + low);
    *k = (n - j) / 128;
    return s; /* not normalized: |lo| < 2^-17 |hi| */
}

/* round 2^k (e.hi + e.lo) once (e from exp_kernel, -1080 <= k <= 1024) */
static double exp_finish(mf_dd e, int k)
{
    double y = e.hi + e.lo;
    if (k > -1022 || (k == -1022 && y >= 1.0)) {
        if (k > 1023) /* k == 1024: y 2 <= 4 is exact, the second product overflows or not */
            return (y * 2.0) * pow2i(k - 1);
        return y * pow2i(k);
    }
    if (k < -1076)
        return 0.0;
    {
        /* subnormal: v = e 2^(k+1022) < 1 exactly; rounding 1 + v to the 2^-52 grid is
           rounding the result to the 2^-1074 grid */
        double sc = pow2i(k + 1022);
        mf_dd v = dd_make(e.hi * sc, e.lo * sc);
        mf_dd w = two_sum(1.0, v.hi);
        double t = w.hi + (w.lo + v.lo);
        return (t - 1.0) * 0x1p-1022;
    }
}

MF_MATH_INTERNAL double mf_exp(double x)
{
    int k;
    mf_dd e;
    if (is_nan(x))
        return quiet(x);
    if (x > 709.8)
        return inf_result();
    if (x < -745.2)
        return 0.0;
    e = exp_kernel(x, 0.0, &k);
    return exp_finish(e, k);
}

/* e^x - 1 in dd for |x| <= 709, relative error < 2^-60 */
static mf_dd expm1_dd(double x)
{
    int k;
    double sc;
    mf_dd e, w;
    if (absd(x) < 0x1.6p-9) { /* n = 0 in exp_kernel: the series directly */
        double x2 = x * x;
        double q = x2 * ((EXP_C[0] + x * EXP_C[1]) +
                         x2 * ((EXP_C[2] + x * EXP_C[3]) + x2 * (EXP_C[4] + x * EXP_C[5])));
        return fast_two_sum(x, q);
    }
    e = exp_kernel(x, 0.0, &k);
    sc = pow2i(k);
    w = two_sum(e.hi * sc, -1.0);
    w.lo += e.lo * sc;
    return two_sum(w.hi, w.lo);
}

MF_MATH_INTERNAL double mf_expm1(double x)
{
    if (is_nan(x))
        return quiet(x);
    if (x > 709.0) /* e^x - 1 and e^x round alike */
        return mf_exp(x);
    if (x < -40.0) /* e^x < 2^-57 */
        return -1.0;
    if (absd(x) < 0x1p-54) /* +-0, subnormals: x + x^2/2 rounds to x */
        return x;
    return dd_round(expm1_dd(x));
}

/* ---- log ---------------------------------------------------------------------------- */

/* log1p(rh + rl) in dd for |r| < 0.0054, |rl| < 2^-51, relative error < 2^-67 */
static mf_dd log1p_kernel(double rh, double rl)
{
    /* rh = a + b with a of 26 bits: rh^2 = a^2 (exact) + b (a + rh) */
    double a = bits2d(d2bits(rh) & 0xfffffffff8000000u), b = rh - a;
    double sq = a * a, sql = b * (a + rh), r2 = rh * rh, r4 = r2 * r2, p;
    mf_dd s;
    /* r^3 (c0 + c1 r + ... + c6 r^6), Estrin's scheme */
    p = rh * r2 *
        ((LOG1P_C[0] + rh * LOG1P_C[1]) + r2 * (LOG1P_C[2] + rh * LOG1P_C[3]) +
         r4 * ((LOG1P_C[4] + rh * LOG1P_C[5]) + r2 * LOG1P_C[6]));
    s = fast_two_sum(rh, -0.5 * sq);
    /* derivative of r - r^2/2 + r^3/3 is 1 - r + r^2: the rl terms */
    s.lo += ((rl - rh * rl + rl * r2) - 0.5 * sql) + p;
    return s; /* not normalized: |lo| < 2^-16 |hi| */
}

/* log x = e ln2 - log(ih) + log1p(m ih - 1) with x = 2^e m, m in [0.7057, 1.4115):
   256 intervals of m (by the bits of x), each with ih = 1/(its middle) rounded to 9 bits
   (ih = 1 for the interval around 1) and c = 1/ih rounded.  m ih - 1 = (m - c) ih +
   (c ih - 1) where m - c is exact (Sterbenz), its product with ih is exact once m - c
   is split into 44 + 9 bits, and c ih - 1 is a tabulated double below 2^-53. */
#define LOG_OFF 0x3fe6955555555555u /* bits of 0.7057..., interval 150 is centred on 1 */

/* log x in dd (not normalized: |lo| < 2^-17 |hi|) for finite x > 0 (subnormals too),
   relative error < 2^-67 */
static mf_dd log_kernel(double x)
{
    uint64_t u = d2bits(x), t;
    int e, i;
    double m, d, d1, fe;
    const double *tab;
    mf_dd l, a, b;
    if (u < 0x0010000000000000u) /* subnormal: the exponent field goes below 0 */
        u = d2bits(x * 0x1p54) - ((uint64_t)54 << 52);
    t = u - LOG_OFF + ((uint64_t)2048 << 52); /* modulo 2^64, in [973, 3073] 2^52 */
    e = (int)(t >> 52) - 2048;
    i = (int)((t >> 44) & 255u);
    m = bits2d((t & MF_MANT) + LOG_OFF);
    tab = LOG_T[i]; /* c, ih, c ih - 1, -log(ih) hi, lo */
    d = m - tab[0];
    d1 = bits2d(d2bits(d) & 0xfffffffffffffe00u);
    l = log1p_kernel(d1 * tab[1], (d - d1) * tab[1] + tab[2]);
    fe = (double)e;
    a = two_sum(fe * LN2_HI42, tab[3]); /* fe * LN2_HI42 exact: 42-bit constant, |e| < 2^11 */
    b = fast_two_sum(a.hi, l.hi);        /* |a.hi| >= |l.hi| or a.hi = 0 (checked by the tests) */
    b.lo += ((a.lo + fe * LN2_LO42) + tab[4]) + l.lo;
    return b;
}

MF_MATH_INTERNAL double mf_ln(double x)
{
    if (is_nan(x))
        return quiet(x);
    if (x < 0.0)
        return nan_result();
    if (x == 0.0)
        return -inf_result();
    if (x == inf_result())
        return x;
    return dd_round(log_kernel(x));
}

MF_MATH_INTERNAL double mf_log1p(double x)
{
    mf_dd a, l;
    double ax = absd(x);
    if (is_nan(x))
        return quiet(x);
    if (x == -1.0)
        return -inf_result();
    if (x < -1.0)
        return nan_result();
    if (x == inf_result())
        return x;
    if (ax < 0x1p-54) /* +-0, subnormals: x - x^2/2 rounds to x */
        return x;
    if (ax < 0x1.6p-8)
        return dd_round(log1p_kernel(x, 0.0));
    a = two_sum(1.0, x); /* 1 + x = a.hi + a.lo exactly */
    l = log_kernel(a.hi);
    return l.hi + (l.lo + a.lo / a.hi);
}

MF_MATH_INTERNAL double mf_log10(double x)
{
    mf_dd l, p;
    if (is_nan(x))
        return quiet(x);
    if (x < 0.0)
        return nan_result();
    if (x == 0.0)
        return -inf_result();
    if (x == inf_result())
        return x;
    l = log_kernel(x);
    p = two_prod(l.hi, INV_LN10_HI);
    p.lo += l.hi * INV_LN10_LO + l.lo * INV_LN10_HI;
    return p.hi + p.lo;
}

/* ---- pow ---------------------------------------------------------------------------- */

/* |y| finite, nonzero: 0 not an integer, 1 odd integer, 2 even integer */
static int int_class(double ay)
{
    int64_t i;
    if (ay >= 0x1p53)
        return 2;
    if (ay < 1.0)
        return 0;
    i = (int64_t)ay;
    if ((double)i != ay)
        return 0;
    return (i & 1) ? 1 : 2;
}

MF_MATH_INTERNAL double mf_pow(double x, double y)
{
    double ax = absd(x), ay = absd(y), sign = 1.0;
    int yc, k;
    mf_dd l, z, e;
    if (y == 0.0) /* pow(x, +-0) = 1 even for a NaN x */
        return 1.0;
    if (x == 1.0) /* pow(1, y) = 1 even for a NaN y */
        return 1.0;
    if (is_nan(x))
        return quiet(x);
    if (is_nan(y))
        return quiet(y);
    if (ay == inf_result()) {
        if (ax == 1.0) /* pow(-1, +-inf) = 1 */
            return 1.0;
        return ((ax > 1.0) == (y > 0.0)) ? inf_result() : 0.0;
    }
    yc = int_class(ay);
    if (x == 0.0 || ax == inf_result()) {
        /* 0^y: inf for y < 0, 0 for y > 0; inf^y the other way round; negative for a
           negative x and an odd integer y */
        double r = ((x == 0.0) == (y < 0.0)) ? inf_result() : 0.0;
        return (is_neg(x) && yc == 1) ? -r : r;
    }
    if (x < 0.0) {
        if (yc == 0)
            return nan_result();
        if (yc == 1)
            sign = -1.0;
    }
    if (ax == 1.0) /* (-1)^integer */
        return sign;
    if (ay >= 0x1p64) /* |y log x| > 2^11 (|log x| >= 2^-53): overflow or underflow; y is even */
        return ((ax > 1.0) == (y > 0.0)) ? inf_result() : 0.0;
    l = log_kernel(ax);
    z = two_prod(y, l.hi);
    z.lo += y * l.lo;
    z = fast_two_sum(z.hi, z.lo); /* exp_kernel needs |z.lo| <= ulp(z.hi) */
    if (z.hi > 709.8)
        return sign * inf_result();
    if (z.hi < -745.2)
        return sign * 0.0;
    e = exp_kernel(z.hi, z.lo, &k);
    return sign * exp_finish(e, k);
}

/* ---- sin, cos, tan -------------------------------------------------------------------- */

/* Payne-Hanek: ax = n pi/2 + r for ax >= 2^30; returns n mod 4, r in dd, |r| <= pi/4 */
static int reduce_large(double ax, mf_dd *r)
{
    uint64_t u = d2bits(ax), acc;
    uint64_t m = (u & MF_MANT) | (MF_MANT + 1u); /* ax = m 2^e */
    int e = (int)(u >> 52) - 1075;               /* >= -22 */
    uint32_t ml = (uint32_t)m, mh = (uint32_t)(m >> 32), carry;
    uint32_t w[8], a0[9], a1[9], p[8];
    /* window of 256 bits of 2/pi starting at fraction bit e - 31 (table bit p0):
       ax 2/pi = m W 2^-224 modulo multiples of 2^32 */
    int p0 = e + 32, wi = p0 >> 5, sh = p0 & 31, i, n, neg;
    double s = 0.0, slo = 0.0;
    mf_dd f, t;
    for (i = 0; i < 8; i++) {
        uint32_t hi = TWO_OVER_PI_BITS[wi + i], lo = TWO_OVER_PI_BITS[wi + i + 1];
        w[7 - i] = sh ? (hi << sh) | (lo >> (32 - sh)) : hi; /* w[0] least significant */
    }
    carry = 0;
    for (i = 0; i < 8; i++) {
        acc = (uint64_t)w[i] * ml + carry;
        a0[i] = (uint32_t)acc;
        carry = (uint32_t)(acc >> 32);
    }
    a0[8] = carry;
    carry = 0;
    for (i = 0; i < 8; i++) {
        acc = (uint64_t)w[i] * mh + carry;
        a1[i] = (uint32_t)acc;
        carry = (uint32_t)(acc >> 32);
    }
    a1[8] = carry;
    p[0] = a0[0];
    carry = 0;
    for (i = 1; i < 8; i++) {
        acc = (uint64_t)a0[i] + a1[i - 1] + carry;
        p[i] = (uint32_t)acc;
        carry = (uint32_t)(acc >> 32);
    }
    /* p[7] & 3: quadrant; p[6..0]: the fraction, 224 bits */
    n = (int)(p[7] & 3u);
    neg = (int)(p[6] >> 31);
    if (neg) { /* fraction >= 1/2: next quadrant, r = -(1 - fraction) pi/2 */
        carry = 1;
        for (i = 0; i < 7; i++) {
            acc = (uint64_t)(uint32_t)~p[i] + carry;
            p[i] = (uint32_t)acc;
            carry = (uint32_t)(acc >> 32);
        }
        n = (n + 1) & 3;
    }
    for (i = 0; i < 7; i++) { /* exact terms, smallest first */
        t = two_sum(s, (double)p[i] * pow2i(32 * i - 224));
        s = t.hi;
        slo += t.lo;
    }
    f = two_sum(s, slo);
    t = two_prod(f.hi, PIO2_1);
    t.lo += f.hi * PIO2_2 + f.lo * PIO2_1;
    t = fast_two_sum(t.hi, t.lo);
    *r = neg ? dd_neg(t) : t;
    return n;
}

/* The exact product of the sine and cosine reduction and kernels.  Where the processor
   always has a fused multiply-add (aarch64) it is p = a b, e = fma(a, b, -p): exact, so
   the same double-double as Dekker's two_prod and the same bits, in a third of the
   operations (the operands here lie between 2^-60 and 2^31: no overflow, no underflow).
   x86_64 has no fused multiply-add before 2013 (and a run-time choice would need state:
   zig's compiler runtime does not fill in __builtin_cpu_supports), so Dekker's there. */
#if defined(__GNUC__) && defined(__aarch64__) && defined(__ARM_FEATURE_FMA)
MF_INLINE mf_dd trig_prod(double a, double b)
{
    double p = a * b;
    return dd_make(p, __builtin_fma(a, b, -p));
}
#else
#define trig_prod two_prod
#endif

/* dd_div with trig_prod */
MF_INLINE mf_dd trig_div(mf_dd a, mf_dd b)
{
    double ib = 1.0 / b.hi, q1 = a.hi * ib;
    mf_dd p = trig_prod(q1, b.hi);
    double rem = (((a.hi - p.hi) - p.lo) + a.lo) - q1 * b.lo;
    return fast_two_sum(q1, rem * ib);
}

/* ax = n pi/2 + r for 0 <= ax < 2^30: Cody-Waite, pi/2 in three 53-bit pieces, exact
   products; returns n mod 4, r in dd (|r| <= pi/4 + 1e-16; r = ax for ax < pi/4) */
MF_INLINE int cody_waite(double ax, mf_dd *r)
{
    double fk = (ax * TWO_OVER_PI + SHIFT) - SHIFT;
    mf_dd p1 = trig_prod(fk, PIO2_1), p2 = trig_prod(fk, PIO2_2), s, t;
    double s1 = ax - p1.hi; /* exact (Sterbenz) */
    s = two_sum(s1, -p1.lo);
    t = two_sum(s.hi, -p2.hi);
    t.lo += s.lo - (p2.lo + fk * PIO2_3);
    *r = two_sum(t.hi, t.lo);
    return (int)((int64_t)fk & 3);
}

/* ax = n pi/2 + r for pi/4 < ax < inf; returns n mod 4, r in dd (|r| <= pi/4 + 1e-16) */
static int trig_reduce(double ax, mf_dd *r)
{
    if (ax < 0x1p30)
        return cody_waite(ax, r);
    return reduce_large(ax, r); /* Payne-Hanek */
}

/* ax = n pi/2 + r for 0 <= ax < inf (no reduction up to pi/4); returns n mod 4 */
static int quadrant(double ax, mf_dd *r)
{
    if (ax <= PIO4) {
        *r = dd_make(ax, 0.0);
        return 0;
    }
    return trig_reduce(ax, r);
}

/* sin and cos of r = rh + rl, |r| <= pi/4 + 1e-16 (|rl| <= ulp(rh)), both in dd with
   relative error < 2^-60.  r = +-(c + d), c = j/64 the nearest to |rh| (SINCOS_T holds
   sin c, cos c in dd) and d = dh + dl, |dh| <= 1/128 exact:
     sin(c + d) = S + C dh + [C (dl + sin d - d) - S (1 - cos d)],
     cos(c + d) = C - S dh - [S (dl + sin d - d) + C (1 - cos d)],
   with C dh and S dh exact products and the brackets in double: they are below 2^-14 of
   the result (j = 0: S = 0, C = 1, the same formulas).  Two exact products instead of the
   Taylor kernels' seven, and polynomials of degree 7 and 8 in d instead of 17 in r. */
MF_INLINE void trig_kernel(double rh, double rl, mf_dd *sp, mf_dd *cp)
{
    uint64_t neg = mask_of(is_neg(rh));
    double dh = absd(rh), dl = flip_if(rl, neg), z, z2, ps, pc;
    int j = (int)(dh * 64.0 + 0.5);
    const double *t = SINCOS_T[j];
    mf_dd p, q, s, c;
    dh -= (double)j * 0x1p-6; /* exact (Sterbenz: |rh| and j/64 within a factor 2) */
    z = dh * dh;
    z2 = z * z; /* Estrin's scheme: the polynomials are the critical path */
    ps = dh * z * ((SINCOS_S[0] + z * SINCOS_S[1]) + z2 * SINCOS_S[2]) + dl;
    pc = z * ((SINCOS_C[0] + z * SINCOS_C[1]) + z2 * (SINCOS_C[2] + z * SINCOS_C[3])) + dl * dh;
    p = trig_prod(t[2], dh); /* C dh */
    q = trig_prod(t[0], dh); /* S dh */
    s = fast_two_sum(t[0], p.hi); /* |S| >= |C dh| or S = 0 */
    s.lo += p.lo + (((t[1] + t[3] * dh) + t[2] * ps) - t[0] * pc);
    c = fast_two_sum(t[2], -q.hi);
    c.lo += ((t[3] - t[1] * dh) - t[0] * ps) - (t[2] * pc + q.lo);
    s = fast_two_sum(s.hi, s.lo);
    *sp = dd_make(flip_if(s.hi, neg), flip_if(s.lo, neg));
    *cp = fast_two_sum(c.hi, c.lo);
}

/* sin x and cos x from n and r of x = +-(n pi/2 + r): the quadrant and sign logic of
   mf_sin, mf_cos and mf_sincos alike */
MF_INLINE void sincos_finish(double x, int n, mf_dd r, double *sp, double *cp)
{
    mf_dd s, c;
    uint64_t odd = mask_of(n & 1);
    double ds, dc;
    trig_kernel(r.hi, r.lo, &s, &c);
    ds = dd_round(s);
    dc = dd_round(c);
    *sp = flip_if(pick(odd, dc, ds), mask_of(n & 2) ^ mask_of(is_neg(x)));
    *cp = flip_if(pick(odd, ds, dc), mask_of(n == 1 || n == 2));
}

MF_MATH_INTERNAL double mf_sin(double x)
{
    double ax = absd(x), s, c;
    mf_dd r;
    int n;
    if (!(ax < inf_result()))
        return is_nan(x) ? quiet(x) : nan_result();
    if (ax < 0x1p-26) /* +-0, subnormals: x - x^3/6 rounds to x */
        return x;
    n = quadrant(ax, &r);
    sincos_finish(x, n, r, &s, &c);
    return s;
}

MF_MATH_INTERNAL double mf_cos(double x)
{
    double ax = absd(x), s, c;
    mf_dd r;
    int n;
    if (!(ax < inf_result()))
        return is_nan(x) ? quiet(x) : nan_result();
    if (ax < 0x1p-27) /* 1 - x^2/2 rounds to 1 */
        return 1.0;
    n = quadrant(ax, &r);
    sincos_finish(x, n, r, &s, &c);
    return c;
}

/* sin(x) and cos(x) from one argument reduction: the same bits as mf_sin(x), mf_cos(x)
   (the same reduction, kernel and finish), for the generated code's sin/cos pairs of one
   angle (codegen.pair_sincos), which line-spectrum sources have for every line. */
MF_MATH_INTERNAL void mf_sincos(double x, double *sp, double *cp)
{
    double ax = absd(x);
    mf_dd r;
    int n;
    if (!(ax < inf_result())) {
        *sp = *cp = is_nan(x) ? quiet(x) : nan_result();
        return;
    }
    if (ax < 0x1p-26) { /* both fast paths of mf_sin (x) and mf_cos (1; 2^-27 <= |x| < 2^-26 below) */
        *sp = x;
        *cp = mf_cos(x);
        return;
    }
    n = quadrant(ax, &r);
    sincos_finish(x, n, r, sp, cp);
}

/* Two mf_sincos at once, the same bits: the generated code's independent sin/cos pairs
   two by two (codegen.pair_sincos2; a line-spectrum source has one per line).  For
   2^-26 <= |x| < 2^30 (every line's phase) both go through one branch-free block, whose
   two dependency chains the processor runs side by side: the reduction and kernel are
   latency-bound, so a pair costs little more than one (Cody-Waite gives r = ax and n = 0
   below pi/4, as quadrant() does without it). */
MF_MATH_INTERNAL void mf_sincos2(double x0, double x1, double *s0, double *c0, double *s1,
                                 double *c1)
{
    double a0 = absd(x0), a1 = absd(x1);
    mf_dd r0, r1;
    int n0, n1;
    if (!(a0 >= 0x1p-26 && a0 < 0x1p30 && a1 >= 0x1p-26 && a1 < 0x1p30)) {
        mf_sincos(x0, s0, c0);
        mf_sincos(x1, s1, c1);
        return;
    }
    n0 = cody_waite(a0, &r0);
    n1 = cody_waite(a1, &r1);
    sincos_finish(x0, n0, r0, s0, c0);
    sincos_finish(x1, n1, r1, s1, c1);
}

MF_MATH_INTERNAL double mf_tan(double x)
{
    double ax = absd(x), res;
    mf_dd r, s, c;
    int n;
    if (!(ax < inf_result()))
        return is_nan(x) ? quiet(x) : nan_result();
    if (ax < 0x1p-27) /* x + x^3/3 rounds to x */
        return x;
    n = quadrant(ax, &r);
    trig_kernel(r.hi, r.lo, &s, &c);
    res = (n & 1) ? -dd_round(trig_div(c, s)) : dd_round(trig_div(s, c));
    return is_neg(x) ? -res : res;
}

/* ---- atan, atan2, asin, acos ------------------------------------------------------------ */

static mf_dd dd_pio2_minus(mf_dd a) /* pi/2 - a */
{
    mf_dd s = two_sum(PIO2_1, -a.hi);
    s.lo += PIO2_2 - a.lo;
    return two_sum(s.hi, s.lo);
}

static mf_dd dd_pi_minus(mf_dd a) /* pi - a */
{
    mf_dd s = two_sum(PI_HI, -a.hi);
    s.lo += PI_LO - a.lo;
    return two_sum(s.hi, s.lo);
}

/* atan(vh + vl) in dd for 0 <= v <= 1 (|vl| <= ulp(vh)), relative error < 2^-62:
   atan(c + h) = a0 + a1 h + ... + a11 h^11 (Taylor) with c = j/32 near v, |h| <= 0.0162 */
static mf_dd atan_dd(double vh, double vl)
{
    int j = (int)(vh * 32.0 + 0x1.fp-2); /* + 0.484375: v >= c/2, so h is exact */
    const double *a = ATAN_T[j];
    double h = vh - (double)j * 0x1p-5; /* exact (Sterbenz) */
    double h2 = h * h, h4 = h2 * h2, h8 = h4 * h4, tail;
    mf_dd p, s;
    tail = h2 * (((a[4] + h * a[5]) + h2 * (a[6] + h * a[7])) +
                 h4 * ((a[8] + h * a[9]) + h2 * (a[10] + h * a[11])) + h8 * (a[12] + h * a[13]));
    p = two_prod(a[2], h);
    p.lo += a[3] * h + vl * (a[2] + 2.0 * a[4] * h); /* vl times the derivative */
    s = fast_two_sum(a[0], p.hi); /* |a0| >= atan(1/32) > |h| or a0 = 0 */
    s.lo += (a[1] + p.lo) + tail;
    return s; /* not normalized: |lo| < 2^-10 |hi| */
}

/* y/x in dd for 2^-60 x <= y <= x, both finite */
static mf_dd ratio_dd(double y, double x)
{
    double q, ix;
    mf_dd p;
    if (x > 0x1p900 || x < 0x1p-900) { /* keep two_prod away from overflow and underflow */
        int ex = exponent_of(x);
        x = scale2(x, -ex);
        y = scale2(y, -ex);
    }
    ix = 1.0 / x;
    q = y * ix; /* within 2 ulp, the exact residual corrects it */
    p = two_prod(q, x);
    return dd_make(q, ((y - p.hi) - p.lo) * ix);
}

MF_MATH_INTERNAL double mf_atan(double x)
{
    double ax = absd(x), res;
    if (is_nan(x))
        return quiet(x);
    if (ax < 0x1p-27) /* x - x^3/3 rounds to x */
        return x;
    if (ax <= 1.0) {
        res = dd_round(atan_dd(ax, 0.0));
    } else if (ax < 0x1p60) {
        mf_dd v = ratio_dd(1.0, ax);
        res = dd_round(dd_pio2_minus(atan_dd(v.hi, v.lo)));
    } else { /* pi/2 - 1/x; inf too */
        res = dd_round(dd_pio2_minus(dd_make(1.0 / ax, 0.0)));
    }
    return is_neg(x) ? -res : res;
}

MF_MATH_INTERNAL double mf_atan2(double y, double x)
{
    double ax = absd(x), ay = absd(y), res;
    int xneg = is_neg(x);
    mf_dd a;
    if (is_nan(y))
        return quiet(y);
    if (is_nan(x))
        return quiet(x);
    if (y == 0.0) { /* atan2(+-0, x): +-0 for x = +0 or x > 0, +-pi for x = -0 or x < 0 */
        if (!xneg)
            return y;
        res = PI_HI;
    } else if (x == 0.0) {
        res = PIO2_1;
    } else if (ay == inf_result()) {
        if (ax == inf_result())
            res = xneg ? PI3O4_HI : 0.5 * PIO2_1;
        else
            res = PIO2_1;
    } else if (ax == inf_result()) {
        res = xneg ? PI_HI : 0.0;
    } else {
        double lo = ay < ax ? ay : ax, hi = ay < ax ? ax : ay;
        if (lo < hi * 0x1p-60) { /* atan(t) = t - t^3/3 rounds to t (may underflow) */
            a = dd_make(lo / hi, 0.0);
        } else {
            mf_dd v = ratio_dd(lo, hi);
            a = atan_dd(v.hi, v.lo);
        }
        if (ay > ax)
            a = dd_pio2_minus(a);
        if (xneg)
            a = dd_pi_minus(a);
        res = dd_round(a);
    }
    return is_neg(y) ? -res : res;
}

/* asin(vh + vl) in dd for 0 <= v <= 0.5 (|vl| <= ulp(vh)), relative error < 2^-62:
   asin(c + h) = a0 + a1 h + ... + a12 h^12 (Taylor) with c = j/32 near v, |h| <= 0.0162 */
static mf_dd asin_dd(double vh, double vl)
{
    int j = (int)(vh * 32.0 + 0x1.fp-2); /* + 0.484375: v >= c/2, so h is exact */
    const double *a = ASIN_T[j];
    double h = vh - (double)j * 0x1p-5; /* exact (Sterbenz) */
    double h2 = h * h, h4 = h2 * h2, h8 = h4 * h4, tail;
    mf_dd p, s;
    tail = h2 * (((a[4] + h * a[5]) + h2 * (a[6] + h * a[7])) +
                 h4 * ((a[8] + h * a[9]) + h2 * (a[10] + h * a[11])) +
                 h8 * ((a[12] + h * a[13]) + h2 * a[14]));
    p = two_prod(a[2], h);
    p.lo += a[3] * h + vl * (a[2] + 2.0 * a[4] * h); /* vl times the derivative */
    s = fast_two_sum(a[0], p.hi); /* |a0| >= asin(1/32) > |h| or a0 = 0 */
    s.lo += (a[1] + p.lo) + tail;
    return s; /* not normalized: |lo| < 2^-10 |hi| */
}

/* asin(sqrt(z)) in dd for 0 < z <= 1/4 */
static mf_dd asin_sqrt(double z)
{
    double iz = 1.0 / z, s = sqrt(z); /* in parallel */
    mf_dd e = two_prod(s, s);
    /* sqrt(z) = s + (z - s^2)/(2 s), 1/(2 s) = s/(2 z) */
    return asin_dd(s, ((z - e.hi) - e.lo) * (0.5 * s * iz));
}

MF_MATH_INTERNAL double mf_asin(double x)
{
    double ax = absd(x), res;
    if (is_nan(x))
        return quiet(x);
    if (ax > 1.0)
        return nan_result();
    if (ax < 0x1p-26) /* x + x^3/6 rounds to x */
        return x;
    if (ax <= 0.5) {
        res = dd_round(asin_dd(ax, 0.0));
    } else if (ax < 1.0) { /* pi/2 - 2 asin(sqrt((1 - x)/2)), 1 - x exact */
        mf_dd a = asin_sqrt((1.0 - ax) * 0.5);
        res = dd_round(dd_pio2_minus(dd_make(2.0 * a.hi, 2.0 * a.lo)));
    } else {
        res = PIO2_1;
    }
    return is_neg(x) ? -res : res;
}

MF_MATH_INTERNAL double mf_acos(double x)
{
    double ax = absd(x);
    mf_dd a;
    if (is_nan(x))
        return quiet(x);
    if (ax > 1.0)
        return nan_result();
    if (x == 1.0)
        return 0.0;
    if (x == -1.0)
        return PI_HI;
    if (ax <= 0.5) { /* pi/2 - asin(x) */
        a = asin_dd(ax, 0.0);
        return dd_round(dd_pio2_minus(is_neg(x) ? dd_neg(a) : a));
    }
    a = asin_sqrt((1.0 - ax) * 0.5); /* acos(|x|) = 2 asin(sqrt((1 - |x|)/2)) */
    a = dd_make(2.0 * a.hi, 2.0 * a.lo);
    return dd_round(is_neg(x) ? dd_pi_minus(a) : a);
}

/* ---- sinh, cosh, tanh ----------------------------------------------------------------- */

/* e^ax / 2 for 22 <= ax <= 711 */
static double exp_half(double ax)
{
    int k;
    mf_dd h = two_sum(ax, -LN2_HI), e;
    e = exp_kernel(h.hi, h.lo - LN2_LO, &k);
    return exp_finish(e, k);
}

/* e^ax / 2 and e^-ax / 2 as dd (not normalized) for 0 <= ax < 22: one reduction for
   both, e^-x = 2^(-k-1) 2^((128-j)/128) e^-r (j > 0), and the series split into its
   even and odd parts */
static void exp_pm_half(double ax, mf_dd *ep, mf_dd *em)
{
    double fn = (ax * EXP_INV_LN2_128 + SHIFT) - SHIFT;
    int n = (int)fn, j = n & 127, k = n >> 7, jm = (128 - j) & 127, km = j ? -k - 1 : -k;
    double r1 = ax - fn * EXP_L1, rh, rl, r2, r4, ev, od, lp, lm, th, tl, uh, ul;
    mf_dd r = two_sum(r1, -(fn * EXP_L2)), a, b, s, t;
    r.lo -= fn * EXP_L3;
    rh = r.hi;
    rl = r.lo;
    r2 = rh * rh;
    r4 = r2 * r2;
    ev = r2 * ((EXP_C[0] + r2 * EXP_C[2]) + r4 * EXP_C[4]);      /* r^2/2 + r^4/24 + r^6/720 */
    od = r2 * rh * ((EXP_C[1] + r2 * EXP_C[3]) + r4 * EXP_C[5]); /* r^3/6 + ... + r^7/5040 */
    lp = rl + rh * rl + (ev + od);  /* e^r = 1 + rh + lp */
    lm = rh * rl - rl + (ev - od);  /* e^-r = 1 - rh + lm */
    th = EXP_T[j][0];
    tl = EXP_T[j][1];
    uh = EXP_T[jm][0];
    ul = EXP_T[jm][1];
    a = two_prod(th, rh);
    s = fast_two_sum(th, a.hi);
    s.lo += a.lo + th * lp + tl + tl * (rh + lp);
    b = two_prod(uh, rh);
    t = fast_two_sum(uh, -b.hi);
    t.lo += (ul + ul * (lm - rh)) + uh * lm - b.lo;
    th = pow2i(k - 1);
    uh = pow2i(km - 1);
    *ep = dd_make(s.hi * th, s.lo * th);
    *em = dd_make(t.hi * uh, t.lo * uh);
}

MF_MATH_INTERNAL double mf_sinh(double x)
{
    double ax = absd(x), res;
    if (is_nan(x))
        return quiet(x);
    if (ax < 0x1p-26) /* x + x^3/6 rounds to x */
        return x;
    if (ax < 0.125) { /* the series: x^3/6 < 2^-8.5 x */
        double z = ax * ax, z2 = z * z;
        res = ax + ax * z *
                       ((SINH_C[0] + z * SINH_C[1]) +
                        z2 * ((SINH_C[2] + z * SINH_C[3]) + z2 * (SINH_C[4] + z * SINH_C[5])));
    } else if (ax < 22.0) { /* (e^ax - e^-ax)/2, cancellation below a factor 8 */
        mf_dd p, m, d;
        exp_pm_half(ax, &p, &m);
        d = two_sum(p.hi, -m.hi);
        res = d.hi + (d.lo + (p.lo - m.lo));
    } else if (ax <= 711.0) { /* e^-ax < 2^-63 e^ax */
        res = exp_half(ax);
    } else {
        res = inf_result();
    }
    return is_neg(x) ? -res : res;
}

MF_MATH_INTERNAL double mf_cosh(double x)
{
    double ax = absd(x);
    mf_dd p, m, d;
    if (is_nan(x))
        return quiet(x);
    if (ax < 0x1p-27) /* 1 + x^2/2 rounds to 1 */
        return 1.0;
    if (ax > 711.0)
        return inf_result();
    if (ax >= 22.0)
        return exp_half(ax);
    exp_pm_half(ax, &p, &m);
    d = fast_two_sum(p.hi, m.hi);
    return d.hi + (d.lo + (p.lo + m.lo));
}

MF_MATH_INTERNAL double mf_tanh(double x)
{
    double ax = absd(x), res;
    if (is_nan(x))
        return quiet(x);
    if (ax < 0x1p-27) /* x - x^3/3 rounds to x */
        return x;
    if (ax > 22.0) { /* 1 - tanh < 2^-62 */
        res = 1.0;
    } else { /* E/(E + 2) with E = e^(2 ax) - 1 */
        mf_dd e = expm1_dd(2.0 * ax);
        res = dd_round(dd_div(e, dd_add(e, dd_make(2.0, 0.0))));
    }
    return is_neg(x) ? -res : res;
}

/* ---- cbrt ------------------------------------------------------------------------------- */

MF_MATH_INTERNAL double mf_cbrt(double x)
{
    double ax = absd(x), m, y, v;
    int e, q, adj = 0, rr, i;
    uint64_t u;
    mf_dd s, c;
    if (is_nan(x))
        return quiet(x);
    if (x == 0.0 || ax == inf_result())
        return x;
    if (ax < 0x1p-1022) { /* subnormal: 2^54 = (2^18)^3 */
        ax *= 0x1p54;
        adj = -18;
    }
    u = d2bits(ax);
    e = (int)(u >> 52) - 1023;
    m = bits2d((u & MF_MANT) | MF_ONE); /* [1, 2) */
    q = (e + 3 * 1100) / 3 - 1100;      /* floor(e / 3) */
    rr = e - 3 * q;                     /* 0, 1, 2 */
    v = m * (double)(1 << rr);          /* [1, 8): cbrt(ax) = cbrt(v) 2^q */
    /* cbrt(m) to 1.3e-3: -0.058636 m^2 + 0.433559 m + 0.62636 (hex: exact everywhere) */
    y = (-0x1.e0589acbc8c0dp-5 * m + 0x1.bbf6e3f78bbd4p-2) * m + 0x1.40b242070b8d0p-1;
    if (rr == 1)
        y *= CBRT2;
    else if (rr == 2)
        y *= CBRT4;
    for (i = 0; i < 3; i++) /* Newton: 1e-3 -> 1e-6 -> 1e-12 -> 1e-24 */
        y = y - (y * y * y - v) / (3.0 * y * y);
    /* one more step with the exact residual y^3 - v */
    s = two_prod(y, y);
    c = two_prod(s.hi, y);
    c.lo += s.lo * y;
    y = y - ((c.hi - v) + c.lo) / (3.0 * y * y);
    y *= pow2i(q + adj);
    return is_neg(x) ? -y : y;
}
