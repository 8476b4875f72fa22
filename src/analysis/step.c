/* Step responses of the cable platform (Sect. 6, Fig. 13): a constant force or
 * moment at O_C switched on at t = 0, the dominant frequency of the response and
 * the static offset it oscillates about. */
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "fss/lumped.h"
#include "math/lin6.h"

static double hann(size_t i, size_t n) { return 0.5 * (1.0 - cos(2.0 * M_PI * (double)i / (double)(n - 1))); }

static double hann_mean(const double *x, size_t n, size_t stride)
{
    double sw = 0, sx = 0;
    for (size_t i = 0; i < n; i++) {
        double w = hann(i, n);
        sw += w;
        sx += w * x[i * stride];
    }
    return sx / sw;
}

/* |DTFT|^2 of y at frequency f (Goertzel recurrence). */
static double dtft_power(const double *y, size_t n, double f, double dt)
{
    double cf = 2.0 * cos(2.0 * M_PI * f * dt), s1 = 0, s2 = 0;
    for (size_t i = 0; i < n; i++) {
        double s0 = y[i] + cf * s1 - s2;
        s2 = s1;
        s1 = s0;
    }
    return s1 * s1 + s2 * s2 - cf * s1 * s2;
}

int fss_dominant_frequency(const double *x, size_t n, size_t stride, double dt_s, double fmax_hz, double *f_hz,
                           double *mean)
{
    if (n < 16 || !(dt_s > 0)) return -1;
    double mu = hann_mean(x, n, stride), T = (double)n * dt_s;
    if (mean) *mean = mu;
    size_t N = 1;
    while (N < 8 * n) N *= 2; /* zero padding: bins of 1/(8 T) or finer */
    double *y = calloc(N, sizeof *y), *p = calloc(n, sizeof *p);
    if (!y || !p) {
        free(y);
        free(p);
        return -1;
    }
    for (size_t i = 0; i < n; i++) p[i] = y[i] = (x[i * stride] - mu) * hann(i, n);
    gsl_fft_real_radix2_transform(y, 1, N);
    double df = 1.0 / ((double)N * dt_s), fmax = 0.5 / dt_s;
    if (fmax_hz > 0 && fmax_hz < fmax) fmax = fmax_hz;
    size_t best = 0;
    double pbest = 0;
    for (size_t k = 1; k < N / 2 && (double)k * df <= fmax; k++) {
        if ((double)k * df < 1.0 / T) continue;
        double pk = y[k] * y[k] + y[N - k] * y[N - k];
        if (pk > pbest) pbest = pk, best = k;
    }
    int st = -1;
    if (best > 0 && pbest > 0) {
        /* golden-section search for the maximum of |DTFT|^2 within one bin either side */
        const double g = 0.5 * (sqrt(5.0) - 1.0);
        double a = ((double)best - 1.0) * df, b = ((double)best + 1.0) * df;
        double c = b - g * (b - a), d = a + g * (b - a);
        double pc = dtft_power(p, n, c, dt_s), pd = dtft_power(p, n, d, dt_s);
        while (b - a > 1e-9 * b) {
            if (pc > pd) {
                b = d, d = c, pd = pc;
                c = b - g * (b - a);
                pc = dtft_power(p, n, c, dt_s);
            } else {
                a = c, c = d, pc = pd;
                d = a + g * (b - a);
                pd = dtft_power(p, n, d, dt_s);
            }
        }
        *f_hz = 0.5 * (a + b);
        st = 0;
    }
    free(y);
    free(p);
    return st;
}

size_t fss_step_samples(double duration_s, double dt_s) { return (size_t)floor(duration_s / dt_s + 0.5) + 1; }

