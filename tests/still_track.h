/* A still track for the tracking tests: three samples 1 s apart (t = 0, 1, 2 s) that hold the planned pose of a
 * source at declination dec_rad and hour angle ha_h (fss_plan_row_at), the commanded lengths by the model's
 * inverse statics there. Header-only (static), included by the test executables that use it. */
#ifndef FSS_TESTS_STILL_TRACK_H
#define FSS_TESTS_STILL_TRACK_H

#include <string.h>

#include "fss/plan.h"
#include "fss/sim.h"
#include "test.h"

static void still_track_at(const fss_model *m, double dec_rad, double ha_h, fss_track_point p[3])
{
    fss_plan_row row;
    char err[512];
    CHECK_MSG(fss_plan_row_at(m, dec_rad, ha_h, 0.0, &row, err, sizeof err) == FSS_OK, "%s", err);
    CHECK(row.flags == 0);
    memset(p, 0, 3 * sizeof *p);
    memcpy(p[0].platform_m, row.platform_m, sizeof p[0].platform_m);
    memcpy(p[0].platform_phi_rad, row.platform_phi_rad, sizeof p[0].platform_phi_rad);
    p[0].theta_a_rad = row.theta_a_rad;
    p[0].theta_b_rad = row.theta_b_rad;
    CHECK_MSG(fss_track_point_lengths(m, &p[0], NULL, err, sizeof err) == FSS_OK, "%s", err);
    p[1] = p[2] = p[0];
    p[1].t_s = 1, p[2].t_s = 2;
}

#endif
