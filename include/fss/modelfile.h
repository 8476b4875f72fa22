/* fss — model files (JSON). A model file overrides any subset of the fields of
 * a preset; the full resolved model printed by fss_model_def_to_json() is itself
 * a valid model file. Field names, units and sources: docs/model-file.md. */
#ifndef FSS_MODELFILE_H
#define FSS_MODELFILE_H

#include <stdio.h>

#include "fss/def.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Read the "preset" key of a model file if it has one: returns the preset, -1 if
 * the file has no such key, or -2 on error (message in err). */
int fss_model_file_preset(const char *path, char *err, size_t errlen);

/* The text of a model file, read once (a pipe or `<(...)` works) and bounded in size and values
 * before any parsing (FSS_MODEL_FILE_MAX_*); caller frees. NULL on error (message in err,
 * status in *status if not NULL). */
char *fss_model_file_read(const char *path, char *err, size_t errlen, int *status);
/* The "preset" key of a model text: the preset, -1 if absent, -2 on error (message in err). */
int fss_model_string_preset(const char *json, char *err, size_t errlen);
/* Apply the overrides of a JSON model file to def. Unknown keys, wrong types and
 * non-finite numbers are errors (FSS_ERR_PARSE); ranges are checked later by
 * fss_model_def_validate(). Output-only blocks ("derived", "provenance") are
 * accepted and ignored. def is unchanged on error. */
int fss_model_def_load_file(fss_model_def *def, const char *path, char *err, size_t errlen);
/* The same from a string. */
int fss_model_def_load_string(fss_model_def *def, const char *json, char *err, size_t errlen);

/* Set one field from text, by its dotted JSON path ("wind.v10_mps", "wind.noise",
 * "cable.nominal_position_m"; vectors as "0,0,150.3"). Checks type and range. */
int fss_model_def_set(fss_model_def *def, const char *path, const char *value, char *err, size_t errlen);

/* The full definition as canonical JSON (caller frees with free()). extra_json, if
 * not NULL, is a JSON object text whose keys are appended (e.g. "derived"). */
char *fss_model_def_to_json(const fss_model_def *def, const char *extra_json);

/* 64-bit FNV-1a hash of the canonical JSON of def. */
uint64_t fss_model_def_hash(const fss_model_def *def);

/* Field metadata, for help texts and documentation. */
typedef struct {
    const char *path;   /* dotted JSON path */
    const char *type;   /* "number", "vec3", "mat3", "points6x3", "array", "enum", "integer" */
    const char *unit;   /* SI unit, "1" if dimensionless */
    const char *range;  /* accepted range as text */
    const char *source; /* paper section, or "assumed: reason" */
} fss_field_info;
int fss_model_field_count(void);
int fss_model_field_info(int index, fss_field_info *info);
/* The new path of a renamed (deprecated) field path, or NULL if path was not renamed.
 * Renamed paths are still accepted everywhere a path is. */
const char *fss_model_field_renamed(const char *path);
/* Limits checked before a model file or string is parsed. */
enum { FSS_MODEL_FILE_MAX_BYTES = 1048576, FSS_MODEL_FILE_MAX_VALUES = 100000 };
/* Current value of a field as text (for help defaults); writes into buf. */
int fss_model_def_get_text(const fss_model_def *def, const char *path, char *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif
