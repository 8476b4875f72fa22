/* fss linearize: the coupled plant as a continuous-time state-space system (fss/linear.h). */
#include <math.h>
#include <stdlib.h>

#include "cli.h"
#include "fss/linear.h"

static json_t *rows_json(const double *a, int nr, int nc)
{
    json_t *rows = json_array();
    for (int i = 0; i < nr; i++) {
        json_t *r = json_array();
        for (int j = 0; j < nc; j++) json_array_append_new(r, json_real(a[i * nc + j]));
        json_array_append_new(rows, r);
    }
    return rows;
}

static json_t *names_json(const char *const *names, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_string(names[i]));
    return a;
}

int cmd_linearize(int argc, char **argv)
{
    int as_json = 0;
    const cli_opt opts[] = {{"--json", OPT_FLAG, &as_json, NULL, NULL, "print A, B, C, D and the names as JSON"},
                            {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("linearize",
                      "The coupled model (cable platform + A-B rotator + SAS, as fss simulate integrates it) linearised "
                      "about its unloaded equilibrium: x' = A x + B u, y = C x + D u, SI units, central differences of "
                      "the simulation's derivative. States: platform pose offset and twist, SAS pose offset and "
                      "velocity; inputs: force and moment at the wind's application point, SAS commanded "
                      "acceleration; outputs: terminal error, pointing error, accelerometer, pose measurement. "
                      "Without --json: the eigenvalues of A.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    fss_model *m = malloc(sizeof *m);
    fss_linear_model *L = malloc(sizeof *L);
    char err[512] = "";
    int rc = 0;
    if (!m || !L || cli_resolve_model(&mo, m)) {
        rc = 2;
    } else if (fss_linearize(m, L, err, sizeof err)) {
        fprintf(stderr, "fss linearize: %s\n", err);
        rc = 1;
    } else if (as_json) {
        json_t *o = json_object();
        json_object_set_new(o, "A", rows_json(&L->A[0][0], FSS_LIN_NX, FSS_LIN_NX));
        json_object_set_new(o, "B", rows_json(&L->B[0][0], FSS_LIN_NX, FSS_LIN_NU));
        json_object_set_new(o, "C", rows_json(&L->C[0][0], FSS_LIN_NY, FSS_LIN_NX));
        json_object_set_new(o, "D", rows_json(&L->D[0][0], FSS_LIN_NY, FSS_LIN_NU));
        json_object_set_new(o, "state_names", names_json(fss_lin_state_names, FSS_LIN_NX));
        json_object_set_new(o, "input_names", names_json(fss_lin_input_names, FSS_LIN_NU));
        json_object_set_new(o, "output_names", names_json(fss_lin_output_names, FSS_LIN_NY));
        json_object_set_new(o, "equilibrium", rows_json(L->x0, 1, FSS_LIN_NX));
        json_object_set_new(o, "layout", json_string("row-major: A[i][j] = d(x_i')/d(x_j); deviations from the equilibrium"));
        json_object_set_new(o, "provenance", cli_provenance(m));
        cli_print_json(o);
        json_decref(o);
    } else {
        double ev_re[FSS_LIN_NX], ev_im[FSS_LIN_NX];
        int n = fss_linear_eigenvalues(&L->A[0][0], FSS_LIN_NX, ev_re, ev_im);
        if (n < 0) {
            fprintf(stderr, "fss linearize: the eigenvalues of A did not converge\n");
            rc = 1;
        } else {
            printf("# eigenvalues of A (1/s), preset %s; the 12 zeros are the SAS's pose and velocity (integrators of "
                   "the command)\n%24s %24s %14s %14s\n", fss_preset_name(m->def.preset), "real_per_s", "imag_radps",
                   "frequency_hz", "damping_ratio");
            for (int i = 0; i < n; i++) {
                double w = hypot(ev_re[i], ev_im[i]);
                printf("%24.15g %24.15g %14.8f %14.6g\n", ev_re[i], ev_im[i], fabs(ev_im[i]) / (2 * M_PI),
                       w > 0 ? -ev_re[i] / w : 0.0);
            }
        }
    }
    free(m);
    free(L);
    return rc;
}
