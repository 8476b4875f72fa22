/* The elastic catenary (src/cable/catenary.c) and the catenary cable model:
 * closed form against an independent quadrature of the cable's differential equation,
 * Newton solve round trips, analytic flexibility and stiffness against finite
 * differences, the inextensible catenary's sag, the straight cable as the mass goes to
 * zero, the energy as the potential of the end force, and the static equilibrium of the
 * cabin on six sagging cables (force balance at the cabin and over the whole system). */
#include <string.h>

#include "cable/cable_internal.h"
#include "fss/cable_analysis.h"
#include "fss/fss.h"
#include "math/rotation.h"
#include "test.h"

static const double EA = 8.04e-4 * 1.6e11; /* the paper's cable */

/* independent: the end (l, h) by composite Simpson quadrature of
 * dx/ds = H/T + H/EA, dz/ds = Tz/T + Tz/EA, Tz = V - w (L0 - s) (Irvine Eq. 2.25-2.26) */
static void quadrature(double H, double V, double L0, double w, double ea, double *l, double *h)
{
    const int n = 20000;
    double sx = 0, sz = 0, ds = L0 / n;
    for (int i = 0; i <= n; i++) {
        double s = i * ds, Tz = V - w * (L0 - s), T = hypot(H, Tz);
        double c = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sx += c * (H / T + H / ea);
        sz += c * (Tz / T + Tz / ea);
    }
    *l = sx * ds / 3, *h = sz * ds / 3;
}

/* H, V, L0, w for: FAST-like taut cable from a tower top down to the cabin (B below A),
 * a rising cable, a horizontal loose span, a steep light one, a very slack one */
static const double cases[][4] = {
    {146e3, -50e3, 317.4, 61.9}, {146e3, 80e3, 317.4, 61.9}, {2e4, 310 * 61.9 / 2, 320, 61.9},
    {5e3, 1e5, 200, 1.0},        {800, 9e3, 300, 61.9},
};

static void test_closed_form(void)
{
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double H = cases[k][0], V = cases[k][1], L0 = cases[k][2], w = cases[k][3];
        double l, h, lq, hq;
        fss_catenary c;
        fss_catenary_geometry(H, V, L0, w, EA, &l, &h, &c);
        quadrature(H, V, L0, w, EA, &lq, &hq);
        NEAR(l, lq, 1e-9 * L0);
        NEAR(h, hq, 1e-9 * L0);
        /* round trip: the end force from the end position */
        fss_catenary s;
        int st = fss_catenary_solve(l, h, L0, w, EA, &s);
        CHECK_MSG(st == 0, "case %zu: no convergence", k);
        NEAR_REL(s.H_N, H, 1e-9);
        NEAR(s.V_N, V, 1e-9 * hypot(H, V));
        NEAR(s.VA_N, V - w * L0, 1e-9 * hypot(H, V));
        CHECK_MSG(s.iterations < 30, "case %zu: %d iterations", k, s.iterations);
        /* flexibility and d/dL0 against central differences */
        double e = 1e-6;
        double lp, hp, lm, hm;
        fss_catenary_geometry(H * (1 + e), V, L0, w, EA, &lp, &hp, NULL);
        fss_catenary_geometry(H * (1 - e), V, L0, w, EA, &lm, &hm, NULL);
        double dH = 2 * e * H, f00 = (lp - lm) / dH, f10 = (hp - hm) / dH;
        double dv = e * hypot(H, V);
        fss_catenary_geometry(H, V + dv, L0, w, EA, &lp, &hp, NULL);
        fss_catenary_geometry(H, V - dv, L0, w, EA, &lm, &hm, NULL);
        double f01 = (lp - lm) / (2 * dv), f11 = (hp - hm) / (2 * dv);
        double fs = fabs(c.flex[0][0]) + fabs(c.flex[1][1]);
        NEAR(c.flex[0][0], f00, 1e-6 * fs);
        NEAR(c.flex[1][0], f10, 1e-6 * fs);
        NEAR(c.flex[0][1], f01, 1e-6 * fs);
        NEAR(c.flex[1][1], f11, 1e-6 * fs);
        /* dL0 at fixed (H, V): V is the force at B, so A's vertical force changes */
        fss_catenary_geometry(H, V, L0 * (1 + e), w, EA, &lp, &hp, NULL);
        fss_catenary_geometry(H, V, L0 * (1 - e), w, EA, &lm, &hm, NULL);
        NEAR(c.dlen[0], (lp - lm) / (2 * e * L0), 1e-6);
        NEAR(c.dlen[1], (hp - hm) / (2 * e * L0), 1e-6);
        /* energy: dU/dl = H, dU/dh = V */
        double el = 1e-4;
        fss_catenary a, b;
        CHECK(fss_catenary_solve(l + el, h, L0, w, EA, &a) == 0 && fss_catenary_solve(l - el, h, L0, w, EA, &b) == 0);
        double dUdl = (fss_catenary_energy(&a, l + el, h, L0, w, EA) - fss_catenary_energy(&b, l - el, h, L0, w, EA)) / (2 * el);
        CHECK(fss_catenary_solve(l, h + el, L0, w, EA, &a) == 0 && fss_catenary_solve(l, h - el, L0, w, EA, &b) == 0);
        double dUdh = (fss_catenary_energy(&a, l, h + el, L0, w, EA) - fss_catenary_energy(&b, l, h - el, L0, w, EA)) / (2 * el);
        NEAR(dUdl, H, 1e-5 * hypot(H, V));
        NEAR(dUdh, V, 1e-5 * hypot(H, V));
        /* the shape ends at B, and the sag is the largest distance below the chord (sampled) */
        double xe, ze, smax = 0;
        fss_catenary_point(&s, L0, w, EA, L0, &xe, &ze);
        NEAR(xe, l, 1e-9 * L0);
        NEAR(ze, h, 1e-9 * L0);
        for (int i = 0; i <= 4000; i++) {
            double x, z;
            fss_catenary_point(&s, L0, w, EA, L0 * i / 4000.0, &x, &z);
            smax = fmax(smax, (h / l * x - z) * l / hypot(l, h));
        }
        double sag = fss_catenary_sag(&s, l, h, L0, w, EA);
        CHECK_MSG(sag >= smax - 1e-9 && sag <= smax + 1e-5 * L0, "case %zu: sag %g vs sampled %g", k, sag, smax);
    }
}

