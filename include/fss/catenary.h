/* fss — the elastic catenary (Irvine 1981, Sect. 2.2) of one cable in its vertical plane.
 *
 * Plane coordinates: the anchor A at (0, 0), the other end B at (l, h): l >= 0 the
 * horizontal span, h the height of B above A (negative when B is lower). Lagrangian
 * coordinate s along the unstretched cable from A (s = 0) to B (s = L0). The cable
 * weighs w per unstretched metre (N/m) and has axial stiffness EA (N).
 *
 * The support at B pulls the cable with (H, V) (H > 0 horizontal, towards +l; V
 * vertical, up); the tension vector at s is (H, V - w (L0 - s)), so the anchor end's
 * vertical component is V_A = V - w L0. Closed form (Irvine Eqs. 2.29-2.30):
 *   l = H L0/EA + (H/w) [asinh(V/H) - asinh(V_A/H)]
 *   h = (V L0 - w L0^2/2)/EA + (1/w) [sqrt(H^2 + V^2) - sqrt(H^2 + V_A^2)]
 * evaluated here in forms without cancellation as w -> 0 (docs/cable.md), so that w = 0
 * is the straight elastic cable exactly.
 */
#ifndef FSS_CATENARY_H
#define FSS_CATENARY_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double H_N;          /* horizontal tension (constant along the cable) */
    double V_N;          /* vertical force of the support at B on the cable (up positive) */
    double VA_N;         /* vertical tension component at A, V - w L0 (positive: rising from A) */
    double tension_B_N;  /* sqrt(H^2 + V^2) */
    double tension_A_N;  /* sqrt(H^2 + VA^2) */
    double flex[2][2];   /* flexibility d(l, h)/d(H, V) (symmetric, positive definite) */
    double dlen[2];      /* d(l, h)/dL0 at fixed (H, V) */
    double stiff[2][2];  /* stiffness d(H, V)/d(l, h) = flex^-1 */
    int iterations;      /* Newton iterations used by fss_catenary_solve */
} fss_catenary;

/* End geometry (l, h) of a cable of unstretched length L0 under end force (H, V),
 * with the flexibility and d/dL0 filled into *c (H_N, V_N set from the arguments).
 * H > 0, L0 > 0, w >= 0, EA > 0. */
void fss_catenary_geometry(double H, double V, double L0, double w, double EA, double *l, double *h, fss_catenary *c);

/* The end force (H, V) for the end positions (l, h): Newton on the closed form with the
 * analytic flexibility, backtracking, from a straight-cable or Peyrot-Goulois start.
 * Returns 0 on convergence (|residual| <= 1e-12 (l + |h| + L0)), -1 otherwise (l <= 0,
 * or no convergence in 100 iterations). No allocation. */
int fss_catenary_solve(double l, double h, double L0, double w, double EA, fss_catenary *c);

/* The point at unstretched coordinate s (0..L0) of the solved cable c: x (horizontal,
 * from A) and z (up, from A). */
void fss_catenary_point(const fss_catenary *c, double L0, double w, double EA, double s, double *x, double *z);

/* Largest distance (m) of the cable below its chord from A to B (l, h), perpendicular to
 * the chord; 0 when the cable nowhere hangs below it. */
double fss_catenary_sag(const fss_catenary *c, double l, double h, double L0, double w, double EA);

/* Potential energy (J) of the cable, elastic + gravitational (A at height 0), so that
 * dU/dl = H and dU/dh = V: U = H l + V h - Phi(H, V), Phi = int (T + T^2 / (2 EA)) ds. */
double fss_catenary_energy(const fss_catenary *c, double l, double h, double L0, double w, double EA);

#ifdef __cplusplus
}
#endif
#endif
