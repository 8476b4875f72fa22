/* The elastic catenary (Irvine 1981, Eqs. 2.29-2.30) of one cable in its vertical plane:
 * closed form, analytic flexibility, Newton solve for the end force, shape, sag, energy.
 * Notation in include/fss/catenary.h.
 *
 * Cancellation-free forms. For a stretch of unstretched length n whose tension has
 * vertical components Vt at its upper-s end and Vb = Vt - w n at its lower-s end
 * (Tt, Tb the tension magnitudes):
 *   (asinh(Vt/H) - asinh(Vb/H)) / w = n (Vt + Vb) / (Vt Tb + Vb Tt) * asinh(y)/y,
 *        y = w n (Vt + Vb) / (Vt Tb + Vb Tt)               when Vt Vb > 0
 *   (Tt - Tb) / w = n (Vt + Vb) / (Tt + Tb)                 always
 *   (Vt/Tt - Vb/Tb) / w = H^2 n (Vt + Vb) / ((Vt Tb + Vb Tt) Tt Tb)   when Vt Vb > 0
 * and the plain differences otherwise (opposite signs: no cancellation). w = 0 takes the
 * limits, so the straight elastic cable is the exact special case. */
#include "fss/catenary.h"

#include <math.h>

/* asinh(y)/y, -> 1 as y -> 0 */
static double asinhc(double y) { return fabs(y) < 1e-8 ? 1.0 - y * y / 6.0 : asinh(y) / y; }

/* (asinh(Vt/H) - asinh(Vb/H)) / w */
static double asinh_diff(double H, double Vt, double Vb, double Tt, double Tb, double n, double w)
{
    if (w == 0) return n / Tt;
    if (Vt * Vb > 0) {
        double q = n * (Vt + Vb) / (Vt * Tb + Vb * Tt);
        return q * asinhc(w * q);
    }
    return (asinh(Vt / H) - asinh(Vb / H)) / w;
}

/* (Vt/Tt - Vb/Tb) / w */
static double sine_diff(double H, double Vt, double Vb, double Tt, double Tb, double n, double w)
{
    if (w == 0) return n * H * H / (Tt * Tt * Tt);
    if (Vt * Vb > 0) return H * H * n * (Vt + Vb) / ((Vt * Tb + Vb * Tt) * Tt * Tb);
    return (Vt / Tt - Vb / Tb) / w;
}

/* span (x) and rise (z) of a stretch of unstretched length n, lower-s vertical Vb */
static void stretch(double H, double Vb, double n, double w, double EA, double *x, double *z)
{
    double Vt = Vb + w * n, Tt = hypot(H, Vt), Tb = hypot(H, Vb);
    *x = H * n / EA + H * asinh_diff(H, Vt, Vb, Tt, Tb, n, w);
    *z = n * (Vt + Vb) / (2 * EA) + n * (Vt + Vb) / (Tt + Tb);
}

void fss_catenary_geometry(double H, double V, double L0, double w, double EA, double *l, double *h, fss_catenary *c)
{
    double VA = V - w * L0, TB = hypot(H, V), TA = hypot(H, VA);
    double X = asinh_diff(H, V, VA, TB, TA, L0, w);
    double Z = sine_diff(H, V, VA, TB, TA, L0, w);
    *l = H * L0 / EA + H * X;
    *h = L0 * (V + VA) / (2 * EA) + L0 * (V + VA) / (TA + TB);
    if (!c) return;
    c->H_N = H;
    c->V_N = V;
    c->VA_N = VA;
    c->tension_B_N = TB;
    c->tension_A_N = TA;
    c->flex[0][0] = L0 / EA + X - Z;                              /* dl/dH */
    c->flex[0][1] = c->flex[1][0] = -H * L0 * (V + VA) / ((TA + TB) * TA * TB); /* dl/dV = dh/dH */
    c->flex[1][1] = L0 / EA + Z;                                  /* dh/dV */
    c->dlen[0] = H / EA + H / TA;                                 /* dl/dL0 */
    c->dlen[1] = VA / EA + VA / TA;                               /* dh/dL0 */
    double det = c->flex[0][0] * c->flex[1][1] - c->flex[0][1] * c->flex[1][0];
    c->stiff[0][0] = c->flex[1][1] / det;
    c->stiff[1][1] = c->flex[0][0] / det;
    c->stiff[0][1] = c->stiff[1][0] = -c->flex[0][1] / det;
}

