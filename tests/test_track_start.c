/* The start of a tracking run (docs/tracking.md, "The start"): sim.start = rest puts the platform at rest on
 * the plan's first pose; sim.start = equilibrium at the static equilibrium under the mean wind with the
 * plan's first lengths, angles and the SAS at nominal (the chains and drive sides with it). Checked: the
 * static balance holds at t = 0 (the platform's acceleration in the run's first record) and the platform
 * stays where it starts, where a start at rest is pushed off by the mean wind; without wind it is the rest
 * start (straight cables); on the nominal pose with the model's lengths it is the fixed-target run's
 * equilibrium (start_equilibrium: the composite body's statics, an independent formulation), straight and
 * lumped cables with drive sides and the 3-D field; no equilibrium is an error naming sim.start. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "fss/plan.h"
#include "fss/sim.h"
#include "still_track.h"
#include "test.h"

static int sanitized(void) { return getenv("FSS_SANITIZED") != NULL; }

static fss_model *model_of(const fss_model_def *d)
{
    fss_model *m = malloc(sizeof *m);
    char err[512];
    CHECK_MSG(fss_model_init(m, d, err, sizeof err) == FSS_OK, "%s", err);
    return m;
}

/* the physical preset with straight or lumped cables, no control, the mean wind on a 150 m^2 cabin with
 * (next to) no turbulence (sigma_u = sqrt(6 kappa) V: 4e-10 m/s) */
static fss_model_def quiet_def(int preset, int cable_model, double v10_mps, int start, double duration_s)
{
    fss_model_def d = fss_default_model_def(preset);
    d.cable.model = cable_model;
    if (preset == FSS_PRESET_PHYSICAL) d.wind.area_m2 = 150.0;
    d.wind.v10_mps = v10_mps;
    d.wind.kappa = 1e-20;
    d.control.kind = FSS_CONTROL_NONE;
    d.sim.start = start;
    d.sim.stats_from_s = 0.0;
    d.sim.duration_s = duration_s;
    return d;
}

/* a planned pose (offset dx along X and a tilt about Y from the nominal, the B axis turned back) with its
 * lengths by the model's statics, held from t = 0 to t = 2 s (still) or moving from the nominal pose over
 * 20 s (moving: samples every 5 s on a cosine profile, at rest at both ends) */
static int points(const fss_model *m, double dx_m, double tilt_rad, int moving, fss_track_point *p)
{
    int n = moving ? 5 : 3;
    char err[512];
    for (int i = 0; i < n; i++) {
        double u = moving ? 0.5 * (1.0 - cos(M_PI * i / (n - 1))) : 1.0;
        memset(&p[i], 0, sizeof p[i]);
        p[i].t_s = moving ? 5.0 * i : (double)i;
        memcpy(p[i].platform_m, m->def.cable.nominal_position_m, sizeof p[i].platform_m);
        p[i].platform_m[0] += dx_m * u;
        p[i].platform_phi_rad[1] = tilt_rad * u;
        p[i].theta_b_rad = -tilt_rad * u;
        CHECK_MSG(fss_track_point_lengths(m, &p[i], NULL, err, sizeof err) == FSS_OK, "%s", err);
    }
    return n;
}

typedef struct {
    fss_platform_state p0; /* the initial platform state */
    double a0, e0;         /* |platform acceleration| and |angular acceleration| at t = 0 (the first record) */
    double moved;          /* the platform's largest distance from its initial position */
} start_probe;

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static int probe(const fss_model *m, int n, const fss_track_point *p, start_probe *o, char *err, size_t errlen)
{
    fss_sim *s;
    memset(o, 0, sizeof *o);
    int st = fss_model_sim_create_track(m, n, p, &s, err, errlen);
    if (st) return st;
    fss_sim_platform(s, &o->p0);
    for (long k = 0; fss_sim_step(s); k++) {
        const fss_sim_record *r = fss_sim_last(s);
        if (k == 0) o->a0 = norm3(r->platform_a_mps2), o->e0 = norm3(r->platform_e_radps2);
        fss_platform_state q;
        fss_sim_platform(s, &q);
        double d[3] = {q.t_m[0] - o->p0.t_m[0], q.t_m[1] - o->p0.t_m[1], q.t_m[2] - o->p0.t_m[2]};
        o->moved = fmax(o->moved, norm3(d));
    }
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    CHECK(!sum.diverged && sum.tracking);
    fss_sim_free(s);
    return FSS_OK;
}

