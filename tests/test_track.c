/* Tracking in the coupled simulation (issue 14, docs/tracking.md): winches drive the unstretched
 * cable lengths to the plan's, the rotator follows it, the target moves with it. */
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "fss/plan.h"
#include "fss/sim.h"
#include "math/rotation.h"
#include "sim/track.h"
#include "still_track.h"
#include "test.h"

static int sanitized(void) { return getenv("FSS_SANITIZED") != NULL; }

static fss_model *make(int cable_model, double area_m2, int control)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.cable.model = cable_model;
    d.wind.area_m2 = area_m2;
    d.control.kind = control;
    fss_model *m = malloc(sizeof *m);
    char err[512];
    int st = fss_model_init(m, &d, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return m;
}

/* a synthetic path: the platform moves along X by dx_m and tilts about Y by tilt_rad on a cosine profile
 * (at rest at both ends; smooth: peak speed pi/2 times the mean), the B axis turns back by the same angle
 * (the SAS base stays level); n samples dt_s apart; lengths by statics */
static fss_track_point *path(const fss_model *m, int n, double dt_s, double dx_m, double tilt_rad)
{
    fss_track_point *p = calloc((size_t)n, sizeof *p);
    char err[512];
    for (int i = 0; i < n; i++) {
        double t = i * dt_s, u = 0.5 * (1.0 - cos(M_PI * i / (n - 1)));
        p[i].t_s = 100.0 + t; /* the run's time 0 is the first sample */
        memcpy(p[i].platform_m, m->def.cable.nominal_position_m, sizeof p[i].platform_m);
        p[i].platform_m[0] += dx_m * u;
        p[i].platform_phi_rad[1] = tilt_rad * u;
        p[i].theta_b_rad = -tilt_rad * u;
        int st = fss_track_point_lengths(m, &p[i], NULL, err, sizeof err);
        CHECK_MSG(st == FSS_OK, "%s", err);
    }
    return p;
}

typedef struct {
    double max_dev, end_dev, rms_e, max_e; /* platform deviation from the plan: max, mean over the last hold */
} track_result;

static fss_sim_summary run_track(const fss_model *m, const fss_track_point *p, int n, double duration_s,
                                 double hold_from_s, track_result *res)
{
    fss_model_def d = m->def;
    fss_sim *s = NULL;
    char err[512];
    fss_model *mm = malloc(sizeof *mm);
    d.sim.duration_s = duration_s;
    CHECK(fss_model_init(mm, &d, err, sizeof err) == FSS_OK);
    CHECK_MSG(fss_model_sim_create_track(mm, n, p, &s, err, sizeof err) == FSS_OK, "%s", err);
    memset(res, 0, sizeof *res);
    double mean[3] = {0, 0, 0};
    long nh = 0;
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        double dev = sqrt(r->platform_offset_m[0] * r->platform_offset_m[0] + r->platform_offset_m[1] * r->platform_offset_m[1] +
                          r->platform_offset_m[2] * r->platform_offset_m[2]);
        res->max_dev = fmax(res->max_dev, dev);
        if (r->t_s >= hold_from_s) {
            for (int i = 0; i < 3; i++) mean[i] += r->platform_offset_m[i];
            nh++;
        }
    }
    if (nh) res->end_dev = sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]) / (double)nh;
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    res->rms_e = sum.terminal_error_rms_m;
    res->max_e = sum.terminal_error_max_m;
    fss_sim_free(s);
    free(mm);
    return sum;
}

/* the commanded lengths put the platform on the planned pose: a slow windless run, straight and catenary
 * cables (the static residual at the last pose, after the motion has settled) */
