/* Hop planner: Newton shooting on the STM, finite burn, least-propellant tof, routes. See planner.h. */
#include "amigo_gnc/planner.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/vec.h"

/* state of the planner's own arcs: [r v] + 4 sensitivity columns of 6 */
#define ARC_N 30
#define ARC_NCOL 4
#define MAX_SAMPLES 4096
/* tube passes: trust region on the unknowns, relative */
#define TUBE_TRUST 0.3

typedef enum model_kind { MODEL_EXACT = 0, MODEL_TUBE = 1, MODEL_STATIC = 2 } model_kind;

/* thrust of the burn: a_T = F / (m0 - mdot t) u, t from the burn start */
typedef struct burn_def {
    double u[3];
    double F, m0, mdot;
} burn_def;

/* one node of the tube (reference path + exact-minus-point-mass corrections) */
typedef struct tube_node {
    double t, r[3], v[3], dg[3], dH[6];
} tube_node;

struct amigo_planner {
    amigo_planner_params p;
    const amigo_polygrav *g;
    const amigo_bvh *b;
    double gm, omega[3], rC[3], jcrit, mdot, soft2;
    /* model used by the Newton arcs */
    model_kind kind;
    double t_model; /* absolute time of the current model evaluation (set by the arc rhs) */
    size_t n_tube;
    tube_node tube[AMIGO_PLANNER_MAX_NODES];
    /* static surrogate: affine exact-field models at the two (lifted) ends, blended along the chord */
    double st_r[2][3], st_g[2][3], st_H[2][6], st_U[2], st_dhat[3], st_d;
    burn_def burn;      /* burn of the planner's arcs */
    burn_def burn_x;    /* burn of the exact check */
    amigo_orbit_params op_mb, op_mc; /* model field: burn (thrust extra), coast */
    amigo_orbit_params op_eb, op_ec; /* exact field: burn, coast */
    amigo_orbit_prop *prop_b, *prop_c; /* exact check propagators with the impact root */
    amigo_ode *ode;
    /* arc settings read by the rhs */
    int arc_burn;
    double arc_Tb;
    /* samples of the last arc runs (tube nodes) */
    size_t n_smp;
    double smp_t[AMIGO_PLANNER_MAX_NODES], smp_r[AMIGO_PLANNER_MAX_NODES][3], smp_v[AMIGO_PLANNER_MAX_NODES][3];
    /* exact-check samples (terrain) */
    double chk[MAX_SAMPLES][3];
    amigo_field_sample fs[AMIGO_PLANNER_MAX_NODES];
    double pts[3 * AMIGO_PLANNER_MAX_NODES];
};

/* ------------------------------------------------------------------ params */

amigo_planner_params amigo_planner_params_default(void)
{
    amigo_planner_params p;
    memset(&p, 0, sizeof p);
    p.period_s = 0.0;
    p.thrust_N = 8.0 * 30e-6;
    /* the URDF robot's mass through robot.c's documented copy (test_urdf_model.c fails when that copy drifts
       from urdf/amigo.urdf); programs set it from the URDF itself (amigo_hop, the hop planner node) */
    p.mass_kg = amigo_robot_params_default().mass_kg;
    p.isp_s = 60.0;
    p.mass_flow = 1;
    p.propellant_kg = 0.010;
    p.burn_max_s = 3600.0;
    p.cone_half_angle_rad = 60.0 * AMIGO_PI / 180.0;
    p.escape_speed_frac = 0.9;
    p.jacobi_guard = 0;
    p.terrain_clearance_m = 0.05;
    p.terrain_end_m = 2.0;
    p.terrain_sample_s = 30.0;
    p.land_tol_m = 0.05;
    p.newton_tol_m = 1e-4;
    p.max_iter = 30;
    p.max_step_frac = 0.5;
    p.rtol = 1e-10;
    p.atol = 1e-10;
    p.fast = 1;
    p.n_nodes_burn = 12;
    p.n_nodes_coast = 48;
    p.tube_tol_m = 2e-3;
    p.max_tube_iter = 16;
    p.verify = 1;
    p.max_polish = 2;
    p.tof_min_frac = 0.35;
    p.tof_max_frac = 2.5;
    p.n_tof_scan = 12;
    p.max_hop_m = 150.0;
    p.n_crit_azimuths = 24;
    return p;
}

static int pos(double x) { return isfinite(x) && x > 0.0; }

amigo_status amigo_planner_params_validate(const amigo_planner_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!pos(p->period_s) || !pos(p->thrust_N) || !pos(p->mass_kg) || !pos(p->isp_s) || !pos(p->propellant_kg) ||
        !pos(p->burn_max_s))
        return AMIGO_ERR_PARAM;
    if (p->mass_flow != 0 && p->mass_flow != 1) return AMIGO_ERR_PARAM;
    if (!pos(p->cone_half_angle_rad) || !(p->cone_half_angle_rad < 0.5 * AMIGO_PI)) return AMIGO_ERR_PARAM;
    if (!pos(p->escape_speed_frac) || p->escape_speed_frac > 1.0) return AMIGO_ERR_PARAM;
    if (p->jacobi_guard != 0 && p->jacobi_guard != 1) return AMIGO_ERR_PARAM;
    if (!isfinite(p->terrain_clearance_m) || p->terrain_clearance_m < 0.0) return AMIGO_ERR_PARAM;
    if (!isfinite(p->terrain_end_m) || p->terrain_end_m < 0.0) return AMIGO_ERR_PARAM;
    if (!pos(p->terrain_sample_s) || !pos(p->land_tol_m) || !pos(p->newton_tol_m) || !pos(p->max_step_frac))
        return AMIGO_ERR_PARAM;
    if (p->max_iter < 1 || !pos(p->rtol) || !(p->rtol < 1.0) || !pos(p->atol)) return AMIGO_ERR_PARAM;
    if (p->fast != 0 && p->fast != 1) return AMIGO_ERR_PARAM;
    if (p->verify != 0 && p->verify != 1) return AMIGO_ERR_PARAM;
    if (p->n_nodes_burn < 2 || p->n_nodes_coast < 2 || p->n_nodes_burn + p->n_nodes_coast > AMIGO_PLANNER_MAX_NODES)
        return AMIGO_ERR_PARAM;
    if (!pos(p->tube_tol_m) || p->max_tube_iter < 1 || p->max_polish < 0) return AMIGO_ERR_PARAM;
    if (!pos(p->tof_min_frac) || !(p->tof_max_frac > p->tof_min_frac) || !isfinite(p->tof_max_frac))
        return AMIGO_ERR_PARAM;
    if (p->n_tof_scan < 3 || p->n_tof_scan > 200) return AMIGO_ERR_PARAM;
    if (!pos(p->max_hop_m) || p->n_crit_azimuths < 4 || p->n_crit_azimuths > 360) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ models */

static void pointmass(const amigo_planner *pl, const double r[3], amigo_field_sample *s)
{
    double d[3];
    amigo_v3_sub(d, r, pl->rC);
    /* softened (Plummer) point mass: the base of the tube model must stay finite on trial paths that
       cross the body far from the reference (the corrections make it exact on the reference) */
    double r2 = amigo_v3_dot(d, d) + pl->soft2, rn = sqrt(r2), r3 = r2 * rn, r5 = r3 * r2;
    s->U_m2ps2 = pl->gm / rn;
    for (int i = 0; i < 3; ++i) s->g_A_mps2[i] = -pl->gm * d[i] / r3;
    s->H_A_ps2[0] = pl->gm * (3.0 * d[0] * d[0] / r5 - 1.0 / r3);
    s->H_A_ps2[1] = pl->gm * 3.0 * d[0] * d[1] / r5;
    s->H_A_ps2[2] = pl->gm * 3.0 * d[0] * d[2] / r5;
    s->H_A_ps2[3] = pl->gm * (3.0 * d[1] * d[1] / r5 - 1.0 / r3);
    s->H_A_ps2[4] = pl->gm * 3.0 * d[1] * d[2] / r5;
    s->H_A_ps2[5] = pl->gm * (3.0 * d[2] * d[2] / r5 - 1.0 / r3);
    s->laplacian_ps2 = 0.0;
}

