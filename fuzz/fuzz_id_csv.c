/* libFuzzer harness: the trajectory reader and inverse dynamics of fss id (cli_id_run). Oracles:
 * ASan/UBSan, and an accepted trajectory's output CSV holds no non-finite number. */
#include "csv_inputs.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    FILE *in = fuzz_stream(data, size);
    if (!in) return 0;
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    if (!out) {
        fclose(in);
        return 0;
    }
    int rc = cli_id_run(fuzz_model(), in, "fuzz.csv", out, NULL);
    fclose(in);
    fclose(out);
    if (rc == 0) fuzz_assert_finite_text(buf, len, "the fss id output");
    free(buf);
    return 0;
}
