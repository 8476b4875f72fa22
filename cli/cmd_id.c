/* fss id: Newton-Euler inverse dynamics of the feed cabin along a given trajectory
 * (Sect. 5.2): leg forces, A/B drive torques and the cabin's wrench on the cable platform. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "csv_inputs.h"

/* Input columns: the first 19 are required; the rest default to the initial state. */
enum { COL_REQUIRED = 19, COL_ROTATOR = 19, COL_PLATFORM = 25, NCOL = 43 };
static const char *const col_names[NCOL] = {
    "t_s",        "px_m",         "py_m",          "pz_m",       "vx_mps",       "vy_mps",        "vz_mps",
    "ax_mps2",    "ay_mps2",      "az_mps2",       "psi_rad",    "theta_rad",    "phi_rad",       "wx_radps",
    "wy_radps",   "wz_radps",     "ex_radps2",     "ey_radps2",  "ez_radps2",
    "thetaA_rad", "thetaA_radps", "thetaA_radps2", "thetaB_rad", "thetaB_radps", "thetaB_radps2",
    "xC_m",       "yC_m",         "zC_m",          "vxC_mps",    "vyC_mps",      "vzC_mps",       "axC_mps2",
    "ayC_mps2",   "azC_mps2",     "aC_rad",        "bC_rad",     "cC_rad",       "wxC_radps",     "wyC_radps",
    "wzC_radps",  "exC_radps2",   "eyC_radps2",    "ezC_radps2"};

static const char *const summary =
    "Inverse dynamics of the feed cabin (Sect. 5.2, Newton-Euler on the moving cable platform) along a trajectory.\n"
    "\n"
    "Input CSV (header row; '#' lines are comments; SI units):\n"
    "  required: t_s, px_m,py_m,pz_m (B t_P: end-effector origin in the SAS base frame {B}, nominal [0,0,-3.3]),\n"
    "            vx_mps,vy_mps,vz_mps, ax_mps2,ay_mps2,az_mps2 (its rates in {B}),\n"
    "            psi_rad,theta_rad,phi_rad (B R_P = Rz(phi) Ry(theta) Rx(psi)),\n"
    "            wx_radps,wy_radps,wz_radps, ex_radps2,ey_radps2,ez_radps2 (angular velocity of {P} relative to {B}\n"
    "            and its rate, both in {B})\n"
    "  optional: thetaA_rad,thetaA_radps,thetaA_radps2,thetaB_rad,thetaB_radps,thetaB_radps2 (A-B rotator);\n"
    "            xC_m,yC_m,zC_m,vxC_mps,vyC_mps,vzC_mps,axC_mps2,ayC_mps2,azC_mps2 (cable-platform centre offset\n"
    "            from its nominal position and its rates, global), aC_rad,bC_rad,cC_rad (orientation offset as a\n"
    "            rotation vector: G R_C = exp([a b c]x) R_nom), wxC_radps..wzC_radps, exC_radps2..ezC_radps2\n"
    "            (platform angular velocity and acceleration, global). Absent = fixed at the initial state.\n"
    "  Angles, rates and accelerations are taken as given: nothing checks that they are derivatives of each other.\n"
    "\n"
    "Output CSV: t_s, L1_m..L6_m, F1_N..F6_N (leg drive forces, positive = extending), cabx_N,caby_N,cabz_N,\n"
    "  cabmx_Nm,cabmy_Nm,cabmz_Nm (wrench the whole cabin exerts on the cable platform, global, moment about the\n"
    "  platform centre), TA_Nm,TB_Nm (A drive torque on the SAS base, B drive torque on the framework, about their\n"
    "  axes), FBx_N..FBz_N, MBx_Nm..MBz_Nm (the paper's F_B, M_B: platform on framework, moment about the rotator\n"
    "  centre). Rows with a value that is not a finite number or outside its range (SAS positions 100 m, platform offsets 1e3 m, velocities\n"
    "  1e3 m/s or rad/s, accelerations 1e5 m/s^2 or rad/s^2, angles 2 pi, A-B angles pi, rates 100 rad/s, 1e4 rad/s^2),\n"
    "  outside the SAS workspace, singular, or whose results are not finite are reported by row and line number\n"
    "  and no output is written (exit 2). Example: examples/id_trajectory.csv.";