/* reference path and corrections at time t (cubic Hermite; linear extrapolation outside) */
static void tube_at(const amigo_planner *pl, double t, double rr[3], double dg[3], double dH[6])
{
    const tube_node *T = pl->tube;
    size_t n = pl->n_tube;
    if (n == 1 || t <= T[0].t || t >= T[n - 1].t) {
        const tube_node *e = (n == 1 || t <= T[0].t) ? &T[0] : &T[n - 1];
        double dt = n == 1 ? 0.0 : t - e->t, hv[3];
        amigo_sym6_mul_v3(hv, e->dH, e->v);
        for (int i = 0; i < 3; ++i) {
            rr[i] = e->r[i] + dt * e->v[i];
            dg[i] = e->dg[i] + dt * hv[i];
        }
        memcpy(dH, e->dH, 6 * sizeof(double));
        return;
    }
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (T[mid].t <= t) lo = mid; else hi = mid;
    }
    const tube_node *a = &T[lo], *c = &T[hi];
    double h = c->t - a->t, s = (t - a->t) / h, s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    double ha[3], hc[3];
    amigo_sym6_mul_v3(ha, a->dH, a->v);
    amigo_sym6_mul_v3(hc, c->dH, c->v);
    for (int i = 0; i < 3; ++i) {
        rr[i] = h00 * a->r[i] + h10 * h * a->v[i] + h01 * c->r[i] + h11 * h * c->v[i];
        dg[i] = h00 * a->dg[i] + h10 * h * ha[i] + h01 * c->dg[i] + h11 * h * hc[i];
    }
    for (int i = 0; i < 6; ++i) dH[i] = (1.0 - s) * a->dH[i] + s * c->dH[i];
}

/* field.h evaluator of the Newton model (ctx = planner; time from pl->t_model) */
static amigo_status model_eval(const void *ctx, const double r[3], amigo_field_sample *out)
{
    const amigo_planner *pl = (const amigo_planner *)ctx;
    if (pl->kind == MODEL_EXACT) return amigo_polygrav_eval(pl->g, r, out);
    amigo_field_sample s;
    if (pl->kind == MODEL_STATIC) {
        double d0[3], b = 0.0;
        amigo_v3_sub(d0, r, pl->st_r[0]);
        b = amigo_v3_dot(d0, pl->st_dhat) / pl->st_d;
        if (b < 0.0) b = 0.0;
        if (b > 1.0) b = 1.0;
        memset(&s, 0, sizeof s);
        for (int e = 0; e < 2; ++e) {
            double wgt = e ? b : 1.0 - b, d[3], hd[3];
            amigo_v3_sub(d, r, pl->st_r[e]);
            amigo_sym6_mul_v3(hd, pl->st_H[e], d);
            s.U_m2ps2 += wgt * (pl->st_U[e] + amigo_v3_dot(pl->st_g[e], d));
            for (int i = 0; i < 3; ++i) s.g_A_mps2[i] += wgt * (pl->st_g[e][i] + hd[i]);
            for (int i = 0; i < 6; ++i) s.H_A_ps2[i] += wgt * pl->st_H[e][i];
        }
        if (!amigo_v3_isfinite(s.g_A_mps2)) return AMIGO_ERR_NONFINITE;
        *out = s;
        return AMIGO_OK;
    }
    pointmass(pl, r, &s);
    double rr[3], dg[3], dH[6], d[3], hd[3];
    tube_at(pl, pl->t_model, rr, dg, dH);
    amigo_v3_sub(d, r, rr);
    amigo_sym6_mul_v3(hd, dH, d);
    for (int i = 0; i < 3; ++i) s.g_A_mps2[i] += dg[i] + hd[i];
    for (int i = 0; i < 6; ++i) s.H_A_ps2[i] += dH[i];
    if (!isfinite(s.U_m2ps2) || !amigo_v3_isfinite(s.g_A_mps2)) return AMIGO_ERR_NONFINITE;
    *out = s;
    return AMIGO_OK;
}

static amigo_status thrust_extra(void *user, double t, const double r[3], const double v[3], double a[3])
{
    (void)r;
    (void)v;
    const burn_def *bd = (const burn_def *)user;
    double m = bd->m0 - bd->mdot * t;
    if (!(m > 0.0)) return AMIGO_ERR_RANGE;
    amigo_v3_scale(a, bd->F / m, bd->u);
    return AMIGO_OK;
}

/* build a tube from the samples: batch exact evaluation at the sample points */
static amigo_status tube_build(amigo_planner *pl, size_t n, const double *t, const double (*r)[3],
                               const double (*v)[3])
{
    for (size_t k = 0; k < n; ++k) memcpy(pl->pts + 3 * k, r[k], 3 * sizeof(double));
    amigo_status st = amigo_polygrav_eval_batch(pl->g, n, pl->pts, pl->fs, 0);
    if (st < 0) return st;
    size_t m = 0;
    for (size_t k = 0; k < n; ++k) {
        if (m > 0 && !(t[k] > pl->tube[m - 1].t)) continue; /* duplicate time (burn end = coast start) */
        amigo_field_sample s;
        pointmass(pl, r[k], &s);
        tube_node *T = &pl->tube[m++];
        T->t = t[k];
        amigo_v3_copy(T->r, r[k]);
        amigo_v3_copy(T->v, v[k]);
        for (int i = 0; i < 3; ++i) T->dg[i] = pl->fs[k].g_A_mps2[i] - s.g_A_mps2[i];
        for (int i = 0; i < 6; ++i) T->dH[i] = pl->fs[k].H_A_ps2[i] - s.H_A_ps2[i];
    }
    pl->n_tube = m;
    pl->kind = MODEL_TUBE;
    return AMIGO_OK;
}

/* static surrogate (tof scan, first tube pass): the exact field's affine expansions about the launch
   and target points lifted 1 m along their normals (exterior side), blended linearly along the chord */
