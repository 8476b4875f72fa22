/* libFuzzer harness: the measured-wind reader of fss simulate --wind (cli_read_wind_fp), then a
 * 10-step coupled simulation driven by it. Oracles: ASan/UBSan, and every record of a run that
 * did not diverge is finite. */
#include "csv_inputs.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

static void run_checked(fss_sim *s)
{
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        if (!isfinite(r->terminal_error_norm_m) || !isfinite(r->leg_force_N[0]) || !isfinite(r->wind_force_N)) {
            fprintf(stderr, "fuzz: a non-finite record in a run that goes on\n");
            abort();
        }
    }
}

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    FILE *fp = fuzz_stream(data, size);
    if (!fp) return 0;
    double *t = NULL, *v = NULL;
    int n = 0, is_speed = 0;
    int st = cli_read_wind_fp(fp, "fuzz.csv", &t, &v, &n, &is_speed);
    fclose(fp);
    if (st) return 0;
    fss_sim *s = NULL;
    char err[512];
    if (fss_sim_create(fuzz_model(), NULL, &s, err, sizeof err) == FSS_OK &&
        fss_sim_set_wind_series(s, n, t, v, is_speed, err, sizeof err) == FSS_OK)
        run_checked(s);
    fss_sim_free(s);
    free(t);
    free(v);
    return 0;
}
