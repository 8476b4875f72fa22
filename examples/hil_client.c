/* Example: a controller running outside the plant, across the socket of `fss serve` (docs/hil.md).
 *
 * It connects, reads the served model, designs that model's own controller (control.kind: lqg,
 * none, kinematic or dynamic; fss_model_controller of fss/design.h, as docs/lqg.md "Embedding the
 * controller" shows for lqg), starts the run and answers every measurement with the
 * controller's command until the server ends the run. With --hold it sends "hold nominal" (the SAS
 * stays at its nominal pose) instead: the served run is then `fss simulate --control none`.
 *
 *   fss serve --udp 127.0.0.1:5600 --preset physical --control lqg --duration 60 --json &
 *   cc hil_client.c $(pkg-config --cflags --libs fss) -o hil_client && ./hil_client 127.0.0.1:5600
 *
 * In lock-step the served run is then the run of `fss simulate --preset physical --control lqg
 * --duration 60`, bit for bit. */
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fss/design.h>
#include <fss/fss.h>
#include <fss/hil.h>

static int usage(void)
{
    fprintf(stderr, "usage: hil_client HOST:PORT [--hold] [--timeout S] [--rt-priority N] [--quiet]\n"
                    "  runs the served model's controller (control.kind) across the socket of fss serve;\n"
                    "  --hold sends the hold-nominal command (zero) every period instead;\n"
                    "  --timeout S: give up when the server is silent for S s [10];\n"
                    "  --rt-priority N: run at SCHED_FIFO priority N when permitted [0: no]\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 2 || argv[1][0] == '-') return usage();
    const char *address = argv[1];
    int hold = 0, quiet = 0, prio = 0;
    double timeout_s = 10.0;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--hold")) hold = 1;
        else if (!strcmp(argv[i], "--quiet")) quiet = 1;
        else if (!strcmp(argv[i], "--timeout") && i + 1 < argc) timeout_s = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rt-priority") && i + 1 < argc) prio = atoi(argv[++i]);
        else return usage();
    }
    if (!(timeout_s > 0)) return usage();
    char err[512];
    fss_hil_client *c;
    if (fss_hil_connect(address, timeout_s, &c, err, sizeof err)) {
        fprintf(stderr, "hil_client: %s\n", err);
        return 1;
    }
    const fss_hil_session *ses = fss_hil_session_info(c);
    fss_model *m;
    if (fss_hil_model(c, &m, err, sizeof err)) {
        fprintf(stderr, "hil_client: %s\n", err);
        fss_hil_close(c);
        return 1;
    }
    /* the served model's controller, designed here for that model */
    int kind = m->def.control.kind;
    fss_controller k = {.name = "hold"};
    if (!hold && fss_model_controller(m, &k, err, sizeof err)) {
        fprintf(stderr, "hil_client: the served model's controller: %s%s\n", err,
                kind == FSS_CONTROL_USER ? " (control.kind=user names none: use --hold, or serve with --control "
                                           "none|kinematic|dynamic|lqg|robust)"
                                         : "");
        fss_model_free(m);
        fss_hil_close(c);
        return 1;
    }
    if (k.init) k.init(k.ctx, m);
    if (prio > 0) {
        struct sched_param sp = {.sched_priority = prio};
        int r = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
        if (r && !quiet) fprintf(stderr, "hil_client: SCHED_FIFO %d refused: %s\n", prio, strerror(r));
    }
    if (!quiet)
        fprintf(stderr, "hil_client: session %08x, %s, %ld periods of %g s, controller %s\n", (unsigned)ses->session,
                ses->clock == FSS_HIL_REALTIME ? "realtime" : "lockstep", ses->total_steps, ses->dt_s,
                hold ? "hold nominal" : fss_control_name(kind));
    fss_hil_start(c);
    fss_measurement meas;
    fss_sas_command cmd;
    memset(&cmd, 0, sizeof cmd);
    int r, rc = 0;
    while ((r = fss_hil_receive(c, &meas, NULL, timeout_s)) == FSS_HIL_MEASUREMENT) {
        if (hold) {
            fss_hil_send_hold(c);
            continue;
        }
        k.update(k.ctx, m, &meas, &cmd); /* the built-in controllers may hold the last command */
        fss_hil_send(c, &cmd);
    }
    int reason = 0;
    long steps = 0;
    double t_end = 0;
    if (r == FSS_HIL_END) {
        fss_hil_end_info(c, &reason, &steps, &t_end);
    } else {
        fprintf(stderr, "hil_client: %s\n", r == FSS_HIL_TIMEOUT ? "the server fell silent" : fss_hil_error(c));
        rc = 1;
    }
    fss_hil_client_stats st;
    fss_hil_client_get_stats(c, &st);
    if (!quiet)
        fprintf(stderr,
                "hil_client: run ended (%s) after %ld periods, t = %g s; %ld measurements, %ld commands, %ld answered "
                "again, %ld stale, %ld rejected, %ld periods lost (run synthesized)\n",
                fss_hil_end_reason_name(reason), steps, t_end, st.measurements, st.commands, st.answered_again, st.stale,
                st.rejected, st.missed_steps);
    fss_controller_free(&k);
    fss_model_free(m);
    fss_hil_close(c);
    return rc;
}