static amigo_status static_build(amigo_planner *pl, const double r0[3], const double n0[3], const double rt[3],
                                 const double nt[3])
{
    double pts[6];
    amigo_v3_axpy(pts, r0, 1.0, n0);
    amigo_v3_axpy(pts + 3, rt, 1.0, nt);
    amigo_field_sample fs[2];
    amigo_status st = amigo_polygrav_eval_batch(pl->g, 2, pts, fs, 1);
    if (st < 0) return st;
    for (int e = 0; e < 2; ++e) {
        amigo_v3_copy(pl->st_r[e], pts + 3 * e);
        amigo_v3_copy(pl->st_g[e], fs[e].g_A_mps2);
        memcpy(pl->st_H[e], fs[e].H_A_ps2, sizeof fs[e].H_A_ps2);
        pl->st_U[e] = fs[e].U_m2ps2;
    }
    amigo_v3_sub(pl->st_dhat, pts + 3, pts);
    pl->st_d = amigo_v3_normalize(pl->st_dhat);
    if (!(pl->st_d > 0.0)) return AMIGO_ERR_RANGE;
    pl->kind = MODEL_STATIC;
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ arcs */

static int arc_rhs(double t, const double *y, double *yd, void *user)
{
    amigo_planner *pl = (amigo_planner *)user;
    double tabs = pl->arc_burn ? pl->arc_Tb * t : pl->arc_Tb + t;
    pl->t_model = tabs;
    const amigo_orbit_params *op = pl->arc_burn ? &pl->op_mb : &pl->op_mc;
    double a[3], A[36];
    amigo_field_sample s;
    if (amigo_orbit_accel(op, tabs, y, y + 3, a, &s) != AMIGO_OK) return -1;
    if (amigo_orbit_variational_matrix(op, s.H_A_ps2, A) != AMIGO_OK) return -1;
    double sc = pl->arc_burn ? pl->arc_Tb : 1.0;
    for (int i = 0; i < 3; ++i) {
        yd[i] = sc * y[3 + i];
        yd[3 + i] = sc * a[i];
    }
    double k = 0.0, dk = 0.0;
    if (pl->arc_burn) {
        double m = pl->burn.m0 - pl->burn.mdot * tabs;
        k = pl->burn.F / m;
        dk = k * k * pl->burn.mdot / pl->burn.F;
    }
    for (int j = 0; j < ARC_NCOL; ++j) {
        const double *c = y + 6 + 6 * j;
        double *cd = yd + 6 + 6 * j;
        for (int i = 0; i < 6; ++i) {
            double acc = 0.0;
            for (int l = 0; l < 6; ++l) acc += A[6 * i + l] * c[l];
            cd[i] = sc * acc;
        }
        if (pl->arc_burn) {
            if (j < 3) {
                cd[3 + j] += sc * k;
            } else { /* d/dTb of Tb f(x, Tb tau): f + Tb tau df/dt */
                for (int i = 0; i < 3; ++i) {
                    cd[i] += y[3 + i];
                    cd[3 + i] += a[i] + tabs * dk * pl->burn.u[i];
                }
            }
        }
    }
    return 0;
}

/* run one arc of the model from y0 (ARC_N values) over [0, dur] (burn: tau in [0, 1], dur = Tb),
   recording samples at the n_out Chebyshev-Lobatto times when n_out > 0 */
static amigo_status arc_run(amigo_planner *pl, int burn, double Tb, double dur, const double *y0, double *y1,
                            int n_out)
{
    pl->arc_burn = burn;
    pl->arc_Tb = Tb;
    double tend = burn ? 1.0 : dur;
    amigo_status st = amigo_ode_reset(pl->ode, 0.0, y0);
    if (st != AMIGO_OK) return AMIGO_ERR_INTEGRATOR;
    double y[ARC_N], t = 0.0;
    memcpy(y, y0, sizeof y);
    int k0 = 0;
    if (n_out > 0 && pl->n_smp < AMIGO_PLANNER_MAX_NODES) { /* first sample: the start */
        size_t m = pl->n_smp++;
        pl->smp_t[m] = burn ? 0.0 : Tb;
        amigo_v3_copy(pl->smp_r[m], y);
        amigo_v3_copy(pl->smp_v[m], y + 3);
        k0 = 1;
    }
    int nseg = n_out > 1 ? n_out - 1 : 1;
    for (int k = k0; k <= nseg; ++k) {
        double tk = (n_out > 1) ? 0.5 * tend * (1.0 - cos(AMIGO_PI * k / nseg)) : tend;
        if (k == nseg) tk = tend;
        if (tk > t) {
            st = amigo_ode_advance(pl->ode, tk, &t, y, NULL);
            if (st < 0) return AMIGO_ERR_INTEGRATOR;
        }
        if (n_out > 0 && pl->n_smp < AMIGO_PLANNER_MAX_NODES) {
            size_t m = pl->n_smp++;
            pl->smp_t[m] = burn ? Tb * tk : Tb + tk;
            amigo_v3_copy(pl->smp_r[m], y);
            amigo_v3_copy(pl->smp_v[m], y + 3);
        }
    }
    memcpy(y1, y, sizeof y);
    return AMIGO_OK;
}

/* ballistic: from (r0, v0) over tof; F = r - rt, J = dr/dv0 */
static amigo_status run_ballistic(amigo_planner *pl, const double r0[3], const double v0[3], double tof, int rec,
                                  double F[3], double J[9], double *yend)
{
    double y0[ARC_N], y1[ARC_N];
    memset(y0, 0, sizeof y0);
    amigo_v3_copy(y0, r0);
    amigo_v3_copy(y0 + 3, v0);
    for (int j = 0; j < 3; ++j) y0[6 + 6 * j + 3 + j] = 1.0;
    if (rec) pl->n_smp = 0;
    amigo_status st = arc_run(pl, 0, 0.0, tof, y0, y1, rec ? pl->p.n_nodes_coast : 0);
    if (st < 0) return st;
    for (int i = 0; i < 3; ++i) {
        F[i] = y1[i];
        for (int j = 0; j < 3; ++j) J[3 * i + j] = y1[6 + 6 * j + i];
    }
    if (yend) memcpy(yend, y1, sizeof y1);
    return AMIGO_OK;
}

/* finite: burn w = Tb u from rest at r0, then coast tc; F = r_f, J = dr_f/dw; xb = burn-end state */
static amigo_status run_finite(amigo_planner *pl, const double r0[3], const double w[3], double tc, int rec,
                               double F[3], double J[9], double xb[6])
{
    double Tb = amigo_v3_norm(w);
    if (!(Tb > 0.0)) return AMIGO_ERR_CONVERGENCE;
    double u[3];
    amigo_v3_scale(u, 1.0 / Tb, w);
    amigo_v3_copy(pl->burn.u, u);
    double y0[ARC_N], y1[ARC_N], y2[ARC_N];
    memset(y0, 0, sizeof y0);
    amigo_v3_copy(y0, r0);
    if (rec) pl->n_smp = 0;
    amigo_status st = arc_run(pl, 1, Tb, Tb, y0, y1, rec ? pl->p.n_nodes_burn : 0);
    if (st < 0) return st;
    if (xb) memcpy(xb, y1, 6 * sizeof(double));
    st = arc_run(pl, 0, Tb, tc, y1, y2, rec ? pl->p.n_nodes_coast : 0);
    if (st < 0) return st;
    double Ju[9], JT[3];
    for (int i = 0; i < 3; ++i) {
        F[i] = y2[i];
        for (int j = 0; j < 3; ++j) Ju[3 * i + j] = y2[6 + 6 * j + i];
        JT[i] = y2[6 + 18 + i];
    }
    /* dr/dw = Ju (I - u u^T) / Tb + JT u^T */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double acc = 0.0;
            for (int l = 0; l < 3; ++l) acc += Ju[3 * i + l] * ((l == j ? 1.0 : 0.0) - u[l] * u[j]);
            J[3 * i + j] = acc / Tb + JT[i] * u[j];
        }
    return AMIGO_OK;
}

/* Newton on x (3 unknowns): mode 0 ballistic (x = v0), 1 finite (x = w). Returns the initial miss. */
/* trust > 0: the unknowns may move at most trust |x| from the start; at that boundary the arc is
   evaluated there (samples recorded) and AMIGO_INFO_CLAMPED returned (the tube is then re-sampled) */
static amigo_status newton(amigo_planner *pl, int finite, const double r0[3], const double rt[3], double tof,
                           double x[3], int rec, double trust, double *miss0, double *miss, int *iters, double xb[6])
{
    double F[3], J[9], Ji[9], xx[3], xs[3];
    amigo_v3_copy(xx, x);
    amigo_v3_copy(xs, x);
    const double rad = trust * amigo_v3_norm(x);
    int clamped = 0;
    for (int it = 0;; ++it) {
        amigo_status st = finite ? run_finite(pl, r0, xx, tof, rec, F, J, xb)
                                 : run_ballistic(pl, r0, xx, tof, rec, F, J, NULL);
        if (st < 0) return st;
        double res[3];
        amigo_v3_sub(res, F, rt);
        double e = amigo_v3_norm(res);
        if (!isfinite(e)) return AMIGO_ERR_CONVERGENCE;
        if (it == 0 && miss0) *miss0 = e;
        if (e <= pl->p.newton_tol_m || clamped) {
            amigo_v3_copy(x, xx);
            if (miss) *miss = e;
            if (iters) *iters += it;
            return clamped ? AMIGO_INFO_CLAMPED : AMIGO_OK;
        }
        if (it >= pl->p.max_iter) return AMIGO_ERR_CONVERGENCE;
        if (amigo_m33_inv(Ji, J) == 0.0) return AMIGO_ERR_CONVERGENCE;
        double dx[3];
        amigo_m33_mul_v3(dx, Ji, res);
        double nd = amigo_v3_norm(dx), nx = amigo_v3_norm(xx), lim = pl->p.max_step_frac * nx;
        if (nd > lim && lim > 0.0) amigo_v3_scale(dx, lim / nd, dx);
        for (int i = 0; i < 3; ++i) xx[i] -= dx[i];
        if (!amigo_v3_isfinite(xx)) return AMIGO_ERR_CONVERGENCE;
        if (rad > 0.0) {
            double d[3];
            amigo_v3_sub(d, xx, xs);
            double nd2 = amigo_v3_norm(d);
            if (nd2 > rad) {
                amigo_v3_axpy(xx, xs, rad / nd2, d);
                clamped = 1;
            }
        }
    }
}

