/* fss — lumped-mass cables (cable.model = lumped): each cable a chain of cable.lumped_elements
 * axial spring-dampers with point masses between them, coupled to the rigid platform.
 *
 * Cable j: unstretched length L0_j (the catenary's, fss_cable_init), n elements of ell = L0_j/n,
 * nodes i = 0..n at s = i ell from the anchor; node 0 is the anchor (fixed), node n the
 * attachment D_j (moves with the platform), nodes 1..n-1 carry m_e = mu ell (mu = density A).
 * Element force T = EA/ell (|d| - ell) + n zeta d|d|/dt (the n dampers in series give the
 * cable's zeta of Eq. 11), zero when it would push. The half element at D_j hangs on the
 * platform (its weight, not its inertia); the half at the anchor on the tower.
 *
 * Drive sides (cable.drive_length_m > 0): the cable runs from the tower top c_j over a frictionless pulley
 * (it transfers the tension) down to its capstan. The drive side is elastic (EA / L_du in series with the
 * span: the cable's axial stiffness EA / (L_span + L_drive)) and its mass moves axially: one coordinate per
 * cable, s_j, the cable paid out over the pulley towards the span (the span's first element has the
 * unstretched length ell + s_j), carried by the pulley node of mass mu ell / 2 + mu L_du / 3 (the span's
 * half element and the drive side's Rayleigh mass: its first own axial mode, c / (4 L_d) ~ 11 Hz, is far
 * above the system's, so it moves quasi-statically, linearly from the capstan): mP s'' = T_1 - T_drive,
 * T_drive = Td0 + kd s + cd s'. With every Td0 the first element's static tension at the nominal pose.
 *
 * Cable state (fss_lumped_state_size doubles): positions of the 6 (n-1) interior nodes, then with drive
 * sides the six s_j; then their velocities (and s_j'), global, node (j, i) at 3 (j (n-1) + i - 1) of each
 * half. See docs/cable.md. */
#ifndef FSS_LUMPED_H
#define FSS_LUMPED_H

#include <stddef.h>

#include "fss/cable.h"
#include "fss/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fss_lumped fss_lumped; /* layout and all scratch of the coupled integrator */

/* Allocate for model m (any cable.model; the layout follows cable.lumped_elements). In the
 * pretensioned convention the chains' unstretched lengths are solved so that they carry the
 * cabin at the nominal pose (as the catenary's do; they differ from those by O(1/n^2)). */
int fss_lumped_create(const fss_model *m, fss_lumped **out, char *err, size_t errlen);
/* The chains' unstretched lengths (m): read, or set (e.g. to the catenary's, for comparison). */
void fss_lumped_lengths(const fss_lumped *L, double L0_m[6]);
void fss_lumped_set_lengths(fss_lumped *L, const double L0_m[6]);
void fss_lumped_free(fss_lumped *L);
/* Interior nodes per cable (cable.lumped_elements - 1) and the cable-state length (doubles). */
int fss_lumped_nodes(const fss_lumped *L);
size_t fss_lumped_state_size(const fss_lumped *L);

/* Wind on the chains from now on: at time t_s (the mean's switch-on ramp) with the gust speed
 * gust_mps (Eq. 1: the gust of the cabin's wind model, fully correlated along the cables);
 * local speed v_mean(z) (Eq. 2) + gust along wind.direction. Drag per node on its element length,
 * 1/2 rho C_d d |v_n| v_n with v_n the relative wind normal to the cable (cable.drag_coefficient,
 * cable.diameter_m); the node's own velocity enters (aerodynamic damping). Before the first call:
 * no wind (still air: the damping remains). */
void fss_lumped_set_wind(fss_lumped *L, double t_s, double gust_mps);
/* Wind from the 3-D field instead (wind.model = field): V_mps (global, m/s) holds cable j's node i
 * (1..n, n at D_j) at V_mps + 3 (j n + i - 1) (the cable part of fss_wind_points_fill's standard set with
 * cable_nodes = n); fss_wind_cable_drag per node on its element length, the node's velocity relative. The
 * array is read at every fss_lumped_forces (and the statics: the drag at rest); NULL: back to the scalar
 * wind. */
void fss_lumped_set_wind_velocities(fss_lumped *L, const double *V_mps);
/* 1 when the chains have drive sides (their pulley coordinates are part of the state). */
int fss_lumped_drive(const fss_lumped *L);
/* The drive sides' stiffness kd_j = EA / L_du,j (N/m; EA / 1 mm for a cable without one): at rest the span
 * takes s_j = (T_1,j - Td0_j) / kd_j over the pulley (T_drive = Td0 + kd s). All 0 without drive sides. */
void fss_lumped_drive_stiffness(const fss_lumped *L, double kd_npm[6]);

/* The cables with the platform at pose p, node state yc: the cable forces on the platform
 * (out: tension_N = tension at D_j incl. the half element's weight, unit = chord unit,
 * length/rate = chord, force_N / moment_Nm summed, slack_count = slack elements) and, when
 * dyc != NULL, the node state derivative. No allocation. */
void fss_lumped_forces(const fss_lumped *L, const fss_platform_state *p, const double *yc, double *dyc,
                       fss_cable_forces *out);

/* Static equilibrium of the nodes with the platform held at pose p (Newton on each chain,
 * dense LU, started from the catenary's shape); velocities set to zero. */
int fss_lumped_static(fss_lumped *L, const fss_platform_state *p, double *yc, char *err, size_t errlen);
/* (With drive sides the pulley coordinates too; with a wind set, the nodes' drag at rest is balanced.) */