int fss_catenary_solve(double l, double h, double L0, double w, double EA, fss_catenary *c)
{
    c->iterations = 0;
    if (!(l > 0) || !(L0 > 0) || !(EA > 0) || !(w >= 0)) return -1;
    double C = hypot(l, h), scale = l + fabs(h) + L0;
    /* start: the straight elastic cable carrying half its weight at each end, or
     * Peyrot & Goulois (1979) for a loose cable, whichever has the larger H */
    double Ts = EA * (C - L0) / L0, H = Ts * l / C, V = Ts * h / C + 0.5 * w * L0;
    if (w > 0) {
        double lam = L0 * L0 > C * C ? sqrt(3.0 * ((L0 * L0 - h * h) / (l * l) - 1.0)) : 0.2;
        double Hp = w * l / (2 * lam);
        if (Hp > H) {
            H = Hp;
            V = 0.5 * w * (h / tanh(lam) + L0);
        }
    }
    if (!(H > 0)) return -1; /* a weightless cable shorter than its chord carries nothing */
    double lc, hc, r0, r1, rn;
    fss_catenary_geometry(H, V, L0, w, EA, &lc, &hc, c);
    r0 = lc - l, r1 = hc - h, rn = hypot(r0, r1);
    for (int it = 0; it < 100; it++) {
        if (rn <= 1e-12 * scale) {
            c->iterations = it;
            return 0;
        }
        /* Newton step: flex * d = -r */
        double dH = -(c->stiff[0][0] * r0 + c->stiff[0][1] * r1);
        double dV = -(c->stiff[1][0] * r0 + c->stiff[1][1] * r1);
        double lam = 1.0, Hn = H, Vn = V, q0 = r0, q1 = r1, qn = rn;
        fss_catenary trial;
        for (int k = 0; k < 60; k++, lam *= 0.5) {
            Hn = H + lam * dH, Vn = V + lam * dV;
            if (!(Hn > 0)) continue;
            fss_catenary_geometry(Hn, Vn, L0, w, EA, &lc, &hc, &trial);
            q0 = lc - l, q1 = hc - h, qn = hypot(q0, q1);
            if (qn < rn) break;
        }
        if (!(qn < rn)) { /* no descent left: accept if at rounding level */
            c->iterations = it;
            return rn <= 1e-9 * scale ? 0 : -1;
        }
        H = Hn, V = Vn, r0 = q0, r1 = q1, rn = qn;
        *c = trial;
    }
    c->iterations = 100;
    return rn <= 1e-9 * scale ? 0 : -1;
}

void fss_catenary_point(const fss_catenary *c, double L0, double w, double EA, double s, double *x, double *z)
{
    (void)L0;
    stretch(c->H_N, c->VA_N, s, w, EA, x, z);
}

double fss_catenary_sag(const fss_catenary *c, double l, double h, double L0, double w, double EA)
{
    if (!(w > 0)) return 0;
    /* the tangent is parallel to the chord where T_z / H = h / l (Irvine Eq. 2.9's slope) */
    double s = (c->H_N * h / l - c->VA_N) / w;
    if (!(s > 0 && s < L0)) return 0;
    double x, z;
    stretch(c->H_N, c->VA_N, s, w, EA, &x, &z);
    double d = (h / l * x - z) * l / hypot(l, h);
    return d > 0 ? d : 0;
}

double fss_catenary_energy(const fss_catenary *c, double l, double h, double L0, double w, double EA)
{
    double H = c->H_N, V = c->V_N, VA = c->VA_N, TB = c->tension_B_N, TA = c->tension_A_N;
    /* int T ds = (1/2) [ (V TB - VA TA)/w + H^2 (asinh(V/H) - asinh(VA/H))/w ] */
    double P;
    if (w == 0)
        P = L0 * (TB * TB + V * V) / TB;
    else if (V * VA > 0)
        P = L0 * (V + VA) * (H * H + V * V + VA * VA) / (V * TB + VA * TA);
    else
        P = (V * TB - VA * TA) / w;
    double intT = 0.5 * (P + H * H * asinh_diff(H, V, VA, TB, TA, L0, w));
    double intT2 = H * H * L0 + L0 * (V * V + V * VA + VA * VA) / 3.0;
    return H * l + V * h - (intT + intT2 / (2 * EA));
}
