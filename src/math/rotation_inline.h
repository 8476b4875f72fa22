/* The coefficient functions of the rotation formulas (src/math/rotation.c) and rot_exp_jlinv as
 * inline functions, for a caller on a hot path (the simulation's platform rotation, every RK4
 * stage): the same operations, so the same results as the library's functions. */
#ifndef FSS_MATH_ROTATION_INLINE_H
#define FSS_MATH_ROTATION_INLINE_H

#include <math.h>

#include "math/vec3.h"

/* The coefficient functions of the rotation formulas below, with their Taylor series for small
 * angles: below 0.1 rad the series (five terms, truncation below 1e-17 relative) are exact to
 * rounding and avoid both the trigonometry and the cancellation of 1 - cos t and t - sin t (which
 * costs digits: 1e-8 relative at t = 1e-4). x = t^2 = |phi|^2 (no square root for the series). The series multiply by the coefficients'
 * reciprocals (rounded constants; a division's latency is several multiplications'). */
static const double rot_series_x = 0.01; /* t below 0.1 rad: x = t^2 below 0.01 */

/* [phi]x [phi]x, the products of m3_mul(K, K) without its zero terms (the same values). */
static inline m3 skew_sq(v3 p)
{
    m3 r = {{{(-p.z) * p.z + p.y * (-p.y), p.y * p.x, (-p.z) * (-p.x)},
             {(-p.x) * (-p.y), p.z * (-p.z) + (-p.x) * p.x, p.z * p.y},
             {p.x * p.z, (-p.y) * (-p.z), (-p.y) * p.y + p.x * (-p.x)}}};
    return r;
}
static inline double sinc_t(double t, double x, double st) /* sin t / t */
{
    return x < rot_series_x ? 1.0 - x * (1.0 / 6.0) * (1.0 - x * (1.0 / 20.0) * (1.0 - x * (1.0 / 42.0) * (1.0 - x * (1.0 / 72.0)))) : st / t;
}
static inline double cosc_t(double t, double x, double ct) /* (1 - cos t) / t^2 */
{
    return x < rot_series_x ? 0.5 - x * (1.0 / 24.0) * (1.0 - x * (1.0 / 30.0) * (1.0 - x * (1.0 / 56.0) * (1.0 - x * (1.0 / 90.0)))) : (1.0 - ct) / x;
}
static inline double sinc3_t(double t, double x, double st) /* (t - sin t) / t^3 */
{
    return x < rot_series_x ? (1.0 - x * (1.0 / 20.0) * (1.0 - x * (1.0 / 42.0) * (1.0 - x * (1.0 / 72.0) * (1.0 - x * (1.0 / 110.0))))) * (1.0 / 6.0)
                                : (t - st) / (x * t);
}
static inline double jinv_t(double t, double x, double st, double ct) /* (1 - (t/2) cot(t/2)) / t^2 */
{
    return x < rot_series_x ? 1.0 / 12.0 + x * (1.0 / 720.0 + x * (1.0 / 30240.0 + x * (1.0 / 1209600.0 + x * (1.0 / 47900160.0))))
                                : (1.0 - 0.5 * t * st / (1.0 - ct)) / x;
}

/* rot_exp(phi) and rot_left_jacobian_inv(phi) together (rot_exp_jlinv); always inline (the
 * simulation calls it on both its platform and its SAS rotation: out of line, its outputs would
 * go through memory) */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void rot_exp_jlinv_inline(v3 phi, m3 *R, m3 *Jinv)
{
    /* the formulas of rot_exp and rot_left_jacobian_inv, the trigonometry once */
    double x = v3_dot(phi, phi), t = x < rot_series_x ? 0.0 : sqrt(x); /* t only outside the series */
    m3 K = m3_skew(phi);
    m3 K2 = skew_sq(phi);
    double st = x < rot_series_x ? 0.0 : sin(t), ct = x < rot_series_x ? 1.0 : cos(t);
    *R = m3_add(m3_identity(), m3_add(m3_scale(K, sinc_t(t, x, st)), m3_scale(K2, cosc_t(t, x, ct))));
    *Jinv = m3_add(m3_sub(m3_identity(), m3_scale(K, 0.5)), m3_scale(K2, jinv_t(t, x, st, ct)));
}

#endif