static void test_lengths_hold_pose(void)
{
    const int models[2] = {FSS_CABLE_STRAIGHT, FSS_CABLE_CATENARY};
    static const char *const names[2] = {"straight", "catenary"};
    for (int k = 0; k < 2; k++) {
        fss_model *m = make(models[k], 0.0, FSS_CONTROL_NONE);
        int n = sanitized() ? 16 : 61;
        /* 0.5 m and 0.3 deg in a minute (n = 61): about the sidereal speed over the focal sphere, 11.6 mm/s */
        fss_track_point *p = path(m, n, 1.0, 0.5 * (n - 1) / 60.0, 0.3 * M_PI / 180 * (n - 1) / 60.0);
        track_result r;
        fss_sim_summary sum = run_track(m, p, n, n - 1 + 30.0, n - 1.0, &r);
        CHECK(!sum.diverged && sum.tracking);
        printf("  %s cables: platform deviation from the plan max %.3g mm, mean over the last 30 s (at rest) %.3g mm; "
               "terminal %.3g mm RMS\n",
               names[k], r.max_dev * 1e3, r.end_dev * 1e3, r.rms_e * 1e3);
        CHECK_MSG(r.end_dev < 0.02e-3, "end deviation %g m", r.end_dev);
        CHECK_MSG(r.max_dev < 1e-3, "max deviation %g m", r.max_dev);
        /* without wind, tracking alone holds the terminal within 10 mm RMS of the moving target */
        CHECK_MSG(r.rms_e < 10e-3, "terminal RMS %g m", r.rms_e);
        free(p);
        free(m);
    }
}

/* the statics alone, every cable model: a still track at an off-nominal pose (0.5 m, 0.3 deg) with its
 * commanded lengths holds the platform there, windless (lumped: the chains' offset from the catenary's
 * lengths is taken at the nominal pose) */
static void test_still_offnominal(void)
{
    const int models[3] = {FSS_CABLE_STRAIGHT, FSS_CABLE_CATENARY, FSS_CABLE_LUMPED};
    static const char *const names[3] = {"straight", "catenary", "lumped"};
    for (int k = 0; k < 3; k++) {
        fss_model *m = make(models[k], 0.0, FSS_CONTROL_NONE);
        fss_track_point *p = path(m, 3, 1.0, 0.5, 0.3 * M_PI / 180);
        p[0] = p[1] = p[2];
        p[0].t_s = 0, p[1].t_s = 1, p[2].t_s = 2;
        track_result r;
        fss_sim_summary sum = run_track(m, p, 3, sanitized() ? 5.0 : 20.0, 0.0, &r);
        /* the same model's fixed-target run at its nominal pose: its own windless motion (the lumped chains'
         * initial state is not exactly the platform's equilibrium: millimetres) */
        fss_model_def d = m->def;
        d.sim.duration_s = sanitized() ? 5.0 : 20.0;
        fss_sim_summary fixed;
        char err[512];
        fss_model *mf = malloc(sizeof *mf);
        CHECK(fss_model_init(mf, &d, err, sizeof err) == FSS_OK);
        CHECK(fss_model_sim_run(mf, &fixed, NULL, NULL, err, sizeof err) == FSS_OK);
        printf("  still at an off-nominal pose, %s cables: deviation from the pose at most %.3g mm (the fixed-target "
               "run at the nominal pose: %.3g mm)\n", names[k], r.max_dev * 1e3, fixed.platform_offset_max_m * 1e3);
        CHECK(!sum.diverged);
        if (k < 2)
            CHECK_MSG(r.max_dev < 1e-6, "%s: %g m", names[k], r.max_dev);
        else
            CHECK_MSG(fabs(r.max_dev - fixed.platform_offset_max_m) < 0.05 * fixed.platform_offset_max_m + 1e-5, "%s: %g m",
                      names[k], r.max_dev);
        free(mf);
        free(p);
        free(m);
    }
}

/* lumped cables far from the nominal pose: a still track at the planned pose of a 35 deg source (h = 0),
 * windless, no control. There the shortest cable is about 223 m instead of 317 m: its chain's axial modes
 * are above the RK4 step's limit (h omega_max 3.2 > 2.8) unless the step is cut into sub-steps; and with drive
 * sides (the fast preset's cables) the tower tensions differ from the nominal ones by up to 220 kN, which
 * pays up to 0.17 m of cable over the pulleys unless the winches take it back. Either way the platform
 * left the pose by 0.3-1 m; held, it moves by millimetres (the chains' own start, as at the nominal pose). */