/* The motion of one row: values v[] of every column (defaults filled in). */
static void row_motion(const fss_model *m, const double v[NCOL], fss_cabin_motion *in)
{
    fss_cabin_motion_initial(m, in);
    for (int j = 0; j < 3; j++) {
        in->tP_m[j] = v[1 + j];
        in->vP_mps[j] = v[4 + j];
        in->aP_mps2[j] = v[7 + j];
        in->angP_rad[j] = v[10 + j];
        in->wP_radps[j] = v[13 + j];
        in->eP_radps2[j] = v[16 + j];
    }
    const double *r = v + COL_ROTATOR;
    in->thA_rad = r[0], in->thA_radps = r[1], in->thA_radps2 = r[2];
    in->thB_rad = r[3], in->thB_radps = r[4], in->thB_radps2 = r[5];
    const double *p = v + COL_PLATFORM;
    fss_cabin_platform_pose(m, p, p + 9, in->tC_m, in->RC);
    for (int j = 0; j < 3; j++) {
        in->vC_mps[j] = p[3 + j];
        in->aC_mps2[j] = p[6 + j];
        in->wC_radps[j] = p[12 + j];
        in->eC_radps2[j] = p[15 + j];
    }
}

static void write_header(FILE *fp)
{
    fputs("t_s", fp);
    for (int i = 1; i <= 6; i++) fprintf(fp, ",L%d_m", i);
    for (int i = 1; i <= 6; i++) fprintf(fp, ",F%d_N", i);
    fputs(",cabx_N,caby_N,cabz_N,cabmx_Nm,cabmy_Nm,cabmz_Nm,TA_Nm,TB_Nm,FBx_N,FBy_N,FBz_N,MBx_Nm,MBy_Nm,MBz_Nm\n", fp);
}

static void write_row(FILE *fp, double t, const fss_cabin_forces *f)
{
    fprintf(fp, "%.12g", t);
    for (int i = 0; i < 6; i++) fprintf(fp, ",%.12g", f->L_m[i]);
    for (int i = 0; i < 6; i++) fprintf(fp, ",%.12g", f->F_N[i]);
    for (int j = 0; j < 3; j++) fprintf(fp, ",%.12g", f->cab_force_N[j]);
    for (int j = 0; j < 3; j++) fprintf(fp, ",%.12g", f->cab_moment_Nm[j]);
    fprintf(fp, ",%.12g,%.12g", f->TA_Nm, f->TB_Nm);
    for (int j = 0; j < 3; j++) fprintf(fp, ",%.12g", f->FB_N[j]);
    for (int j = 0; j < 3; j++) fprintf(fp, ",%.12g", f->MB_Nm[j]);
    fputc('\n', fp);
}

/* Ranges of the input columns: generous physical limits of the SAS and cable platform. */
static double col_limit(int c)
{
    if (c == 0) return 1e7;                                  /* t_s */
    if (c >= 1 && c <= 3) return 100;                        /* SAS position, m */
    if (c >= 4 && c <= 6) return 1e3;                        /* m/s */
    if (c >= 7 && c <= 9) return 1e5;                        /* m/s^2 */
    if (c >= 10 && c <= 12) return 2 * M_PI;                 /* rad */
    if (c >= 13 && c <= 15) return 1e3;                      /* rad/s */
    if (c >= 16 && c <= 18) return 1e5;                      /* rad/s^2 */
    if (c >= COL_ROTATOR && c < COL_PLATFORM) {              /* A-B: rad, rad/s, rad/s^2 */
        static const double lim[3] = {M_PI, 100, 1e4};
        return lim[(c - COL_ROTATOR) % 3];
    }
    static const double plat[6] = {1e3, 1e3, 1e5, 2 * M_PI, 1e3, 1e5}; /* offset m, m/s, m/s^2, rad, rad/s, rad/s^2 */
    return plat[(c - COL_PLATFORM) / 3];
}

