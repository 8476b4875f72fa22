#include "math/rotation.h"
#include "math/rotation_inline.h"

m3 rot_exp(v3 phi)
{
    double x = v3_dot(phi, phi), t = x < rot_series_x ? 0.0 : sqrt(x); /* t only outside the series */
    m3 K = m3_skew(phi);
    m3 K2 = skew_sq(phi);
    double st = x < rot_series_x ? 0.0 : sin(t), ct = x < rot_series_x ? 1.0 : cos(t);
    double a = sinc_t(t, x, st), b = cosc_t(t, x, ct); /* sin(t)/t, (1 - cos t)/t^2 */
    return m3_add(m3_identity(), m3_add(m3_scale(K, a), m3_scale(K2, b)));
}

v3 rot_log(m3 R)
{
    double tr = R.m[0][0] + R.m[1][1] + R.m[2][2];
    double c = 0.5 * (tr - 1.0);
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    double t = acos(c);
    v3 w = v3_make(R.m[2][1] - R.m[1][2], R.m[0][2] - R.m[2][0], R.m[1][0] - R.m[0][1]);
    if (t < 1e-5) return v3_scale(w, 0.5 * (1.0 + t * t / 6.0));
    if (M_PI - t < 1e-6) {
        /* angle near pi: axis from the largest diagonal of (R + I)/2 */
        int k = 0;
        for (int i = 1; i < 3; i++)
            if (R.m[i][i] > R.m[k][k]) k = i;
        v3 col = m3_col(m3_add(R, m3_identity()), k);
        return v3_scale(v3_unit(col), t);
    }
    return v3_scale(w, t / (2.0 * sin(t)));
}

m3 rot_zyx(double psi, double theta, double phi)
{
    return m3_mul(m3_rot_z(phi), m3_mul(m3_rot_y(theta), m3_rot_x(psi)));
}

void rot_zyx_angles(m3 R, double out[3])
{
    out[1] = asin(fmax(-1.0, fmin(1.0, -R.m[2][0])));
    out[0] = atan2(R.m[2][1], R.m[2][2]);
    out[2] = atan2(R.m[1][0], R.m[0][0]);
}

m3 rot_zyx_rate_matrix(double psi, double theta, double phi)
{
    (void)psi;
    /* w = phi_dot z + theta_dot Rz(phi) y + psi_dot Rz(phi) Ry(theta) x */
    m3 Rz = m3_rot_z(phi);
    m3 Rzy = m3_mul(Rz, m3_rot_y(theta));
    return m3_cols(m3_col(Rzy, 0), m3_col(Rz, 1), v3_make(0, 0, 1));
}

m3 rot_left_jacobian_inv(v3 phi)
{
    double x = v3_dot(phi, phi), t = x < rot_series_x ? 0.0 : sqrt(x); /* t only outside the series */
    m3 K = m3_skew(phi);
    double st = x < rot_series_x ? 0.0 : sin(t), ct = x < rot_series_x ? 1.0 : cos(t);
    double c = jinv_t(t, x, st, ct);
    return m3_add(m3_sub(m3_identity(), m3_scale(K, 0.5)), m3_scale(skew_sq(phi), c));
}

m3 rot_left_jacobian(v3 phi)
{
    double x = v3_dot(phi, phi), t = x < rot_series_x ? 0.0 : sqrt(x); /* t only outside the series */
    m3 K = m3_skew(phi);
    double st = x < rot_series_x ? 0.0 : sin(t), ct = x < rot_series_x ? 1.0 : cos(t);
    double a = cosc_t(t, x, ct), b = sinc3_t(t, x, st); /* (1 - cos t)/t^2, (t - sin t)/t^3 */
    return m3_add(m3_identity(), m3_add(m3_scale(K, a), m3_scale(skew_sq(phi), b)));
}

m3 rot_orthonormalize(m3 R)
{
    v3 x = v3_unit(m3_col(R, 0));
    v3 y = m3_col(R, 1);
    y = v3_unit(v3_sub(y, v3_scale(x, v3_dot(x, y))));
    v3 z = v3_cross(x, y);
    return m3_cols(x, y, z);
}

void rot_exp_jlinv(v3 phi, m3 *R, m3 *Jinv) { rot_exp_jlinv_inline(phi, R, Jinv); }
