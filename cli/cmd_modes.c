/* fss modes: the linearised stiffness, mass and damping matrices of the cable robot
 * carrying the whole cabin, and its modes (Sect. 6). */
#include <stdlib.h>
#include <string.h>

#include "cable_opts.h"
#include "cli.h"
#include "fss/cable_analysis.h"
#include "io/outputs_json.h"

int cmd_modes(int argc, char **argv)
{
    int as_json = 0;
    const cli_opt opts[] = {
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print modes and matrices as JSON"},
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
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    fss_modes md;
    char err[512];
    int st = fss_cable_modes(&m, NULL, &md, err, sizeof err);
    if (st) {
        fprintf(stderr, "fss modes: %s\n", err);
        return 1;
    }
    double axis_k[6]; /* stiffness along each axis as a step response sees it: 1 / (K^-1)_ii */
    fss_modes_axis_stiffness(&md, axis_k);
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
        return 0;
    }
    json_t *root = fss_modes_object(&m, &md);
    cli_print_json(root);
    json_decref(root);
    return 0;
}