static const char *col_unit(const char *name)
{
    const char *u = strrchr(name, '_');
    return u ? u + 1 : "";
}

enum { MAX_REPORTED = 20 };

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int forces_finite(const fss_cabin_forces *f)
{
    return all_finite(f->L_m, 6) && all_finite(f->F_N, 6) && all_finite(f->cab_force_N, 3) &&
           all_finite(f->cab_moment_Nm, 3) && isfinite(f->TA_Nm) && isfinite(f->TB_Nm) && all_finite(f->FB_N, 3) &&
           all_finite(f->MB_Nm, 3);
}

int cli_id_run(const fss_model *m, FILE *in, const char *path, FILE *out, long *rows_written)
{
    char *line = NULL, *fld[CSV_MAX_COLS], *p;
    size_t cap = 0;
    int lineno = 0, ncols = -1, got, map[CSV_MAX_COLS], rc = 0;
    long row = 0, nbad = 0;
    while (!rc && (got = cli_csv_next_line(in, &line, &cap, &lineno, path, "--trajectory", &p)) > 0) {
        int nf = cli_csv_split(p, fld, CSV_MAX_COLS);
        if (nf < 0) {
            fprintf(stderr, "fss id: %s line %d: more than %d fields\n", path, lineno, CSV_MAX_COLS);
            rc = CLI_EXIT_INPUT;
            break;
        }
        if (ncols < 0) { /* header: map each field to a column id; unknown, duplicate and missing columns */
            int seen[NCOL] = {0};
            ncols = nf;
            if (cli_csv_header(fld, nf, path, "--trajectory", lineno)) rc = CLI_EXIT_INPUT;
            for (int k = 0; k < nf; k++) {
                map[k] = -1;
                for (int c = 0; c < NCOL; c++)
                    if (strcmp(fld[k], col_names[c]) == 0) map[k] = c;
                if (map[k] < 0) {
                    fprintf(stderr, "fss id: %s line %d: unknown column '%s' (accepted: see fss id --help)\n", path, lineno, fld[k]);
                    rc = CLI_EXIT_INPUT;
                } else {
                    seen[map[k]] = 1;
                }
            }
            for (int c = 0; c < COL_REQUIRED; c++)
                if (!seen[c]) {
                    fprintf(stderr, "fss id: %s line %d: missing required column '%s'\n", path, lineno, col_names[c]);
                    rc = CLI_EXIT_INPUT;
                }
            if (!rc) {
                cli_provenance_comment(out, m);
                write_header(out);
            }
            continue;
        }
        row++;
        char why[320] = "";
        double v[NCOL];
        for (int c = 0; c < NCOL; c++) v[c] = 0;
        v[COL_ROTATOR] = m->def.cabin.theta_a_rad;
        v[COL_ROTATOR + 3] = m->def.cabin.theta_b_rad;
        if (nf != ncols) snprintf(why, sizeof why, "%d fields, the header has %d", nf, ncols);
        for (int k = 0; k < nf && !why[0]; k++) {
            double x, lim = col_limit(map[k]);
            if (!cli_csv_number(fld[k], &x))
                snprintf(why, sizeof why, "column '%s' = '%.40s': expected a finite number", col_names[map[k]], fld[k]);
            else if (!(fabs(x) <= lim))
                snprintf(why, sizeof why, "%s=%g: must be in [%g, %g] (%s)", col_names[map[k]], x, -lim, lim,
                         col_unit(col_names[map[k]]));
            else
                v[map[k]] = x;
        }
        fss_cabin_motion mot;
        fss_cabin_forces f;
        if (!why[0]) {
            row_motion(m, v, &mot);
            char ws[256];
            if (fss_sas_workspace_check(m, mot.tP_m, mot.angP_rad, ws, sizeof ws))
                snprintf(why, sizeof why, "outside the SAS workspace: %s", ws);
        }
        if (!why[0]) {
            int st = fss_cabin_inverse_dynamics(m, &mot, &f);
            if (st == FSS_ERR_SINGULAR)
                snprintf(why, sizeof why, "singular SAS pose (the leg-force system H F = N of Eq. (29) is not invertible)");
            else if (st)
                snprintf(why, sizeof why, "%s", fss_status_string(st));
            else if (!forces_finite(&f))
                snprintf(why, sizeof why, "the leg forces or the cabin wrench are not finite (rates or accelerations too large)");
        }
        if (why[0]) {
            if (nbad < MAX_REPORTED) fprintf(stderr, "fss id: %s row %ld (line %d): %s\n", path, row, lineno, why);
            nbad++;
            continue;
        }
        write_row(out, v[0], &f);
        if (rows_written) ++*rows_written;
    }
    free(line);
    if (!rc && got < 0) rc = CLI_EXIT_INPUT;
    if (!rc && ncols < 0) {
        fprintf(stderr, "fss id: %s: no header row (expected the columns of fss id --help)\n", path);
        rc = CLI_EXIT_INPUT;
    }
    if (!rc && !nbad && row == 0) {
        fprintf(stderr, "fss id: %s: no data rows\n", path);
        rc = CLI_EXIT_INPUT;
    }
    if (!rc && nbad) {
        fprintf(stderr, "fss id: %ld of %ld rows bad; no output written\n", nbad, row);
        rc = CLI_EXIT_INPUT;
    }
    return rc;
}