static double pose_diff(const fss_platform_state *a, const fss_platform_state *b)
{
    double d = 0;
    for (int i = 0; i < 3; i++) d = fmax(d, fmax(fabs(a->t_m[i] - b->t_m[i]), 10.0 * fabs(a->phi_rad[i] - b->phi_rad[i])));
    return d;
}

/* straight and lumped cables, on a still track at an off-nominal pose (0.5 m, 0.3 deg) and on a moving one,
 * in the mean wind: the equilibrium start's platform is balanced at t = 0 and stays put; the rest start's is
 * pushed off by the mean wind */
static void test_balance(void)
{
    static const char *const names[2] = {"straight", "lumped"};
    const int models[2] = {FSS_CABLE_STRAIGHT, FSS_CABLE_LUMPED};
    double dur = sanitized() ? 2.0 : 6.0;
    for (int k = 0; k < 2; k++)
        for (int moving = 0; moving < 2; moving++) {
            start_probe pr[2];
            for (int q = 0; q < 2; q++) {
                fss_model_def d = quiet_def(FSS_PRESET_PHYSICAL, models[k], 4.0, q ? FSS_START_EQUILIBRIUM : FSS_START_REST,
                                            dur);
                fss_model *m = model_of(&d);
                fss_track_point p[5];
                int n = points(m, 0.5, 0.3 * M_PI / 180, moving, p);
                char err[512];
                CHECK_MSG(probe(m, n, p, &pr[q], err, sizeof err) == FSS_OK, "%s", err);
                free(m);
            }
            double off = pose_diff(&pr[1].p0, &pr[0].p0); /* the mean wind's offset from the planned pose */
            printf("  %s cables, %s track, mean wind: start at rest: acceleration at t = 0 %.3g m/s^2 (%.3g rad/s^2), "
                   "moved %.3g mm in %g s; at the equilibrium (%.3g mm from the pose): %.3g m/s^2 (%.3g rad/s^2), moved "
                   "%.3g mm\n", names[k], moving ? "moving" : "still", pr[0].a0, pr[0].e0, pr[0].moved * 1e3, dur,
                   off * 1e3, pr[1].a0, pr[1].e0, pr[1].moved * 1e3);
            CHECK(pr[0].a0 > 1e-3); /* the mean wind on a platform at rest on the pose */
            CHECK(off > 1e-3);
            CHECK_MSG(pr[1].a0 < 1e-6 * pr[0].a0 && pr[1].e0 < 1e-6 * pr[0].a0, "%g %g", pr[1].a0, pr[1].e0);
            /* the equilibrium start stays put where the rest start moves by millimetres; the moving track's
             * winches pull it along the plan's first 6 s, a few millimetres */
            if (!moving) CHECK_MSG(pr[1].moved < 1e-3 * pr[0].moved, "%g m vs %g m", pr[1].moved, pr[0].moved);
        }
}

/* without wind: straight cables start where the rest start does (the plan's lengths hold its pose); lumped
 * chains at their own equilibrium near it, which the platform then keeps (the rest start moves by the
 * chains' own discretisation, millimetres) */
