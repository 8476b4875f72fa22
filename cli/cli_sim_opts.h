/* Options shared by `fss simulate`, `fss sweep` and the report: rows of a cli_opt table
 * that set model fields (validated by the field table). */
#ifndef FSS_CLI_SIM_OPTS_H
#define FSS_CLI_SIM_OPTS_H

#include "cli.h"
#include "fss/sim.h"

/* the run's start and statistics window (simulate, sweep) */
#define CLI_RUN_OPTIONS                                                                                           \
    {"--start", OPT_MODEL, NULL, "sim.start", "NAME", "initial state (equilibrium: the mean wind's static one)"},    \
    {"--stats-from", OPT_MODEL, NULL, "sim.stats_from_s", "T", "start of the statistics window (s)"}

/* the controller choice (simulate) */
#define CLI_SIM_OPTIONS                                                                                           \
    {"--control", OPT_MODEL, NULL, "control.kind", "NAME",                                                         \
     "vibration controller (kinematic: Sect. 8.1; dynamic: Sect. 8.2; lqg: model-based, Kalman filter + LQR; robust: lqg for a plant it does not know exactly; docs/lqg.md)"}, \
    {"--kinematic-mode", OPT_MODEL, NULL, "control.kinematic_mode", "NAME",                                        \
     "kinematic compensation (cycle: Sect. 8.1; rest: arrive at rest; continuous: ideal, exact)"},               \
    CLI_RUN_OPTIONS

/* Append the --gain / --gain-rot overrides: --gain sets both gains, --gain-rot then overrides the
 * rotational one (either may be NULL). Returns non-zero (message printed) on a bad value. */
int cli_add_gain_overrides(cli_model_opts *mo, const char *gain, const char *gain_rot);

/* --gain / --gain-rot (from the command line, --set or the model file) with a controller that does
 * not use them: message naming the source, returns 2; 0 otherwise. */
int cli_check_gain_use(const char *cmd, const cli_model_opts *mo, const fss_model *m);

#include "fss/linear.h"

#endif