int cmd_id(int argc, char **argv)
{
    const char *traj = NULL, *csv = NULL;
    const cli_opt opts[] = {
        {"--trajectory", OPT_STRING, &traj, NULL, "FILE", "input trajectory CSV (columns above; example: examples/id_trajectory.csv)"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write the results to FILE (default: standard output)"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("id", summary, opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (!traj) {
        fprintf(stderr, "fss id: --trajectory FILE is required (see fss id --help; example: examples/id_trajectory.csv)\n");
        return CLI_EXIT_INPUT;
    }
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return CLI_EXIT_INPUT;
    FILE *in = fopen(traj, "r");
    if (!in) {
        fprintf(stderr, "fss id: cannot open %s: %s\n", traj, strerror(errno));
        return CLI_EXIT_INPUT;
    }
    cli_output out = {0};
    FILE *fp;
    int rc;
    if (csv) {
        if ((rc = cli_output_open(&out, csv))) {
            fclose(in);
            return rc;
        }
        fp = out.fp;
    } else if (!(fp = tmpfile())) {
        fprintf(stderr, "fss id: cannot create a temporary file: %s\n", strerror(errno));
        fclose(in);
        return CLI_EXIT_IO;
    }
    long rows = 0;
    rc = cli_id_run(&m, in, traj, fp, &rows);
    fclose(in);
    if (csv) {
        if (rc) {
            cli_output_abort(&out);
            return rc;
        }
        if ((rc = cli_output_commit(&out))) return rc;
        if (!out.is_stdout) printf("fss id: %ld rows of inverse dynamics written to %s\n", rows, csv);
        return 0;
    }
    /* standard output: copy the complete result only */
    if (!rc) {
        char buf[8192];
        size_t n;
        rewind(fp);
        while ((n = fread(buf, 1, sizeof buf, fp)) > 0) fwrite(buf, 1, n, stdout);
        if (ferror(fp)) rc = CLI_EXIT_IO;
        if (!rc && (fflush(stdout) || ferror(stdout))) {
            fprintf(stderr, "fss id: cannot write the standard output: %s\n", strerror(errno));
            rc = CLI_EXIT_IO;
        }
    }
    fclose(fp);
    return rc;
}
