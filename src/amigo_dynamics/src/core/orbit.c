/* Rotating-frame point-mass dynamics (paper eq 1), Jacobi integral, variational equations and a
 * propagator with impact detection. See orbit.h for the equations. */
#include "amigo_dynamics/orbit.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/vec.h"

amigo_orbit_params amigo_orbit_params_default(void)
{
    amigo_orbit_params p;
    memset(&p, 0, sizeof p);
    p.field.eval = NULL;
    p.field.ctx = NULL;
    p.extra = NULL;
    p.extra_user = NULL;
    return p;
}

amigo_status amigo_orbit_params_validate(const amigo_orbit_params *p)
{
    if (p == NULL || p->field.eval == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(p->omega_AN_A_radps) || !amigo_v3_isfinite(p->r_CO_A_m)) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_orbit_spin_from_period(double period_s, double omega_AN_A_radps[3])
{
    if (omega_AN_A_radps == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(period_s) || !(period_s > 0.0)) return AMIGO_ERR_RANGE;
    amigo_v3_set(omega_AN_A_radps, 0.0, 0.0, 2.0 * AMIGO_PI / period_s);
    return AMIGO_OK;
}

/* a = g + a_extra - 2 w x v - w x (w x (r - r_C)) without argument checks */
static amigo_status accel_raw(const amigo_orbit_params *p, double t, const double r[3], const double v[3],
                              double a[3], amigo_field_sample *smp)
{
    amigo_status st = p->field.eval(p->field.ctx, r, smp);
    if (st < 0) return st;
    const double *w = p->omega_AN_A_radps;
    double rho[3], wxr[3], wxwxr[3], wxv[3];
    amigo_v3_sub(rho, r, p->r_CO_A_m);
    amigo_v3_cross(wxr, w, rho);
    amigo_v3_cross(wxwxr, w, wxr);
    amigo_v3_cross(wxv, w, v);
    double ex[3] = {0.0, 0.0, 0.0};
    if (p->extra) {
        st = p->extra(p->extra_user, t, r, v, ex);
        if (st < 0) return st;
        if (!amigo_v3_isfinite(ex)) return AMIGO_ERR_NONFINITE;
    }
    for (int i = 0; i < 3; ++i) a[i] = smp->g_A_mps2[i] + ex[i] - 2.0 * wxv[i] - wxwxr[i];
    return AMIGO_OK;
}

amigo_status amigo_orbit_accel(const amigo_orbit_params *p, double t_s, const double r_PO_A_m[3],
                               const double v_A_mps[3], double a_A_mps2[3], amigo_field_sample *sample)
{
    if (p == NULL || r_PO_A_m == NULL || v_A_mps == NULL || a_A_mps2 == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_orbit_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (!isfinite(t_s) || !amigo_v3_isfinite(r_PO_A_m) || !amigo_v3_isfinite(v_A_mps)) return AMIGO_ERR_NONFINITE;
    amigo_field_sample smp;
    double a[3];
    st = accel_raw(p, t_s, r_PO_A_m, v_A_mps, a, &smp);
    if (st < 0) return st;
    amigo_v3_copy(a_A_mps2, a);
    if (sample) *sample = smp;
    return AMIGO_OK;
}

amigo_status amigo_orbit_jacobi(const amigo_orbit_params *p, const double r_PO_A_m[3], const double v_A_mps[3],
                                double *jacobi_m2ps2)
{
    if (p == NULL || r_PO_A_m == NULL || v_A_mps == NULL || jacobi_m2ps2 == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_orbit_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (!amigo_v3_isfinite(r_PO_A_m) || !amigo_v3_isfinite(v_A_mps)) return AMIGO_ERR_NONFINITE;
    amigo_field_sample smp;
    st = p->field.eval(p->field.ctx, r_PO_A_m, &smp);
    if (st < 0) return st;
    double rho[3], wxr[3];
    amigo_v3_sub(rho, r_PO_A_m, p->r_CO_A_m);
    amigo_v3_cross(wxr, p->omega_AN_A_radps, rho);
    *jacobi_m2ps2 = 0.5 * amigo_v3_dot(v_A_mps, v_A_mps) - 0.5 * amigo_v3_dot(wxr, wxr) - smp.U_m2ps2;
    return AMIGO_OK;
}

static void variational_raw(const double w[3], const double H[6], double A[36])
{
    double ww = amigo_v3_dot(w, w), Hm[9];
    amigo_sym6_to_m33(Hm, H);
    memset(A, 0, 36 * sizeof(double));
    for (int i = 0; i < 3; ++i) {
        A[6 * i + 3 + i] = 1.0;
        for (int j = 0; j < 3; ++j) A[6 * (3 + i) + j] = Hm[3 * i + j] + (i == j ? ww : 0.0) - w[i] * w[j];
    }
    /* -2 [w x] */
    A[6 * 3 + 4] = 2.0 * w[2];
    A[6 * 3 + 5] = -2.0 * w[1];
    A[6 * 4 + 3] = -2.0 * w[2];
    A[6 * 4 + 5] = 2.0 * w[0];
    A[6 * 5 + 3] = 2.0 * w[1];
    A[6 * 5 + 4] = -2.0 * w[0];
}

amigo_status amigo_orbit_variational_matrix(const amigo_orbit_params *p, const double H_A_ps2[6], double A_out[36])
{
    if (p == NULL || H_A_ps2 == NULL || A_out == NULL) return AMIGO_ERR_NULL;
    for (int i = 0; i < 6; ++i)
        if (!isfinite(H_A_ps2[i])) return AMIGO_ERR_NONFINITE;
    if (!amigo_v3_isfinite(p->omega_AN_A_radps)) return AMIGO_ERR_NONFINITE;
    variational_raw(p->omega_AN_A_radps, H_A_ps2, A_out);
    return AMIGO_OK;
}

int amigo_orbit_rhs(double t, const double *y, double *ydot, void *user)
{
    const amigo_orbit_params *p = (const amigo_orbit_params *)user;
    if (p == NULL || y == NULL || ydot == NULL) return -1;
    for (int i = 0; i < 6; ++i)
        if (!isfinite(y[i])) return -1;
    amigo_field_sample smp;
    double a[3];
    if (accel_raw(p, t, y, y + 3, a, &smp) < 0) return -1;
    ydot[0] = y[3];
    ydot[1] = y[4];
    ydot[2] = y[5];
    ydot[3] = a[0];
    ydot[4] = a[1];
    ydot[5] = a[2];
    return 0;
}

int amigo_orbit_rhs_stm(double t, const double *y, double *ydot, void *user)
{
    const amigo_orbit_params *p = (const amigo_orbit_params *)user;
    if (p == NULL || y == NULL || ydot == NULL) return -1;
    for (int i = 0; i < AMIGO_ORBIT_N_STM; ++i)
        if (!isfinite(y[i])) return -1;
    amigo_field_sample smp;
    double a[3], A[36];
    if (accel_raw(p, t, y, y + 3, a, &smp) < 0) return -1;
    ydot[0] = y[3];
    ydot[1] = y[4];
    ydot[2] = y[5];
    ydot[3] = a[0];
    ydot[4] = a[1];
    ydot[5] = a[2];
    variational_raw(p->omega_AN_A_radps, smp.H_A_ps2, A);
    const double *Phi = y + 6;
    double *dPhi = ydot + 6;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) s += A[6 * i + k] * Phi[6 * k + j];
            dPhi[6 * i + j] = s;
        }
    return 0;
}

amigo_status amigo_orbit_altitude_sphere(const void *ctx, const double r_PO_A_m[3], double *altitude_m)
{
    if (ctx == NULL || r_PO_A_m == NULL || altitude_m == NULL) return AMIGO_ERR_NULL;
    const double *c = (const double *)ctx;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    double d[3];
    amigo_v3_sub(d, r_PO_A_m, c);
    *altitude_m = amigo_v3_norm(d) - c[3];
    return AMIGO_OK;
}

/* ---------------- propagator ---------------- */

struct amigo_orbit_prop {
    const amigo_orbit_params *p;
    amigo_orbit_prop_opts o;
    amigo_ode *ode;
    size_t n;
    int ready;
    double y[AMIGO_ORBIT_N_STM];
};

amigo_orbit_prop_opts amigo_orbit_prop_opts_default(void)
{
    amigo_orbit_prop_opts o;
    memset(&o, 0, sizeof o);
    o.method = AMIGO_ODE_CVODE_ADAMS;
    o.rtol = 1e-10;
    o.atol = 1e-10;
    o.h_s = 0.0;
    o.max_steps = 1000000;
    o.with_stm = 0;
    o.altitude = NULL;
    o.altitude_ctx = NULL;
    o.impact_altitude_m = 0.0;
    return o;
}

static amigo_ode_params ode_params_of(const amigo_orbit_prop_opts *o)
{
    amigo_ode_params q = amigo_ode_params_default();
    q.method = o->method;
    q.n = o->with_stm ? AMIGO_ORBIT_N_STM : 6;
    q.rtol = o->rtol;
    q.atol = o->atol;
    q.h_s = o->h_s;
    q.max_steps = o->max_steps;
    q.n_roots = o->altitude ? 1 : 0;
    return q;
}

amigo_status amigo_orbit_prop_opts_validate(const amigo_orbit_prop_opts *o)
{
    if (o == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(o->impact_altitude_m)) return AMIGO_ERR_PARAM;
    if (o->with_stm != 0 && o->with_stm != 1) return AMIGO_ERR_PARAM;
    amigo_ode_params q = ode_params_of(o);
    return amigo_ode_params_validate(&q) == AMIGO_OK ? AMIGO_OK : AMIGO_ERR_PARAM;
}

static int prop_rhs(double t, const double *y, double *ydot, void *user)
{
    amigo_orbit_prop *pr = (amigo_orbit_prop *)user;
    void *pu = (void *)(uintptr_t)pr->p; /* the rhs only reads the params */
    return pr->o.with_stm ? amigo_orbit_rhs_stm(t, y, ydot, pu) : amigo_orbit_rhs(t, y, ydot, pu);
}

static int prop_root(double t, const double *y, double *g, void *user)
{
    (void)t;
    amigo_orbit_prop *pr = (amigo_orbit_prop *)user;
    double h;
    if (pr->o.altitude(pr->o.altitude_ctx, y, &h) < 0 || !isfinite(h)) return -1;
    g[0] = h - pr->o.impact_altitude_m;
    return 0;
}

amigo_status amigo_orbit_prop_create(const amigo_orbit_params *p, const amigo_orbit_prop_opts *o,
                                     amigo_orbit_prop **out)
{
    if (p == NULL || o == NULL || out == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_orbit_params_validate(p);
    if (st != AMIGO_OK) return st;
    st = amigo_orbit_prop_opts_validate(o);
    if (st != AMIGO_OK) return st;
    amigo_orbit_prop *pr = (amigo_orbit_prop *)calloc(1, sizeof *pr);
    if (pr == NULL) return AMIGO_ERR_NOMEM;
    pr->p = p;
    pr->o = *o;
    amigo_ode_params q = ode_params_of(o);
    pr->n = q.n;
    st = amigo_ode_create(&q, prop_rhs, o->altitude ? prop_root : NULL, NULL, pr, &pr->ode);
    if (st != AMIGO_OK) {
        free(pr);
        return st;
    }
    *out = pr;
    return AMIGO_OK;
}

void amigo_orbit_prop_destroy(amigo_orbit_prop *pr)
{
    if (pr == NULL) return;
    amigo_ode_destroy(pr->ode);
    free(pr);
}

amigo_status amigo_orbit_prop_reset(amigo_orbit_prop *pr, double t0_s, const double r_PO_A_m[3], const double v_A_mps[3])
{
    if (pr == NULL || r_PO_A_m == NULL || v_A_mps == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t0_s) || !amigo_v3_isfinite(r_PO_A_m) || !amigo_v3_isfinite(v_A_mps)) return AMIGO_ERR_NONFINITE;
    double y[AMIGO_ORBIT_N_STM];
    memset(y, 0, sizeof y);
    amigo_v3_copy(y, r_PO_A_m);
    amigo_v3_copy(y + 3, v_A_mps);
    for (int i = 0; i < 6; ++i) y[6 + 7 * i] = 1.0;
    amigo_status st = amigo_ode_reset(pr->ode, t0_s, y);
    if (st != AMIGO_OK) return st;
    memcpy(pr->y, y, sizeof y);
    pr->ready = 1;
    return AMIGO_OK;
}

amigo_status amigo_orbit_prop_advance(amigo_orbit_prop *pr, double t_out_s, double *t_s, double r_PO_A_m[3],
                                      double v_A_mps[3], double Phi[36])
{
    if (pr == NULL || t_s == NULL || r_PO_A_m == NULL || v_A_mps == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(t_out_s)) return AMIGO_ERR_NONFINITE;
    if (!pr->ready || (Phi != NULL && !pr->o.with_stm)) return AMIGO_ERR_STATE;
    double y[AMIGO_ORBIT_N_STM], t = 0.0;
    int roots[1] = {0};
    amigo_status st;
    for (;;) {
        st = amigo_ode_advance(pr->ode, t_out_s, &t, y, roots);
        if (st < 0) return st;
        if (st == AMIGO_INFO_EVENT && roots[0] >= 0) continue; /* leaving the surface: not an impact */
        break;
    }
    memcpy(pr->y, y, pr->n * sizeof(double));
    *t_s = t;
    amigo_v3_copy(r_PO_A_m, y);
    amigo_v3_copy(v_A_mps, y + 3);
    if (Phi) memcpy(Phi, y + 6, 36 * sizeof(double));
    return st;
}

amigo_status amigo_orbit_propagate(const amigo_orbit_params *p, const amigo_orbit_prop_opts *o, double t0_s,
                                   const double r0_PO_A_m[3], const double v0_A_mps[3], double t_end_s,
                                   double *t_s, double r_PO_A_m[3], double v_A_mps[3], double Phi[36],
                                   int *impacted)
{
    if (p == NULL || o == NULL || r0_PO_A_m == NULL || v0_A_mps == NULL || t_s == NULL || r_PO_A_m == NULL ||
        v_A_mps == NULL)
        return AMIGO_ERR_NULL;
    if (!isfinite(t0_s) || !isfinite(t_end_s) || !amigo_v3_isfinite(r0_PO_A_m) || !amigo_v3_isfinite(v0_A_mps))
        return AMIGO_ERR_NONFINITE;
    if (Phi != NULL && !o->with_stm) return AMIGO_ERR_STATE;
    amigo_orbit_prop *pr = NULL;
    amigo_status st = amigo_orbit_prop_create(p, o, &pr);
    if (st != AMIGO_OK) return st;
    st = amigo_orbit_prop_reset(pr, t0_s, r0_PO_A_m, v0_A_mps);
    if (st == AMIGO_OK) {
        double t, r[3], v[3], F[36];
        st = amigo_orbit_prop_advance(pr, t_end_s, &t, r, v, Phi ? F : NULL);
        if (st >= 0) {
            *t_s = t;
            amigo_v3_copy(r_PO_A_m, r);
            amigo_v3_copy(v_A_mps, v);
            if (Phi) memcpy(Phi, F, sizeof F);
            if (impacted) *impacted = st == AMIGO_INFO_EVENT;
        }
    }
    amigo_orbit_prop_destroy(pr);
    return st;
}