static void test_lumped_far_pose(void)
{
    static const char *const names[2] = {"lumped", "lumped with drive sides (fast)"};
    for (int k = 0; k < 2; k++) {
        fss_model_def d = fss_default_model_def(k ? FSS_PRESET_FAST : FSS_PRESET_PHYSICAL);
        d.cable.model = FSS_CABLE_LUMPED;
        d.wind.v10_mps = 0.0;
        d.control.kind = FSS_CONTROL_NONE;
        d.sim.start = FSS_START_REST;
        d.sim.stats_from_s = 0.0;
        d.sim.duration_s = sanitized() ? 4.0 : 10.0;
        fss_model *m = malloc(sizeof *m);
        char err[512];
        CHECK_MSG(fss_model_init(m, &d, err, sizeof err) == FSS_OK, "%s", err);
        fss_track_point p[3];
        still_track_at(m, d.site.latitude_rad - 35.0 * M_PI / 180, 0.0, p);
        track_result r;
        fss_sim_summary sum = run_track(m, p, 3, d.sim.duration_s, 0.0, &r);
        printf("  still at the 35 deg pose (shortest cable %.0f m), %s: deviation from the pose at most %.3g mm, "
               "tensions %.0f..%.0f kN\n", fmin(fmin(fmin(p[0].unstretched_m[0], p[0].unstretched_m[1]), fmin(p[0].unstretched_m[2], p[0].unstretched_m[3])), fmin(p[0].unstretched_m[4], p[0].unstretched_m[5])),
               names[k], r.max_dev * 1e3, sum.cable_tension_min_N / 1e3, sum.cable_tension_max_N / 1e3);
        CHECK(!sum.diverged);
        CHECK_MSG(r.max_dev < 10e-3, "%s: %g m", names[k], r.max_dev);
        free(m);
    }
}

/* the winches keep their limits: a path that asks for more than they can give */
static void test_winch_limits(void)
{
    fss_model *m = make(FSS_CABLE_STRAIGHT, 0.0, FSS_CONTROL_NONE);
    int n = 3;
    fss_track_point *p = path(m, n, 5.0, 4.0, 0.0); /* 4 m in 10 s: the winches saturate */
    track_result r;
    fss_sim_summary sum = run_track(m, p, n, sanitized() ? 5.0 : 20.0, 1e9, &r);
    const fss_winch_def *w = &m->def.winch;
    printf("  winch speed max %.4g m/s (limit %g), acceleration max %.4g m/s^2 (limit %g)\n", sum.winch_speed_max_mps,
           w->speed_max_mps, sum.winch_accel_max_mps2, w->accel_max_mps2);
    CHECK(sum.winch_speed_max_mps <= w->speed_max_mps * (1 + 1e-12));
    CHECK(sum.winch_accel_max_mps2 <= w->accel_max_mps2 * (1 + 1e-12));
    CHECK(sum.winch_accel_max_mps2 >= w->accel_max_mps2 * (1 - 1e-12)); /* it did saturate */
    free(p);
    free(m);
}

/* a track that holds the nominal pose with the model's lengths is the fixed-target run, wind and all */
static void test_still_track_is_fixed_run(void)
{
    fss_model *m = make(FSS_CABLE_STRAIGHT, 150.0, FSS_CONTROL_KINEMATIC);
    fss_model_def d = m->def;
    d.sim.duration_s = sanitized() ? 2.0 : 10.0;
    fss_model *mm = malloc(sizeof *mm);
    char err[512];
    CHECK(fss_model_init(mm, &d, err, sizeof err) == FSS_OK);
    fss_track_point p[2];
    memset(p, 0, sizeof p);
    for (int i = 0; i < 2; i++) {
        p[i].t_s = i * 1e6;
        memcpy(p[i].platform_m, mm->def.cable.nominal_position_m, sizeof p[i].platform_m);
        memcpy(p[i].unstretched_m, mm->cable.unstretched_m, sizeof p[i].unstretched_m);
    }
    fss_sim *a, *b;
    CHECK(fss_model_sim_create(mm, &a, err, sizeof err) == FSS_OK);
    fss_sim_set_rotator_trajectory(a, 1, (double[]){0}, (const double(*)[6])(double[6]){0}, err, sizeof err); /* unlocked */
    CHECK_MSG(fss_model_sim_create_track(mm, 2, p, &b, err, sizeof err) == FSS_OK, "%s", err);
    double dmax = 0, emax = 0;
    while (fss_sim_step(a) && fss_sim_step(b)) {
        const fss_sim_record *ra = fss_sim_last(a), *rb = fss_sim_last(b);
        for (int i = 0; i < 3; i++) dmax = fmax(dmax, fabs(ra->terminal_error_m[i] - rb->terminal_error_m[i]));
        emax = fmax(emax, ra->terminal_error_norm_m);
    }
    printf("  still track vs fixed target: terminal error differs by %.3g m at most (error up to %.3g m)\n", dmax, emax);
    CHECK(emax > 1e-4);
    CHECK(dmax <= 1e-9 * emax + 1e-12);
    fss_sim_free(a);
    fss_sim_free(b);
    free(mm);
    free(m);
}

