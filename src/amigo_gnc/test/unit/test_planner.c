/* Unit tests of planner.h (paper "Ballistic hopping", eq 1, Figure 9; issue 5 "Done when").
 *
 * References:
 * - Independent re-propagation: every planned hop is re-flown here with amigo_dynamics' orbit
 *   propagator (amigo_orbit_propagate, exact polyhedron, the code `./amigo propagate --stop-on-impact`
 *   runs): the burn with this file's own thrust callback (F / (m0 - mdot t) along the plan's
 *   direction, constant in asteroid_fixed) from rest at the launch point, then the coast from the
 *   burn-end state to the first downward crossing of the surface (signed distance root). The landing
 *   must be within 0.25 m of the target (the requirement; the planner itself aims at
 *   land_tol_m = 0.05 m). The re-flown burn end must equal the plan's burn end to 1e-6 m / 1e-9 m/s
 *   (same propagator and tolerances, different callback: only round-off and CVODE's tolerance
 *   1e-10 separate them).
 * - Direct exact Newton (fast = 0, Newton on the exact field) against the tube model (fast = 1) on
 *   the coarse 1622-face Itokawa: the same impulsive launch velocity to 1e-4 relative (the tube
 *   fixed point stops at a 2 mm landing change; the Newton tolerance is 0.1 mm on ~30 m hops, so the
 *   velocities agree to ~1e-5 relative; 1e-4 leaves margin and still fails on a wrong gradient).
 * - Closed forms: propellant = F Tb / (Isp g0), Delta-v = Isp g0 ln(m0 / (m0 - mdot Tb)) (rocket
 *   equation), 1e-12 relative (same formula, different evaluation order).
 * - Constructed geometry: a prism with a 40 m ridge between launch and target (terrain refusal; a
 *   high lob over it must pass), hops requiring more than the escape speed (escape refusal).
 * - Default mass: robot.c's copy of the URDF robot's (drift-checked there against urdf/amigo.urdf) and
 *   the URDF's 1.0655 kg to 0.1 g.
 * Full meshes (49152-face Itokawa, 14744-face Bennu) are used for the landing tests: each hop plans
 * in < 1 s and re-propagates in < 1 s here.
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_check.h"
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/planner.h"

#define LAND_TOL_M 0.25

typedef struct world {
    amigo_shape s;
    amigo_polygrav *g;
    amigo_bvh *b;
    amigo_planner *pl;
    amigo_planner_params pp;
    double period_s;
} world;

static void world_make(world *w, const amigo_shape *s, double density, double period_s, const amigo_planner_params *pp)
{
    ck_assert_int_eq(amigo_polygrav_create(s, density, &w->g), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_create(s, &w->b), AMIGO_OK);
    w->pp = pp ? *pp : amigo_planner_params_default();
    w->pp.period_s = period_s;
    w->period_s = period_s;
    ck_assert_int_eq(amigo_planner_create(&w->pp, w->g, w->b, &w->pl), AMIGO_OK);
}

static void world_body(world *w, const char *name, const amigo_planner_params *pp)
{
    const amigo_body_info *bi = amigo_body_find(name);
    ck_assert_ptr_nonnull(bi);
    ck_assert_int_eq(amigo_body_load_shape(bi, NULL, &w->s, NULL), AMIGO_OK);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&w->s, bi->gm_m3s2, &rho), AMIGO_OK);
    world_make(w, &w->s, rho, bi->period_s, pp);
}

static void world_free(world *w)
{
    amigo_planner_destroy(w->pl);
    amigo_bvh_destroy(w->b);
    amigo_polygrav_destroy(w->g);
    amigo_shape_free(&w->s);
}

/* surface point hit by a ray from far away along -dir through the point c + 2000 dir */
static void surf_point(const world *w, const double c[3], const double dir[3], double out[3])
{
    double d[3], o[3], m[3];
    amigo_v3_copy(d, dir);
    amigo_v3_normalize(d);
    amigo_v3_axpy(o, c, 2000.0, d);
    amigo_v3_scale(m, -1.0, d);
    int hit = 0;
    double t;
    ck_assert_int_eq(amigo_surface_raycast(w->b, o, m, 4000.0, &hit, &t, NULL), AMIGO_OK);
    ck_assert_int_eq(hit, 1);
    amigo_v3_axpy(out, o, t, m);
}

/* top of the body at (x, y) */
static void top(const world *w, double x, double y, double out[3])
{
    double c[3] = {x, y, 0.0}, d[3] = {0.0, 0.0, 1.0};
    surf_point(w, c, d, out);
}

/* radial surface point at latitude/longitude [deg] seen from the centre of mass */
static void radial(const world *w, double lat_deg, double lon_deg, double out[3])
{
    double c[3], la = lat_deg * AMIGO_PI / 180.0, lo = lon_deg * AMIGO_PI / 180.0;
    amigo_polygrav_com(w->g, c);
    double d[3] = {cos(la) * cos(lo), cos(la) * sin(lo), sin(la)};
    surf_point(w, c, d, out);
}

