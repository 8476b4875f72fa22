/* Lumped-mass cables (include/fss/lumped.h): chains of point masses and axial
 * spring-dampers between the anchors and the platform, their statics, the coupled RK4
 * of platform + nodes and the structural damping of every mode (the energy and the coupled modes:
 * lumped_modes.c). */
#include "fss/lumped.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cable/cable_internal.h"
#include "cable/damping_lanes.h"
#include "cable/lumped_internal.h"
#include "fss/wind.h"
#include "fss/wind_field.h"
#include "fss/cable_analysis.h"
#include "fss/cable_statics.h"
#include "math/lin6.h"
#include "math/rotation.h"


int fss_lumped_nodes(const fss_lumped *L) { return L->nn; }
static int lumped_lengths(fss_lumped *L, char *err, size_t errlen);
size_t fss_lumped_state_size(const fss_lumped *L) { return L->size; }

/* the platform wrench residual (chains + gravity) at the nominal pose with the chains static */
static int nominal_residual(fss_lumped *L, double *yc, double W[6], char *err, size_t errlen)
{
    const fss_model *m = L->m;
    fss_platform_state s = fss_platform_nominal(m);
    int st = fss_lumped_static(L, &s, yc, err, errlen);
    if (st) return st;
    fss_cable_forces cf;
    fss_lumped_forces(L, &s, yc, NULL, &cf);
    fss_rigid_body b = fss_cabin_rigid_body(m);
    double R[3][3], wg[6];
    fss_platform_rotation(m, s.phi_rad, R);
    fss_platform_gravity_wrench(m, &b, CM33(R), wg);
    for (int i = 0; i < 3; i++) W[i] = cf.force_N[i] + wg[i], W[3 + i] = cf.moment_Nm[i] + wg[3 + i];
    return FSS_OK;
}

/* The chains' own unstretched lengths: those for which they carry the cabin at the nominal pose
 * (as the catenary's do), by Newton from the catenary's with a finite-difference Jacobian.
 * They differ from the catenary's by O(1/n^2). */
static int lumped_lengths(fss_lumped *L, char *err, size_t errlen)
{
    const fss_model *m = L->m;
    double *yc = calloc(L->size, sizeof *yc), L0[6], W[6], res = INFINITY;
    if (!yc) return FSS_ERR_NOMEM;
    double scale = m->cabin.mass_kg * 10.0;
    int st = FSS_OK;
    for (int j = 0; j < 6; j++) L0[j] = m->cable.unstretched_m[j];
    for (int it = 0; it < 20 && !st; it++) {
        fss_lumped_set_lengths(L, L0);
        if ((st = nominal_residual(L, yc, W, err, errlen))) break;
        res = fabs(W[0]) + fabs(W[1]) + fabs(W[2]) + 0.1 * (fabs(W[3]) + fabs(W[4]) + fabs(W[5]));
        if (res <= 1e-10 * scale) break;
        mat6 J;
        for (int j = 0; j < 6 && !st; j++) {
            double Lp[6], Wp[6], dl = 1e-6;
            memcpy(Lp, L0, sizeof Lp);
            Lp[j] += dl;
            fss_lumped_set_lengths(L, Lp);
            st = nominal_residual(L, yc, Wp, err, errlen);
            for (int i = 0; i < 6; i++) J.a[i][j] = (Wp[i] - W[i]) / dl;
        }
        double d[6];
        if (!st && mat6_solve(&J, W, d)) st = FSS_ERR_SINGULAR;
        for (int j = 0; j < 6 && !st; j++) L0[j] -= d[j];
    }
    fss_lumped_set_lengths(L, L0);
    free(yc);
    if (!st && !(res <= 1e-8 * scale)) st = FSS_ERR_NOCONV;
    if (st && err) snprintf(err, errlen, "cable.model=lumped: the chains cannot carry the cabin at the nominal pose (%s)",
                            fss_status_string(st));
    return st;
}

enum { LUMPED_DAMPING_MAX = 4096 }; /* generalised coordinates of the system damping (6 + 18 (n - 1) + 6 <= 3600) */
static int drive_init(fss_lumped *L, char *err, size_t errlen);
static int system_damping_init(fss_lumped *L, char *err, size_t errlen);