/* The cabin at rest on its nominal pose with the rotator at the track's angles, rates and
 * accelerations (value y, first and second derivative y1, y2 of fss_track_at). */
static void rotator_motion(const fss_model *m, const double *y, const double *y1, const double *y2, fss_cabin_motion *mo)
{
    fss_cabin_motion_initial(m, mo);
    mo->thA_rad = y[FSS_TRK_THA], mo->thA_radps = y1[FSS_TRK_THA], mo->thA_radps2 = y2[FSS_TRK_THA];
    mo->thB_rad = y[FSS_TRK_THB], mo->thB_radps = y1[FSS_TRK_THB], mo->thB_radps2 = y2[FSS_TRK_THB];
}

/* the interpolant's rates are its derivatives, and a rotator moving at them keeps the cabin's Newton-Euler
 * consistent: the drives' power T_A thA' + T_B thB' equals the rate of change of the cabin's mechanical
 * energy (platform held, SAS at nominal: nothing else does work) */
static void test_rotator_power(void)
{
    fss_model *m = make(FSS_CABLE_STRAIGHT, 0.0, FSS_CONTROL_NONE);
    enum { N = 6 };
    double t[N], v[N * FSS_TRK_NCOL];
    memset(v, 0, sizeof v);
    for (int i = 0; i < N; i++) { /* a fast swing (0.2 rad in 10 s) so that the inertial terms show */
        t[i] = 2.0 * i;
        v[i * FSS_TRK_NCOL + FSS_TRK_THA] = 0.2 * sin(0.3 * t[i]);
        v[i * FSS_TRK_NCOL + FSS_TRK_THB] = -0.15 * sin(0.2 * t[i]) + 0.05;
    }
    fss_series s = {0};
    char err[256];
    CHECK(fss_track_set(&s, N, t, v, err, sizeof err) == FSS_OK);
    double worst = 0, scale = 0, dworst = 0;
    for (double tt = 0.5; tt < 9.5; tt += 0.37) {
        double x[FSS_TRK_NCOL], d1[FSS_TRK_NCOL], d2[FSS_TRK_NCOL], xp[FSS_TRK_NCOL], xm[FSS_TRK_NCOL], hd = 1e-4;
        fss_track_at(&s, tt, x, d1, d2);
        fss_track_at(&s, tt + hd, xp, NULL, NULL);
        fss_track_at(&s, tt - hd, xm, NULL, NULL);
        for (int k = FSS_TRK_THA; k <= FSS_TRK_THB; k++) {
            dworst = fmax(dworst, fabs((xp[k] - xm[k]) / (2 * hd) - d1[k]));
            dworst = fmax(dworst, fabs((xp[k] - 2 * x[k] + xm[k]) / (hd * hd) - d2[k]) * 1e-3);
        }
        /* energy of the cabin's bodies at tt +- hd */
        double E[2];
        for (int q = 0; q < 2; q++) {
            double tq = tt + (q ? hd : -hd), y[FSS_TRK_NCOL], y1[FSS_TRK_NCOL], y2[FSS_TRK_NCOL];
            fss_track_at(&s, tq, y, y1, y2);
            fss_cabin_motion mo;
            rotator_motion(m, y, y1, y2, &mo);
            fss_cabin_kin k;
            CHECK(fss_cabin_kinematics(m, &mo, &k) == FSS_OK);
            double e = 0;
            for (int b = 0; b < FSS_CABIN_NBODIES; b++) {
                const fss_cabin_body *bd = &k.body[b];
                double Iw[3] = {0};
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) Iw[i] += bd->inertia_kgm2[i][j] * bd->w_radps[j];
                for (int i = 0; i < 3; i++)
                    e += 0.5 * bd->mass_kg * bd->v_mps[i] * bd->v_mps[i] + 0.5 * bd->w_radps[i] * Iw[i] -
                         bd->mass_kg * m->def.gravity_mps2[i] * bd->com_m[i];
            }
            E[q] = e;
        }
        fss_cabin_motion mo;
        rotator_motion(m, x, d1, d2, &mo);
        fss_cabin_forces f;
        CHECK(fss_cabin_inverse_dynamics(m, &mo, &f) == FSS_OK);
        double P = f.TA_Nm * mo.thA_radps + f.TB_Nm * mo.thB_radps, dE = (E[1] - E[0]) / (2 * hd);
        worst = fmax(worst, fabs(P - dE));
        scale = fmax(scale, fabs(P));
    }
    printf("  rotator: drive power vs dE/dt differ by %.3g W at most (power up to %.3g W); interpolant rates off by %.3g\n",
           worst, scale, dworst);
    CHECK(scale > 10.0);
    CHECK(worst < 1e-5 * scale + 1e-3);
    CHECK(dworst < 1e-5);
    fss_series_free(&s);
    free(m);
}

