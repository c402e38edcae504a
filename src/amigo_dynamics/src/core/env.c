/* Environment models (paper eqs 16-31): point-mass and degree-2 fields, the paper's C20/C22
 * disturbance, SRP, gravity-gradient torque, Sun direction. Derivations in env.h. */
#include "amigo_dynamics/env.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

/* ======================= point mass ======================= */

amigo_env_pointmass amigo_env_pointmass_default(void)
{
    amigo_env_pointmass p;
    memset(&p, 0, sizeof p);
    p.gm_m3s2 = 1.0;
    return p;
}

amigo_status amigo_env_pointmass_validate(const amigo_env_pointmass *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(p->gm_m3s2) || !(p->gm_m3s2 > 0.0) || !amigo_v3_isfinite(p->r_CO_A_m)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

/* central term GM/r, its gradient and tensor, added into out */
static void central_add(double gm, const double x[3], double r, amigo_field_sample *o)
{
    double r2 = r * r, r3 = r2 * r, r5 = r3 * r2;
    o->U_m2ps2 += gm / r;
    for (int i = 0; i < 3; ++i) o->g_A_mps2[i] -= gm * x[i] / r3;
    int k = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j, ++k) o->H_A_ps2[k] += gm * (3.0 * x[i] * x[j] / r5 - (i == j ? 1.0 / r3 : 0.0));
}