static void test_no_wind(void)
{
    const int models[2] = {FSS_CABLE_STRAIGHT, FSS_CABLE_LUMPED};
    static const char *const names[2] = {"straight", "lumped"};
    for (int k = 0; k < 2; k++) {
        start_probe pr[2];
        for (int q = 0; q < 2; q++) {
            fss_model_def d = quiet_def(FSS_PRESET_PHYSICAL, models[k], 0.0, q ? FSS_START_EQUILIBRIUM : FSS_START_REST,
                                        sanitized() ? 2.0 : 6.0);
            fss_model *m = model_of(&d);
            fss_track_point p[5];
            int n = points(m, 0.5, 0.3 * M_PI / 180, 0, p);
            char err[512];
            CHECK_MSG(probe(m, n, p, &pr[q], err, sizeof err) == FSS_OK, "%s", err);
            free(m);
        }
        double diff = pose_diff(&pr[1].p0, &pr[0].p0);
        printf("  %s cables, no wind: the equilibrium start is %.3g mm from the rest start; moved %.3g mm (at rest: %.3g mm)\n",
               names[k], diff * 1e3, pr[1].moved * 1e3, pr[0].moved * 1e3);
        if (k == 0) {
            CHECK_MSG(diff < 1e-9, "%g m", diff);
        } else {
            CHECK(diff < 20e-3);
            CHECK_MSG(pr[1].moved < 1e-2 * pr[0].moved, "%g m vs %g m", pr[1].moved, pr[0].moved);
        }
    }
}

/* fast at the first pose of the 35 deg source's hour (hour angle -0.5 h, the cables 225-395 m long; lumped with
 * drive sides, the field's mean wind on the cabin's panels and the chains): balanced at t = 0 and still */
static void test_fast_far_pose(void)
{
    start_probe pr[2];
    for (int q = 0; q < 2; q++) {
        fss_model_def d = quiet_def(FSS_PRESET_FAST, FSS_CABLE_LUMPED, 4.0, q ? FSS_START_EQUILIBRIUM : FSS_START_REST,
                                    sanitized() ? 0.5 : 2.0);
        fss_model *m = model_of(&d);
        fss_track_point p[3];
        char err[512];
        still_track_at(m, d.site.latitude_rad - 35.0 * M_PI / 180, -0.5, p);
        CHECK_MSG(probe(m, 3, p, &pr[q], err, sizeof err) == FSS_OK, "%s", err);
        free(m);
    }
    double off = pose_diff(&pr[1].p0, &pr[0].p0);
    printf("  fast, the 35 deg source's first pose: the equilibrium %.3g mm from the pose; acceleration at t = 0 %.3g "
           "m/s^2 (at rest: %.3g m/s^2); moved %.3g mm in %g s (at rest: %.3g mm)\n", off * 1e3, pr[1].a0, pr[0].a0,
           pr[1].moved * 1e3, sanitized() ? 0.5 : 2.0, pr[0].moved * 1e3);
    CHECK(off > 1e-3 && pr[0].a0 > 1e-3);
    CHECK_MSG(pr[1].a0 < 1e-6 * pr[0].a0 && pr[1].e0 < 1e-6 * pr[0].a0, "%g %g", pr[1].a0, pr[1].e0);
    CHECK_MSG(pr[1].moved < 1e-3 * pr[0].moved, "%g m vs %g m", pr[1].moved, pr[0].moved);
}

/* on the nominal pose with the model's own lengths the track's equilibrium is the fixed-target run's
 * (start_equilibrium: the composite body's statics, fss_cable_equilibrium or fss_lumped_equilibrium, with the
 * mean wind's wrench at the nominal orientation): straight cables on physical, and fast (lumped cables with
 * drive sides, the 3-D field's mean on the cabin's panels and the chains) */