/* Newton with the tube fixed point (fast) or on the exact field */
static amigo_status solve(amigo_planner *pl, int finite, const double r0[3], const double rt[3], double tof,
                          double x[3], double *miss, int *iters, double xb[6])
{
    double xx[3];
    amigo_v3_copy(xx, x);
    if (!pl->p.fast) {
        pl->kind = MODEL_EXACT;
        amigo_status st = newton(pl, finite, r0, rt, tof, xx, 1, 0.0, NULL, miss, iters, xb);
        if (st == AMIGO_OK) amigo_v3_copy(x, xx);
        return st;
    }
    pl->kind = MODEL_STATIC; /* built by the caller (static_build) */
    amigo_status st = AMIGO_ERR_CONVERGENCE;
    for (int pass = 0; pass <= pl->p.max_tube_iter; ++pass) {
        double m0 = INFINITY;
        /* pass 0 on the static surrogate; then on tubes, within a trust region (the tube is accurate
           only near its reference path) */
        st = newton(pl, finite, r0, rt, tof, xx, 1, pass > 0 ? TUBE_TRUST : 0.0, &m0, miss, iters, xb);
        if (st < 0) break;
        if (pass > 0 && st == AMIGO_OK && m0 <= pl->p.tube_tol_m) {
            amigo_v3_copy(x, xx);
            return AMIGO_OK;
        }
        /* re-sample the exact field on the new path */
        st = tube_build(pl, pl->n_smp, pl->smp_t, (const double(*)[3])pl->smp_r, (const double(*)[3])pl->smp_v);
        if (st < 0) return st;
        st = AMIGO_ERR_CONVERGENCE;
    }
    if (st != AMIGO_ERR_CONVERGENCE) return st;
    /* the tube did not settle (e.g. long lobs far from the surrogate): Newton on the exact field from
       the start point (slow but robust) */
    pl->kind = MODEL_EXACT;
    amigo_v3_copy(xx, x);
    st = newton(pl, finite, r0, rt, tof, xx, 1, 0.0, NULL, miss, iters, xb);
    if (st == AMIGO_OK) amigo_v3_copy(x, xx);
    return st;
}

/* ------------------------------------------------------------------ create */