static double dist(const double a[3], const double b[3])
{
    double d[3];
    amigo_v3_sub(d, a, b);
    return amigo_v3_norm(d);
}

/* the test's own thrust model */
typedef struct tburn {
    double u[3], F, m0, mdot;
} tburn;

static amigo_status tthrust(void *user, double t, const double r[3], const double v[3], double a[3])
{
    (void)r;
    (void)v;
    const tburn *b = (const tburn *)user;
    amigo_v3_scale(a, b->F / (b->m0 - b->mdot * t), b->u);
    return AMIGO_OK;
}

static amigo_status talt(const void *ctx, const double r[3], double *h)
{
    return amigo_surface_signed_distance((const amigo_bvh *)ctx, r, h);
}

/* re-fly a hop independently; returns the landing error */
static double refly(const world *w, const amigo_planner_hop *h, double landing[3])
{
    amigo_orbit_params op = amigo_orbit_params_default();
    op.field = amigo_polygrav_field(w->g);
    amigo_polygrav_com(w->g, op.r_CO_A_m);
    ck_assert_int_eq(amigo_orbit_spin_from_period(w->period_s, op.omega_AN_A_radps), AMIGO_OK);
    tburn tb;
    amigo_v3_copy(tb.u, h->burn_dir_A);
    tb.F = w->pp.thrust_N;
    tb.m0 = w->pp.mass_kg;
    tb.mdot = w->pp.mass_flow ? w->pp.thrust_N / (w->pp.isp_s * 9.80665) : 0.0;
    amigo_orbit_params ob = op;
    ob.extra = tthrust;
    ob.extra_user = &tb;
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default(); /* rtol = atol = 1e-10, as propagate's defaults */
    double zero[3] = {0.0, 0.0, 0.0}, t, r[3], v[3];
    int imp = -1;
    ck_assert_int_eq(amigo_orbit_propagate(&ob, &o, 0.0, h->launch_A_m, zero, h->burn_s, &t, r, v, NULL, &imp), AMIGO_OK);
    ck_assert_msg(dist(r, h->burn_end_r_A_m) <= 1e-6, "burn end position differs by %g m", dist(r, h->burn_end_r_A_m));
    ck_assert_msg(dist(v, h->burn_end_v_A_mps) <= 1e-9, "burn end velocity differs by %g m/s", dist(v, h->burn_end_v_A_mps));
    /* coast from the PLAN's burn-end state (what ./amigo propagate --stop-on-impact is run from) */
    o.altitude = talt;
    o.altitude_ctx = w->b;
    ck_assert_int_eq(amigo_orbit_propagate(&op, &o, 0.0, h->burn_end_r_A_m, h->burn_end_v_A_mps, 4.0 * h->tof_s + 1000.0,
                                           &t, r, v, NULL, &imp),
                     AMIGO_INFO_EVENT);
    ck_assert_int_eq(imp, 1);
    ck_assert_msg(fabs(t - h->tof_s) <= 1e-3 * h->tof_s, "landing at %g s, plan %g s", t, h->tof_s);
    if (landing) amigo_v3_copy(landing, r);
    return dist(r, h->target_A_m);
}

static void check_hop(const world *w, const double a[3], const double c[3], double len_lo, double len_hi)
{
    amigo_planner_hop h;
    amigo_status st = amigo_planner_hop_plan(w->pl, a, c, 0.0, &h);
    ck_assert_msg(st == AMIGO_OK, "plan: %s", amigo_status_str(st));
    double len = dist(h.launch_A_m, h.target_A_m);
    ck_assert_msg(len >= len_lo && len <= len_hi, "hop length %g m not in [%g, %g]", len, len_lo, len_hi);
    ck_assert_int_eq(h.verified, 1);
    double land[3], err = refly(w, &h, land);
    ck_assert_msg(err <= LAND_TOL_M, "landing error %g m (plan says %g m)", err, h.landing_error_m);
    ck_assert_msg(fabs(err - h.landing_error_m) <= 1e-3, "re-flown error %g vs reported %g", err, h.landing_error_m);
    /* constraints and closed forms */
    double c0 = amigo_v3_dot(h.burn_dir_A, h.launch_n_A);
    ck_assert(c0 >= cos(w->pp.cone_half_angle_rad) - 1e-12);
    ck_assert(fabs(amigo_v3_norm(h.burn_dir_A) - 1.0) <= 1e-12);
    double ve = w->pp.isp_s * 9.80665, mdot = w->pp.thrust_N / ve;
    double prop = w->pp.thrust_N * h.burn_s / ve, dv = ve * log(w->pp.mass_kg / (w->pp.mass_kg - mdot * h.burn_s));
    ck_assert(fabs(h.propellant_kg - prop) <= 1e-12 * prop);
    ck_assert(fabs(h.dv_mps - dv) <= 1e-12 * dv);
    ck_assert(h.escape_ratio <= w->pp.escape_speed_frac);
    ck_assert(h.burn_s <= w->pp.burn_max_s && h.propellant_kg <= w->pp.propellant_kg);
}