int fss_lumped_create(const fss_model *m, fss_lumped **out, char *err, size_t errlen)
{
    const fss_cable_def *c = &m->def.cable;
    *out = NULL;
    if (c->lumped_elements < 2) {
        if (err) snprintf(err, errlen, "cable.lumped_elements=%d: must be >= 2", c->lumped_elements);
        return FSS_ERR_INVALID;
    }
    fss_lumped *L = calloc(1, sizeof *L);
    if (!L) return FSS_ERR_NOMEM;
    L->m = m;
    L->n = c->lumped_elements;
    L->nn = L->n - 1;
    for (int j = 0; j < 6; j++) L->drive |= c->drive_length_m[j] > 0;
    L->off_s = (size_t)18 * L->nn;
    L->size = (size_t)36 * L->nn + (L->drive ? 12 : 0);
    double EA = c->area_m2 * c->modulus_pa, mu = c->density_kgpm3 * c->area_m2;
    for (int j = 0; j < 6; j++) {
        L->ell[j] = m->cable.unstretched_m[j] / L->n;
        L->k_el[j] = EA / L->ell[j];
        L->m_nodej[j] = mu * L->ell[j];
    }
    L->m_node = mu * m->cable.unstretched_m[0] / L->n;
    L->c_el = L->n * c->damping_nspm;
    L->g = v3_load(m->def.gravity_mps2);
    L->drag_k = 0.5 * m->def.wind.air_density_kgpm3 * c->drag_coefficient * fss_cable_diameter(c);
    L->wdir = v3_load(m->wind.direction);
    L->ramp = 0, L->gust = 0; /* no wind until set */
    size_t N = 12 + L->size;
    double *buf = malloc(6 * N * sizeof(double));
    if (!buf) {
        free(L);
        return FSS_ERR_NOMEM;
    }
    L->y0 = buf, L->yt = buf + N;
    for (int i = 0; i < 4; i++) L->k[i] = buf + (2 + i) * N;
    *out = L;
    if (c->convention != FSS_CABLE_PRETENSIONED) {
        if (L->drive || c->structural_damping_modes == FSS_DAMPING_SYSTEM) {
            if (err) snprintf(err, errlen, "cable.model=lumped with drive sides or cable.structural_damping_modes=system: "
                                           "needs cable.convention=pretensioned");
            fss_lumped_free(L);
            *out = NULL;
            return FSS_ERR_INVALID;
        }
        return FSS_OK;
    }
    int st = lumped_lengths(L, err, errlen);
    if (!st) st = drive_init(L, err, errlen);
    if (!st && c->structural_damping_modes == FSS_DAMPING_SYSTEM && c->structural_damping_ratio > 0)
        st = system_damping_init(L, err, errlen);
    if (st) {
        fss_lumped_free(L);
        *out = NULL;
    }
    return st;
}

void fss_lumped_set_lengths(fss_lumped *L, const double L0_m[6])
{
    const fss_cable_def *c = &L->m->def.cable;
    for (int j = 0; j < 6; j++) {
        L->ell[j] = L0_m[j] / L->n;
        L->k_el[j] = c->area_m2 * c->modulus_pa / L->ell[j];
        L->m_nodej[j] = c->density_kgpm3 * c->area_m2 * L->ell[j];
        if (L->drive) L->mP[j] = c->density_kgpm3 * c->area_m2 * (0.5 * L->ell[j] + L->Ldu[j] / 3.0);
    }
}

void fss_lumped_lengths(const fss_lumped *L, double L0_m[6])
{
    for (int j = 0; j < 6; j++) L0_m[j] = L->ell[j] * L->n;
}

void fss_lumped_free(fss_lumped *L)
{
    if (!L) return;
    free(L->y0);
    free(L->Cs);
    free(L->minv);
    free(L);
}


void fss_lumped_set_wind(fss_lumped *L, double t_s, double gust_mps)
{
    const fss_model *m = L->m;
    L->ramp = m->wind.v_mean_mps > 0 ? fss_wind_mean_at(m, t_s) / m->wind.v_mean_mps : 0.0;
    L->gust = gust_mps;
}

void fss_lumped_set_wind_velocities(fss_lumped *L, const double *V_mps) { L->Vf = V_mps; }

int fss_lumped_drive(const fss_lumped *L) { return L->drive; }

void fss_lumped_drive_stiffness(const fss_lumped *L, double kd_npm[6])
{
    for (int j = 0; j < 6; j++) kd_npm[j] = L->drive ? L->kd[j] : 0.0;
}

/* the wind is on (the statics include the drag at rest) */
static int wind_on(const fss_lumped *L) { return L->drag_k > 0 && (L->Vf || L->ramp != 0 || L->gust != 0); }

/* cross-flow drag (Morison / independence principle) on a cable stretch of unstretched length len
 * with tangent u at point x moving with velocity v: q = 1/2 rho C_d d |v_n| v_n len, v_n the
 * part of the relative wind (mean at the height of x + gust, minus v) normal to the cable */
v3 lumped_drag(const fss_lumped *L, int j, int i, v3 x, v3 v, v3 u, double len)
{
    if (!(L->drag_k > 0)) return v3_zero();
    if (L->Vf) { /* the field's wind at node (j, i): fss_wind_cable_drag per unit length */
        double q[3], vv[3], uu[3];
        v3_store(v, vv), v3_store(u, uu);
        fss_wind_cable_drag(L->m, L->Vf + 3 * ((size_t)j * L->n + i - 1), vv, uu, q, NULL);
        return v3_scale(v3_load(q), len);
    }
    double z = v3_dot(x, fss_cable_up(L->m));
    double sp = (z > 0 ? fss_wind_mean_speed(&L->m->def.wind, z) : 0.0) * L->ramp + L->gust;
    v3 vr = v3_sub(v3_scale(L->wdir, sp), v);
    v3 vn = v3_axpy(-v3_dot(vr, u), u, vr);
    return v3_scale(vn, L->drag_k * v3_norm(vn) * len);
}

