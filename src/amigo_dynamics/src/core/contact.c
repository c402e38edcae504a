/* Robot-regolith contact: penalty normal force, Coulomb friction with an elastic-plastic stick spring.
 * See contact.h. */
#include "amigo_dynamics/contact.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"

amigo_contact_params amigo_contact_params_default(void)
{
    amigo_contact_params p;
    /* ASSUMED (the paper gives none). Sphere: K from NOTES.md's worst-case 60 mm deformation at
     * 0.4 m/s on ~1.07 kg (K = m v^2 / d^2 ~ 47 N/m). Cube corner: a stiffer 200 N/m each (800 N/m on a
     * face). C = 8.5 N s/m gives zeta ~ 0.58 for the sphere with the whole robot mass and for each of
     * 4 corners carrying a quarter of it: restitution ~ 0.5 in both cases (amigo_contact_restitution). */
    p.K_cube_npm = 200.0;
    p.C_cube_nspm = 8.5;
    p.K_sphere_npm = 50.0;
    p.C_sphere_nspm = 8.5;
    p.mu = 0.6;
    p.kt_over_k = 1.0;
    p.ct_over_c = 1.0;
    p.tau_release_s = 0.05;
    return p;
}

amigo_status amigo_contact_params_validate(const amigo_contact_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(isfinite(p->K_cube_npm) && p->K_cube_npm > 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->C_cube_nspm) && p->C_cube_nspm >= 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->K_sphere_npm) && p->K_sphere_npm > 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->C_sphere_nspm) && p->C_sphere_nspm >= 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->mu) && p->mu >= 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->kt_over_k) && p->kt_over_k > 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->ct_over_c) && p->ct_over_c >= 0.0)) return AMIGO_ERR_PARAM;
    if (!(isfinite(p->tau_release_s) && p->tau_release_s > 0.0)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_contact_shape_validate(const amigo_contact_shape *g)
{
    if (g == NULL) return AMIGO_ERR_NULL;
    if (g->n_corners > 8) return AMIGO_ERR_PARAM;
    for (size_t k = 0; k < g->n_corners; ++k)
        if (!amigo_v3_isfinite(g->r_corner_B_m[k])) return AMIGO_ERR_PARAM;
    if (!amigo_v3_isfinite(g->r_sphere_B_m) || !(isfinite(g->sphere_radius_m) && g->sphere_radius_m >= 0.0))
        return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

static double restitution_of_zeta(double z)
{
    if (z <= 0.0) return 1.0;
    if (fabs(z - 1.0) < 1e-9) return exp(-1.0);
    if (z < 1.0) {
        double w = sqrt(1.0 - z * z);
        return exp(-z / w * atan2(w, z));
    }
    /* atanh(w / z) = ln(z + w) since (z + w)(z - w) = 1: stable for large zeta */
    double w = sqrt(z * z - 1.0);
    return exp(-z / w * log(z + w));
}

amigo_status amigo_contact_restitution(double K_npm, double C_nspm, double m_kg, double *e)
{
    if (e == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(K_npm) || !isfinite(C_nspm) || !isfinite(m_kg)) return AMIGO_ERR_NONFINITE;
    if (K_npm <= 0.0 || C_nspm < 0.0 || m_kg <= 0.0) return AMIGO_ERR_RANGE;
    *e = restitution_of_zeta(C_nspm / (2.0 * sqrt(K_npm * m_kg)));
    return AMIGO_OK;
}

amigo_status amigo_contact_damping_for_restitution(double K_npm, double m_kg, double e, double *C_nspm)
{
    if (C_nspm == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(K_npm) || !isfinite(m_kg) || !isfinite(e)) return AMIGO_ERR_NONFINITE;
    if (K_npm <= 0.0 || m_kg <= 0.0 || !(e > 0.0 && e <= 1.0)) return AMIGO_ERR_RANGE;
    if (e == 1.0) { *C_nspm = 0.0; return AMIGO_OK; }
    /* e(zeta) decreases monotonically from 1 (zeta = 0) towards 0 (zeta -> inf) */
    double lo = 0.0, hi = 1.0;
    while (restitution_of_zeta(hi) > e) {
        hi *= 2.0;
        if (hi > 1e12) return AMIGO_ERR_RANGE;
    }
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
        double mid = 0.5 * (lo + hi);
        if (restitution_of_zeta(mid) > e) lo = mid;
        else hi = mid;
    }
    *C_nspm = 0.5 * (lo + hi) * 2.0 * sqrt(K_npm * m_kg);
    return AMIGO_OK;
}

/* Friction and normal force of one point; fills the slot of out, adds to F and L_A. */
static void point_force(const amigo_contact_params *p, double K, double C, double delta, const double n[3],
                        const double x_c[3], const double r_B[3], const double v_B[3], const double w_A[3],
                        const double s[3], int slot, amigo_contact_output *o, double F[3], double L_A[3])
{
    double rel[3], wxr[3], v_c[3];
    amigo_v3_sub(rel, x_c, r_B);
    amigo_v3_cross(wxr, w_A, rel);
    amigo_v3_add(v_c, v_B, wxr);
    double vn = amigo_v3_dot(v_c, n);
    double ddelta = -vn;
    double Fn = K * delta + (ddelta > 0.0 ? C * ddelta : 0.0);
    double v_t[3], s_t[3], Ft[3];
    amigo_v3_axpy(v_t, v_c, -vn, n);
    amigo_v3_axpy(s_t, s, -amigo_v3_dot(s, n), n);
    double Kt = p->kt_over_k * K, Ct = p->ct_over_c * C;
    double cap = p->mu * Fn;
    for (int k = 0; k < 3; ++k) Ft[k] = -Kt * s_t[k] - Ct * v_t[k];
    double ftn = amigo_v3_norm(Ft);
    int sliding = 0;
    if (ftn > cap) {
        double sc = ftn > 0.0 ? cap / ftn : 0.0;
        amigo_v3_scale(Ft, sc, Ft);
        sliding = 1;
    }
    /* stick-spring rate: elastic below the cap; at the cap it stops stretching */
    double ds[3];
    amigo_v3_copy(ds, v_t);
    double sn = amigo_v3_norm(s_t);
    if (sn > 0.0 && Kt * sn >= cap) {
        double sh[3];
        amigo_v3_scale(sh, 1.0 / sn, s_t);
        double out_rate = amigo_v3_dot(v_t, sh);
        if (out_rate > 0.0) amigo_v3_axpy(ds, ds, -out_rate, sh);
    }
    double f[3], m[3];
    amigo_v3_scale(f, Fn, n);
    amigo_v3_add(f, f, Ft);
    amigo_v3_add(F, F, f);
    amigo_v3_cross(m, rel, f);
    amigo_v3_add(L_A, L_A, m);
    o->active[slot] = 1;
    o->sliding[slot] = sliding;
    o->Fn_n[slot] = Fn;
    amigo_v3_copy(o->Ft_A_n[slot], Ft);
    amigo_v3_copy(o->ds_A_mps[slot], ds);
}

amigo_status amigo_contact_eval(const amigo_contact_params *p, const amigo_contact_shape *g, const amigo_bvh *terrain,
                                const amigo_contact_pose *pose, const double s_A_m[AMIGO_CONTACT_MAX_POINTS][3],
                                amigo_contact_output *out)
{
    if (p == NULL || g == NULL || terrain == NULL || pose == NULL || s_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(pose->r_BO_A_m) || !amigo_v3_isfinite(pose->v_BO_A_mps) ||
        !amigo_v3_isfinite(pose->omega_BA_B_radps) || !isfinite(pose->q_AB[0]) || !isfinite(pose->q_AB[1]) ||
        !isfinite(pose->q_AB[2]) || !isfinite(pose->q_AB[3]))
        return AMIGO_ERR_NONFINITE;
    for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i)
        if (!amigo_v3_isfinite(s_A_m[i])) return AMIGO_ERR_NONFINITE;
    if (g->n_corners > 8) return AMIGO_ERR_PARAM;

    amigo_contact_output o;
    memset(&o, 0, sizeof o);
    double dcm[9], w_A[3], F[3] = {0.0, 0.0, 0.0}, L_A[3] = {0.0, 0.0, 0.0};
    amigo_q_to_dcm(dcm, pose->q_AB);
    amigo_m33_mul_v3(w_A, dcm, pose->omega_BA_B_radps);
    for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) {
        /* out of contact: the stick spring relaxes */
        amigo_v3_scale(o.ds_A_mps[i], -1.0 / p->tau_release_s, s_A_m[i]);
        o.depth_m[i] = -INFINITY;
    }
    amigo_status st;
    /* broad phase: the signed distance is 1-Lipschitz, so when the CoM is farther from the surface
     * than every contact point is from the CoM, nothing can touch (one query instead of nine in flight) */
    double bound = g->sphere_radius_m > 0.0 ? amigo_v3_norm(g->r_sphere_B_m) + g->sphere_radius_m : 0.0;
    for (size_t k = 0; k < g->n_corners; ++k) bound = fmax(bound, amigo_v3_norm(g->r_corner_B_m[k]));
    double d_com;
    st = amigo_surface_signed_distance(terrain, pose->r_BO_A_m, &d_com);
    if (st != AMIGO_OK) return st;
    if (d_com > bound * (1.0 + 1e-12) + 1e-9) {
        for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) o.depth_m[i] = bound - d_com;
        o.broad_phase = 1;
        amigo_m33t_mul_v3(o.L_B_nm, dcm, L_A);
        *out = o;
        return AMIGO_OK;
    }
    for (size_t k = 0; k < g->n_corners; ++k) {
        double x[3], rc[3];
        amigo_m33_mul_v3(rc, dcm, g->r_corner_B_m[k]);
        amigo_v3_add(x, pose->r_BO_A_m, rc);
        amigo_surface_point sp;
        st = amigo_surface_closest(terrain, x, &sp);
        if (st != AMIGO_OK) return st;
        double delta = -sp.signed_distance_m;
        o.depth_m[k] = delta;
        amigo_v3_copy(o.p_A_m[k], x);
        amigo_v3_copy(o.n_A[k], sp.n_A);
        if (delta > 0.0) {
            point_force(p, p->K_cube_npm, p->C_cube_nspm, delta, sp.n_A, x, pose->r_BO_A_m, pose->v_BO_A_mps, w_A,
                        s_A_m[k], (int)k, &o, F, L_A);
            ++o.n_active;
        }
    }
    if (g->sphere_radius_m > 0.0) {
        const int k = AMIGO_CONTACT_SPHERE;
        double c[3], rc[3];
        amigo_m33_mul_v3(rc, dcm, g->r_sphere_B_m);
        amigo_v3_add(c, pose->r_BO_A_m, rc);
        amigo_surface_point sp;
        st = amigo_surface_closest(terrain, c, &sp);
        if (st != AMIGO_OK) return st;
        double delta = g->sphere_radius_m - sp.signed_distance_m;
        double n[3];
        amigo_v3_sub(n, c, sp.p_PO_A_m);
        double dn = amigo_v3_norm(n);
        if (sp.signed_distance_m > 1e-9 * g->sphere_radius_m && dn > 0.0) amigo_v3_scale(n, 1.0 / dn, n);
        else amigo_v3_copy(n, sp.n_A);
        o.depth_m[k] = delta;
        amigo_v3_copy(o.p_A_m[k], sp.p_PO_A_m);
        amigo_v3_copy(o.n_A[k], n);
        if (delta > 0.0) {
            point_force(p, p->K_sphere_npm, p->C_sphere_nspm, delta, n, sp.p_PO_A_m, pose->r_BO_A_m, pose->v_BO_A_mps,
                        w_A, s_A_m[k], k, &o, F, L_A);
            ++o.n_active;
        }
    }
    amigo_v3_copy(o.F_A_n, F);
    amigo_v3_copy(o.L_A_nm, L_A);
    amigo_m33t_mul_v3(o.L_B_nm, dcm, L_A);
    *out = o;
    return o.n_active > 0 ? AMIGO_INFO_CONTACT : AMIGO_OK;
}

amigo_status amigo_contact_project(const amigo_contact_params *p, const amigo_contact_output *out,
                                   double s_A_m[AMIGO_CONTACT_MAX_POINTS][3])
{
    if (p == NULL || out == NULL || s_A_m == NULL) return AMIGO_ERR_NULL;
    for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) {
        double *s = s_A_m[i];
        if (!out->active[i]) {
            amigo_v3_set(s, 0.0, 0.0, 0.0);
            continue;
        }
        const double *n = out->n_A[i];
        amigo_v3_axpy(s, s, -amigo_v3_dot(s, n), n);
        double K = (i == AMIGO_CONTACT_SPHERE) ? p->K_sphere_npm : p->K_cube_npm;
        double smax = p->mu * out->Fn_n[i] / (p->kt_over_k * K);
        double sn = amigo_v3_norm(s);
        if (sn > smax) amigo_v3_scale(s, smax / sn, s);
    }
    return AMIGO_OK;
}