/* Static equilibrium of platform and cables together under gravity and ext (NULL = none):
 * outer Newton on the platform pose with the catenary's stiffness as the Jacobian, the chains
 * in equilibrium at each pose. Residual wrench below 1e-9 (m g + |ext|). */
int fss_lumped_equilibrium(fss_lumped *L, const fss_rigid_body *b, const double ext[6], fss_platform_state *s,
                           double *yc, char *err, size_t errlen);

/* One step h of classical RK4 on platform + nodes together, split into equal substeps so that
 * h_sub omega_max <= 0.5 (omega_max = 2 sqrt(EA/(ell m_e)), the chain's highest axial mode).
 * slack (may be NULL): most slack elements seen. No allocation. */
int fss_lumped_rk4_step(fss_lumped *L, const fss_rigid_body *b, const double ext[6], double h, fss_platform_state *s,
                        double *yc, int *slack);
int fss_lumped_substeps(const fss_lumped *L, double h);

/* Total mechanical energy (J): platform kinetic + node kinetic + element elastic + gravity of
 * the cabin, the nodes and the half elements at D_j. */
double fss_lumped_energy(const fss_lumped *L, const fss_rigid_body *b, const fss_platform_state *s, const double *yc);

/* Undamped modes of platform + cables about an equilibrium (s, yc): K by central differences of
 * the forces (symmetrised), M = the platform's mass matrix and the node masses, K u = w^2 M u
 * (GSL gensymmv). Each mode is labelled by its kinetic-energy share: "platform <axis>" when the
 * platform has most of it, else "cable <j> <in-plane|out-of-plane|axial>" by the direction of the
 * node motion relative to cable j's vertical plane (several cables: the largest share).
 * Allocates (not a step function). Returns the number of modes (<= max) or a negative status. */
typedef struct {
    double frequency_hz;
    double damping_ratio;    /* phi^T C phi / (2 w) of the unit-modal-mass shape phi, C the system's damping (element
                                and drive dampers, the present wind's drag, the structural damping, fss_lumped_modes_ex's
                                Cplat): exact for the modal structural damping, first order for the rest */
    double platform_share;   /* platform's share of the kinetic energy */
    int cable;               /* 0: platform mode; else 1..6 the cable with the largest share */
    int dominant_axis;       /* platform modes: 0..5 (x, y, z, a, b, c) */
    char label[40];
} fss_lumped_mode;
int fss_lumped_modes(fss_lumped *L, const fss_rigid_body *b, const fss_platform_state *s, const double *yc, int max,
                     fss_lumped_mode *modes, char *err, size_t errlen);
/* The same with the damping matrix Cplat (may be NULL) added on the platform's block (the cabin's
 * aerodynamic damping, fss_wind_cabin_wrench_jacobian). */
int fss_lumped_modes_ex(fss_lumped *L, const fss_rigid_body *b, const fss_platform_state *s, const double *yc,
                        const double Cplat[6][6], int max, fss_lumped_mode *modes, char *err, size_t errlen);
/* The damped eigenvalues (re[k], im[k], 2 N of them, N = fss_lumped_system_size) of M q'' + C q' + K q = 0 of the
 * whole system about (s, yc), C as in fss_lumped_modes_ex. Returns 2 N or a negative status. Allocates. */
int fss_lumped_damped_eigen(fss_lumped *L, const fss_rigid_body *b, const fss_platform_state *s, const double *yc,
                            const double Cplat[6][6], double *re, double *im, char *err, size_t errlen);
size_t fss_lumped_system_size(const fss_lumped *L); /* N: 6 platform coordinates + the nodes' and pulleys' */

/* The structural damping of every mode (cable.structural_damping_modes = system, built by fss_lumped_create):
 * the modal damping matrix C_s = M Phi diag(2 zeta w_k) Phi^T M of the whole system's undamped modes about its
 * still-air equilibrium. fss_lumped_damping applies -C_s qd at platform state p and chain state yc: the
 * platform's part as the wrench W (about O_C, global), the nodes' and pulleys' as accelerations added to
 * dyc's velocity half (may be NULL), and its power loss qd^T C_s qd. No allocation. */
int fss_lumped_has_system_damping(const fss_lumped *L);
void fss_lumped_damping(const fss_lumped *L, const fss_platform_state *p, const double *yc, double *dyc, double W[6],
                        double *loss_W);

/* The same about the joint equilibrium under ext (NULL = none) of model m: create, equilibrium,
 * modes, free. Returns the number of modes or a negative status. */
int fss_lumped_modes_about(const fss_model *m, const double ext[6], int max, fss_lumped_mode *modes, char *err,
                           size_t errlen);
/* With wind.model = field both include the mean wind's aerodynamic damping (cabin: fss_wind_cabin_wrench_jacobian
 * at rest; cables: the drag's Jacobian at the nodes' mean velocities), about the same equilibrium.
 * fss_lumped_damped_about: the damped eigenproblem of the same system: the smallest damping ratio over all its
 * modes (and that mode's damped frequency), the lowest damped frequency and the modes' count. FSS_OK or a
 * status. Allocates. */
int fss_lumped_damped_about(const fss_model *m, const double ext[6], double out[4], char *err, size_t errlen);
/* (out: {zeta_min, the damped frequency of that mode (Hz), the lowest damped frequency (Hz), the number of
 * oscillating modes}) */

#ifdef __cplusplus
}
#endif
#endif