START_TEST(itokawa_short_medium_long_land_on_target)
{
    world w;
    world_body(&w, "itokawa", NULL);
    double a[3], c1[3], c2[3], a3[3], c3[3];
    top(&w, -8.0, 0.0, a);
    top(&w, 2.0, 0.0, c1);
    top(&w, 42.0, 0.0, c2);
    top(&w, -60.0, 0.0, a3);
    top(&w, 90.0, 0.0, c3);
    check_hop(&w, a, c1, 7.0, 13.0);
    check_hop(&w, a, c2, 40.0, 60.0);
    check_hop(&w, a3, c3, 130.0, 170.0);
    world_free(&w);
}
END_TEST

START_TEST(bennu_short_medium_long_land_on_target)
{
    world w;
    world_body(&w, "bennu", NULL);
    double a[3], c1[3], c2[3], c3[3];
    radial(&w, 40.0, 20.0, a);
    radial(&w, 42.3, 20.0, c1);
    radial(&w, 51.5, 20.0, c2);
    radial(&w, 40.0 + 35.0, 20.0, c3);
    check_hop(&w, a, c1, 7.0, 13.0);
    check_hop(&w, a, c2, 40.0, 60.0);
    check_hop(&w, a, c3, 130.0, 170.0);
    world_free(&w);
}
END_TEST

START_TEST(tube_model_agrees_with_exact_newton)
{
    amigo_planner_params pe = amigo_planner_params_default();
    pe.fast = 0;
    world w, x;
    world_body(&w, "itokawa_1622", NULL);
    world_body(&x, "itokawa_1622", &pe);
    double a[3], c[3];
    top(&w, -8.0, 0.0, a);
    top(&w, 25.0, 5.0, c);
    amigo_planner_ballistic_result rf, re;
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, c, 900.0, &rf), AMIGO_OK);
    ck_assert_int_eq(amigo_planner_ballistic(x.pl, a, c, 900.0, &re), AMIGO_OK);
    ck_assert_msg(dist(rf.v0_A_mps, re.v0_A_mps) <= 1e-4 * re.dv_mps, "tube %g exact %g", rf.dv_mps, re.dv_mps);
    /* the impulsive solution, propagated exactly, arrives at the target */
    amigo_orbit_params op = amigo_orbit_params_default();
    op.field = amigo_polygrav_field(w.g);
    amigo_polygrav_com(w.g, op.r_CO_A_m);
    amigo_orbit_spin_from_period(w.period_s, op.omega_AN_A_radps);
    amigo_orbit_prop_opts o = amigo_orbit_prop_opts_default();
    double t, r[3], v[3];
    ck_assert_int_eq(amigo_orbit_propagate(&op, &o, 0.0, rf.launch_A_m, rf.v0_A_mps, 900.0, &t, r, v, NULL, NULL), AMIGO_OK);
    ck_assert_msg(dist(r, rf.target_A_m) <= 0.01, "impulsive miss %g m", dist(r, rf.target_A_m));
    ck_assert(rf.cone_angle_rad <= w.pp.cone_half_angle_rad);
    /* finite burn with the exact-field Newton lands as well */
    amigo_planner_hop h;
    ck_assert_int_eq(amigo_planner_hop_plan(x.pl, a, c, 0.0, &h), AMIGO_OK);
    ck_assert(refly(&x, &h, NULL) <= LAND_TOL_M);
    world_free(&w);
    world_free(&x);
}
END_TEST