/* Inextensible symmetric span: z(x) = (H/w)(cosh(w (x - l/2)/H) - cosh(w l/(2H))), so the
 * midspan sag is (H/w)(cosh(w l/(2H)) - 1) and the length 2 (H/w) sinh(w l/(2H)). */
static void test_inextensible(void)
{
    double H = 3e4, w = 61.9, l = 300, L0 = 2 * H / w * sinh(w * l / (2 * H));
    fss_catenary c;
    CHECK(fss_catenary_solve(l, 0, L0, w, 1e20, &c) == 0);
    NEAR_REL(c.H_N, H, 1e-9);
    NEAR_REL(c.V_N, w * L0 / 2, 1e-9);
    NEAR_REL(fss_catenary_sag(&c, l, 0, L0, w, 1e20), H / w * (cosh(w * l / (2 * H)) - 1), 1e-9);
    printf("inextensible: L0 = %.6f m, sag %.6f m, %d Newton iterations\n", L0, fss_catenary_sag(&c, l, 0, L0, w, 1e20),
           c.iterations);
}

/* w -> 0: the straight elastic cable, T = EA (C - L0)/L0 along the chord, sag 0. */
static void test_straight_limit(void)
{
    double l = 294.37, h = -119.7, L0 = 317.4, C = hypot(l, h), T = EA * (C - L0) / L0;
    double prev = INFINITY;
    for (int k = 0; k <= 6; k++) {
        double w = k == 6 ? 0.0 : 61.9 * pow(10.0, -2.0 * k);
        fss_catenary c;
        CHECK(fss_catenary_solve(l, h, L0, w, EA, &c) == 0);
        double dev = fabs(c.H_N - T * l / C) + fabs(c.V_N - T * h / C - w * L0 / 2);
        if (k == 6) NEAR(dev, 0, 1e-9 * T);
        else CHECK_MSG(dev < prev || dev < 1e-9 * T, "w = %g: deviation %g does not decrease", w, dev);
        if (k > 1 && k < 6) CHECK_MSG(dev < 1e-2 * T * pow(10.0, -2.0 * k) * 1e2, "w = %g: deviation %g", w, dev);
        prev = dev;
    }
}

static fss_model physical(const char *model, double density, double damping)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.cable.model = strcmp(model, "catenary") == 0 ? FSS_CABLE_CATENARY : FSS_CABLE_STRAIGHT;
    if (density >= 0) d.cable.density_kgpm3 = density;
    if (damping >= 0) d.cable.damping_nspm = damping;
    fss_model m;
    char err[512];
    int st = fss_model_init(&m, &d, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return m;
}

/* The cabin on six sagging cables at the nominal pose: the cables carry its weight
 * (force and moment balance at the platform to 1e-9), and over the whole system the six
 * anchors carry the cabin plus the cables' own weight (independently from the anchor ends). */
