/* Cable robot: derived quantities at the nominal pose (Sect. 4). Placeholder
 * until the cable module lands: nominal lengths and stiffnesses (Eqs. 6, 7, 11). */
#include <string.h>

#include "fss/model.h"
#include "math/rotation.h"

int fss_cable_init(fss_model *m, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const fss_cable_def *c = &m->def.cable;
    fss_cable_model *k = &m->cable;
    memset(k, 0, sizeof *k);
    m3 R = rot_exp(v3_load(c->nominal_rotation_rad));
    v3 t = v3_load(c->nominal_position_m);
    for (int j = 0; j < 6; j++) {
        v3 S = v3_sub(v3_add(t, m3_mulv(R, v3_load(c->platform_points_m[j]))), v3_load(c->base_points_m[j])); /* Eq. (6) */
        k->length0_m[j] = v3_norm(S);                                                                    /* Eq. (7) */
        k->unstretched_m[j] = k->length0_m[j];
        k->stiffness_npm[j] = c->area_m2 * c->modulus_pa / k->length0_m[j]; /* Eq. (11) */
    }
    return FSS_OK;
}