/* the attachment D_j and its velocity at platform state p */
void lumped_attach(const fss_lumped *L, const fss_platform_state *p, const double R[3][3], int j, v3 *D, v3 *Dv, v3 *r)
{
    *r = m3_mulv(m3_load(R), v3_load(L->m->def.cable.platform_points_m[j]));
    *D = v3_add(v3_load(p->t_m), *r);
    *Dv = v3_add(v3_load(p->v_mps), v3_cross(v3_load(p->w_radps), *r));
}

/* element from a to b: the tension (>= 0) and its unit vector a -> b; ds, dsdot: cable paid into it over
 * the pulley (the first element with a drive side: its unstretched length ell + s), else 0 */
double lumped_element(const fss_lumped *L, int j, v3 xa, v3 xb, v3 va, v3 vb, double ds, double dsdot, v3 *u, int *slack)
{
    v3 d = v3_sub(xb, xa);
    double len = v3_norm(d);
    *u = v3_scale(d, 1.0 / len);
    double T = L->k_el[j] * (len - L->ell[j] - ds) + L->c_el * (v3_dot(*u, v3_sub(vb, va)) - dsdot);
    if (T < 0) {
        (*slack)++;
        return 0;
    }
    return T;
}

void fss_lumped_forces(const fss_lumped *L, const fss_platform_state *p, const double *yc, double *dyc,
                       fss_cable_forces *out)
{
    const fss_cable_def *c = &L->m->def.cable;
    const int nn = L->nn;
    const size_t half = L->size / 2;
    double R[3][3];
    fss_platform_rotation(L->m, p->phi_rad, R);
    v3 F = v3_zero(), N = v3_zero();
    out->slack_count = 0;
    for (int j = 0; j < 6; j++) {
        v3 D, Dv, r, A = v3_load(c->base_points_m[j]);
        lumped_attach(L, p, CM33(R), j, &D, &Dv, &r);
        double mj = L->m_nodej[j];
        v3 xa = A, va = v3_zero(), prev = v3_zero(), ulow = v3_zero(); /* prev, ulow: the element below */
        for (int i = 1; i <= L->n; i++) {
            v3 xb = i < L->n ? node_x(L, yc, j, i) : D, vb = i < L->n ? node_v(L, yc, j, i) : Dv, u;
            double ds = 0.0, dsd = 0.0; /* the pulley node (drive side) */
            if (i == 1 && L->drive) ds = yc[L->off_s + j], dsd = yc[half + L->off_s + j];
            double T = lumped_element(L, j, xa, xb, va, vb, ds, dsd, &u, &out->slack_count);
            if (i == 1 && L->drive && dyc) { /* mP s'' = T_1 - T_drive (the pulley carries the node's weight) */
                double Td = L->Td0[j] + L->kd[j] * ds + L->cd[j] * dsd;
                if (Td < 0) Td = 0, out->slack_count++;
                dyc[L->off_s + j] = dsd;
                dyc[half + L->off_s + j] = (T - Td) / L->mP[j];
            }
            v3 fb = v3_scale(u, -T); /* on the upper-s node b; +T u on a */
            if (dyc && i > 1) {      /* node a = i - 1 is complete: lower element prev, upper +T u, weight, drag */
                v3 fa = v3_add(v3_add(prev, v3_scale(u, T)), v3_scale(L->g, mj));
                fa = v3_add(fa, lumped_drag(L, j, i - 1, xa, va, v3_unit(v3_add(u, ulow)), L->ell[j]));
                size_t o = 3 * ((size_t)j * nn + i - 2);
                v3_store(v3_load(yc + half + o), dyc + o);
                v3_store(v3_scale(fa, 1.0 / mj), dyc + half + o);
            }
            prev = fb;
            ulow = u;
            xa = xb, va = vb;
        }
        /* prev: the last element's force on D_j; plus the half element's weight and drag */
        v3 f = v3_add(v3_add(prev, v3_scale(L->g, 0.5 * mj)), lumped_drag(L, j, L->n, D, Dv, ulow, 0.5 * L->ell[j]));
        F = v3_add(F, f);
        N = v3_add(N, v3_cross(r, f));
        v3 S = v3_sub(D, A);
        out->length_m[j] = v3_norm(S);
        v3 s = v3_scale(S, 1.0 / out->length_m[j]);
        v3_store(s, out->unit[j]);
        out->rate_mps[j] = v3_dot(s, Dv);
        out->tension_N[j] = v3_norm(f);
    }
    v3_store(F, out->force_N);
    v3_store(N, out->moment_Nm);
}

