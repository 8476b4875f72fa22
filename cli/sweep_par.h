/* fss sweep (and fss report) across processes and time: MPI ranks (when launched by mpirun and built with MPI),
 * streamed results (one JSON line per finished run) and resuming from such a stream. */
#ifndef FSS_CLI_SWEEP_PAR_H
#define FSS_CLI_SWEEP_PAR_H

#include <stddef.h>

#include "fss/sweep.h"

typedef struct {
    int rank, size; /* 0, 1 without MPI */
    int active;     /* MPI_Init was called */
} sweep_mpi;

/* MPI_Init when this process was started by mpirun (OpenMPI's environment), else one rank. */
void sweep_mpi_start(sweep_mpi *p);
void sweep_mpi_stop(sweep_mpi *p);
/* rank 0's value of v on every rank */
int sweep_mpi_bcast_int(const sweep_mpi *p, int v);
void sweep_mpi_bcast_bytes(const sweep_mpi *p, void *buf, size_t n);
/* root's n bytes to every rank (fss report's exchanges) */
void sweep_mpi_bcast_from(const sweep_mpi *p, int root, void *buf, size_t n);
/* the number of ranks on this host (this one included; 1 without MPI) */
int sweep_mpi_local_size(const sweep_mpi *p);
/* the largest v over the ranks, on every rank */
int sweep_mpi_max_int(const sweep_mpi *p, int v);
/* stop every rank with status code (MPI_Abort); exit(code) without MPI */
void sweep_mpi_abort(const sweep_mpi *p, int code) __attribute__((noreturn));
/* rank 0 receives every other rank's runs (index i belongs to rank i % size; skipped ones stay) */
void sweep_mpi_gather(const sweep_mpi *p, fss_sweep_run *runs, int n, const unsigned char *skip);
/* "mpi" or "none" */
const char *sweep_mpi_name(void);

/* The stream's first line: what the sweep is (a resumed stream must start with the same line).
 * field: NULL for the gain sweep, else the model field whose values gains holds. */
char *sweep_stream_header(const char *field, const double *gains, int ngains, int seeds, double fixed_rot,
                          unsigned long long first_seed, unsigned long long model_hash);
/* One finished run as one line (with '\n'); values round-trip exactly. Caller frees. */
char *sweep_stream_line(int i, const fss_sweep_run *r);
/* Read a stream: check its header against header, fill runs[i] and skip[i] = 1 for every
 * complete line (an unfinished last line is ignored: good_bytes is where the complete lines
 * end). A missing file is an empty stream. Returns 0, or 2 after printing why. */
int sweep_stream_read(const char *path, const char *header, int n, fss_sweep_run *runs, unsigned char *skip, int *found,
                      long *good_bytes);
/* Append text with one write() (O_APPEND: whole lines even from several processes). */
int sweep_stream_append(int fd, const char *text);

#endif
