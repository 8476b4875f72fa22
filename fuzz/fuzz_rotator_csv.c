/* libFuzzer harness: the A-B rotator trajectory reader of fss simulate --ab (cli_read_rotator_fp),
 * then a 10-step coupled simulation along it. Oracles: ASan/UBSan, finite records of a run that
 * goes on. */
#include "csv_inputs.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    FILE *fp = fuzz_stream(data, size);
    if (!fp) return 0;
    fss_sim *s = NULL;
    char err[512];
    if (fss_sim_create(fuzz_model(), NULL, &s, err, sizeof err) == FSS_OK && cli_read_rotator_fp(fp, "fuzz.csv", s) == 0) {
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            if (!isfinite(r->TA_Nm) || !isfinite(r->TB_Nm) || !isfinite(r->leg_force_N[0])) {
                fprintf(stderr, "fuzz: a non-finite record in a run that goes on\n");
                abort();
            }
        }
    }
    fclose(fp);
    fss_sim_free(s);
    return 0;
}
