/* fss modes: the linearised stiffness, mass and damping matrices of the cable robot
 * carrying the whole cabin, and its modes (Sect. 6). */
#include <stdlib.h>
#include <string.h>

#include "cable_opts.h"
#include "cli.h"
#include "fss/cable_analysis.h"
#include "math/lin6.h"

static const char *const coord_names[6] = {"x_m", "y_m", "z_m", "a_rad", "b_rad", "c_rad"};

static json_t *matrix_json(const double A[6][6])
{
    json_t *rows = json_array();
    for (int i = 0; i < 6; i++) {
        json_t *r = json_array();
        for (int j = 0; j < 6; j++) json_array_append_new(r, json_real(A[i][j]));
        json_array_append_new(rows, r);
    }
    return rows;
}

static json_t *vector_json(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_real(v[i]));
    return a;
}

int cmd_modes(int argc, char **argv)
{
    int as_json = 0, ncoupled = 24;
    const cli_opt opts[] = {
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print modes and matrices as JSON"},
        {"--coupled-modes", OPT_INT, &ncoupled, NULL, "N",
         "cable.model=lumped: the N lowest modes of platform + cables, labelled, 1..1000 [24]"},
        CABLE_MODEL_OPTS,
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("modes",
                      "Modes of the cable platform carrying the whole feed cabin, about its unloaded equilibrium: "
                      "damped frequencies, damping ratios, unit-modal-mass shapes and the dominant coordinate "
                      "(largest kinetic-energy share), with the 6x6 stiffness, mass and damping matrices about the "
                      "cable-platform centre (coordinates x, y, z, rotations a, b, c about X, Y, Z; SI units).",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (ncoupled < 1 || ncoupled > 1000) {
        fprintf(stderr, "fss modes: --coupled-modes %d: must be in 1..1000\n", ncoupled);
        return 2;
    }
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    /* lumped cables: the coupled modes of platform + chains (the six rigid-body modes below are
     * those of the quasi-static catenary the chains converge to) */
    fss_lumped_mode *lm = NULL;
    int nlm = 0;
    if (m.def.cable.model == FSS_CABLE_LUMPED) {
        char e2[512];
        if (!(lm = malloc(sizeof *lm * (size_t)ncoupled))) return 1;
        nlm = fss_lumped_modes_about(&m, NULL, ncoupled, lm, e2, sizeof e2);
        if (nlm < 0) {
            fprintf(stderr, "fss modes: lumped cables: %s\n", e2);
            free(lm);
            return 1;
        }
    }
    fss_modes md;
    char err[512];
    int st = fss_cable_modes(&m, NULL, &md, err, sizeof err);
    if (st) {
        fprintf(stderr, "fss modes: %s\n", err);
        free(lm);
        return 1;
    }
    /* stiffness along each axis as a step response sees it: 1 / (K^-1)_ii */
    mat6 K, Ki;
    double axis_k[6] = {0};
    memcpy(K.a, md.K, sizeof K.a);
    if (mat6_inverse(&K, &Ki) == 0)
        for (int i = 0; i < 6; i++) axis_k[i] = 1.0 / Ki.a[i][i];
    if (!as_json) {
        printf("# fss modes, preset %s, cable convention %s, platform equation %s\n", fss_preset_name(m.def.preset),
               m.def.cable.convention == FSS_CABLE_PRETENSIONED ? "pretensioned" : "perturbation",
               m.def.cable.platform_equation == FSS_EQ_PRINTED ? "printed" : "complete");
        printf("%4s %14s %14s %9s  %s\n", "mode", "frequency_hz", "damping_ratio", "dominant",
               "energy share x y z a b c");
        for (int k = 0; k < 6; k++) {
            printf("%4d %14.6f %14.6g %9s ", k + 1, md.frequency_hz[k], md.damping_ratio[k], fss_axis_name(md.dominant[k]));
            for (int i = 0; i < 6; i++) printf(" %.3f", md.energy_share[k][i]);
            printf("\n");
        }
        printf("# axis stiffness 1/(K^-1)_ii: x %.5g y %.5g z %.5g N/m, a %.5g b %.5g c %.5g N m/rad\n", axis_k[0],
               axis_k[1], axis_k[2], axis_k[3], axis_k[4], axis_k[5]);
        if (lm) {
            printf("# the six above: quasi-static catenary; coupled modes of the platform and the lumped cables "
                   "(%d elements each), undamped:\n", m.def.cable.lumped_elements);
            printf("%4s %14s %16s  %s\n", "mode", "frequency_hz", "platform_share", "label");
            for (int k = 0; k < nlm; k++)
                printf("%4d %14.6f %16.3f  %s\n", k + 1, lm[k].frequency_hz, lm[k].platform_share, lm[k].label);
        }
        free(lm);
        return 0;
    }
    json_t *root = json_object(), *modes = json_array(), *coords = json_array();
    for (int k = 0; k < 6; k++) {
        json_t *o = json_object();
        json_object_set_new(o, "frequency_hz", json_real(md.frequency_hz[k]));
        json_object_set_new(o, "natural_frequency_hz", json_real(md.natural_hz[k]));
        json_object_set_new(o, "damping_ratio", json_real(md.damping_ratio[k]));
        json_object_set_new(o, "dominant", json_string(fss_axis_name(md.dominant[k])));
        json_object_set_new(o, "shape", vector_json(md.shape[k], 6));
        json_object_set_new(o, "energy_share", vector_json(md.energy_share[k], 6));
        json_array_append_new(modes, o);
    }
    for (int i = 0; i < 6; i++) json_array_append_new(coords, json_string(coord_names[i]));
    json_object_set_new(root, "modes", modes);
    json_object_set_new(root, "stiffness_matrix", matrix_json((const double(*)[6])md.K));
    json_object_set_new(root, "mass_matrix", matrix_json((const double(*)[6])md.M));
    json_object_set_new(root, "damping_matrix", matrix_json((const double(*)[6])md.C));
    json_object_set_new(root, "coordinates", coords);
    json_object_set_new(root, "units",
                        json_pack("{s:s, s:s, s:s, s:s, s:s}", "shape", "m or rad per sqrt(kg) (unit modal mass)",
                                  "stiffness_matrix", "blocks [[N/m, N/rad], [N m/m, N m/rad]]", "mass_matrix",
                                  "blocks [[kg, kg m], [kg m, kg m^2]]", "damping_matrix",
                                  "blocks [[N s/m, N s/rad], [N m s/m, N m s/rad]]", "axis_stiffness",
                                  "N/m for x, y, z; N m/rad for a, b, c"));
    json_object_set_new(root, "axis_stiffness", vector_json(axis_k, 6));
    json_object_set_new(root, "cable_convention",
                        json_string(m.def.cable.convention == FSS_CABLE_PRETENSIONED ? "pretensioned" : "perturbation"));
    json_object_set_new(root, "platform_equation",
                        json_string(m.def.cable.platform_equation == FSS_EQ_PRINTED ? "printed" : "complete"));
    json_object_set_new(root, "reference_point", json_string("cable-platform centre O_C, global axes"));
    if (lm) {
        json_t *cm = json_array();
        for (int k = 0; k < nlm; k++)
            json_array_append_new(cm, json_pack("{s:f,s:f,s:i,s:s}", "frequency_hz", lm[k].frequency_hz, "platform_share",
                                                lm[k].platform_share, "cable", lm[k].cable, "label", lm[k].label));
        json_object_set_new(root, "coupled_modes", cm);
        json_object_set_new(root, "lumped_elements", json_integer(m.def.cable.lumped_elements));
        free(lm);
    }
    json_object_set_new(root, "provenance", cli_provenance(&m));
    cli_print_json(root);
    json_decref(root);
    return 0;
}