int fss_lumped_static(fss_lumped *L, const fss_platform_state *p, double *yc, char *err, size_t errlen)
{
    const fss_model *m = L->m;
    const fss_cable_def *c = &m->def.cable;
    /* unknowns per chain: its nodes' positions, and with a free drive side the pulley coordinate s */
    const int nn = L->nn, nx = 3 * nn, nu = nx + (L->drive_free ? 1 : 0), wind = wind_on(L);
    double R[3][3], EA = c->area_m2 * c->modulus_pa, w = fss_cable_weight_npm(m);
    fss_platform_rotation(m, p->phi_rad, R);
    memset(yc, 0, L->size * sizeof *yc);
    gsl_matrix *J = gsl_matrix_alloc(nu, nu);
    gsl_vector *r = gsl_vector_alloc(nu), *dx = gsl_vector_alloc(nu);
    gsl_permutation *perm = gsl_permutation_alloc(nu);
    int st = (J && r && dx && perm) ? FSS_OK : FSS_ERR_NOMEM;
    v3 up = fss_cable_up(m);
    for (int j = 0; j < 6 && !st; j++) {
        v3 D, Dv, rr, A = v3_load(c->base_points_m[j]);
        lumped_attach(L, p, CM33(R), j, &D, &Dv, &rr);
        double *x = yc + 3 * (size_t)j * nn, sj = 0.0;
        /* start: the catenary's points at s = i ell (the straight chord if it has none), of the model's length
         * while the chain's is within 0.1 % of it (the chains' own lengths differ by O(1/n^2), 7e-6 at 8
         * elements), else of the chain's own (the winches' on a track: far from the nominal pose the nominal
         * length can be tens of metres off, and Newton from that shape does not converge) */
        fss_cable_end e;
        v3 S = v3_sub(D, A);
        const double Lm = m->cable.unstretched_m[j], Lc = L->ell[j] * L->n;
        const double L0 = fabs(Lc - Lm) <= 1e-3 * Lm ? Lm : Lc;
        fss_cable_catenary_end(m, S, L0, 0, &e);
        double h = v3_dot(S, up);
        v3 eh = v3_unit(v3_axpy(-h, up, S));
        for (int i = 1; i <= nn; i++) {
            v3 q;
            if (e.slack || w == 0) {
                q = v3_axpy((double)i / L->n, S, A);
            } else {
                double xs, zs;
                fss_catenary_point(&e.cat, L0, w, EA, i * L->ell[j], &xs, &zs);
                q = v3_add(A, v3_add(v3_scale(eh, xs), v3_scale(up, zs)));
            }
            v3_store(q, x + 3 * (i - 1));
        }
        /* forces to balance: the node weight and the tension (rounding level ~1e-16 T per node) */
        double scale = L->m_nodej[j] * v3_norm(L->g) + 1e-3 * (e.slack ? 0.0 : e.F) + 1.0, res = INFINITY;
        for (int it = 0; it < 50; it++) {
            gsl_matrix_set_zero(J);
            for (int i = 0; i < nn; i++)
                for (int k = 0; k < 3; k++) gsl_vector_set(r, 3 * i + k, L->m_nodej[j] * v3_get(L->g, k));
            if (wind) /* the wind's drag on the nodes at rest (its small dependence on the shape: not in J) */
                for (int i = 1; i <= nn; i++) {
                    v3 xi = v3_load(x + 3 * (i - 1)), xl = i > 1 ? v3_load(x + 3 * (i - 2)) : A,
                       xu = i < nn ? v3_load(x + 3 * i) : D;
                    v3 t = v3_unit(v3_add(v3_unit(v3_sub(xi, xl)), v3_unit(v3_sub(xu, xi))));
                    v3 f = lumped_drag(L, j, i, xi, v3_zero(), t, L->ell[j]);
                    for (int k = 0; k < 3; k++) *gsl_vector_ptr(r, 3 * (i - 1) + k) += v3_get(f, k);
                }
            v3 xa = A;
            for (int i = 1; i <= L->n; i++) {
                v3 xb = i < L->n ? v3_load(x + 3 * (i - 1)) : D, d = v3_sub(xb, xa), u;
                double len = v3_norm(d);
                u = v3_scale(d, 1.0 / len);
                double ds = i == 1 && L->drive ? sj : 0.0; /* the first element's unstretched length ell + s */
                double T = L->k_el[j] * (len - L->ell[j] - ds);
                m3 Ke;
                int taut = T > 0;
                if (taut) {
                    m3 uu = m3_outer(u, u);
                    Ke = m3_add(m3_scale(uu, L->k_el[j]), m3_scale(m3_sub(m3_identity(), uu), T / len));
                } else { /* slack element: a small stiffness keeps Newton regular */
                    T = 0;
                    Ke = m3_scale(m3_identity(), 1e-6 * L->k_el[j]);
                }
                int ia = i - 2, ib = i - 1; /* unknown indices of nodes a (i-1) and b (i); -1 / nn = fixed */
                for (int k = 0; k < 3; k++) {
                    if (ia >= 0) *gsl_vector_ptr(r, 3 * ia + k) += T * v3_get(u, k);
                    if (ib < nn) *gsl_vector_ptr(r, 3 * ib + k) -= T * v3_get(u, k);
                }
                /* J = -dr/dx: the stiffness */
                for (int a = 0; a < 3; a++)
                    for (int bq = 0; bq < 3; bq++) {
                        double kv = Ke.m[a][bq];
                        if (ia >= 0) *gsl_matrix_ptr(J, 3 * ia + a, 3 * ia + bq) += kv;
                        if (ib < nn) *gsl_matrix_ptr(J, 3 * ib + a, 3 * ib + bq) += kv;
                        if (ia >= 0 && ib < nn) {
                            *gsl_matrix_ptr(J, 3 * ia + a, 3 * ib + bq) -= kv;
                            *gsl_matrix_ptr(J, 3 * ib + a, 3 * ia + bq) -= kv;
                        }
                    }
                if (i == 1 && L->drive_free) {
                    /* the pulley: T_1 = Td0 + kd s; dT_1/ds = -k_el, dT_1/dx_1 = k_el u */
                    gsl_vector_set(r, nx, T - L->Td0[j] - L->kd[j] * sj);
                    *gsl_matrix_ptr(J, nx, nx) += L->kd[j] + (taut ? L->k_el[j] : 0.0);
                    for (int k = 0; k < 3 && taut; k++) {
                        *gsl_matrix_ptr(J, nx, k) -= L->k_el[j] * v3_get(u, k);
                        *gsl_matrix_ptr(J, k, nx) -= L->k_el[j] * v3_get(u, k);
                    }
                }
                xa = xb;
            }
            res = 0;
            for (int k = 0; k < nu; k++) res = fmax(res, fabs(gsl_vector_get(r, k)));
            if (res <= 1e-10 * scale) break;
            int sg;
            if (gsl_linalg_LU_decomp(J, perm, &sg) || gsl_linalg_LU_solve(J, perm, r, dx)) {
                st = FSS_ERR_SINGULAR;
                break;
            }
            /* K dx = r: the displacement that cancels the residual force */
            for (int k = 0; k < nx; k++) x[k] += gsl_vector_get(dx, k);
            if (L->drive_free) sj += gsl_vector_get(dx, nx);
        }
        if (L->drive) yc[L->off_s + j] = sj;
        if (!st && !(res <= 1e-8 * scale)) st = FSS_ERR_NOCONV;
        if (st && err) snprintf(err, errlen, "lumped cable %d: static equilibrium of the chain failed (residual %g N)", j + 1, res);
    }
    gsl_matrix_free(J);
    gsl_vector_free(r);
    gsl_vector_free(dx);
    gsl_permutation_free(perm);
    return st;
}

