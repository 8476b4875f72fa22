/* fss — heap handles for foreign-function interfaces (Python's cffi, ctypes, ...) that cannot see
 * the layout of fss_model_def and fss_model. C programs use the structs directly. */
#ifndef FSS_HANDLES_H
#define FSS_HANDLES_H

#include <stddef.h>

#include "fss/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A heap copy of fss_default_model_def(preset) (NULL if preset is unknown or out of memory). */
fss_model_def *fss_model_def_new(int preset);
/* A heap copy of def. */
fss_model_def *fss_model_def_clone(const fss_model_def *def);
void fss_model_def_free(fss_model_def *def);
/* fss_model_init on the heap: NULL with the message in err when def is invalid. */
fss_model *fss_model_new(const fss_model_def *def, char *err, size_t errlen);
void fss_model_free(fss_model *m);
const fss_model_def *fss_model_get_def(const fss_model *m);
/* sizeof of a public struct by its name ("fss_model_def", "fss_sim_summary", "fss_measurement",
 * "fss_sas_command", "fss_controller", ...), 0 if unknown: lets a binding check its declarations. */
size_t fss_sizeof(const char *type_name);

#ifdef __cplusplus
}
#endif
#endif
