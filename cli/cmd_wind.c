/* fss wind: a wind speed and force time series (Sect. 3, Eqs. 1-5, Fig. 8). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_wind_opts.h"

/* running mean / variance / extremes (Welford) */
typedef struct {
    size_t n;
    double mean, m2, min, max;
} run_stats;

static void stats_add(run_stats *s, double x)
{
    if (s->n == 0) s->min = s->max = x;
    s->n++;
    double d = x - s->mean;
    s->mean += d / (double)s->n;
    s->m2 += d * (x - s->mean);
    if (x < s->min) s->min = x;
    if (x > s->max) s->max = x;
}

static double stats_std(const run_stats *s)
{
    return s->n > 1 ? sqrt(s->m2 / (double)(s->n - 1)) : 0.0;
}

static const char *name_of(const char *const *names, int n, int i)
{
    return (i >= 0 && i < n) ? names[i] : "?";
}

static const char *const generator_names[] = {"filter", "spectral"};
static const char *const noise_names[] = {"psd", "unit-variance"};
static const char *const spectrum_names[] = {"davenport", "kaimal", "karman"};

static json_t *summary_json(const fss_model *m, const fss_wind_gen *g, size_t n, const run_stats *vg, const run_stats *v,
                            const run_stats *F, const char *csv)
{
    const fss_wind_def *w = &m->def.wind;
    double ef = 0.5 * w->air_density_kgpm3 * w->area_m2 * (m->wind.v_mean_mps * m->wind.v_mean_mps + fss_wind_gen_variance(g));
    json_t *o = json_object();
    json_object_set_new(o, "generator", json_string(name_of(generator_names, 2, w->generator)));
    json_object_set_new(o, "noise", json_string(name_of(noise_names, 2, w->noise)));
    json_object_set_new(o, "target_spectrum",
                        json_string(w->generator == FSS_GEN_FILTER ? "eq4-filter" : name_of(spectrum_names, 3, w->spectrum)));
    json_object_set_new(o, "dt_s", json_real(m->def.sim.dt_s));
    json_object_set_new(o, "duration_s", json_real(m->def.sim.duration_s));
    json_object_set_new(o, "samples", json_integer((json_int_t)n));
    json_object_set_new(o, "stats_from_s", json_real(m->def.sim.stats_from_s));
    json_object_set_new(o, "v10_mps", json_real(w->v10_mps));
    json_object_set_new(o, "v_mean_mps", json_real(m->wind.v_mean_mps));
    json_object_set_new(o, "spectrum_speed_mps", json_real(m->wind.spectrum_speed_mps));
    json_object_set_new(o, "filter_speed_ratio", json_real(m->wind.filter_ratio));
    json_object_set_new(o, "gust_mean_mps", json_real(vg->mean));
    json_object_set_new(o, "gust_std_mps", json_real(stats_std(vg)));
    json_object_set_new(o, "gust_std_expected_mps", json_real(sqrt(fss_wind_gen_variance(g))));
    json_object_set_new(o, "gust_min_mps", json_real(vg->min));
    json_object_set_new(o, "gust_max_mps", json_real(vg->max));
    json_object_set_new(o, "v_min_mps", json_real(v->min));
    json_object_set_new(o, "v_max_mps", json_real(v->max));
    json_object_set_new(o, "force_mean_N", json_real(F->mean));
    json_object_set_new(o, "force_std_N", json_real(stats_std(F)));
    json_object_set_new(o, "force_min_N", json_real(F->min));
    json_object_set_new(o, "force_max_N", json_real(F->max));
    json_object_set_new(o, "force_mean_expected_N", json_real(ef));
    if (csv) json_object_set_new(o, "csv", json_string(csv));
    json_object_set_new(o, "provenance", cli_provenance(m));
    return o;
}

int cmd_wind(int argc, char **argv)
{
    const char *csv = NULL;
    int as_json = 0;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write columns t_s,v_mean_mps,v_gust_mps,v_mps,force_N"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print a JSON summary (gust and force statistics, provenance)"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("wind",
                      "Wind speed and Eq. (5) force at the cabin: mean profile (Eq. 2) plus gusts from the Eq. (4)\n"
                      "filter or the spectral method. Row n holds the gust over [t_n, t_n + dt). See docs/wind.md.\n"
                      "A one-line summary goes to stdout (JSON with --json), the series to --csv FILE.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    const fss_wind_def *w = &m.def.wind;
    double dt = m.def.sim.dt_s, T = m.def.sim.duration_s;
    size_t n = (size_t)llround(T / dt);
    if (n < 1) n = 1;
    if (cli_check_wind_length(&m, "wind")) return CLI_EXIT_INPUT;
    if (w->generator == FSS_GEN_FILTER && w->spectrum != FSS_SPECTRUM_DAVENPORT)
        fprintf(stderr, "fss wind: note: the filter generator follows its fit to Davenport; --spectrum %s affects "
                        "the spectral generator only\n", name_of(spectrum_names, 3, w->spectrum));
    fss_wind_gen *g = NULL;
    int st = fss_wind_gen_create(&m, m.def.sim.seed, dt, T, &g);
    if (st) {
        fprintf(stderr, "fss wind: cannot create the gust generator: %s\n", fss_status_string(st));
        return cli_exit_status(st);
    }
    cli_output out = {0};
    int rc;
    if (csv && (rc = cli_output_open(&out, csv))) {
        fss_wind_gen_free(g);
        return rc;
    }
    if (csv) {
        cli_provenance_comment(out.fp, &m);
        fprintf(out.fp, "t_s,v_mean_mps,v_gust_mps,v_mps,force_N\n");
    }
    run_stats svg = {0}, sv = {0}, sf = {0};
    cli_progress prog;
    cli_progress_begin(&prog, "fss wind");
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        double vg = fss_wind_gen_next(g), vm = fss_wind_mean_at(&m, t), F = fss_wind_force(&m, t, vg);
        if (!isfinite(vg) || !isfinite(vm) || !isfinite(F)) {
            fprintf(stderr, "fss wind: a non-finite sample at t = %g s (mean %g, gust %g m/s, force %g N): no output written\n",
                    t, vm, vg, F);
            if (csv) cli_output_abort(&out);
            fss_wind_gen_free(g);
            return CLI_EXIT_NUMERIC;
        }
        if (csv) fprintf(out.fp, "%.10g,%.10g,%.10g,%.10g,%.10g\n", t, vm, vg, vm + vg, F);
        if (t >= m.def.sim.stats_from_s) {
            stats_add(&svg, vg);
            stats_add(&sv, vm + vg);
            stats_add(&sf, F);
        }
        if (i % 4096 == 0) cli_progress_update(&prog, (double)i, (double)n, "samples");
    }
    cli_progress_end(&prog);
    if (csv && (rc = cli_output_commit(&out))) {
        fss_wind_gen_free(g);
        return rc;
    }
    if (as_json) {
        json_t *o = summary_json(&m, g, n, &svg, &sv, &sf, csv);
        cli_print_json(o);
        json_decref(o);
    } else if (!out.is_stdout) { /* not beside a CSV written to stdout */
        printf("wind %zu samples of %g s: v %.3f m/s mean, gust std %.3f m/s (expected %.3f), force %.1f N mean, "
               "%.1f N std, max %.1f N%s%s\n",
               n, dt, sv.mean, stats_std(&svg), sqrt(fss_wind_gen_variance(g)), sf.mean, stats_std(&sf), sf.max,
               csv ? "; written to " : "", csv ? csv : "");
    }
    fss_wind_gen_free(g);
    return 0;
}