int fss_lumped_equilibrium(fss_lumped *L, const fss_rigid_body *b, const double ext[6], fss_platform_state *s,
                           double *yc, char *err, size_t errlen)
{
    const fss_model *m = L->m;
    *s = fss_platform_nominal(m);
    double scale = b->mass_kg * 10.0;
    if (ext) scale += fabs(ext[0]) + fabs(ext[1]) + fabs(ext[2]) + 0.1 * (fabs(ext[3]) + fabs(ext[4]) + fabs(ext[5]));
    int st = fss_cable_equilibrium(m, b, ext, s, NULL, NULL, err, errlen); /* the catenary's: a close start */
    if (st) return st;
    for (int it = 0; it < 40; it++) {
        if ((st = fss_lumped_static(L, s, yc, err, errlen))) return st;
        fss_cable_forces cf;
        double R[3][3], wg[6], W[6], K[6][6], dq[6];
        fss_lumped_forces(L, s, yc, NULL, &cf);
        fss_platform_rotation(m, s->phi_rad, R);
        fss_platform_gravity_wrench(m, b, CM33(R), wg);
        double res = 0;
        for (int i = 0; i < 3; i++) {
            W[i] = cf.force_N[i] + wg[i] + (ext ? ext[i] : 0);
            W[3 + i] = cf.moment_Nm[i] + wg[3 + i] + (ext ? ext[3 + i] : 0);
            res += fabs(W[i]) + 0.1 * fabs(W[3 + i]);
        }
        if (res <= 1e-9 * scale) return FSS_OK;
        fss_cable_stiffness(m, b, s->t_m, CM33(R), K); /* catenary K: within 1 % of the chains' */
        mat6 A;
        memcpy(A.a, K, sizeof A.a);
        if (mat6_solve(&A, W, dq)) return FSS_ERR_SINGULAR;
        for (int i = 0; i < 3; i++) s->t_m[i] += dq[i];
        m3 Rn = m3_mul(rot_exp(v3_make(dq[3], dq[4], dq[5])), m3_load(CM33(R)));
        m3 Rnom = rot_exp(v3_load(m->def.cable.nominal_rotation_rad));
        v3_store(rot_log(m3_mul(Rn, m3_transpose(Rnom))), s->phi_rad);
    }
    if (err) snprintf(err, errlen, "lumped cables: the platform equilibrium did not converge");
    return FSS_ERR_NOCONV;
}