static void test_fixed_target_agrees(void)
{
    for (int k = 0; k < 2; k++) {
        fss_model_def d = k ? quiet_def(FSS_PRESET_FAST, FSS_CABLE_LUMPED, 4.0, FSS_START_EQUILIBRIUM, 0.1)
                            : quiet_def(FSS_PRESET_PHYSICAL, FSS_CABLE_STRAIGHT, 4.0, FSS_START_EQUILIBRIUM, 0.1);
        fss_model *m = model_of(&d);
        fss_track_point p[2];
        memset(p, 0, sizeof p);
        for (int i = 0; i < 2; i++) {
            p[i].t_s = i;
            memcpy(p[i].platform_m, m->def.cable.nominal_position_m, sizeof p[i].platform_m);
            memcpy(p[i].unstretched_m, m->cable.unstretched_m, sizeof p[i].unstretched_m);
            p[i].theta_a_rad = m->def.cabin.theta_a_rad;
            p[i].theta_b_rad = m->def.cabin.theta_b_rad;
        }
        fss_sim *a, *b;
        char err[512];
        CHECK_MSG(fss_model_sim_create(m, &a, err, sizeof err) == FSS_OK, "%s", err);
        CHECK_MSG(fss_model_sim_create_track(m, 2, p, &b, err, sizeof err) == FSS_OK, "%s", err);
        fss_platform_state pa, pb;
        fss_sim_platform(a, &pa);
        fss_sim_platform(b, &pb);
        double off[3], diff = pose_diff(&pa, &pb);
        for (int i = 0; i < 3; i++) off[i] = pa.t_m[i] - m->def.cable.nominal_position_m[i];
        printf("  %s: the track's equilibrium on the nominal pose vs the fixed target's: %.3g mm apart (the mean wind's "
               "offset %.3g mm)\n", k ? "fast (lumped, drive sides, field)" : "physical, straight cables", diff * 1e3,
               norm3(off) * 1e3);
        CHECK(norm3(off) > 1e-3);
        CHECK_MSG(diff < 1e-6 * norm3(off), "%g m", diff);
        fss_sim_free(a);
        fss_sim_free(b);
        free(m);
    }
}

/* no equilibrium: a mean wind that lifts the cabin by more than its weight (about 3 MN up against 0.3 MN; the
 * cables run up to the tower tops and can only pull up as well); the error names sim.start */
static void test_none(void)
{
    fss_model_def d = quiet_def(FSS_PRESET_PHYSICAL, FSS_CABLE_STRAIGHT, 100.0, FSS_START_EQUILIBRIUM, 1.0);
    d.wind.direction[0] = d.wind.direction[1] = 0.0;
    d.wind.direction[2] = 1.0;
    fss_model *m = model_of(&d);
    fss_track_point p[5];
    int n = points(m, 0.5, 0.3 * M_PI / 180, 0, p);
    fss_sim *s = NULL;
    char err[512] = "";
    int st = fss_model_sim_create_track(m, n, p, &s, err, sizeof err);
    printf("  a mean wind lifting the cabin: %s\n", err);
    CHECK(st != FSS_OK && s == NULL);
    CHECK(strstr(err, "sim.start=equilibrium") != NULL);
    free(m);
    /* the plan's first pose only: its lengths 20 m too long (every cable slack there; the nominal pose, where the
     * fixed-target start balances, has one) */
    d = quiet_def(FSS_PRESET_PHYSICAL, FSS_CABLE_STRAIGHT, 4.0, FSS_START_EQUILIBRIUM, 1.0);
    m = model_of(&d);
    n = points(m, 0.5, 0.3 * M_PI / 180, 0, p);
    for (int j = 0; j < 6; j++) p[0].unstretched_m[j] += 20.0;
    err[0] = 0;
    st = fss_model_sim_create_track(m, n, p, &s, err, sizeof err);
    printf("  the first pose's cables slack: %s\n", err);
    CHECK(st != FSS_OK && s == NULL);
    CHECK(strstr(err, "sim.start=equilibrium") != NULL && strstr(err, "plan's first pose") != NULL);
    free(m);
}

int main(void)
{
    test_balance();
    test_no_wind();
    test_fixed_target_agrees();
    test_fast_far_pose();
    test_none();
    return test_report("test_track_start");
}