int fss_step_response(const fss_model *m, int axis, double magnitude, double duration_s, double *record,
                      size_t record_rows, fss_step_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    const double dt = m->def.sim.dt_s;
    if (axis < 0 || axis > 5) {
        if (err) snprintf(err, errlen, "step: axis %d: must be one of x, y, z, a, b, c", axis);
        return FSS_ERR_INVALID;
    }
    if (!isfinite(magnitude) || magnitude == 0) {
        if (err) snprintf(err, errlen, "step: magnitude=%g: must be finite and non-zero (N or N m)", magnitude);
        return FSS_ERR_INVALID;
    }
    if (!isfinite(duration_s) || !(duration_s >= 64 * dt) || duration_s / dt > 1e8) {
        if (err) snprintf(err, errlen, "step: duration=%g s: must be at least 64 steps of sim.dt_s=%g s and at most 1e8 steps",
                          duration_s, dt);
        return FSS_ERR_INVALID;
    }
    size_t n = fss_step_samples(duration_s, dt);
    double *rec = record;
    if (rec && record_rows < n) {
        if (err) snprintf(err, errlen, "step: record has %zu rows, needs %zu", record_rows, n);
        return FSS_ERR_INVALID;
    }
    if (!rec && !(rec = malloc(n * 7 * sizeof *rec))) return FSS_ERR_NOMEM;
    res->axis = axis;
    res->magnitude = magnitude;
    res->duration_s = duration_s;
    res->dt_s = dt;
    res->samples = n;

    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state s = fss_platform_nominal(m);
    double ext[6] = {0};
    ext[axis] = magnitude;
    int st = FSS_OK;
    /* lumped cables: platform and chains in one RK4 from their joint unloaded equilibrium, the
     * offsets measured from it (it differs from the nominal pose by the discretisation) */
    fss_lumped *L = NULL;
    double *yc = NULL, t_ref[3], phi_ref[3] = {0, 0, 0};
    memcpy(t_ref, m->def.cable.nominal_position_m, sizeof t_ref);
    if (m->def.cable.model == FSS_CABLE_LUMPED) {
        if ((st = fss_lumped_create(m, &L, err, errlen))) goto done;
        if (!(yc = calloc(fss_lumped_state_size(L), sizeof *yc))) {
            st = FSS_ERR_NOMEM;
            goto done;
        }
        if ((st = fss_lumped_equilibrium(L, &b, NULL, &s, yc, err, errlen))) goto done;
        memcpy(t_ref, s.t_m, sizeof t_ref);
        memcpy(phi_ref, s.phi_rad, sizeof phi_ref);
    }
    for (size_t i = 0; i < n; i++) {
        double *row = rec + 7 * i;
        row[0] = (double)i * dt;
        for (int k = 0; k < 3; k++) {
            row[1 + k] = s.t_m[k] - t_ref[k];
            row[4 + k] = s.phi_rad[k] - phi_ref[k];
        }
        for (int k = 0; k < 6; k++) res->max_abs_offset[k] = fmax(res->max_abs_offset[k], fabs(row[1 + k]));
        if (i + 1 == n) break;
        int slack = 0;
        if ((st = L ? fss_lumped_rk4_step(L, &b, ext, dt, &s, yc, &slack) : fss_platform_rk4_step(m, &b, ext, dt, &s, &slack))) {
            if (err) snprintf(err, errlen, "step: singular mass matrix at t = %g s", row[0]);
            goto done;
        }
        if (slack) res->slack_steps++;
        if (slack > res->slack_max) res->slack_max = slack;
    }
    for (int k = 0; k < 6; k++) res->mean_offset[k] = hann_mean(rec + 1 + k, n, 7);
    if (fss_dominant_frequency(rec + 1 + axis, n, 7, dt, 10.0, &res->frequency_hz, &res->static_offset)) {
        res->frequency_hz = NAN;
        res->static_offset = res->mean_offset[axis];
    }
    res->stiffness = magnitude / res->static_offset;

    /* cross-checks: linear K^-1 w about the unloaded equilibrium, and the nonlinear equilibrium */
    {
        fss_platform_state s0 = fss_platform_nominal(m), se;
        double R[3][3], K[6][6], q[6];
        fss_platform_rotation(m, s0.phi_rad, R);
        fss_cable_stiffness(m, &b, s0.t_m, (const double(*)[3])R, K);
        mat6 A;
        memcpy(A.a, K, sizeof A.a);
        if (mat6_solve(&A, ext, q)) {
            if (err) snprintf(err, errlen, "step: the stiffness matrix is singular at the nominal pose");
            st = FSS_ERR_SINGULAR;
            goto done;
        }
        res->static_offset_linear = q[axis];
        res->stiffness_linear = magnitude / q[axis];
        if ((st = fss_cable_equilibrium(m, &b, ext, &se, NULL, NULL, err, errlen))) goto done;
        res->static_offset_newton =
            axis < 3 ? se.t_m[axis] - m->def.cable.nominal_position_m[axis] : se.phi_rad[axis - 3];
    }
done:
    if (rec != record) free(rec);
    free(yc);
    fss_lumped_free(L);
    return st;
}