static void test_equilibrium(void)
{
    fss_model m = physical("catenary", -1, -1);
    fss_rigid_body b = fss_cabin_rigid_body(&m);
    fss_platform_state s = fss_platform_nominal(&m);
    double R[3][3], wg[6], z[3] = {0, 0, 0};
    fss_platform_rotation(&m, s.phi_rad, R);
    fss_cable_forces cf;
    fss_cable_wrench(&m, s.t_m, CM33(R), z, z, &cf);
    fss_platform_gravity_wrench(&m, &b, CM33(R), wg);
    double mg = b.mass_kg * 9.80664;
    for (int i = 0; i < 3; i++) NEAR(cf.force_N[i] + wg[i], 0, 1e-9 * mg);
    for (int i = 0; i < 3; i++) NEAR(cf.moment_Nm[i] + wg[3 + i], 0, 1e-9 * mg * 10);
    CHECK(cf.slack_count == 0);
    double w = fss_cable_weight_npm(&m), anchors_z = 0, cables_kg = 0;
    NEAR_REL(w, 8.04e-4 * 7850 * 9.80664, 1e-14);
    for (int j = 0; j < 6; j++) {
        fss_cable_end e;
        v3 S = v3_sub(v3_load(s.t_m), v3_load(m.def.cable.base_points_m[j]));
        S = v3_add(S, v3_load(m.def.cable.platform_points_m[j]));
        fss_cable_catenary_end(&m, S, m.cable.unstretched_m[j], 0, &e);
        anchors_z += -e.cat.VA_N; /* the anchor holds the cable with -VA upwards */
        cables_kg += m.def.cable.density_kgpm3 * m.def.cable.area_m2 * m.cable.unstretched_m[j];
        NEAR_REL(e.cat.tension_B_N, m.cable.tension0_n[j], 1e-12);
    }
    NEAR_REL(anchors_z, (b.mass_kg + cables_kg) * 9.80664, 1e-9);
    /* Newton's equilibrium stays at the nominal pose */
    fss_platform_state se;
    int it;
    char err[256];
    CHECK(fss_cable_equilibrium(&m, &b, NULL, &se, NULL, &it, err, sizeof err) == FSS_OK);
    for (int i = 0; i < 3; i++) NEAR(se.t_m[i], s.t_m[i], 1e-9);
    /* the estimates: ~2 t per cable, metres of sag, Ernst's modulus about half */
    printf("estimates: cables %.0f kg in all (%.0f kg each), w = %.3f N/m\n", cables_kg, cables_kg / 6, w);
    for (int j = 0; j < 6; j++) {
        fss_cable_end e;
        v3 S = v3_add(v3_sub(v3_load(s.t_m), v3_load(m.def.cable.base_points_m[j])), v3_load(m.def.cable.platform_points_m[j]));
        fss_cable_catenary_end(&m, S, m.cable.unstretched_m[j], 1, &e);
        double h = S.z, l = hypot(S.x, S.y), L0 = m.cable.unstretched_m[j];
        double sag = fss_catenary_sag(&e.cat, l, h, L0, w, EA);
        v3 sc = v3_unit(S);
        double kax = v3_dot(sc, m3_mulv(e.Kc, sc)), kea = EA / L0;
        /* Ernst: E_eq = E / (1 + (w l)^2 E A / (12 T^3)) with T the mean tension */
        double T = 0.5 * (e.cat.tension_A_N + e.cat.tension_B_N), ernst = 1 / (1 + pow(w * l, 2) * EA / (12 * pow(T, 3)));
        if (j == 0)
            printf("cable %d: L0 %.3f m, T_B %.0f N, T_A %.0f N, sag %.3f m, chord stiffness %.4g N/m = %.3f EA/L0 "
                   "(Ernst %.3f)\n",
                   j + 1, L0, e.cat.tension_B_N, e.cat.tension_A_N, sag, kax, kax / kea, ernst);
        CHECK(sag > 2 && sag < 10);
        CHECK(kax / kea > 0.35 && kax / kea < 0.75);
        NEAR(kax / kea, ernst, 0.1);
    }
}

