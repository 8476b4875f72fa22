/* fss spectrum: the gust spectra and the Eq. (4) filter on a log-spaced grid (Fig. 6). */
#include <math.h>
#include <string.h>

#include "cli.h"

int cmd_spectrum(int argc, char **argv)
{
    const char *csv = NULL;
    int as_json = 0, points = 200;
    double fmin = 1e-4, fmax = 10.0;
    const cli_opt opts[] = {
        {"--v10", OPT_MODEL, NULL, "wind.v10_mps", "M/S", "mean wind speed 10 m above ground (m/s)"},
        {"--dt", OPT_MODEL, NULL, "sim.dt_s", "S", "step of the unit-variance level 2 dt |TF|^2 (s)"},
        {"--fmin", OPT_DOUBLE, &fmin, NULL, "HZ", "lowest frequency (Hz), >= 1e-9 [1e-4]"},
        {"--fmax", OPT_DOUBLE, &fmax, NULL, "HZ", "highest frequency (Hz), <= 1e4 [10]"},
        {"--points", OPT_INT, &points, NULL, "N", "number of log-spaced frequencies, 2..1000000 [200]"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE",
         "write f_hz,davenport_m2ps2_per_hz,kaimal_m2ps2_per_hz,karman_m2ps2_per_hz,filter_m2ps2_per_hz,"
         "filter_unit_variance_m2ps2_per_hz"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the fit summary as JSON instead of text"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("spectrum",
                      "One-sided gust spectra ((m/s)^2/Hz) at the spectrum speed (wind.spectrum_speed): Davenport (Eq. 3),\n"
                      "Kaimal, von Karman, and the Eq. (4) filter |TF(j 2 pi f)|^2 (the gust PSD under the psd noise\n"
                      "convention; 2 dt |TF|^2 under unit-variance). Prints the filter's deviation from Davenport in dB.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (!(fmin > 0)) {
        fprintf(stderr, "fss spectrum: --fmin %g: must be > 0 (Hz)\n", fmin);
        return 2;
    }
    if (!(fmax > fmin)) {
        fprintf(stderr, "fss spectrum: --fmax %g: must be > --fmin %g (Hz)\n", fmax, fmin);
        return 2;
    }
    if (fmin < 1e-9 || fmax > 1e4) { /* far beyond the 1e-4..10 Hz of the paper; the spectra stay finite */
        fprintf(stderr, "fss spectrum: --fmin %g --fmax %g: the band must lie within [1e-09, 10000] Hz\n", fmin, fmax);
        return 2;
    }
    if (points < 2 || points > 1000000) {
        fprintf(stderr, "fss spectrum: --points %d: must be in [2, 1000000]\n", points);
        return 2;
    }
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    cli_output out = {0};
    int rc;
    if (csv) {
        if ((rc = cli_output_open(&out, csv))) return rc;
        cli_provenance_comment(out.fp, &m);
        fprintf(out.fp, "f_hz,davenport_m2ps2_per_hz,kaimal_m2ps2_per_hz,karman_m2ps2_per_hz,filter_m2ps2_per_hz,"
                        "filter_unit_variance_m2ps2_per_hz\n");
    }
    double dt = m.def.sim.dt_s, max_db = 0, f_max = fmin, sum2 = 0;
    for (int i = 0; i < points; i++) {
        double f = fmin * pow(fmax / fmin, (double)i / (double)(points - 1));
        double sd = fss_wind_psd(&m, FSS_SPECTRUM_DAVENPORT, f), sf = fss_wind_filter_psd(&m, f);
        double row[6] = {f, sd, fss_wind_psd(&m, FSS_SPECTRUM_KAIMAL, f), fss_wind_psd(&m, FSS_SPECTRUM_KARMAN, f), sf,
                         fss_wind_filter_output_psd(&m, FSS_NOISE_UNIT_VARIANCE, dt, f)};
        for (int k = 0; k < 6; k++)
            if (!isfinite(row[k])) {
                fprintf(stderr, "fss spectrum: a non-finite spectrum value at f = %g Hz (column %d): no output written\n", f, k + 1);
                if (csv) cli_output_abort(&out);
                return CLI_EXIT_NUMERIC;
            }
        if (csv)
            fprintf(out.fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", row[0], row[1], row[2], row[3], row[4], row[5]);
        double db = (sd > 0 && sf > 0) ? 10.0 * log10(sf / sd) : 0.0;
        if (fabs(db) > fabs(max_db)) {
            max_db = db;
            f_max = f;
        }
        sum2 += db * db;
    }
    if (csv && (rc = cli_output_commit(&out))) return rc;
    double rms_db = sqrt(sum2 / points);
    int no_wind = !(m.wind.spectrum_speed_mps > 0);
    if (as_json) {
        json_t *o = json_object();
        json_object_set_new(o, "fmin_hz", json_real(fmin));
        json_object_set_new(o, "fmax_hz", json_real(fmax));
        json_object_set_new(o, "points", json_integer(points));
        json_object_set_new(o, "spectrum_speed_mps", json_real(m.wind.spectrum_speed_mps));
        json_object_set_new(o, "filter_speed_ratio", json_real(m.wind.filter_ratio));
        json_object_set_new(o, "filter_vs_davenport_max_db", json_real(max_db));
        json_object_set_new(o, "filter_vs_davenport_max_at_hz", json_real(f_max));
        json_object_set_new(o, "filter_vs_davenport_rms_db", json_real(rms_db));
        json_object_set_new(o, "davenport_variance_m2ps2", json_real(m.wind.sigma_mps * m.wind.sigma_mps));
        json_object_set_new(o, "filter_variance_m2ps2", json_real(m.wind.filter_variance_m2ps2));
        json_object_set_new(o, "filter_unit_variance_variance_m2ps2", json_real(2.0 * dt * m.wind.filter_variance_m2ps2));
        if (csv) json_object_set_new(o, "csv", json_string(csv));
        json_object_set_new(o, "provenance", cli_provenance(&m));
        cli_print_json(o);
        json_decref(o);
    } else if (out.is_stdout) {
        /* the spectra went to stdout: no summary beside them */
    } else if (no_wind) {
        printf("no wind (spectrum speed 0): all spectra are zero\n");
    } else {
        printf("Eq. (4) filter vs Davenport at v = %.4g m/s over [%g, %g] Hz (%d log-spaced points):\n"
               "  max deviation %+.2f dB at %.4g Hz, RMS deviation %.2f dB\n"
               "  variance: Davenport 6 kappa v^2 = %.4g (m/s)^2, filter int |TF|^2 df = %.4g (m/s)^2\n",
               m.wind.spectrum_speed_mps, fmin, fmax, points, max_db, f_max, rms_db, m.wind.sigma_mps * m.wind.sigma_mps,
               m.wind.filter_variance_m2ps2);
    }
    if (!csv && !as_json) fprintf(stderr, "fss spectrum: (no file written: give --csv FILE for the spectra)\n");
    else if (csv && !as_json && !out.is_stdout) printf("  spectra written to %s\n", csv);
    return 0;
}