START_TEST(escape_guard_refuses)
{
    world w;
    world_body(&w, "itokawa_1622", NULL);
    double a[3], c[3];
    top(&w, -8.0, 0.0, a);
    top(&w, 42.0, 0.0, c);
    /* 50 m in 100 s needs ~0.5 m/s, above the ~0.17 m/s two-body escape speed */
    amigo_planner_ballistic_result r;
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, c, 100.0, &r), AMIGO_ERR_ESCAPE);
    amigo_planner_hop h;
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 100.0, &h), AMIGO_ERR_ESCAPE);
    /* the same hop at its least-propellant tof is fine */
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 0.0, &h), AMIGO_OK);
    {
        /* the Jacobi guard (Itokawa's surface lies below C_crit): 0 < v_esc_J < sqrt(2U) at the launch
           (C_crit + |w x r|^2 / 2 < 0), the medium hop passes it, the 100 s hop does not */
        amigo_planner_params pj = w.pp;
        pj.jacobi_guard = 1;
        amigo_planner *pk = NULL;
        ck_assert_int_eq(amigo_planner_create(&pj, w.g, w.b, &pk), AMIGO_OK);
        double vj, burn_end_speed = amigo_v3_norm(h.burn_end_v_A_mps);
        amigo_field_sample fs;
        ck_assert_int_eq(amigo_planner_escape_speed(pk, a, &vj), AMIGO_OK);
        ck_assert_int_eq(amigo_polygrav_eval(w.g, a, &fs), AMIGO_OK);
        ck_assert(vj > 0.0 && vj < sqrt(2.0 * fs.U_m2ps2));
        amigo_planner_hop hj;
        ck_assert_int_eq(amigo_planner_hop_plan(pk, a, c, 0.0, &hj), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_escape_speed(pk, hj.burn_end_r_A_m, &vj), AMIGO_OK);
        ck_assert(burn_end_speed < pj.escape_speed_frac * vj);
        ck_assert_int_eq(amigo_planner_hop_plan(pk, a, c, 100.0, &hj), AMIGO_ERR_ESCAPE);
        amigo_planner_destroy(pk);
    }
    world_free(&w);
    /* Bennu: a long prograde hop along the equator starts with w x r = 0.11 m/s and is refused at a
       1500 s flight; the same hop retrograde passes (the launch cancels most of the rotation speed) */
    world_body(&w, "bennu_1474", NULL);
    double e0[3], e1[3], e2[3];
    radial(&w, 0.0, 0.0, e0);
    radial(&w, 0.0, 35.0, e1);
    radial(&w, 0.0, -35.0, e2);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, e0, e1, 1500.0, &h), AMIGO_ERR_ESCAPE);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, e0, e2, 1500.0, &h), AMIGO_OK);
    ck_assert(h.escape_ratio < 0.5);
    /* Jacobi guard on Bennu: the surface is already above C_crit at mid latitudes (no C_crit without it) */
    double ve = -1.0, m[3];
    radial(&w, 45.0, 0.0, m);
    ck_assert_int_eq(amigo_planner_escape_speed(w.pl, m, &ve), AMIGO_ERR_STATE);
    ck_assert(isnan(amigo_planner_jacobi_crit(w.pl)));
    {
        amigo_planner_params pj = w.pp;
        pj.jacobi_guard = 1;
        amigo_planner *pk = NULL;
        ck_assert_int_eq(amigo_planner_create(&pj, w.g, w.b, &pk), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_escape_speed(pk, m, &ve), AMIGO_OK);
        ck_assert(ve == 0.0);
        ck_assert_int_eq(amigo_planner_hop_plan(pk, e0, e2, 1500.0, &h), AMIGO_ERR_ESCAPE);
        amigo_planner_destroy(pk);
    }
    world_free(&w);
}
END_TEST

/* prism extruded along y from a star-shaped profile in x-z with a 40 m ridge at x = 0 */
static void ridge_world(world *w)
{
    const double px[7] = {-100.0, 100.0, 100.0, 5.0, 0.0, -5.0, -100.0};
    const double pz[7] = {-50.0, -50.0, 0.0, 0.0, 40.0, 0.0, 0.0};
    double v[3 * 16];
    for (int k = 0; k < 7; ++k) {
        amigo_v3_set(v + 3 * k, px[k], -100.0, pz[k]);
        amigo_v3_set(v + 3 * (7 + k), px[k], 100.0, pz[k]);
    }
    amigo_v3_set(v + 3 * 14, 0.0, -100.0, -25.0);
    amigo_v3_set(v + 3 * 15, 0.0, 100.0, -25.0);
    uint32_t f[3 * 28];
    int n = 0;
    for (int k = 0; k < 7; ++k) {
        uint32_t a = (uint32_t)k, b = (uint32_t)((k + 1) % 7);
        /* caps: fan around the centres; sides: quad a-b on both caps */
        f[n++] = 14; f[n++] = a; f[n++] = b;
        f[n++] = 15; f[n++] = 7 + b; f[n++] = 7 + a;
        f[n++] = a; f[n++] = 7 + a; f[n++] = 7 + b;
        f[n++] = a; f[n++] = 7 + b; f[n++] = b;
    }
    amigo_errbuf eb = {{0}};
    amigo_status st = amigo_shape_from_arrays(16, v, 28, f, 1, &w->s, &eb);
    ck_assert_msg(st == AMIGO_OK || st == AMIGO_INFO_FLIPPED, "mesh: %s %s", amigo_status_str(st), eb.msg);
    world_make(w, &w->s, 2000.0, 1e6, NULL);
}