/* along a real plan (fss_plan_compute, 33 deg zenith angle) the simulation's moving target is the plan's
 * target at every plan row, and lqg holds the terminal on it without wind */
static void test_plan_target(void)
{
    fss_model *m = make(FSS_CABLE_STRAIGHT, 0.0, FSS_CONTROL_LQG);
    double dec = m->def.site.latitude_rad - 33.0 * M_PI / 180;
    int n = 7;
    fss_plan_row rows[7];
    char err[512];
    CHECK_MSG(fss_plan_compute(m, dec, 0.0, 60.0 / 3600 * FSS_SIDEREAL_RATE, 10.0, rows, n, err, sizeof err) == FSS_OK, "%s", err);
    fss_track_point p[7];
    memset(p, 0, sizeof p);
    for (int i = 0; i < n; i++) {
        p[i].t_s = rows[i].t_s;
        memcpy(p[i].platform_m, rows[i].platform_m, sizeof p[i].platform_m);
        memcpy(p[i].platform_phi_rad, rows[i].platform_phi_rad, sizeof p[i].platform_phi_rad);
        p[i].theta_a_rad = rows[i].theta_a_rad;
        p[i].theta_b_rad = rows[i].theta_b_rad;
        CHECK(fss_track_point_lengths(m, &p[i], NULL, err, sizeof err) == FSS_OK);
        for (int j = 0; j < 6; j++) NEAR(p[i].unstretched_m[j], rows[i].unstretched_m[j], 1e-9);
    }
    fss_model_def d = m->def;
    d.sim.duration_s = sanitized() ? 20.0 : 60.0;
    fss_model *mm = malloc(sizeof *mm);
    CHECK(fss_model_init(mm, &d, err, sizeof err) == FSS_OK);
    fss_sim *s;
    CHECK_MSG(fss_model_sim_create_track(mm, n, p, &s, err, sizeof err) == FSS_OK, "%s", err);
    double worst = 0, e2 = 0;
    long k = 0, compared = 0;
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        e2 += r->terminal_error_norm_m * r->terminal_error_norm_m;
        long i = lround(r->t_s / 10.0);
        if (fabs(r->t_s - 10.0 * i) < 1e-6 && i < n) {
            for (int q = 0; q < 3; q++) worst = fmax(worst, fabs(r->target_m[q] - rows[i].target_m[q]));
            compared++;
        }
        k++;
    }
    double rms = sqrt(e2 / (double)k);
    printf("  plan at 33 deg: target vs the plan's %.3g m at %ld rows; lqg without wind %.3g mm RMS\n", worst, compared, rms * 1e3);
    CHECK(compared >= 2);
    CHECK(worst < 1e-9);
    CHECK(rms < 10e-3);
    fss_sim_free(s);
    free(mm);
    free(m);
}

/* determinism: a copied tracking simulation (lqg scheduled along the same track: three designs, 10 s of
 * plan each) continues bit-identically, across a hand-over between designs; the hand-over is smooth */