/* derivative of the packed state {platform 12; cables}; returns the status */
static int deriv(fss_lumped *L, const fss_rigid_body *b, const double ext[6], const double *y, double *dy, int *slack)
{
    const fss_model *m = L->m;
    fss_platform_state p, dp;
    fss_platform_state_unpack(y, &p);
    fss_cable_forces cf;
    fss_lumped_forces(L, &p, y + 12, dy + 12, &cf);
    if (cf.slack_count > *slack) *slack = cf.slack_count;
    double R[3][3], wg[6], wr[6], acc[6];
    fss_platform_rotation(m, p.phi_rad, R);
    fss_platform_gravity_wrench(m, b, CM33(R), wg);
    for (int i = 0; i < 3; i++) {
        wr[i] = cf.force_N[i] + wg[i] + (ext ? ext[i] : 0.0);
        wr[3 + i] = cf.moment_Nm[i] + wg[3 + i] + (ext ? ext[3 + i] : 0.0);
    }
    int st = fss_platform_accel(m, b, CM33(R), p.w_radps, wr, acc);
    if (st) return st;
    v3 phidot = m3_mulv(rot_left_jacobian_inv(v3_load(p.phi_rad)), v3_load(p.w_radps));
    memcpy(dp.t_m, p.v_mps, sizeof dp.t_m);
    v3_store(phidot, dp.phi_rad);
    memcpy(dp.v_mps, acc, 3 * sizeof(double));
    memcpy(dp.w_radps, acc + 3, 3 * sizeof(double));
    fss_platform_state_pack(&dp, dy);
    return FSS_OK;
}

int fss_lumped_substeps(const fss_lumped *L, double h)
{
    double kmax = 0, mmin = INFINITY;
    for (int j = 0; j < 6; j++) kmax = fmax(kmax, L->k_el[j]), mmin = fmin(mmin, L->m_nodej[j]);
    double wmax = 2.0 * sqrt(kmax / mmin); /* the chain's highest axial mode */
    for (int j = 0; j < 6 && L->drive; j++) /* the pulley node (Gershgorin: its row of M^-1 K) */
        wmax = fmax(wmax, sqrt((2.0 * L->k_el[j] + L->kd[j]) / L->mP[j]));
    int n = (int)ceil(h * wmax / 0.5);
    return n < 1 ? 1 : n;
}