START_TEST(terrain_check_refuses_hop_through_ridge)
{
    world w;
    ridge_world(&w);
    double a[3] = {-40.0, 0.0, 0.0}, c[3] = {40.0, 0.0, 0.0};
    amigo_planner_hop h;
    /* g ~ 2e-5 m/s^2: a 2000 s flight rises ~10 m, the ridge is 40 m */
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 2000.0, &h), AMIGO_ERR_TERRAIN);
    {
        /* without the exact check the model path is terrain-tested too */
        amigo_planner_params pv = w.pp;
        pv.verify = 0;
        amigo_planner *pn = NULL;
        ck_assert_int_eq(amigo_planner_create(&pv, w.g, w.b, &pn), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_hop_plan(pn, a, c, 2000.0, &h), AMIGO_ERR_TERRAIN);
        ck_assert_int_eq(amigo_planner_hop_plan(pn, a, c, 5500.0, &h), AMIGO_OK);
        ck_assert_int_eq(h.verified, 0);
        ck_assert(refly(&w, &h, NULL) <= LAND_TOL_M);
        amigo_planner_destroy(pn);
    }
    /* a high lob (apex ~ g tof^2 / 8 > 60 m) clears it and lands */
    amigo_status st = amigo_planner_hop_plan(w.pl, a, c, 5500.0, &h);
    ck_assert_msg(st == AMIGO_OK, "lob: %s", amigo_status_str(st));
    ck_assert(h.min_clearance_m >= w.pp.terrain_clearance_m);
    ck_assert(refly(&w, &h, NULL) <= LAND_TOL_M);
    /* least-propellant tof: the cheapest arc hits the ridge, a fallback tof (a higher lob) clears it */
    st = amigo_planner_hop_plan(w.pl, a, c, 0.0, &h);
    ck_assert_msg(st == AMIGO_OK, "auto tof: %s", amigo_status_str(st));
    ck_assert(refly(&w, &h, NULL) <= LAND_TOL_M);
    amigo_planner_trade_point tp[12];
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 0.0, 0.0, 12, tp), AMIGO_OK);
    double best = INFINITY;
    for (int k = 0; k < 12; ++k)
        if (tp[k].status == AMIGO_OK) best = fmin(best, tp[k].dv_mps);
    ck_assert_msg(h.impulsive_dv_mps > best, "the cheapest scan arc (%g m/s) should be blocked, chosen %g m/s", best,
                  h.impulsive_dv_mps);
    world_free(&w);
}
END_TEST

/* a 100 m cube: outside ~3 sides its field is a point mass to ~1e-4 (no degree-2 term), so the
   lowest saddle of V_eff = -U - w^2 rho^2 / 2 is at the synchronous radius r_eq = (GM / w^2)^(1/3) with
   C_crit = -3/2 GM / r_eq (closed form). Tolerance 1e-3 relative: the cube's degree-4 term at
   r_eq = 300 m and the parabolic refinement of the ray scan are both below it. */
START_TEST(jacobi_crit_of_cube_matches_point_mass)
{
    world w;
    double v[24], h = 50.0;
    for (int k = 0; k < 8; ++k) amigo_v3_set(v + 3 * k, (k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
    const uint32_t f[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                            2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    amigo_status st = amigo_shape_from_arrays(8, v, 12, f, 1, &w.s, NULL);
    ck_assert(st == AMIGO_OK || st == AMIGO_INFO_FLIPPED);
    double gm = AMIGO_G_SI * 2000.0 * 1e6, req = 300.0, wr = sqrt(gm / (req * req * req));
    amigo_planner_params pj = amigo_planner_params_default();
    pj.jacobi_guard = 1;
    world_make(&w, &w.s, 2000.0, 2.0 * AMIGO_PI / wr, &pj);
    double ref = -1.5 * gm / req, got = amigo_planner_jacobi_crit(w.pl);
    ck_assert_msg(fabs(got - ref) <= 1e-3 * fabs(ref), "C_crit %.9g, point mass %.9g", got, ref);
    world_free(&w);
}
END_TEST

START_TEST(route_through_waypoints_figure9)
{
    world w;
    world_body(&w, "itokawa", NULL);
    /* start, two waypoints, goal (Figure 9), the last segment ~ 200 m: split under max_hop_m = 150 */
    double pts[12];
    top(&w, -100.0, 0.0, pts);
    top(&w, -60.0, 10.0, pts + 3);
    top(&w, -20.0, 0.0, pts + 6);
    top(&w, 170.0, 0.0, pts + 9);
    pts[5] += 7.0; /* an off-surface waypoint: projected */
    amigo_planner_hop legs[8];
    size_t nl = 0;
    int failed = 7;
    double proj[12];
    amigo_status st = amigo_planner_route(w.pl, 4, pts, 0.0, proj, 8, legs, &nl, &failed);
    ck_assert_msg(st == AMIGO_OK, "route: %s at leg %d", amigo_status_str(st), failed);
    ck_assert_int_eq(failed, -1);
    ck_assert_uint_eq(nl, 4);
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_closest(w.b, pts + 3, &sp), AMIGO_OK);
    ck_assert(dist(sp.p_PO_A_m, proj + 3) <= 1e-12);
    for (int i = 0; i < 4; ++i) {
        double d;
        ck_assert_int_eq(amigo_surface_signed_distance(w.b, proj + 3 * i, &d), AMIGO_OK);
        ck_assert(fabs(d) <= 1e-9);
    }
    ck_assert(dist(legs[0].launch_A_m, proj) <= 1e-12);
    ck_assert(dist(legs[0].target_A_m, proj + 3) <= 1e-12);
    ck_assert(dist(legs[1].target_A_m, proj + 6) <= 1e-12);
    ck_assert(dist(legs[3].target_A_m, proj + 9) <= 1e-12);
    for (size_t k = 0; k < nl; ++k) {
        if (k > 0) ck_assert(dist(legs[k].launch_A_m, legs[k - 1].target_A_m) <= 1e-12);
        ck_assert(dist(legs[k].launch_A_m, legs[k].target_A_m) <= w.pp.max_hop_m);
        ck_assert_msg(refly(&w, &legs[k], NULL) <= LAND_TOL_M, "leg %zu", k);
    }
    /* capacity */
    ck_assert_int_eq(amigo_planner_route(w.pl, 4, pts, 0.0, NULL, 3, legs, &nl, NULL), AMIGO_ERR_CAPACITY);
    world_free(&w);
}
END_TEST

START_TEST(dv_trade_and_least_propellant_tof)
{
    world w;
    world_body(&w, "itokawa_1622", NULL);
    double a[3], c[3];
    top(&w, -8.0, 0.0, a);
    top(&w, 42.0, 0.0, c);
    amigo_planner_trade_point tp[16];
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 0.0, 0.0, 16, tp), AMIGO_OK);
    double best = INFINITY;
    int nok = 0;
    for (int k = 0; k < 16; ++k) {
        if (k > 0) ck_assert(tp[k].tof_s > tp[k - 1].tof_s);
        if (tp[k].status == AMIGO_OK) {
            ++nok;
            ck_assert(isfinite(tp[k].dv_mps) && tp[k].dv_mps > 0.0);
            best = fmin(best, tp[k].dv_mps);
        }
    }
    ck_assert_int_ge(nok, 3);
    /* the short end of the scan costs more than the optimum (a true trade) */
    ck_assert(tp[0].dv_mps > best);
    amigo_planner_hop h;
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 0.0, &h), AMIGO_OK);
    ck_assert_msg(h.impulsive_dv_mps <= best * (1.0 + 1e-9), "chosen %g > scan min %g", h.impulsive_dv_mps, best);
    /* user tof honoured */
    amigo_planner_hop h2;
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 1500.0, &h2), AMIGO_OK);
    ck_assert(fabs(h2.impulsive_tof_s - 1500.0) <= 1e-12);
    ck_assert(h2.propellant_kg > h.propellant_kg * 0.9);
    /* explicit bounds */
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 400.0, 1600.0, 2, tp), AMIGO_OK);
    ck_assert(fabs(tp[0].tof_s - 400.0) <= 1e-9 && fabs(tp[1].tof_s - 1600.0) <= 1e-9);
    world_free(&w);
}
END_TEST