amigo_status amigo_env_pointmass_eval(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out)
{
    const amigo_env_pointmass *p = (const amigo_env_pointmass *)ctx;
    if (p == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (amigo_env_pointmass_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    double x[3];
    amigo_v3_sub(x, r_PO_A_m, p->r_CO_A_m);
    double r = amigo_v3_norm(x);
    if (!(r > 0.0)) return AMIGO_ERR_RANGE;
    amigo_field_sample s;
    memset(&s, 0, sizeof s);
    central_add(p->gm_m3s2, x, r, &s);
    s.laplacian_ps2 = 0.0;
    *out = s;
    return AMIGO_OK;
}

amigo_field amigo_env_pointmass_field(const amigo_env_pointmass *p)
{
    amigo_field f;
    f.eval = amigo_env_pointmass_eval;
    f.ctx = p;
    return f;
}

/* ======================= degree 2 ======================= */

amigo_env_deg2 amigo_env_deg2_default(void)
{
    amigo_env_deg2 p;
    memset(&p, 0, sizeof p);
    p.gm_m3s2 = 1.0;
    p.r_ref_m = 1.0;
    p.include_central = 1;
    return p;
}

amigo_status amigo_env_deg2_validate(const amigo_env_deg2 *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(p->gm_m3s2) || !(p->gm_m3s2 > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->r_ref_m) || !(p->r_ref_m > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->C20) || !isfinite(p->C21) || !isfinite(p->S21) || !isfinite(p->C22) || !isfinite(p->S22))
        return AMIGO_ERR_PARAM;
    if (!amigo_v3_isfinite(p->r_CO_A_m)) return AMIGO_ERR_PARAM;
    if (p->include_central != 0 && p->include_central != 1) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

/* U2 = k Q / r^5, Q = x^T M x (M symmetric, traceless):
 *   grad = k (2 M x r^-5 - 5 Q x r^-7)
 *   H_ij = k (2 M_ij r^-5 - 10 [(Mx)_i x_j + x_i (Mx)_j] r^-7 - 5 Q d_ij r^-7 + 35 Q x_i x_j r^-9) */
static void quadform_add(double k, const double M[9], const double x[3], double r, amigo_field_sample *o)
{
    double Mx[3];
    amigo_m33_mul_v3(Mx, M, x);
    double Q = amigo_v3_dot(x, Mx);
    double r2 = r * r, r5 = r2 * r2 * r, r7 = r5 * r2, r9 = r7 * r2;
    o->U_m2ps2 += k * Q / r5;
    for (int i = 0; i < 3; ++i) o->g_A_mps2[i] += k * (2.0 * Mx[i] / r5 - 5.0 * Q * x[i] / r7);
    int n = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j, ++n)
            o->H_A_ps2[n] += k * (2.0 * M[3 * i + j] / r5 - 10.0 * (Mx[i] * x[j] + x[i] * Mx[j]) / r7 -
                                  (i == j ? 5.0 * Q / r7 : 0.0) + 35.0 * Q * x[i] * x[j] / r9);
}

amigo_status amigo_env_deg2_eval(const void *ctx, const double r_PO_A_m[3], amigo_field_sample *out)
{
    const amigo_env_deg2 *p = (const amigo_env_deg2 *)ctx;
    if (p == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (amigo_env_deg2_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    double x[3];
    amigo_v3_sub(x, r_PO_A_m, p->r_CO_A_m);
    double r = amigo_v3_norm(x);
    if (!(r > 0.0)) return AMIGO_ERR_RANGE;
    const double M[9] = {-0.5 * p->C20 + 3.0 * p->C22, 3.0 * p->S22, 1.5 * p->C21,
                         3.0 * p->S22, -0.5 * p->C20 - 3.0 * p->C22, 1.5 * p->S21,
                         1.5 * p->C21, 1.5 * p->S21, p->C20};
    amigo_field_sample s;
    memset(&s, 0, sizeof s);
    if (p->include_central) central_add(p->gm_m3s2, x, r, &s);
    quadform_add(p->gm_m3s2 * p->r_ref_m * p->r_ref_m, M, x, r, &s);
    s.laplacian_ps2 = 0.0; /* exterior harmonic expansion */
    *out = s;
    return AMIGO_OK;
}

amigo_field amigo_env_deg2_field(const amigo_env_deg2 *p)
{
    amigo_field f;
    f.eval = amigo_env_deg2_eval;
    f.ctx = p;
    return f;
}

amigo_status amigo_env_deg2_from_shape(const amigo_shape *s, double gm_m3s2, double r_ref_m, amigo_env_deg2 *out)
{
    if (s == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(gm_m3s2) || !(gm_m3s2 > 0.0) || !isfinite(r_ref_m) || !(r_ref_m > 0.0)) return AMIGO_ERR_RANGE;
    amigo_shape_massprops mp;
    amigo_status st = amigo_shape_massprops_compute(s, 1.0, &mp); /* the CoM does not depend on the density */
    if (st < 0) return st;
    amigo_shape_degree2 c;
    st = amigo_shape_degree2_compute(s, r_ref_m, &c);
    if (st < 0) return st;
    amigo_env_deg2 d = amigo_env_deg2_default();
    d.gm_m3s2 = gm_m3s2;
    d.r_ref_m = r_ref_m;
    d.C20 = c.C20;
    d.C21 = c.C21;
    d.S21 = c.S21;
    d.C22 = c.C22;
    d.S22 = c.S22;
    amigo_v3_copy(d.r_CO_A_m, mp.com_PO_A_m);
    d.include_central = 1;
    *out = d;
    return AMIGO_OK;
}

/* ======================= paper eqs 18 / 31 ======================= */

amigo_env_paper_deg2 amigo_env_paper_deg2_default(void)
{
    amigo_env_paper_deg2 p;
    memset(&p, 0, sizeof p);
    p.gm_m3s2 = 1.0;
    p.r_ref_m = 1.0;
    amigo_v3_set(p.s_A, 1.0, 0.0, 0.0);
    amigo_v3_set(p.q_A, 0.0, 1.0, 0.0);
    amigo_v3_set(p.p_A, 0.0, 0.0, 1.0);
    return p;
}

amigo_status amigo_env_paper_deg2_validate(const amigo_env_paper_deg2 *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(p->gm_m3s2) || !(p->gm_m3s2 > 0.0) || !isfinite(p->r_ref_m) || !(p->r_ref_m > 0.0))
        return AMIGO_ERR_PARAM;
    if (!isfinite(p->C20) || !isfinite(p->C22)) return AMIGO_ERR_PARAM;
    if (!amigo_v3_isfinite(p->p_A) || !amigo_v3_isfinite(p->q_A) || !amigo_v3_isfinite(p->s_A)) return AMIGO_ERR_PARAM;
    const double *ax[3] = {p->s_A, p->q_A, p->p_A};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (fabs(amigo_v3_dot(ax[i], ax[j]) - (i == j ? 1.0 : 0.0)) > 1e-9) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

static amigo_status paper_check(const amigo_env_paper_deg2 *p, const double r[3], const void *out, double *rn)
{
    if (p == NULL || r == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r)) return AMIGO_ERR_NONFINITE;
    if (amigo_env_paper_deg2_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    *rn = amigo_v3_norm(r);
    if (!(*rn > 0.0)) return AMIGO_ERR_RANGE;
    return AMIGO_OK;
}

amigo_status amigo_env_paper_deg2_potential(const amigo_env_paper_deg2 *p, const double r_PC_A_m[3], double *R_m2ps2)
{
    double r;
    amigo_status st = paper_check(p, r_PC_A_m, R_m2ps2, &r);
    if (st != AMIGO_OK) return st;
    double rh[3];
    amigo_v3_scale(rh, 1.0 / r, r_PC_A_m);
    double c = amigo_v3_dot(rh, p->p_A), a = amigo_v3_dot(rh, p->s_A), b = amigo_v3_dot(rh, p->q_A);
    double k = p->gm_m3s2 * p->r_ref_m * p->r_ref_m / (r * r * r);
    *R_m2ps2 = k * (-0.5 * p->C20 * (1.0 - 3.0 * c * c) + 3.0 * p->C22 * (a * a - b * b));
    return AMIGO_OK;
}

amigo_status amigo_env_paper_deg2_accel(const amigo_env_paper_deg2 *p, const double r_PC_A_m[3], double a_A_mps2[3])
{
    double r;
    amigo_status st = paper_check(p, r_PC_A_m, a_A_mps2, &r);
    if (st != AMIGO_OK) return st;
    double rh[3];
    amigo_v3_scale(rh, 1.0 / r, r_PC_A_m);
    double c = amigo_v3_dot(rh, p->p_A), a = amigo_v3_dot(rh, p->s_A), b = amigo_v3_dot(rh, p->q_A);
    double k = 3.0 * p->gm_m3s2 * p->r_ref_m * p->r_ref_m / (r * r * r * r);
    for (int i = 0; i < 3; ++i)
        a_A_mps2[i] = k * (0.5 * p->C20 * ((1.0 - 5.0 * c * c) * rh[i] + 2.0 * c * p->p_A[i]) +
                           p->C22 * (-5.0 * (a * a - b * b) * rh[i] + 2.0 * a * p->s_A[i] - 2.0 * b * p->q_A[i]));
    return AMIGO_OK;
}

/* ======================= SRP ======================= */

amigo_env_srp_params amigo_env_srp_params_default(void)
{
    amigo_env_srp_params p;
    memset(&p, 0, sizeof p);
    p.P_1AU_Nm2 = 4.56e-6;
    p.au_m = 1.495978707e11;
    p.area_m2 = AMIGO_PI * 0.5 * 0.5;
    p.mass_kg = 1.06;
    p.albedo = 0.05;
    amigo_v3_set(p.r_cp_B_m, 0.0, 0.0, 0.52);
    return p;
}

amigo_status amigo_env_srp_params_validate(const amigo_env_srp_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(p->P_1AU_Nm2) || p->P_1AU_Nm2 < 0.0) return AMIGO_ERR_PARAM;
    if (!isfinite(p->au_m) || !(p->au_m > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->area_m2) || p->area_m2 < 0.0) return AMIGO_ERR_PARAM;
    if (!isfinite(p->mass_kg) || !(p->mass_kg > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->albedo) || p->albedo < 0.0 || p->albedo > 1.0) return AMIGO_ERR_PARAM;
    if (!amigo_v3_isfinite(p->r_cp_B_m)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

static int q_isfinite(const double q[4]) { return isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) && isfinite(q[3]); }
static double q_norm(const double q[4]) { return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); }

amigo_status amigo_env_srp(const amigo_env_srp_params *p, const double s_sun_A[3], double d_sun_m, double illumination,
                           const double q_AB[4], double a_A_mps2[3], double L_B_Nm[3])
{
    if (p == NULL || s_sun_A == NULL || q_AB == NULL || a_A_mps2 == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(s_sun_A) || !isfinite(d_sun_m) || !isfinite(illumination) || !q_isfinite(q_AB))
        return AMIGO_ERR_NONFINITE;
    if (amigo_env_srp_params_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    if (fabs(amigo_v3_norm(s_sun_A) - 1.0) > 1e-9 || !(d_sun_m > 0.0) || illumination < 0.0 || illumination > 1.0 ||
        fabs(q_norm(q_AB) - 1.0) > 1e-9)
        return AMIGO_ERR_RANGE;
    double ratio = p->au_m / d_sun_m;
    /* eq 17 beta / d^2 with P_phi = P_1AU AU^2 */
    double amag = illumination * (1.0 + p->albedo) * (p->area_m2 / p->mass_kg) * p->P_1AU_Nm2 * ratio * ratio;
    double a[3];
    amigo_v3_scale(a, -amag, s_sun_A); /* away from the Sun */
    if (L_B_Nm) {
        double F_A[3], F_B[3], L[3];
        amigo_v3_scale(F_A, p->mass_kg, a);
        amigo_q_rotate_inv(F_B, q_AB, F_A);
        amigo_v3_cross(L, p->r_cp_B_m, F_B);
        amigo_v3_copy(L_B_Nm, L);
    }
    amigo_v3_copy(a_A_mps2, a);
    return AMIGO_OK;
}

/* ======================= gravity gradient ======================= */

amigo_status amigo_env_gravity_gradient_torque(const double J_B_kgm2[9], const double H_A_ps2[6], const double q_AB[4],
                                               double L_B_Nm[3])
{
    if (J_B_kgm2 == NULL || H_A_ps2 == NULL || q_AB == NULL || L_B_Nm == NULL) return AMIGO_ERR_NULL;
    for (int i = 0; i < 9; ++i)
        if (!isfinite(J_B_kgm2[i])) return AMIGO_ERR_NONFINITE;
    for (int i = 0; i < 6; ++i)
        if (!isfinite(H_A_ps2[i])) return AMIGO_ERR_NONFINITE;
    if (!q_isfinite(q_AB)) return AMIGO_ERR_NONFINITE;
    if (fabs(q_norm(q_AB) - 1.0) > 1e-9) return AMIGO_ERR_RANGE;
    double dcm[9], HA[9], T[9], HB[9], JH[9];
    amigo_q_to_dcm(dcm, q_AB);
    amigo_sym6_to_m33(HA, H_A_ps2);
    /* H_B = dcm^T H_A dcm */
    amigo_m33_mul(T, HA, dcm);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            HB[3 * i + j] = dcm[i] * T[j] + dcm[3 + i] * T[3 + j] + dcm[6 + i] * T[6 + j];
    amigo_m33_mul(JH, J_B_kgm2, HB);
    /* L_i = -eps_ijk (J H)_jk */
    L_B_Nm[0] = -(JH[5] - JH[7]);
    L_B_Nm[1] = -(JH[6] - JH[2]);
    L_B_Nm[2] = -(JH[1] - JH[3]);
    return AMIGO_OK;
}

/* ======================= Sun direction ======================= */

amigo_env_sun_params amigo_env_sun_params_default(void)
{
    amigo_env_sun_params p;
    memset(&p, 0, sizeof p);
    amigo_v3_set(p.s_sun_N, 1.0, 0.0, 0.0);
    p.d_sun_m = 1.12 * 1.495978707e11;
    p.spin_rate_radps = 0.0;
    p.theta0_rad = 0.0;
    return p;
}

amigo_status amigo_env_sun_params_validate(const amigo_env_sun_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(p->s_sun_N) || fabs(amigo_v3_norm(p->s_sun_N) - 1.0) > 1e-9) return AMIGO_ERR_PARAM;
    if (!isfinite(p->d_sun_m) || !(p->d_sun_m > 0.0)) return AMIGO_ERR_PARAM;
    if (!isfinite(p->spin_rate_radps) || !isfinite(p->theta0_rad)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_env_sun_direction(const amigo_env_sun_params *p, double t_s, double s_sun_A[3], double *d_sun_m)
{
    if (p == NULL || s_sun_A == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_s)) return AMIGO_ERR_NONFINITE;
    if (amigo_env_sun_params_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    double th = p->theta0_rad + p->spin_rate_radps * t_s, c = cos(th), s = sin(th);
    const double *v = p->s_sun_N;
    /* s_A = Rz(-theta) s_N */
    amigo_v3_set(s_sun_A, c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]);
    if (d_sun_m) *d_sun_m = p->d_sun_m;
    return AMIGO_OK;
}