int fss_lumped_rk4_step(fss_lumped *L, const fss_rigid_body *b, const double ext[6], double h, fss_platform_state *s,
                        double *yc, int *slack)
{
    const size_t N = 12 + L->size;
    int ns = fss_lumped_substeps(L, h), sl = 0, st = FSS_OK;
    double hs = h / ns;
    double *y = L->y0, *yt = L->yt, **k = L->k;
    fss_platform_state_pack(s, y);
    memcpy(y + 12, yc, L->size * sizeof *yc);
    for (int q = 0; q < ns && !st; q++) {
        if ((st = deriv(L, b, ext, y, k[0], &sl))) break;
        for (size_t i = 0; i < N; i++) yt[i] = y[i] + 0.5 * hs * k[0][i];
        if ((st = deriv(L, b, ext, yt, k[1], &sl))) break;
        for (size_t i = 0; i < N; i++) yt[i] = y[i] + 0.5 * hs * k[1][i];
        if ((st = deriv(L, b, ext, yt, k[2], &sl))) break;
        for (size_t i = 0; i < N; i++) yt[i] = y[i] + hs * k[2][i];
        if ((st = deriv(L, b, ext, yt, k[3], &sl))) break;
        for (size_t i = 0; i < N; i++) y[i] += hs / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
    fss_platform_state_unpack(y, s);
    memcpy(yc, y + 12, L->size * sizeof *yc);
    if (slack) *slack = sl;
    return st;
}

/* The drive sides' constants (drive_init, after the chains' lengths): the pulley's static tension Td0 in the
 * nominal static state (s = 0 there), the drive side's unstretched length at its mean tension (it hangs
 * vertically: Td0 - w Ld / 2), its stiffness and damper, the pulley node's mass. */
static int drive_init(fss_lumped *L, char *err, size_t errlen)
{
    if (!L->drive) return FSS_OK;
    const fss_model *m = L->m;
    const fss_cable_def *c = &m->def.cable;
    double EA = c->area_m2 * c->modulus_pa, w = fss_cable_weight_npm(m), mu = c->density_kgpm3 * c->area_m2;
    double *yc = calloc(L->size, sizeof *yc);
    if (!yc) return FSS_ERR_NOMEM;
    fss_platform_state p = fss_platform_nominal(m);
    L->drive_free = 0;
    int st = fss_lumped_static(L, &p, yc, err, errlen);
    for (int j = 0; j < 6 && !st; j++) {
        v3 x1 = node_x(L, yc, j, 1), A = v3_load(c->base_points_m[j]);
        double T1 = L->k_el[j] * (v3_norm(v3_sub(x1, A)) - L->ell[j]), Ld = c->drive_length_m[j];
        L->Td0[j] = T1;
        if (!(Ld > 0)) { /* no drive side on this cable: the pulley node held by a stiff spring (EA / 1 mm) */
            L->Ldu[j] = 0;
            L->kd[j] = EA / 1e-3;
            L->cd[j] = 0;
            L->mP[j] = mu * 0.5 * L->ell[j];
            continue;
        }
        L->Ldu[j] = Ld / (1.0 + fmax(0.0, T1 - 0.5 * w * Ld) / EA);
        L->kd[j] = EA / L->Ldu[j];
        L->cd[j] = L->kd[j] * L->c_el / L->k_el[j];
        L->mP[j] = mu * (0.5 * L->ell[j] + L->Ldu[j] / 3.0);
    }
    free(yc);
    L->drive_free = 1;
    return st;
}

/* The structural damping of every mode (cable.structural_damping_modes = system): C_s = M Phi diag(2 zeta w_k)
 * Phi^T M of the undamped modes of the whole system (platform, nodes, pulley nodes) about its joint
 * equilibrium in still air, Phi of unit modal mass: every mode gets zeta = cable.structural_damping_ratio and
 * stays uncoupled from the others; symmetric positive semi-definite by construction. */
static int system_damping_init(fss_lumped *L, char *err, size_t errlen)
{
    const fss_model *m = L->m;
    const size_t half = L->size / 2, N = 6 + half;
    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state s;
    double *yc = calloc(L->size, sizeof *yc);
    gsl_matrix *K = gsl_matrix_calloc(N, N), *M = gsl_matrix_calloc(N, N), *V = gsl_matrix_alloc(N, N);
    gsl_matrix *MP = gsl_matrix_alloc(N, N);
    gsl_vector *ev = gsl_vector_alloc(N);
    L->ncs = (int)N;
    L->ncs_pad = (int)((N + 3) / 4 * 4);
    L->Cs = aligned_alloc(32, (size_t)L->ncs_pad * (size_t)L->ncs_pad * sizeof(double));
    L->minv = malloc(half * sizeof *L->minv);
    int st = yc && K && M && V && MP && ev && L->Cs && L->minv ? FSS_OK : FSS_ERR_NOMEM;
    if (!st) st = fss_lumped_equilibrium(L, &b, NULL, &s, yc, err, errlen);
    if (!st) st = lumped_system_matrices(L, &b, &s, yc, K, M, NULL);
    if (!st) st = lumped_undamped_modes(K, M, ev, V);
    for (size_t k = 0; k < N && !st; k++)
        if (!(gsl_vector_get(ev, k) > 0)) {
            if (err) snprintf(err, errlen, "cable.structural_damping_modes=system: a mode of the lumped system has no stiffness");
            st = FSS_ERR_INVALID;
        }
    if (!st) {
        double zeta = m->def.cable.structural_damping_ratio;
        /* MP = M Phi diag(sqrt(2 zeta w_k)): C_s = MP MP^T */
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, M, V, 0.0, MP);
        for (size_t k = 0; k < N; k++) {
            gsl_vector_view col = gsl_matrix_column(MP, k);
            gsl_vector_scale(&col.vector, sqrt(2.0 * zeta * sqrt(gsl_vector_get(ev, k))));
        }
        memset(L->Cs, 0, (size_t)L->ncs_pad * (size_t)L->ncs_pad * sizeof(double));
        gsl_matrix_view Cv = gsl_matrix_view_array_with_tda(L->Cs, N, N, (size_t)L->ncs_pad);
        gsl_blas_dsyrk(CblasLower, CblasNoTrans, 1.0, MP, 0.0, &Cv.matrix);
        for (size_t r = 0; r < N; r++) /* both triangles: exactly symmetric */
            for (size_t c = r + 1; c < N; c++) L->Cs[r * (size_t)L->ncs_pad + c] = L->Cs[c * (size_t)L->ncs_pad + r];
        for (size_t i = 0; i < half; i++) L->minv[i] = 1.0 / gsl_matrix_get(M, 6 + i, 6 + i);
    }
    free(yc);
    gsl_matrix_free(K);
    gsl_matrix_free(M);
    gsl_matrix_free(V);
    gsl_matrix_free(MP);
    gsl_vector_free(ev);
    if (st) {
        free(L->Cs), free(L->minv);
        L->Cs = NULL, L->minv = NULL;
    }
    return st;
}

int fss_lumped_has_system_damping(const fss_lumped *L) { return L->Cs != NULL; }