START_TEST(path_and_fly_burn)
{
    world w;
    world_body(&w, "itokawa_1622", NULL);
    double a[3], c[3];
    top(&w, -8.0, 0.0, a);
    top(&w, 20.0, 0.0, c);
    amigo_planner_hop h;
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 0.0, &h), AMIGO_OK);
    double r[3], v[3];
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, h.launch_A_m, h.burn_dir_A, h.burn_s, r, v), AMIGO_OK);
    ck_assert(dist(r, h.burn_end_r_A_m) <= 1e-9 && dist(v, h.burn_end_v_A_mps) <= 1e-12);
    double t[20], p[60];
    ck_assert_int_eq(amigo_planner_hop_path(w.pl, &h, 20, t, p), AMIGO_OK);
    ck_assert(dist(p, h.launch_A_m) <= 1e-12);
    ck_assert_msg(dist(p + 57, h.landing_A_m) <= 0.01, "path end %g m from landing", dist(p + 57, h.landing_A_m));
    ck_assert(fabs(t[19] - h.burn_s - h.tof_s) <= 1e-9);
    for (int k = 1; k < 19; ++k) {
        double d;
        ck_assert_int_eq(amigo_surface_signed_distance(w.b, p + 3 * k, &d), AMIGO_OK);
        ck_assert(d > 0.0);
    }
    world_free(&w);
}
END_TEST

START_TEST(default_mass_is_the_urdf_robots)
{
    /* the default mass is robot.c's copy of the URDF robot's (test_urdf_model.c fails when that copy drifts
       from urdf/amigo.urdf): equal to it, and 1.0655 kg to 0.1 g (the URDF's total, the bound
       test_urdf_model.c uses), which the hand model without cameras (1.055459 kg) fails by 10 g */
    const amigo_planner_params p = amigo_planner_params_default();
    ck_assert(p.mass_kg == amigo_robot_params_default().mass_kg);
    ck_assert_msg(fabs(p.mass_kg - 1.0655) <= 1e-4, "default mass %.9g kg", p.mass_kg);
}
END_TEST

