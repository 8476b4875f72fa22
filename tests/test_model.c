/* Model definition, presets, model files (round trip, bad input), composite cabin. */
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "math/vec3.h"
#include "test.h"

static int load(fss_model_def *d, const char *json, char *err)
{
    return fss_model_def_load_string(d, json, err, 512);
}

static void test_round_trip(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model_def d = fss_default_model_def((fss_preset)p), e = fss_default_model_def(FSS_PRESET_PAPER);
        d.wind.v10_mps = 7.123456789012345; /* a value no preset has */
        d.sim.seed = 987654321987ULL;
        char *js = fss_model_def_to_json(&d, "{\"derived\": {\"cabin_mass_kg\": 1}}");
        char err[512] = "";
        int st = load(&e, js, err);
        CHECK_MSG(st == FSS_OK, "%s", err);
        CHECK(memcmp(&d, &e, sizeof d) == 0); /* bit-identical after the round trip */
        CHECK(fss_model_def_hash(&d) == fss_model_def_hash(&e));
        free(js);
    }
}

static void test_bad_input(void)
{
    struct { const char *json; int status; const char *needle; } cases[] = {
        {"{\"wind\": {\"v10\": 4}}", FSS_ERR_PARSE, "wind.v10"},                              /* unknown key */
        {"{\"nonsense\": 1}", FSS_ERR_PARSE, "nonsense"},                                     /* unknown block */
        {"{\"wind\": {\"v10_mps\": \"fast\"}}", FSS_ERR_PARSE, "wind.v10_mps"},               /* wrong type */
        {"{\"wind\": 3}", FSS_ERR_PARSE, "wind"},                                             /* block not object */
        {"{\"cable\": {\"nominal_position_m\": [0, 0]}}", FSS_ERR_PARSE, "nominal_position_m"}, /* wrong shape */
        {"{\"wind\": {\"air_density_kgpm3\": 0}}", FSS_ERR_INVALID, "air_density_kgpm3=0"},   /* non-positive */
        {"{\"cabin\": {\"platform\": {\"mass_kg\": -1}}}", FSS_ERR_INVALID, "mass_kg=-1"},     /* negative mass */
        {"{\"wind\": {\"noise\": \"pink\"}}", FSS_ERR_INVALID, "psd|unit-variance"},          /* bad enum */
        {"{\"wind\": {\"v10_mps\": 1e999}}", FSS_ERR_PARSE, ""},                              /* non-finite */
        {"{\"wind\": {\"v10_mps\": 4,}}", FSS_ERR_PARSE, "line 1"},                           /* syntax */
        {"{\"sim\": {\"seed\": -3}}", FSS_ERR_INVALID, "sim.seed"},
        {"{\"wind\": {\"v10_mps\": 4}, \"wind\": {\"v10_mps\": 5}}", FSS_ERR_PARSE, "duplicate"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER), before = d;
        char err[512] = "";
        int st = load(&d, cases[i].json, err);
        CHECK_MSG(st == cases[i].status, "case %zu: status %d, expected %d (%s)", i, st, cases[i].status, err);
        CHECK_MSG(strstr(err, cases[i].needle) != NULL, "case %zu: message '%s' lacks '%s'", i, err, cases[i].needle);
        CHECK(memcmp(&d, &before, sizeof d) == 0); /* unchanged on error */
    }
    /* range checks on programmatic definitions, at the API boundary */
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    fss_model m;
    char err[512];
    d.cable.modulus_pa = NAN;
    CHECK(fss_model_init(&m, &d, err, sizeof err) == FSS_ERR_INVALID);
    CHECK(strstr(err, "cable.modulus_pa") != NULL);
    d = fss_default_model_def(FSS_PRESET_PAPER);
    d.sas.end_effector.inertia_kgm2[0][1] = 5; /* not symmetric */
    CHECK(fss_model_init(&m, &d, err, sizeof err) == FSS_ERR_INVALID);
    CHECK(strstr(err, "sas.end_effector.inertia_kgm2") != NULL);
    d = fss_default_model_def(FSS_PRESET_PAPER);
    d.cabin.framework.inertia_kgm2[2][2] = -1; /* not positive definite */
    CHECK(fss_model_init(&m, &d, err, sizeof err) == FSS_ERR_INVALID);
    /* --set */
    d = fss_default_model_def(FSS_PRESET_PAPER);
    CHECK(fss_model_def_set(&d, "wind.v10_mps", "8", err, sizeof err) == FSS_OK && d.wind.v10_mps == 8);
    CHECK(fss_model_def_set(&d, "cable.nominal_position_m", "1,2,140", err, sizeof err) == FSS_OK &&
          d.cable.nominal_position_m[2] == 140);
    CHECK(fss_model_def_set(&d, "wind.v10_mps", "-2", err, sizeof err) == FSS_ERR_INVALID);
    CHECK(fss_model_def_set(&d, "wind.v10_mps", "inf", err, sizeof err) == FSS_ERR_INVALID);
    CHECK(fss_model_def_set(&d, "wind.noise", "unit-variance", err, sizeof err) == FSS_OK &&
          d.wind.noise == FSS_NOISE_UNIT_VARIANCE);
    CHECK(fss_model_def_set(&d, "no.such", "1", err, sizeof err) == FSS_ERR_INVALID);
}