static void test_copy(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.control.kind = FSS_CONTROL_LQG;
    d.control.lqg.track_interval_s = 10.0;
    d.sim.duration_s = 30.0;
    fss_model *m = malloc(sizeof *m);
    char err[512];
    CHECK(fss_model_init(m, &d, err, sizeof err) == FSS_OK);
    fss_track_point *p = path(m, 7, 5.0, 0.3, 2e-3);
    fss_sim *a, *b;
    CHECK(fss_model_sim_create_track(m, 7, p, &a, err, sizeof err) == FSS_OK &&
          fss_model_sim_create_track(m, 7, p, &b, err, sizeof err) == FSS_OK);
    double jump = 0, prev = 0;
    for (int i = 0; i < 1500; i++) {
        fss_sim_step(a);
        const fss_sim_record *r = fss_sim_last(a);
        if (i == 1000) jump = fabs(r->sas_cmd_a_mps2[0] - prev); /* the hand-over to the second design at 10 s */
        prev = r->sas_cmd_a_mps2[0];
    }
    printf("  scheduled lqg: SAS command change at the hand-over %.3g m/s^2\n", jump);
    CHECK(jump < 0.05);
    CHECK(fss_sim_copy(b, a) == FSS_OK);
    int same = 1;
    for (int i = 0; i < 1000; i++) {
        fss_sim_step(a);
        fss_sim_step(b);
        same = same && !memcmp(fss_sim_last(a), fss_sim_last(b), sizeof(fss_sim_record));
    }
    CHECK(same);
    fss_sim_summary sum;
    fss_sim_get_summary(a, &sum);
    CHECK(!sum.diverged && sum.terminal_error_rms_m < 2e-3);
    fss_sim *c;
    CHECK(fss_model_sim_create(m, &c, err, sizeof err) == FSS_OK);
    CHECK(fss_sim_copy(c, a) == FSS_ERR_INVALID); /* not designed along the track */
    fss_sim_free(a);
    fss_sim_free(b);
    fss_sim_free(c);
    free(p);
    free(m);
}

/* a tracking step never allocates (malloc interposed in this executable), for every cable model and lqg */
#include "alloc_count.h"

static void test_no_allocation(void)
{
#ifdef HAVE_ALLOC_COUNT
    const int models[3] = {FSS_CABLE_STRAIGHT, FSS_CABLE_CATENARY, FSS_CABLE_LUMPED};
    for (int k = 0; k < 3; k++) {
        fss_model *m = make(models[k], 150.0, k == 0 ? FSS_CONTROL_LQG : FSS_CONTROL_KINEMATIC);
        fss_track_point *p = path(m, 4, 1.0, 0.01, 1e-3);
        fss_sim *s = NULL;
        char err[512];
        CHECK_MSG(fss_model_sim_create_track(m, 4, p, &s, err, sizeof err) == FSS_OK, "%s", err);
        long before = alloc_count;
        for (int i = 0; i < 200; i++) fss_sim_step(s);
        CHECK_MSG(alloc_count == before, "a tracking step allocated %ld times (cable model %d)", alloc_count - before, k);
        fss_sim_free(s);
        free(p);
        free(m);
    }
    long before = alloc_count;
    free(malloc(16));
    CHECK(alloc_count == before + 1);
#endif
}

/* bad input: the perturbation convention, a rotator trajectory, too few samples */
static void test_rejects(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    fss_model *m = malloc(sizeof *m);
    char err[512] = "";
    CHECK(fss_model_init(m, &d, err, sizeof err) == FSS_OK);
    fss_sim *s;
    CHECK(fss_sim_create(m, NULL, &s, err, sizeof err) == FSS_OK);
    fss_track_point p[2];
    memset(p, 0, sizeof p);
    p[1].t_s = 1;
    CHECK(fss_sim_set_track(s, 2, p, err, sizeof err) == FSS_ERR_INVALID);
    CHECK(strstr(err, "cable.convention") != NULL);
    fss_sim_free(s);
    free(m);
}

int main(void)
{
    test_lengths_hold_pose();
    test_still_offnominal();
    test_lumped_far_pose();
    test_winch_limits();
    test_still_track_is_fixed_run();
    test_rotator_power();
    test_plan_target();
    test_copy();
    test_no_allocation();
    test_rejects();
    return test_report("test_track");
}