START_TEST(params_and_negative_statuses)
{
    amigo_planner_params p = amigo_planner_params_default();
    ck_assert_int_eq(amigo_planner_params_validate(&p), AMIGO_ERR_PARAM); /* period not set */
    p.period_s = 3600.0;
    ck_assert_int_eq(amigo_planner_params_validate(&p), AMIGO_OK);
    ck_assert_int_eq(amigo_planner_params_validate(NULL), AMIGO_ERR_NULL);
    for (int c = 0; c < 24; ++c) {
        amigo_planner_params q = p;
        switch (c) {
        case 0: q.thrust_N = 0.0; break;
        case 1: q.mass_kg = -1.0; break;
        case 2: q.isp_s = NAN; break;
        case 3: q.mass_flow = 2; break;
        case 4: q.propellant_kg = 0.0; break;
        case 5: q.burn_max_s = 0.0; break;
        case 6: q.cone_half_angle_rad = 0.5 * AMIGO_PI; break;
        case 7: q.escape_speed_frac = 1.5; break;
        case 8: q.jacobi_guard = 3; break;
        case 9: q.terrain_clearance_m = -1.0; break;
        case 10: q.terrain_end_m = NAN; break;
        case 11: q.terrain_sample_s = 0.0; break;
        case 12: q.land_tol_m = 0.0; break;
        case 13: q.max_iter = 0; break;
        case 14: q.rtol = 1.0; break;
        case 15: q.fast = 2; break;
        case 16: q.n_nodes_coast = 1; break;
        case 17: q.n_nodes_burn = 250; break;
        case 18: q.tube_tol_m = 0.0; break;
        case 19: q.max_polish = -1; break;
        case 20: q.tof_max_frac = q.tof_min_frac; break;
        case 21: q.n_tof_scan = 2; break;
        case 22: q.max_hop_m = 0.0; break;
        default: q.n_crit_azimuths = 3; break;
        }
        ck_assert_msg(amigo_planner_params_validate(&q) == AMIGO_ERR_PARAM, "case %d accepted", c);
    }
    world w;
    world_body(&w, "itokawa_1622", NULL);
    amigo_planner *pl = NULL;
    ck_assert_int_eq(amigo_planner_create(NULL, w.g, w.b, &pl), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_create(&p, NULL, w.b, &pl), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_create(&p, w.g, NULL, &pl), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_create(&p, w.g, w.b, NULL), AMIGO_ERR_NULL);
    amigo_planner_params bad = p;
    bad.period_s = -1.0;
    ck_assert_int_eq(amigo_planner_create(&bad, w.g, w.b, &pl), AMIGO_ERR_PARAM);
    ck_assert_ptr_null(pl);
    amigo_planner_destroy(NULL);
    ck_assert(isnan(amigo_planner_jacobi_crit(NULL)));
    ck_assert(isnan(amigo_planner_jacobi_crit(w.pl)));

    double a[3], c[3], nan3[3] = {NAN, 0.0, 0.0}, v;
    top(&w, -8.0, 0.0, a);
    top(&w, 20.0, 0.0, c);
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_planner_escape_speed(NULL, a, &v), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_escape_speed(w.pl, NULL, &v), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_escape_speed(w.pl, a, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_escape_speed(w.pl, nan3, &v), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_project(NULL, a, &sp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_project(w.pl, NULL, &sp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_project(w.pl, a, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_project(w.pl, nan3, &sp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_project(w.pl, a, &sp), AMIGO_OK);

    amigo_planner_ballistic_result br;
    ck_assert_int_eq(amigo_planner_ballistic(NULL, a, c, 900.0, &br), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, NULL, c, 900.0, &br), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, NULL, 900.0, &br), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, c, 900.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, nan3, c, 900.0, &br), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, c, NAN, &br), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, c, 0.0, &br), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_ballistic(w.pl, a, a, 900.0, &br), AMIGO_ERR_RANGE);
    /* cone: a 60 s flat hop needs a launch ~ along the surface, outside a 10 deg cone */
    {
        amigo_planner_params pn = w.pp;
        pn.cone_half_angle_rad = 10.0 * AMIGO_PI / 180.0;
        amigo_planner *pc = NULL;
        ck_assert_int_eq(amigo_planner_create(&pn, w.g, w.b, &pc), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_ballistic(pc, a, c, 300.0, &br), AMIGO_ERR_UNREACHABLE);
        amigo_planner_hop hh;
        ck_assert_int_eq(amigo_planner_hop_plan(pc, a, c, 300.0, &hh), AMIGO_ERR_UNREACHABLE);
        amigo_planner_destroy(pc);
        /* actuators: a burn limit below the needed burn, a propellant load below the needed one */
        pn = w.pp;
        pn.burn_max_s = 10.0;
        ck_assert_int_eq(amigo_planner_create(&pn, w.g, w.b, &pc), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_hop_plan(pc, a, c, 0.0, &hh), AMIGO_ERR_UNREACHABLE);
        amigo_planner_destroy(pc);
        pn = w.pp;
        pn.propellant_kg = 1e-6;
        ck_assert_int_eq(amigo_planner_create(&pn, w.g, w.b, &pc), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_hop_plan(pc, a, c, 0.0, &hh), AMIGO_ERR_UNREACHABLE);
        amigo_planner_destroy(pc);
        /* no convergence: one Newton iteration allowed */
        pn = w.pp;
        pn.max_iter = 1;
        ck_assert_int_eq(amigo_planner_create(&pn, w.g, w.b, &pc), AMIGO_OK);
        ck_assert_int_eq(amigo_planner_ballistic(pc, a, c, 900.0, &br), AMIGO_ERR_CONVERGENCE);
        ck_assert_int_eq(amigo_planner_hop_plan(pc, a, c, 900.0, &hh), AMIGO_ERR_CONVERGENCE);
        amigo_planner_destroy(pc);
    }

    amigo_planner_hop h;
    memset(&h, 0, sizeof h);
    ck_assert_int_eq(amigo_planner_hop_plan(NULL, a, c, 0.0, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, NULL, c, 0.0, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, NULL, 0.0, &h), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 0.0, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, nan3, 0.0, &h), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, INFINITY, &h), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, -1.0, &h), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, a, 0.0, &h), AMIGO_ERR_RANGE);
    ck_assert(h.burn_s == 0.0); /* untouched on failure */

    amigo_planner_trade_point tp[4];
    ck_assert_int_eq(amigo_planner_dv_trade(NULL, a, c, 0.0, 0.0, 4, tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, NULL, c, 0.0, 0.0, 4, tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, NULL, 0.0, 0.0, 4, tp), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 0.0, 0.0, 4, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, NAN, 10.0, 4, tp), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 0.0, 0.0, 1, tp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, c, 100.0, 50.0, 4, tp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, a, a, 0.0, 0.0, 4, tp), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_dv_trade(w.pl, nan3, c, 0.0, 0.0, 4, tp), AMIGO_ERR_NONFINITE);

    double pts[6] = {a[0], a[1], a[2], c[0], c[1], c[2]}, ptn[6] = {a[0], a[1], a[2], NAN, 0.0, 0.0};
    double pp2[6] = {a[0], a[1], a[2], a[0], a[1], a[2]};
    amigo_planner_hop legs[2];
    size_t nl = 0;
    ck_assert_int_eq(amigo_planner_route(NULL, 2, pts, 0.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, NULL, 0.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pts, 0.0, NULL, 2, NULL, &nl, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pts, 0.0, NULL, 2, legs, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_route(w.pl, 1, pts, 0.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pts, -1.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pts, NAN, NULL, 2, legs, &nl, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, ptn, 0.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pp2, 0.0, NULL, 2, legs, &nl, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_route(w.pl, 2, pts, 0.0, NULL, 0, legs, &nl, NULL), AMIGO_ERR_CAPACITY);
    {
        int failed = 9;
        double far[6] = {a[0], a[1], a[2], c[0], c[1], c[2]};
        ck_assert_int_eq(amigo_planner_route(w.pl, 2, far, 30.0, NULL, 2, legs, &nl, &failed), AMIGO_ERR_ESCAPE);
        ck_assert_int_eq(failed, 0);
    }

    double t2[2], p2[6], r[3], vv[3], u[3] = {0.0, 0.0, 1.0}, z3[3] = {0.0, 0.0, 0.0};
    ck_assert_int_eq(amigo_planner_hop_plan(w.pl, a, c, 0.0, &h), AMIGO_OK);
    ck_assert_int_eq(amigo_planner_hop_path(NULL, &h, 2, t2, p2), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_path(w.pl, NULL, 2, t2, p2), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_path(w.pl, &h, 2, NULL, p2), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_path(w.pl, &h, 2, t2, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_hop_path(w.pl, &h, 1, t2, p2), AMIGO_ERR_RANGE);
    {
        amigo_planner_hop hb = h;
        hb.burn_s = NAN;
        ck_assert_int_eq(amigo_planner_hop_path(w.pl, &hb, 2, t2, p2), AMIGO_ERR_NONFINITE);
        hb.burn_s = -1.0;
        ck_assert_int_eq(amigo_planner_hop_path(w.pl, &hb, 2, t2, p2), AMIGO_ERR_RANGE);
    }
    ck_assert_int_eq(amigo_planner_fly_burn(NULL, a, u, 10.0, r, vv), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, NULL, u, 10.0, r, vv), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, NULL, 10.0, r, vv), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, u, 10.0, NULL, vv), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, u, 10.0, r, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, u, NAN, r, vv), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, z3, 10.0, r, vv), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_planner_fly_burn(w.pl, a, u, 0.0, r, vv), AMIGO_ERR_RANGE);
    {
        /* a burn pointed into the ground: the burn arc crosses the surface */
        double dn[3];
        amigo_v3_scale(dn, -1.0, h.launch_n_A);
        double up[3];
        amigo_v3_axpy(up, h.launch_A_m, 0.5, h.launch_n_A);
        ck_assert_int_eq(amigo_planner_fly_burn(w.pl, up, dn, 200.0, r, vv), AMIGO_ERR_TERRAIN);
    }
    world_free(&w);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("planner");
    TCase *tc = tcase_create("planner");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, default_mass_is_the_urdf_robots);
    tcase_add_test(tc, params_and_negative_statuses);
    tcase_add_test(tc, tube_model_agrees_with_exact_newton);
    tcase_add_test(tc, dv_trade_and_least_propellant_tof);
    tcase_add_test(tc, path_and_fly_burn);
    tcase_add_test(tc, escape_guard_refuses);
    tcase_add_test(tc, terrain_check_refuses_hop_through_ridge);
    tcase_add_test(tc, itokawa_short_medium_long_land_on_target);
    tcase_add_test(tc, bennu_short_medium_long_land_on_target);
    tcase_add_test(tc, route_through_waypoints_figure9);
    tcase_add_test(tc, jacobi_crit_of_cube_matches_point_mass);
    suite_add_tcase(s, tc);
    return amigo_check_run(s);
}
