/*
 * mf_math.h -- deterministic elementary functions of the MountFMI runtime (mf_math.c).
 *
 * Same bits on every platform and C runtime (libm's sin, exp, pow, ... are not):
 * only IEEE basic operations, sqrt and integer arithmetic inside.  Every function is
 * within 1 ulp of the exact result for all finite arguments (most within 0.51 ulp),
 * with the C99 Annex F special values; see the README of this folder for the figures.
 *
 * The natural logarithm is mf_ln, not mf_log: mf_log is the runtime's logger
 * (mf_runtime.h), and both are linked into every FMU.
 *
 * Self-contained: a generated model.c that includes only "mountfmi_model.h" and
 * <math.h> can include this header too.  Like the rest of the runtime the functions
 * have hidden visibility: the FMU's shared library does not export them.
 */
#ifndef MF_MATH_H
#define MF_MATH_H

#if defined(__GNUC__) && !defined(_WIN32)
#define MF_MATH_INTERNAL __attribute__((visibility("hidden")))
#else
#define MF_MATH_INTERNAL
#endif

#ifdef __cplusplus
extern "C" {
#endif

MF_MATH_INTERNAL double mf_sin(double x);
MF_MATH_INTERNAL double mf_cos(double x);
MF_MATH_INTERNAL void mf_sincos(double x, double *s, double *c);  /* both, one reduction */
MF_MATH_INTERNAL void mf_sincos2(double x0, double x1, double *s0, double *c0, double *s1,
                                 double *c1);                      /* two mf_sincos */
MF_MATH_INTERNAL double mf_tan(double x);
MF_MATH_INTERNAL double mf_asin(double x);
MF_MATH_INTERNAL double mf_acos(double x);
MF_MATH_INTERNAL double mf_atan(double x);
MF_MATH_INTERNAL double mf_atan2(double y, double x);
MF_MATH_INTERNAL double mf_sinh(double x);
MF_MATH_INTERNAL double mf_cosh(double x);
MF_MATH_INTERNAL double mf_tanh(double x);
MF_MATH_INTERNAL double mf_exp(double x);
MF_MATH_INTERNAL double mf_expm1(double x);
MF_MATH_INTERNAL double mf_ln(double x);    /* natural logarithm (C's log) */
MF_MATH_INTERNAL double mf_log1p(double x);
MF_MATH_INTERNAL double mf_log10(double x);
MF_MATH_INTERNAL double mf_pow(double x, double y);
MF_MATH_INTERNAL double mf_cbrt(double x);

#ifdef __cplusplus
}
#endif

#endif /* MF_MATH_H */