void fss_lumped_damping(const fss_lumped *L, const fss_platform_state *p, const double *yc, double *dyc, double W[6],
                        double *loss_W)
{
    const size_t half = L->size / 2;
    double f[LUMPED_DAMPING_MAX];
    lumped_damping_matvec(L->Cs, L->ncs, L->ncs_pad, p->v_mps, p->w_radps, yc + half, f);
    double loss = 0;
    for (int i = 0; i < 3; i++) {
        W[i] = -f[i], W[3 + i] = -f[3 + i];
        loss += f[i] * p->v_mps[i] + f[3 + i] * p->w_radps[i];
    }
    for (size_t i = 0; i < half; i++) {
        loss += f[6 + i] * yc[half + i];
        if (dyc) dyc[half + i] -= f[6 + i] * L->minv[i];
    }
    *loss_W = loss;
}

static double below_chord(v3 x, v3 A, v3 chord, v3 up)
{
    v3 q = v3_sub(x, A), perp = v3_axpy(-v3_dot(q, chord), chord, q);
    return v3_dot(perp, up) < 0 ? v3_norm(perp) : -v3_norm(perp);
}

int fss_lumped_statics_compute(const fss_model *m, fss_cable_statics *out, double (*nodes_m)[3], char *err,
                               size_t errlen)
{
    const fss_cable_def *c = &m->def.cable;
    memset(out, 0, sizeof *out);
    if (c->convention != FSS_CABLE_PRETENSIONED) {
        if (err) snprintf(err, errlen, "lumped chains' statics: cable.convention=perturbation carries no weight (pretensioned needed)");
        return FSS_ERR_INVALID;
    }
    fss_lumped *L;
    int st = fss_lumped_create(m, &L, err, errlen);
    if (st) return st;
    double *yc = calloc(L->size, sizeof *yc);
    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state s;
    if (!yc) st = FSS_ERR_NOMEM;
    if (!st) st = fss_lumped_equilibrium(L, &b, NULL, &s, yc, err, errlen);
    if (!st) {
        const int n = L->n;
        double R[3][3], w = fss_cable_weight_npm(m);
        v3 up = fss_cable_up(m);
        fss_platform_rotation(m, s.phi_rad, R);
        fss_cable_forces cf;
        fss_lumped_forces(L, &s, yc, NULL, &cf);
        out->weight_npm = w;
        out->axial_stiffness_N = c->area_m2 * c->modulus_pa;
        out->pose = s;
        for (int j = 0; j < 6; j++) {
            fss_cable_static *o = &out->cable[j];
            v3 D, Dv, r, A = v3_load(c->base_points_m[j]);
            lumped_attach(L, &s, CM33(R), j, &D, &Dv, &r);
            v3_store(A, o->anchor_m);
            v3_store(D, o->attach_m);
            o->unstretched_length_m = L->ell[j] * n;
            v3 S = v3_sub(D, A);
            o->chord_length_m = v3_norm(S);
            v3 chord = v3_scale(S, 1.0 / o->chord_length_m);
            /* the first element: H and the anchor end */
            v3 x1 = node_x(L, yc, j, 1), d1 = v3_sub(x1, A), u1 = v3_unit(d1);
            double s1 = L->drive ? yc[L->off_s + j] : 0.0; /* (cable paid over the pulley: the first element's) */
            double T1 = fmax(0.0, L->k_el[j] * (v3_norm(d1) - L->ell[j] - s1));
            double V1 = T1 * v3_dot(u1, up);
            o->horizontal_tension_N = T1 * v3_norm(v3_axpy(-v3_dot(u1, up), up, u1));
            o->vertical_tension_anchor_N = V1 - 0.5 * w * L->ell[j];
            o->tension_anchor_N = hypot(o->horizontal_tension_N, o->vertical_tension_anchor_N);
            o->tension_attach_N = cf.tension_N[j];
            o->slack = T1 <= 0;
            /* sag: the nodes' distances below the chord (perpendicular to it); the largest, refined by
             * the parabola through it and its neighbours (the curve the chain samples: second order
             * in ell, as the nodes themselves; the node alone is off by up to (ell/2)^2 / (2 radius)) */
            int kmax = 0;
            double dmax = 0;
            for (int i = 0; i <= n; i++) {
                v3 x = i == 0 ? A : i == n ? D : node_x(L, yc, j, i);
                if (nodes_m) v3_store(x, nodes_m[j * (n + 1) + i]);
                double di = below_chord(x, A, chord, up);
                if (di > dmax) dmax = di, kmax = i;
            }
            o->sag_m = dmax;
            if (kmax > 0 && kmax < n) {
                double a = below_chord(kmax == 1 ? A : node_x(L, yc, j, kmax - 1), A, chord, up);
                double cq = below_chord(kmax == n - 1 ? D : node_x(L, yc, j, kmax + 1), A, chord, up), den = a - 2 * dmax + cq;
                if (den < 0) o->sag_m = dmax - 0.125 * (cq - a) * (cq - a) / den;
            }
        }
        out->slack_elements = cf.slack_count;
    }
    free(yc);
    fss_lumped_free(L);
    return st;
}
