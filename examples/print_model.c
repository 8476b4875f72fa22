/* Example: build the FAST prototype model with libfss and print a few derived numbers.
 *   cc print_model.c $(pkg-config --cflags --libs fss) -o print_model && ./print_model
 */
#include <stdio.h>

#include <fss/fss.h>

int main(void)
{
    fss_model_def def = fss_default_model_def(FSS_PRESET_PHYSICAL);
    def.wind.v10_mps = 8.0; /* survival wind */
    fss_model m;
    char err[256];
    if (fss_model_init(&m, &def, err, sizeof err) != FSS_OK) {
        fprintf(stderr, "invalid model: %s\n", err);
        return 1;
    }
    printf("fss %s\n", fss_version());
    printf("mean wind at %.0f m: %.3f m/s\n", def.wind.height_m, m.wind.v_mean_mps);
    printf("feed cabin mass: %.1f kg, mass centre %.3f m below the cable platform\n", m.cabin.mass_kg, -m.cabin.com_m[2]);
    printf("cable 1: nominal length %.3f m, static tension %.1f N\n", m.cable.length0_m[0], m.cable.tension0_n[0]);
    return 0;
}