static void test_presets(void)
{
    fss_model_def p = fss_default_model_def(FSS_PRESET_PAPER), q = fss_default_model_def(FSS_PRESET_PHYSICAL);
    CHECK(p.cable.convention == FSS_CABLE_PERTURBATION && q.cable.convention == FSS_CABLE_PRETENSIONED);
    CHECK(p.wind.noise == FSS_NOISE_UNIT_VARIANCE && q.wind.noise == FSS_NOISE_PSD);
    fss_model m;
    char err[512];
    CHECK_MSG(fss_model_init(&m, &p, err, sizeof err) == FSS_OK, "%s", err);
    CHECK_MSG(fss_model_init(&m, &q, err, sizeof err) == FSS_OK, "%s", err);
    CHECK(fss_model_def_hash(&p) != fss_model_def_hash(&q));
}

/* The composite cabin equals the sum of its parts, and the stack puts the terminal
 * 10.3 m below the cable-platform centre (Sect. 2). */
static void test_composite(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    fss_model m;
    char err[512];
    CHECK(fss_model_init(&m, &d, err, sizeof err) == FSS_OK);
    double sum = d.cabin.platform.mass_kg + d.cabin.framework.mass_kg + d.cabin.sas_base.mass_kg +
                 6 * (d.sas.leg_base_side.mass_kg + d.sas.leg_platform_side.mass_kg) + d.sas.end_effector.mass_kg;
    NEAR_REL(m.cabin.mass_kg, sum, 1e-14);
    NEAR(m.cabin.terminal_m[2], -10.3, 1e-12);
    NEAR(m.cabin.terminal_m[0], 0, 1e-12);
    /* mass centre: independent first-moment sum */
    double mz = 0;
    for (int i = 0; i < FSS_CABIN_NPARTS; i++) mz += m.cabin.part[i].mass_kg * m.cabin.part[i].com_m[2];
    NEAR(m.cabin.com_m[2], mz / sum, 1e-12);
    CHECK(m.cabin.com_m[2] < -3 && m.cabin.com_m[2] > -8); /* the cabin hangs below the platform */
    /* inertia about the platform centre: symmetric, and I_zz >= sum of m (x^2 + y^2) */
    double rxy = 0;
    for (int i = 0; i < FSS_CABIN_NPARTS; i++) {
        const double *r = m.cabin.part[i].com_m;
        rxy += m.cabin.part[i].mass_kg * (r[0] * r[0] + r[1] * r[1]);
    }
    CHECK(m.cabin.inertia_kgm2[2][2] > rxy);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) NEAR(m.cabin.inertia_kgm2[i][j], m.cabin.inertia_kgm2[j][i], 1e-6);
    /* legs: all six nominal lengths equal (Sect. 2: "extensible limbs are of uniform length") */
    for (int i = 1; i < 6; i++) NEAR(m.cabin.leg_length0_m[i], m.cabin.leg_length0_m[0], 2e-4);
}

int main(void)
{
    test_round_trip();
    test_bad_input();
    test_presets();
    test_composite();
    return test_report("test_model");
}