/* density -> 0 recovers the straight pretensioned model: tensions, wrench and stiffness */
static void test_model_straight_limit(void)
{
    fss_model ms = physical("straight", -1, -1), m0 = physical("catenary", 0, -1), m1 = physical("catenary", 1e-3, -1);
    fss_rigid_body b = fss_cabin_rigid_body(&ms);
    double R[3][3], t[3] = {0.3, -0.2, 150.1}, v[3] = {0.1, 0.2, -0.1}, w[3] = {0.001, -0.002, 0.003};
    double phi[3] = {0.01, -0.02, 0.005};
    fss_platform_rotation(&ms, phi, R);
    fss_cable_forces a, c0, c1;
    fss_cable_wrench(&ms, t, CM33(R), v, w, &a);
    fss_cable_wrench(&m0, t, CM33(R), v, w, &c0);
    fss_cable_wrench(&m1, t, CM33(R), v, w, &c1);
    for (int j = 0; j < 6; j++) {
        NEAR_REL(m0.cable.unstretched_m[j], ms.cable.unstretched_m[j], 1e-12);
        NEAR_REL(c0.tension_N[j], a.tension_N[j], 1e-9);
        NEAR_REL(c1.tension_N[j], a.tension_N[j], 1e-6);
    }
    for (int i = 0; i < 3; i++) {
        NEAR(c0.force_N[i], a.force_N[i], 1e-9 * 1e6);
        NEAR(c0.moment_Nm[i], a.moment_Nm[i], 1e-9 * 1e7);
    }
    double Ks[6][6], K0[6][6];
    fss_cable_stiffness(&ms, &b, t, CM33(R), Ks);
    fss_cable_stiffness(&m0, &b, t, CM33(R), K0);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) NEAR(K0[i][j], Ks[i][j], 1e-9 * sqrt(fabs(Ks[i][i] * Ks[j][j])));
}

/* The analytic 6x6 stiffness of the catenary cables against central differences of the
 * restoring wrench, at an offset, rotated pose. */
static void test_stiffness_fd(void)
{
    fss_model m = physical("catenary", -1, -1);
    fss_rigid_body b = fss_cabin_rigid_body(&m);
    double t[3] = {2.0, -1.0, 149.0}, phi[3] = {0.02, 0.01, -0.03}, R[3][3], K[6][6];
    fss_platform_rotation(&m, phi, R);
    fss_cable_stiffness(&m, &b, t, CM33(R), K);
    for (int k = 0; k < 6; k++) {
        double Wp[6], Wm[6];
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double h = k < 3 ? 1e-4 : 1e-6, tt[3] = {t[0], t[1], t[2]}, dphi[3] = {0, 0, 0}, Rk[3][3], wg[6], z[3] = {0, 0, 0};
            if (k < 3) tt[k] += sgn * h;
            else dphi[k - 3] = sgn * h;
            m3_store(m3_mul(rot_exp(v3_load(dphi)), m3_load(CM33(R))), Rk);
            fss_cable_forces cf;
            fss_cable_wrench(&m, tt, CM33(Rk), z, z, &cf);
            fss_platform_gravity_wrench(&m, &b, CM33(Rk), wg);
            double *W = sgn > 0 ? Wp : Wm;
            for (int i = 0; i < 3; i++) W[i] = cf.force_N[i] + wg[i], W[3 + i] = cf.moment_Nm[i] + wg[3 + i];
        }
        double h = k < 3 ? 1e-4 : 1e-6;
        for (int i = 0; i < 6; i++)
            NEAR(K[i][k], -(Wp[i] - Wm[i]) / (2 * h), 1e-6 * sqrt(fabs(K[i][i] * K[k][k])));
    }
}

/* No damping: RK4 conserves the energy (cabin + catenary elastic and gravitational). */
static void test_energy(void)
{
    fss_model m = physical("catenary", -1, 0);
    fss_rigid_body b = fss_cabin_rigid_body(&m);
    fss_platform_state s = fss_platform_nominal(&m);
    s.v_mps[0] = 0.05, s.v_mps[2] = -0.03, s.w_radps[1] = 0.004;
    double E0 = fss_platform_energy(&m, &b, &s), Ek = 0.5 * b.mass_kg * (0.05 * 0.05 + 0.03 * 0.03), emax = 0;
    int steps = getenv("FSS_SANITIZED") ? 3000 : 12000;
    for (int n = 0; n < steps; n++) {
        CHECK(fss_platform_rk4_step(&m, &b, NULL, 0.01, &s, NULL) == FSS_OK);
        emax = fmax(emax, fabs(fss_platform_energy(&m, &b, &s) - E0));
    }
    printf("energy: catenary, %d s, drift %.3g of the oscillation energy\n", steps / 100, emax / Ek);
    CHECK_MSG(emax < 1e-4 * Ek, "energy drift %g J of %g J", emax, Ek);
}

static void test_rejects_perturbation(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.cable.model = FSS_CABLE_CATENARY;
    fss_model m;
    char err[512];
    CHECK(fss_model_init(&m, &d, err, sizeof err) == FSS_ERR_INVALID);
    CHECK_MSG(strstr(err, "cable.model=catenary") && strstr(err, "cable.convention"), "%s", err);
}

int main(void)
{
    test_closed_form();
    test_inextensible();
    test_straight_limit();
    test_equilibrium();
    test_model_straight_limit();
    test_stiffness_fd();
    test_energy();
    test_rejects_perturbation();
    return test_report("test_catenary");
}