static amigo_status altitude_fn(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

static amigo_status compute_jcrit(amigo_planner *pl)
{
    /* rays in the equatorial plane through C, radii around the synchronous radius */
    double w2 = amigo_v3_dot(pl->omega, pl->omega);
    double req = cbrt(pl->gm / w2);
    const int nr = 10;
    int na = pl->p.n_crit_azimuths;
    double best = INFINITY;
    double pts[3 * 10];
    amigo_field_sample fs[10];
    for (int a = 0; a < na; ++a) {
        double ph = 2.0 * AMIGO_PI * a / na;
        for (int k = 0; k < nr; ++k) {
            double rr = req * (0.7 + 0.7 * k / (nr - 1));
            pts[3 * k] = pl->rC[0] + rr * cos(ph);
            pts[3 * k + 1] = pl->rC[1] + rr * sin(ph);
            pts[3 * k + 2] = pl->rC[2];
        }
        amigo_status st = amigo_polygrav_eval_batch(pl->g, (size_t)nr, pts, fs, 0);
        if (st < 0) return st;
        double V[10];
        int km = 0;
        for (int k = 0; k < nr; ++k) {
            double rr = req * (0.7 + 0.7 * k / (nr - 1));
            V[k] = -fs[k].U_m2ps2 - 0.5 * w2 * rr * rr;
            if (V[k] > V[km]) km = k;
        }
        double vmax = V[km];
        if (km > 0 && km < nr - 1) { /* parabola through the three samples */
            double den = V[km - 1] - 2.0 * V[km] + V[km + 1];
            if (den < 0.0) vmax = V[km] - 0.125 * (V[km + 1] - V[km - 1]) * (V[km + 1] - V[km - 1]) / den;
        }
        if (vmax < best) best = vmax;
    }
    pl->jcrit = best;
    return AMIGO_OK;
}

amigo_status amigo_planner_create(const amigo_planner_params *p, const amigo_polygrav *g, const amigo_bvh *b,
                                  amigo_planner **out)
{
    if (p == NULL || g == NULL || b == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (amigo_planner_params_validate(p) != AMIGO_OK) return AMIGO_ERR_PARAM;
    amigo_planner *pl = (amigo_planner *)calloc(1, sizeof *pl);
    if (pl == NULL) return AMIGO_ERR_NOMEM;
    pl->p = *p;
    pl->g = g;
    pl->b = b;
    pl->gm = amigo_polygrav_gm(g);
    amigo_polygrav_com(g, pl->rC);
    {
        double rv = cbrt(3.0 * amigo_polygrav_volume(g) / (4.0 * AMIGO_PI));
        pl->soft2 = 0.09 * rv * rv; /* softening length 0.3 x the volume-equivalent radius */
    }
    amigo_orbit_spin_from_period(p->period_s, pl->omega);
    pl->mdot = p->mass_flow ? p->thrust_N / (p->isp_s * AMIGO_PLANNER_G0) : 0.0;
    pl->burn.F = pl->burn_x.F = p->thrust_N;
    pl->burn.m0 = pl->burn_x.m0 = p->mass_kg;
    pl->burn.mdot = pl->burn_x.mdot = pl->mdot;
    amigo_orbit_params base = amigo_orbit_params_default();
    amigo_v3_copy(base.omega_AN_A_radps, pl->omega);
    amigo_v3_copy(base.r_CO_A_m, pl->rC);
    pl->op_mc = base;
    pl->op_mc.field.eval = model_eval;
    pl->op_mc.field.ctx = pl;
    pl->op_mb = pl->op_mc;
    pl->op_mb.extra = thrust_extra;
    pl->op_mb.extra_user = &pl->burn;
    pl->op_ec = base;
    pl->op_ec.field = amigo_polygrav_field(g);
    pl->op_eb = pl->op_ec;
    pl->op_eb.extra = thrust_extra;
    pl->op_eb.extra_user = &pl->burn_x;
    amigo_ode_params q = amigo_ode_params_default();
    q.n = ARC_N;
    q.rtol = p->rtol;
    q.atol = p->atol;
    amigo_status st = amigo_ode_create(&q, arc_rhs, NULL, NULL, pl, &pl->ode);
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    o.rtol = p->rtol;
    o.atol = p->atol;
    o.altitude = altitude_fn;
    o.altitude_ctx = b;
    if (st == AMIGO_OK) st = amigo_orbit_prop_create(&pl->op_ec, &o, &pl->prop_c);
    if (st == AMIGO_OK) st = amigo_orbit_prop_create(&pl->op_eb, &o, &pl->prop_b);
    pl->jcrit = NAN;
    if (st == AMIGO_OK && p->jacobi_guard) st = compute_jcrit(pl); /* ~240 exact evaluations: only when used */
    if (st != AMIGO_OK) {
        amigo_planner_destroy(pl);
        return st == AMIGO_ERR_NOMEM ? st : (st == AMIGO_ERR_PARAM ? st : AMIGO_ERR_INTEGRATOR);
    }
    *out = pl;
    return AMIGO_OK;
}

void amigo_planner_destroy(amigo_planner *pl)
{
    if (pl == NULL) return;
    amigo_orbit_prop_destroy(pl->prop_b);
    amigo_orbit_prop_destroy(pl->prop_c);
    amigo_ode_destroy(pl->ode);
    free(pl);
}

double amigo_planner_jacobi_crit(const amigo_planner *pl) { return pl ? pl->jcrit : NAN; }

static amigo_status esc_speed(const amigo_planner *pl, const double r[3], double *v, double *U)
{
    amigo_field_sample s;
    amigo_status st = amigo_polygrav_eval(pl->g, r, &s);
    if (st < 0) return st;
    double rho[3], wxr[3];
    amigo_v3_sub(rho, r, pl->rC);
    amigo_v3_cross(wxr, pl->omega, rho);
    double e = 2.0 * (pl->jcrit + s.U_m2ps2 + 0.5 * amigo_v3_dot(wxr, wxr));
    *v = e > 0.0 ? sqrt(e) : 0.0;
    if (U) *U = s.U_m2ps2;
    return AMIGO_OK;
}

amigo_status amigo_planner_escape_speed(const amigo_planner *pl, const double r_PO_A_m[3], double *v_mps)
{
    if (pl == NULL || r_PO_A_m == NULL || v_mps == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    if (isnan(pl->jcrit)) return AMIGO_ERR_STATE;
    return esc_speed(pl, r_PO_A_m, v_mps, NULL);
}

amigo_status amigo_planner_project(const amigo_planner *pl, const double r_PO_A_m[3], amigo_surface_point *out)
{
    if (pl == NULL || r_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r_PO_A_m)) return AMIGO_ERR_NONFINITE;
    return amigo_surface_closest(pl->b, r_PO_A_m, out);
}

/* escape guard at state (r, v) (see planner.h): AMIGO_ERR_ESCAPE or OK; ratio = inertial speed / sqrt(2U) */
static amigo_status escape_check(const amigo_planner *pl, const double r[3], const double v[3], double *ratio)
{
    double ve, U;
    amigo_status st = esc_speed(pl, r, &ve, &U);
    if (st < 0) return st;
    double rho[3], wxr[3], vn[3];
    amigo_v3_sub(rho, r, pl->rC);
    amigo_v3_cross(wxr, pl->omega, rho);
    amigo_v3_add(vn, v, wxr);
    *ratio = amigo_v3_norm(vn) / sqrt(2.0 * U);
    if (!(*ratio <= pl->p.escape_speed_frac)) return AMIGO_ERR_ESCAPE;
    if (pl->p.jacobi_guard && !(amigo_v3_norm(v) <= pl->p.escape_speed_frac * ve)) return AMIGO_ERR_ESCAPE;
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ ballistic */

typedef struct hop_geom {
    amigo_surface_point s0, st;
    double d, g, tof_ref;
} hop_geom;

static amigo_status geom(amigo_planner *pl, const double r0[3], const double rt[3], hop_geom *h)
{
    if (!amigo_v3_isfinite(r0) || !amigo_v3_isfinite(rt)) return AMIGO_ERR_NONFINITE;
    amigo_status st = amigo_surface_closest(pl->b, r0, &h->s0);
    if (st == AMIGO_OK) st = amigo_surface_closest(pl->b, rt, &h->st);
    if (st < 0) return st;
    double dd[3];
    amigo_v3_sub(dd, h->st.p_PO_A_m, h->s0.p_PO_A_m);
    h->d = amigo_v3_norm(dd);
    if (!(h->d > 1e-3)) return AMIGO_ERR_RANGE;
    double a[3], zero[3] = {0.0, 0.0, 0.0};
    amigo_field_sample s;
    pl->kind = MODEL_EXACT;
    st = amigo_orbit_accel(&pl->op_ec, 0.0, h->s0.p_PO_A_m, zero, a, &s);
    if (st < 0) return st;
    h->g = amigo_v3_norm(a);
    h->tof_ref = sqrt(2.0 * h->d / h->g);
    return static_build(pl, h->s0.p_PO_A_m, h->s0.n_A, h->st.p_PO_A_m, h->st.n_A);
}

/* uniform-gravity initial guess v0 = d/tof - a tof / 2 (a = effective gravity at launch) */
static void guess_v0(const amigo_planner *pl, const hop_geom *h, double tof, double v0[3])
{
    double a[3], zero[3] = {0.0, 0.0, 0.0};
    amigo_field_sample s;
    if (amigo_polygrav_eval(pl->g, h->s0.p_PO_A_m, &s) != AMIGO_OK) memset(&s, 0, sizeof s);
    double rho[3], wxr[3], wxwxr[3];
    amigo_v3_sub(rho, h->s0.p_PO_A_m, pl->rC);
    amigo_v3_cross(wxr, pl->omega, rho);
    amigo_v3_cross(wxwxr, pl->omega, wxr);
    for (int i = 0; i < 3; ++i) a[i] = s.g_A_mps2[i] - wxwxr[i];
    (void)zero;
    for (int i = 0; i < 3; ++i) v0[i] = (h->st.p_PO_A_m[i] - h->s0.p_PO_A_m[i]) / tof - 0.5 * a[i] * tof;
}

static double angle_to(const double a[3], const double n[3])
{
    double c = amigo_v3_dot(a, n) / (amigo_v3_norm(a) * amigo_v3_norm(n));
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    return acos(c);
}

/* impulsive solve on the current settings; static-only when stat = 1 (tof scan) */
static amigo_status ballistic_solve(amigo_planner *pl, const hop_geom *h, double tof, int stat, double v0[3],
                                    double *miss, int *iters)
{
    double x[3];
    guess_v0(pl, h, tof, x);
    amigo_status st;
    if (stat) {
        pl->kind = MODEL_STATIC;
        st = newton(pl, 0, h->s0.p_PO_A_m, h->st.p_PO_A_m, tof, x, 0, 0.0, NULL, miss, iters, NULL);
    } else {
        st = solve(pl, 0, h->s0.p_PO_A_m, h->st.p_PO_A_m, tof, x, miss, iters, NULL);
    }
    if (st == AMIGO_OK) amigo_v3_copy(v0, x);
    return st;
}

static amigo_status ballistic_constraints(const amigo_planner *pl, const hop_geom *h, const double v0[3],
                                          double *cone, double *ratio)
{
    *cone = angle_to(v0, h->s0.n_A);
    amigo_status st = escape_check(pl, h->s0.p_PO_A_m, v0, ratio);
    if (st < 0) return st;
    if (*cone > pl->p.cone_half_angle_rad) return AMIGO_ERR_UNREACHABLE;
    return AMIGO_OK;
}

amigo_status amigo_planner_ballistic(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                     double tof_s, amigo_planner_ballistic_result *out)
{
    if (pl == NULL || r0_PO_A_m == NULL || rt_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(tof_s)) return AMIGO_ERR_NONFINITE;
    if (!(tof_s > 0.0)) return AMIGO_ERR_RANGE;
    hop_geom h;
    amigo_status st = geom(pl, r0_PO_A_m, rt_PO_A_m, &h);
    if (st < 0) return st;
    double v0[3], miss = NAN, cone, ratio;
    int it = 0;
    st = ballistic_solve(pl, &h, tof_s, 0, v0, &miss, &it);
    if (st < 0) return st;
    st = ballistic_constraints(pl, &h, v0, &cone, &ratio);
    if (st < 0) return st;
    amigo_planner_ballistic_result r;
    amigo_v3_copy(r.launch_A_m, h.s0.p_PO_A_m);
    amigo_v3_copy(r.target_A_m, h.st.p_PO_A_m);
    amigo_v3_copy(r.v0_A_mps, v0);
    r.tof_s = tof_s;
    r.dv_mps = amigo_v3_norm(v0);
    r.cone_angle_rad = cone;
    r.escape_ratio = ratio;
    r.miss_m = miss;
    r.iterations = it;
    *out = r;
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ tof trade */

static amigo_status trade_eval(amigo_planner *pl, const hop_geom *h, double tof, double *dv, double v0[3])
{
    double v[3], miss, cone, ratio;
    int it = 0;
    amigo_status st = ballistic_solve(pl, h, tof, 1, v, &miss, &it);
    if (st == AMIGO_ERR_CONVERGENCE) return st;
    if (st < 0) return st;
    *dv = amigo_v3_norm(v);
    if (v0) amigo_v3_copy(v0, v);
    return ballistic_constraints(pl, h, v, &cone, &ratio);
}

amigo_status amigo_planner_dv_trade(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                    double tof_min_s, double tof_max_s, size_t n, amigo_planner_trade_point *out)
{
    if (pl == NULL || r0_PO_A_m == NULL || rt_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(tof_min_s) || !isfinite(tof_max_s)) return AMIGO_ERR_NONFINITE;
    if (n < 2) return AMIGO_ERR_RANGE;
    int dflt = tof_min_s == 0.0 && tof_max_s == 0.0;
    if (!dflt && !(tof_min_s > 0.0 && tof_max_s > tof_min_s)) return AMIGO_ERR_RANGE;
    hop_geom h;
    amigo_status st = geom(pl, r0_PO_A_m, rt_PO_A_m, &h);
    if (st < 0) return st;
    double lo = dflt ? pl->p.tof_min_frac * h.tof_ref : tof_min_s;
    double hi = dflt ? pl->p.tof_max_frac * h.tof_ref : tof_max_s;
    for (size_t k = 0; k < n; ++k) {
        double tof = lo * pow(hi / lo, (double)k / (double)(n - 1)), dv = NAN;
        amigo_status s = trade_eval(pl, &h, tof, &dv, NULL);
        if (s == AMIGO_ERR_INTEGRATOR || s == AMIGO_ERR_NOMEM) return s;
        out[k].tof_s = tof;
        out[k].dv_mps = (s == AMIGO_OK || s == AMIGO_ERR_UNREACHABLE || s == AMIGO_ERR_ESCAPE) ? dv : NAN;
        out[k].status = s;
    }
    return AMIGO_OK;
}

/* least-Delta-v feasible tof: scan then golden section. Returns the failure of the scan when none. */
/* alt: up to n_alt_max other feasible scan tofs, by increasing Delta-v (fallbacks when the best one
   fails a check of the flown path, e.g. terrain: a higher lob may clear it) */
static amigo_status choose_tof(amigo_planner *pl, const hop_geom *h, double *tof_out, double *alt, int n_alt_max,
                               int *n_alt)
{
    int n = pl->p.n_tof_scan;
    double lo = pl->p.tof_min_frac * h->tof_ref, hi = pl->p.tof_max_frac * h->tof_ref;
    double best = INFINITY;
    int kb = -1, n_esc = 0, n_conv = 0;
    double tofs[200], dvs[200];
    for (int k = 0; k < n; ++k) {
        tofs[k] = lo * pow(hi / lo, (double)k / (n - 1));
        double dv = NAN;
        amigo_status s = trade_eval(pl, h, tofs[k], &dv, NULL);
        if (s == AMIGO_ERR_INTEGRATOR) return s;
        dvs[k] = s == AMIGO_OK ? dv : INFINITY;
        if (s == AMIGO_ERR_ESCAPE) ++n_esc;
        if (s == AMIGO_ERR_CONVERGENCE) ++n_conv;
        if (s == AMIGO_OK && dv < best) {
            best = dv;
            kb = k;
        }
    }
    if (kb < 0) return n_esc > 0 ? AMIGO_ERR_ESCAPE : (n_conv == n ? AMIGO_ERR_CONVERGENCE : AMIGO_ERR_UNREACHABLE);
    /* golden section on log tof between the neighbours (feasible ones) */
    double a = log(tofs[kb > 0 ? kb - 1 : kb]), b = log(tofs[kb < n - 1 ? kb + 1 : kb]);
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - gr * (b - a), d = a + gr * (b - a), fc, fd;
    if (trade_eval(pl, h, exp(c), &fc, NULL) != AMIGO_OK) fc = INFINITY;
    if (trade_eval(pl, h, exp(d), &fd, NULL) != AMIGO_OK) fd = INFINITY;
    double xb = log(tofs[kb]), fb = dvs[kb];
    for (int it = 0; it < 12 && b - a > 1e-3; ++it) {
        if (fc < fd) {
            b = d; d = c; fd = fc;
            c = b - gr * (b - a);
            if (trade_eval(pl, h, exp(c), &fc, NULL) != AMIGO_OK) fc = INFINITY;
        } else {
            a = c; c = d; fc = fd;
            d = a + gr * (b - a);
            if (trade_eval(pl, h, exp(d), &fd, NULL) != AMIGO_OK) fd = INFINITY;
        }
        if (fc < fb) { fb = fc; xb = c; }
        if (fd < fb) { fb = fd; xb = d; }
    }
    *tof_out = exp(xb);
    *n_alt = 0;
    dvs[kb] = INFINITY;
    while (*n_alt < n_alt_max) {
        int km = -1;
        for (int k = 0; k < n; ++k)
            if (dvs[k] < INFINITY && (km < 0 || dvs[k] < dvs[km])) km = k;
        if (km < 0) break;
        alt[(*n_alt)++] = tofs[km];
        dvs[km] = INFINITY;
    }
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ exact check */

/* propagate an exact arc in sample steps, terrain-check the samples; stops at impact */
static amigo_status exact_arc(amigo_planner *pl, amigo_orbit_prop *pr, const double r0[3], const double v0[3],
                              double t_end, double t_mark, double r_mark[3], double *t_hit, double r1[3],
                              double v1[3], int *impact, size_t *ns)
{
    amigo_status st = amigo_orbit_prop_reset(pr, 0.0, r0, v0);
    if (st < 0) return AMIGO_ERR_INTEGRATOR;
    double t = 0.0, r[3], v[3];
    amigo_v3_copy(r, r0);
    amigo_v3_copy(v, v0);
    int marked = t_mark <= 0.0;
    if (marked && r_mark) amigo_v3_copy(r_mark, r0);
    *impact = 0;
    while (t < t_end) {
        double tn = t + pl->p.terrain_sample_s;
        if (!marked && tn > t_mark) tn = t_mark;
        if (tn > t_end) tn = t_end;
        double tr;
        st = amigo_orbit_prop_advance(pr, tn, &tr, r, v, NULL);
        if (st < 0) return AMIGO_ERR_INTEGRATOR;
        if (*ns < MAX_SAMPLES) amigo_v3_copy(pl->chk[(*ns)++], r);
        t = tr;
        if (st == AMIGO_INFO_EVENT) {
            *impact = 1;
            break;
        }
        if (!marked && t >= t_mark) {
            marked = 1;
            if (r_mark) amigo_v3_copy(r_mark, r);
        }
    }
    if (!marked && r_mark) amigo_v3_copy(r_mark, r);
    *t_hit = t;
    amigo_v3_copy(r1, r);
    amigo_v3_copy(v1, v);
    return AMIGO_OK;
}

static amigo_status terrain_check(amigo_planner *pl, size_t ns, const double r0[3], const double rt[3],
                                  double *min_clear)
{
    double mc = NAN;
    const double e = pl->p.terrain_end_m;
    int prev_ok = 0;
    for (size_t k = 0; k < ns; ++k) {
        double d0[3], d1[3];
        amigo_v3_sub(d0, pl->chk[k], r0);
        amigo_v3_sub(d1, pl->chk[k], rt);
        int inner = amigo_v3_norm(d0) > e && amigo_v3_norm(d1) > e;
        if (inner) {
            double h;
            amigo_status st = amigo_surface_signed_distance(pl->b, pl->chk[k], &h);
            if (st < 0) return st;
            if (!(mc <= h)) mc = h;
            if (h < pl->p.terrain_clearance_m) {
                *min_clear = mc;
                return AMIGO_ERR_TERRAIN;
            }
            if (prev_ok) {
                double dir[3];
                amigo_v3_sub(dir, pl->chk[k], pl->chk[k - 1]);
                double len = amigo_v3_normalize(dir);
                int hit = 0;
                if (len > 0.0) {
                    st = amigo_surface_raycast(pl->b, pl->chk[k - 1], dir, len, &hit, NULL, NULL);
                    if (st < 0) return st;
                }
                if (hit) {
                    *min_clear = mc;
                    return AMIGO_ERR_TERRAIN;
                }
            }
        }
        prev_ok = inner;
    }
    *min_clear = mc;
    return AMIGO_OK;
}

amigo_status amigo_planner_fly_burn(amigo_planner *pl, const double r0_PO_A_m[3], const double burn_dir_A[3],
                                    double burn_s, double r_A_m[3], double v_A_mps[3])
{
    if (pl == NULL || r0_PO_A_m == NULL || burn_dir_A == NULL || r_A_m == NULL || v_A_mps == NULL)
        return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(r0_PO_A_m) || !amigo_v3_isfinite(burn_dir_A) || !isfinite(burn_s))
        return AMIGO_ERR_NONFINITE;
    double u[3];
    amigo_v3_copy(u, burn_dir_A);
    if (!(amigo_v3_normalize(u) > 0.0) || !(burn_s > 0.0)) return AMIGO_ERR_RANGE;
    amigo_v3_copy(pl->burn_x.u, u);
    double zero[3] = {0.0, 0.0, 0.0}, th, r[3], v[3];
    int imp;
    size_t ns = 0;
    amigo_status st = exact_arc(pl, pl->prop_b, r0_PO_A_m, zero, burn_s, 0.0, NULL, &th, r, v, &imp, &ns);
    if (st < 0) return st;
    if (imp) return AMIGO_ERR_TERRAIN;
    amigo_v3_copy(r_A_m, r);
    amigo_v3_copy(v_A_mps, v);
    return AMIGO_OK;
}

/* ------------------------------------------------------------------ finite hop */

static void burn_budget(const amigo_planner *pl, double Tb, double *dv, double *prop)
{
    *prop = pl->p.thrust_N * Tb / (pl->p.isp_s * AMIGO_PLANNER_G0);
    if (pl->p.mass_flow)
        *dv = pl->p.isp_s * AMIGO_PLANNER_G0 * log(pl->p.mass_kg / (pl->p.mass_kg - pl->mdot * Tb));
    else
        *dv = pl->p.thrust_N * Tb / pl->p.mass_kg;
}

static amigo_status hop_plan(amigo_planner *pl, const hop_geom *h, double tof_in, amigo_planner_hop *out)
{
    const double *r0 = h->s0.p_PO_A_m, *rt = h->st.p_PO_A_m;
    amigo_status st;
    double tof = tof_in;
    /* impulsive guess on the static surrogate, constraints checked */
    double v0[3], dv_imp, ratio;
    int iters = 0;
    st = trade_eval(pl, h, tof, &dv_imp, v0);
    if (st < 0) return st;
    /* finite burn: w = Tb u, coast tc */
    double a_T = pl->p.thrust_N / pl->p.mass_kg;
    double Tb = dv_imp / a_T;
    double tc = tof - 0.5 * Tb;
    if (!(tc > 0.05 * tof)) tc = 0.05 * tof;
    double w[3], xb[6], miss = NAN;
    amigo_v3_scale(w, Tb / dv_imp, v0);
    st = solve(pl, 1, r0, rt, tc, w, &miss, &iters, xb);
    if (st < 0) return st;
    Tb = amigo_v3_norm(w);
    double u[3];
    amigo_v3_scale(u, 1.0 / Tb, w);
    /* constraints: cone, lift-off, actuators */
    if (angle_to(u, h->s0.n_A) > pl->p.cone_half_angle_rad) return AMIGO_ERR_UNREACHABLE;
    {
        double a[3], zero[3] = {0.0, 0.0, 0.0};
        amigo_field_sample s;
        st = amigo_orbit_accel(&pl->op_ec, 0.0, r0, zero, a, &s);
        if (st < 0) return st;
        if (!(a_T * amigo_v3_dot(u, h->s0.n_A) > -amigo_v3_dot(a, h->s0.n_A))) return AMIGO_ERR_UNREACHABLE;
    }
    double dv, prop;
    if (Tb > pl->p.burn_max_s || (pl->p.mass_flow && pl->mdot * Tb >= pl->p.mass_kg)) return AMIGO_ERR_UNREACHABLE;
    burn_budget(pl, Tb, &dv, &prop);
    if (prop > pl->p.propellant_kg) return AMIGO_ERR_UNREACHABLE;
    /* escape guard at burn end (model state) */
    st = escape_check(pl, xb, xb + 3, &ratio);
    if (st < 0) return st;

    amigo_planner_hop o;
    memset(&o, 0, sizeof o);
    amigo_v3_copy(o.launch_A_m, r0);
    amigo_v3_copy(o.launch_n_A, h->s0.n_A);
    amigo_v3_copy(o.target_A_m, rt);
    o.impulsive_dv_mps = dv_imp;
    o.impulsive_tof_s = tof;
    o.min_clearance_m = NAN;
    double rb[3], vb[3], land[3];
    amigo_v3_copy(rb, xb);
    amigo_v3_copy(vb, xb + 3);
    double t_land = tc;
    amigo_v3_copy(land, rt);
    if (pl->p.verify) {
        for (int pol = 0;; ++pol) {
            size_t ns = 0;
            double th, zero[3] = {0.0, 0.0, 0.0}, rtc[3], vv[3];
            int imp;
            amigo_v3_copy(pl->burn_x.u, u);
            st = exact_arc(pl, pl->prop_b, r0, zero, Tb, 0.0, NULL, &th, rb, vb, &imp, &ns);
            if (st < 0) return st;
            if (imp) return AMIGO_ERR_TERRAIN;
            st = exact_arc(pl, pl->prop_c, rb, vb, 2.0 * tc + 600.0, tc, rtc, &t_land, land, vv, &imp, &ns);
            if (st < 0) return st;
            if (!imp) return AMIGO_ERR_UNREACHABLE; /* never comes down within the time window */
            double e[3];
            amigo_v3_sub(e, land, rt);
            double err = amigo_v3_norm(e);
            if (err > pl->p.terrain_end_m && t_land < tc) return AMIGO_ERR_TERRAIN; /* an earlier crossing */
            st = terrain_check(pl, ns, r0, rt, &o.min_clearance_m);
            if (st < 0) return st;
            if (err <= pl->p.land_tol_m) break;
            if (pol >= pl->p.max_polish) return AMIGO_ERR_CONVERGENCE;
            /* Newton correction with the model Jacobian on the exact miss at t = tc */
            double F[3], J[9], Ji[9], res[3], dw[3], xbm[6];
            st = run_finite(pl, r0, w, tc, 0, F, J, xbm);
            if (st < 0) return st;
            amigo_v3_sub(res, rtc, rt);
            if (amigo_m33_inv(Ji, J) == 0.0) return AMIGO_ERR_CONVERGENCE;
            amigo_m33_mul_v3(dw, Ji, res);
            for (int i = 0; i < 3; ++i) w[i] -= dw[i];
            Tb = amigo_v3_norm(w);
            amigo_v3_scale(u, 1.0 / Tb, w);
            ++iters;
        }
        st = escape_check(pl, rb, vb, &ratio);
        if (st < 0) return st;
        if (angle_to(u, h->s0.n_A) > pl->p.cone_half_angle_rad) return AMIGO_ERR_UNREACHABLE;
        burn_budget(pl, Tb, &dv, &prop);
        if (Tb > pl->p.burn_max_s || prop > pl->p.propellant_kg) return AMIGO_ERR_UNREACHABLE;
        o.verified = 1;
    } else {
        /* no exact check: terrain test on the Newton model's sampled path (tube nodes) */
        size_t ns = pl->n_smp < MAX_SAMPLES ? pl->n_smp : MAX_SAMPLES;
        for (size_t k = 0; k < ns; ++k) amigo_v3_copy(pl->chk[k], pl->smp_r[k]);
        st = terrain_check(pl, ns, r0, rt, &o.min_clearance_m);
        if (st < 0) return st;
    }
    amigo_v3_copy(o.burn_dir_A, u);
    o.burn_s = Tb;
    amigo_v3_copy(o.burn_end_r_A_m, rb);
    amigo_v3_copy(o.burn_end_v_A_mps, vb);
    o.tof_s = t_land;
    amigo_v3_copy(o.landing_A_m, land);
    double e[3];
    amigo_v3_sub(e, land, rt);
    o.landing_error_m = pl->p.verify ? amigo_v3_norm(e) : miss;
    o.dv_mps = dv;
    o.propellant_kg = prop;
    {
        double cj;
        st = amigo_orbit_jacobi(&pl->op_ec, rb, vb, &cj);
        if (st < 0) return st;
        o.jacobi_m2ps2 = cj;
    }
    o.escape_ratio = ratio;
    o.iterations = iters;
    *out = o;
    return AMIGO_OK;
}

amigo_status amigo_planner_hop_plan(amigo_planner *pl, const double r0_PO_A_m[3], const double rt_PO_A_m[3],
                                    double tof_s, amigo_planner_hop *out)
{
    if (pl == NULL || r0_PO_A_m == NULL || rt_PO_A_m == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (!isfinite(tof_s)) return AMIGO_ERR_NONFINITE;
    if (tof_s < 0.0) return AMIGO_ERR_RANGE;
    hop_geom h;
    amigo_status st = geom(pl, r0_PO_A_m, rt_PO_A_m, &h);
    if (st < 0) return st;
    if (tof_s > 0.0) return hop_plan(pl, &h, tof_s, out);
    double tof, alt[AMIGO_PLANNER_TOF_FALLBACKS];
    int n_alt = 0;
    st = choose_tof(pl, &h, &tof, alt, AMIGO_PLANNER_TOF_FALLBACKS, &n_alt);
    if (st < 0) return st;
    amigo_status first = hop_plan(pl, &h, tof, out);
    if (first != AMIGO_ERR_TERRAIN && first != AMIGO_ERR_UNREACHABLE && first != AMIGO_ERR_CONVERGENCE) return first;
    for (int k = 0; k < n_alt; ++k) {
        st = hop_plan(pl, &h, alt[k], out);
        if (st == AMIGO_OK) return st;
    }
    return first;
}

/* ------------------------------------------------------------------ routes */

amigo_status amigo_planner_route(amigo_planner *pl, size_t n_points, const double *points_A_m, double tof_s,
                                 double *projected_A_m, size_t max_legs, amigo_planner_hop *legs, size_t *n_legs,
                                 int *failed_leg)
{
    if (pl == NULL || points_A_m == NULL || legs == NULL || n_legs == NULL) return AMIGO_ERR_NULL;
    if (n_points < 2 || tof_s < 0.0) return AMIGO_ERR_RANGE;
    if (!isfinite(tof_s)) return AMIGO_ERR_NONFINITE;
    for (size_t i = 0; i < 3 * n_points; ++i)
        if (!isfinite(points_A_m[i])) return AMIGO_ERR_NONFINITE;
    if (failed_leg) *failed_leg = -1;
    /* count the hops first (capacity) */
    size_t nl = 0;
    double prev[3];
    amigo_surface_point sp;
    amigo_status st = amigo_surface_closest(pl->b, points_A_m, &sp);
    if (st < 0) return st;
    amigo_v3_copy(prev, sp.p_PO_A_m);
    for (size_t i = 1; i < n_points; ++i) {
        st = amigo_surface_closest(pl->b, points_A_m + 3 * i, &sp);
        if (st < 0) return st;
        double d[3];
        amigo_v3_sub(d, sp.p_PO_A_m, prev);
        double len = amigo_v3_norm(d);
        if (!(len > 1e-3)) return AMIGO_ERR_RANGE;
        nl += (size_t)ceil(len / pl->p.max_hop_m);
        amigo_v3_copy(prev, sp.p_PO_A_m);
    }
    if (nl > max_legs) return AMIGO_ERR_CAPACITY;
    size_t k = 0;
    st = amigo_surface_closest(pl->b, points_A_m, &sp);
    if (st < 0) return st;
    amigo_v3_copy(prev, sp.p_PO_A_m);
    if (projected_A_m) amigo_v3_copy(projected_A_m, prev);
    for (size_t i = 1; i < n_points; ++i) {
        amigo_surface_point se;
        st = amigo_surface_closest(pl->b, points_A_m + 3 * i, &se);
        if (st < 0) return st;
        if (projected_A_m) amigo_v3_copy(projected_A_m + 3 * i, se.p_PO_A_m);
        double d[3], a[3];
        amigo_v3_sub(d, se.p_PO_A_m, prev);
        amigo_v3_copy(a, prev);
        int m = (int)ceil(amigo_v3_norm(d) / pl->p.max_hop_m);
        for (int j = 1; j <= m; ++j) {
            double q[3];
            if (j == m) {
                amigo_v3_copy(q, se.p_PO_A_m);
            } else {
                double c[3];
                amigo_v3_axpy(c, a, (double)j / m, d);
                amigo_surface_point sq;
                st = amigo_surface_closest(pl->b, c, &sq);
                if (st < 0) return st;
                amigo_v3_copy(q, sq.p_PO_A_m);
            }
            st = amigo_planner_hop_plan(pl, prev, q, tof_s, &legs[k]);
            if (st < 0) {
                if (failed_leg) *failed_leg = (int)k;
                return st;
            }
            ++k;
            amigo_v3_copy(prev, q);
        }
    }
    *n_legs = k;
    return AMIGO_OK;
}

amigo_status amigo_planner_hop_path(amigo_planner *pl, const amigo_planner_hop *hop, size_t n, double *t_s,
                                    double *r_A_m)
{
    if (pl == NULL || hop == NULL || t_s == NULL || r_A_m == NULL) return AMIGO_ERR_NULL;
    if (n < 2) return AMIGO_ERR_RANGE;
    if (!amigo_v3_isfinite(hop->launch_A_m) || !amigo_v3_isfinite(hop->burn_dir_A) || !isfinite(hop->burn_s) ||
        !isfinite(hop->tof_s))
        return AMIGO_ERR_NONFINITE;
    if (!(hop->burn_s > 0.0) || !(hop->tof_s >= 0.0)) return AMIGO_ERR_RANGE;
    double T = hop->burn_s + hop->tof_s, zero[3] = {0.0, 0.0, 0.0}, r[3], v[3], tr;
    amigo_v3_copy(pl->burn_x.u, hop->burn_dir_A);
    amigo_v3_normalize(pl->burn_x.u);
    amigo_status st = amigo_orbit_prop_reset(pl->prop_b, 0.0, hop->launch_A_m, zero);
    if (st < 0) return AMIGO_ERR_INTEGRATOR;
    int coast = 0;
    amigo_v3_copy(r, hop->launch_A_m);
    amigo_v3_copy(v, zero);
    for (size_t k = 0; k < n; ++k) {
        double tk = T * (double)k / (double)(n - 1);
        if (!coast && tk > hop->burn_s) {
            st = amigo_orbit_prop_advance(pl->prop_b, hop->burn_s, &tr, r, v, NULL);
            if (st < 0) return AMIGO_ERR_INTEGRATOR;
            st = amigo_orbit_prop_reset(pl->prop_c, hop->burn_s, r, v);
            if (st < 0) return AMIGO_ERR_INTEGRATOR;
            coast = 1;
        }
        if (k > 0) {
            st = amigo_orbit_prop_advance(coast ? pl->prop_c : pl->prop_b, tk, &tr, r, v, NULL);
            if (st < 0) return AMIGO_ERR_INTEGRATOR;
        }
        t_s[k] = tk;
        amigo_v3_copy(r_A_m + 3 * k, r);
    }
    return AMIGO_OK;
}
