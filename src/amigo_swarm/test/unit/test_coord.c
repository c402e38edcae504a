/* Unit tests of coord.h.
 * References: brute force over all injective matchings (assignment, up to 6 x 6 and rectangular,
 * with forbidden entries) and over all permutations (route order, up to 7 sites); properties of the
 * plans (every site assigned exactly once, separation at every slot, failed robot takes no new
 * site). Costs are sums of O(100) doubles: agreement to 1e-9 relative (exact optimum, round-off only). */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/vec.h"
#include "amigo_gnc/planner.h"
#include "amigo_swarm/coord.h"
#include "amigo_swarm/swarm_rng.h"

static amigo_coord_work W;

static void ck_close(double x, double ref, double rtol, double atol)
{
    ck_assert_msg(fabs(x - ref) <= rtol * fabs(ref) + atol, "x = %.17g, ref = %.17g", x, ref);
}

/* brute force: best total over injective partial matchings maximising the matched count first */
static void brute_assign(size_t r, size_t c, const double *cost, size_t row, unsigned used, int matched, double sum,
                         int *best_matched, double *best_sum)
{
    if (row == r) {
        if (matched > *best_matched || (matched == *best_matched && sum < *best_sum)) {
            *best_matched = matched;
            *best_sum = sum;
        }
        return;
    }
    brute_assign(r, c, cost, row + 1, used, matched, sum, best_matched, best_sum); /* row unmatched */
    for (size_t j = 0; j < c; ++j) {
        if (used & (1u << j)) continue;
        double v = cost[row * c + j];
        if (v == INFINITY) continue;
        brute_assign(r, c, cost, row + 1, used | (1u << j), matched + 1, sum + v, best_matched, best_sum);
    }
}

START_TEST(assignment_vs_brute_force)
{
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 5);
    for (int trial = 0; trial < 300; ++trial) {
        size_t r = 1 + amigo_swarm_rng_next(&rng) % 6, c = 1 + amigo_swarm_rng_next(&rng) % 6;
        double cost[36];
        for (size_t k = 0; k < r * c; ++k) {
            cost[k] = floor(100.0 * amigo_swarm_rng_uniform(&rng)) + amigo_swarm_rng_uniform(&rng);
            if (trial % 3 == 0 && amigo_swarm_rng_uniform(&rng) < 0.25) cost[k] = INFINITY;
        }
        int col[6];
        double tot = -1;
        ck_assert_int_eq(amigo_coord_assign(r, c, cost, col, &tot), AMIGO_OK);
        int bm = -1;
        double bs = INFINITY;
        brute_assign(r, c, cost, 0, 0u, 0, 0.0, &bm, &bs);
        int matched = 0;
        unsigned used = 0;
        double sum = 0;
        for (size_t i = 0; i < r; ++i) {
            if (col[i] < 0) continue;
            ck_assert(col[i] < (int)c);
            ck_assert(!(used & (1u << col[i])));
            used |= 1u << col[i];
            ck_assert(cost[i * c + (size_t)col[i]] != INFINITY);
            sum += cost[i * c + (size_t)col[i]];
            ++matched;
        }
        ck_assert_int_eq(matched, bm);
        ck_close(sum, bs, 1e-9, 1e-12);
        ck_close(tot, bs, 1e-9, 1e-12);
    }
}
END_TEST

static void permute_best(size_t n, const double *d, int *perm, size_t k, double *best)
{
    if (k == n) {
        double c = 0;
        size_t prev = 0;
        for (size_t i = 0; i < n; ++i) { c += d[prev * (n + 1) + (size_t)perm[i] + 1]; prev = (size_t)perm[i] + 1; }
        if (c < *best) *best = c;
        return;
    }
    for (size_t i = k; i < n; ++i) {
        int t = perm[k]; perm[k] = perm[i]; perm[i] = t;
        permute_best(n, d, perm, k + 1, best);
        t = perm[k]; perm[k] = perm[i]; perm[i] = t;
    }
}

START_TEST(route_order_vs_brute_force)
{
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 9);
    for (int trial = 0; trial < 60; ++trial) {
        size_t n = 1 + (size_t)trial % 7;
        double pts[8][3], d[64];
        for (size_t i = 0; i <= n; ++i)
            for (int k = 0; k < 3; ++k) pts[i][k] = 100.0 * amigo_swarm_rng_uniform(&rng);
        for (size_t a = 0; a <= n; ++a)
            for (size_t b = 0; b <= n; ++b) {
                double v[3];
                amigo_v3_sub(v, pts[a], pts[b]);
                /* asymmetric on purpose (uphill hops cost more) */
                d[a * (n + 1) + b] = amigo_v3_norm(v) * (1.0 + 0.3 * (pts[b][2] > pts[a][2]));
            }
        int order[8], perm[8];
        double tot;
        ck_assert_int_eq(amigo_coord_order(n, d, &W, order, &tot), AMIGO_OK);
        for (size_t i = 0; i < n; ++i) perm[i] = (int)i;
        double best = INFINITY;
        permute_best(n, d, perm, 0, &best);
        ck_close(tot, best, 1e-9, 1e-12);
        unsigned seen = 0;
        for (size_t i = 0; i < n; ++i) seen |= 1u << order[i];
        ck_assert_uint_eq(seen, (1u << n) - 1);
    }
    /* cheapest insertion above the exact limit: a permutation, and no worse than 1.5x the
     * straight-line lower bound on collinear points (where insertion is optimal) */
    size_t n = AMIGO_COORD_EXACT_MAX + 5;
    static double d[(AMIGO_COORD_EXACT_MAX + 6) * (AMIGO_COORD_EXACT_MAX + 6)];
    for (size_t a = 0; a <= n; ++a)
        for (size_t b = 0; b <= n; ++b) d[a * (n + 1) + b] = fabs((double)((7 * a) % (n + 1)) - (double)((7 * b) % (n + 1)));
    int order[AMIGO_COORD_EXACT_MAX + 5];
    double tot;
    ck_assert_int_eq(amigo_coord_order(n, d, &W, order, &tot), AMIGO_OK);
    unsigned long seen = 0;
    for (size_t i = 0; i < n; ++i) seen |= 1ul << order[i];
    ck_assert_uint_eq(seen, (1ul << n) - 1);
    /* the start sits at coordinate 0, the points at 1..n: the optimum is n (walk outwards) */
    ck_close(tot, (double)n, 1e-12, 0);
}
END_TEST

static void random_instance(amigo_swarm_rng *rng, size_t nr, size_t ns, double dmin, double *rr, double *rs)
{
    /* robots and sites on a 600 m square patch, rejection-sampled to be dmin apart */
    size_t n = 0;
    double all[3 * (AMIGO_COORD_MAX_ROBOTS + AMIGO_COORD_MAX_SITES)];
    while (n < nr + ns) {
        double p[3] = {600.0 * amigo_swarm_rng_uniform(rng), 600.0 * amigo_swarm_rng_uniform(rng), 0.0};
        int ok = 1;
        for (size_t k = 0; k < n && ok; ++k) {
            double v[3];
            amigo_v3_sub(v, p, &all[3 * k]);
            if (amigo_v3_norm(v) < dmin) ok = 0;
        }
        if (ok) { amigo_v3_copy(&all[3 * n], p); ++n; }
    }
    memcpy(rr, all, 3 * nr * sizeof(double));
    memcpy(rs, all + 3 * nr, 3 * ns * sizeof(double));
}

/* separation at every slot: simultaneous targets apart, targets apart from resting robots */
static void check_separation(const amigo_coord_plan *P, const double *rr, const double *rs, double dmin)
{
    const double *pos[AMIGO_COORD_MAX_ROBOTS];
    size_t next[AMIGO_COORD_MAX_ROBOTS];
    for (size_t i = 0; i < P->n_robots; ++i) { pos[i] = &rr[3 * i]; next[i] = 0; }
    for (size_t s = 0; s < P->n_slots; ++s) {
        const double *tgt[AMIGO_COORD_MAX_ROBOTS];
        for (size_t i = 0; i < P->n_robots; ++i)
            tgt[i] = (next[i] < P->route_len[i] && P->slot[i][next[i]] == (int)s) ? &rs[3 * (size_t)P->route[i][next[i]]] : NULL;
        for (size_t i = 0; i < P->n_robots; ++i) {
            if (!tgt[i]) continue;
            for (size_t k = 0; k < P->n_robots; ++k) {
                if (k == i) continue;
                const double *other = tgt[k] ? tgt[k] : pos[k];
                double v[3];
                amigo_v3_sub(v, tgt[i], other);
                ck_assert_msg(amigo_v3_norm(v) >= dmin, "slot %zu: robots %zu and %zu %.1f m apart", s, i, k,
                              amigo_v3_norm(v));
            }
        }
        for (size_t i = 0; i < P->n_robots; ++i)
            if (tgt[i]) { pos[i] = tgt[i]; ++next[i]; }
    }
    for (size_t i = 0; i < P->n_robots; ++i) ck_assert_uint_eq(next[i], P->route_len[i]);
}

START_TEST(plan_covers_sites_and_keeps_apart)
{
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 21);
    amigo_coord_params p = amigo_coord_params_default();
    p.min_separation_m = 40.0;
    static amigo_coord_plan P;
    for (int trial = 0; trial < 20; ++trial) {
        size_t nr = 2 + (size_t)trial % 5, ns = 5 + (size_t)trial * 2;
        double rr[3 * 8], rs[3 * 60];
        random_instance(&rng, nr, ns, p.min_separation_m, rr, rs);
        ck_assert_int_eq(amigo_coord_plan_routes(&p, nr, rr, NULL, ns, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P),
                         AMIGO_OK);
        int count[60] = {0};
        double tot = 0;
        for (size_t i = 0; i < nr; ++i) {
            tot += P.route_cost[i];
            for (size_t k = 0; k < P.route_len[i]; ++k) {
                count[P.route[i][k]]++;
                if (k) ck_assert(P.slot[i][k] > P.slot[i][k - 1]);
            }
        }
        for (size_t k = 0; k < P.n_unassigned; ++k) count[P.unassigned[k]]++;
        for (size_t j = 0; j < ns; ++j) ck_assert_int_eq(count[j], 1);
        ck_close(P.total_cost, tot, 1e-12, 0);
        check_separation(&P, rr, rs, p.min_separation_m);
        /* balanced rounds: route lengths differ by at most one */
        size_t mn = 1000, mx = 0;
        for (size_t i = 0; i < nr; ++i) { if (P.route_len[i] < mn) mn = P.route_len[i]; if (P.route_len[i] > mx) mx = P.route_len[i]; }
        ck_assert_uint_le(mx - mn, 1 + P.n_unassigned); /* dropped sites may unbalance by one each */
    }
    /* a crowded case: two robots, sites 10 m apart with 40 m separation force waits */
    double rr[6] = {0, 0, 0, 200, 0, 0}, rs[12] = {100, 0, 0, 110, 0, 0, 100, 10, 0, 110, 10, 0};
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 2, rr, NULL, 4, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P),
                     AMIGO_OK);
    check_separation(&P, rr, rs, p.min_separation_m);
    /* the sites are within 40 m of one another: whoever lands first blocks the rest for good */
    ck_assert_uint_gt(P.n_unassigned, 0);
}
END_TEST

static amigo_status wall_cost(void *user, size_t robot, const double *a, const double *b, double *c)
{
    (void)user; (void)robot;
    /* a canyon at x = 300 that no hop crosses */
    if ((a[0] < 300.0) != (b[0] < 300.0)) { *c = INFINITY; return AMIGO_OK; }
    return amigo_coord_euclidean_cost(NULL, robot, a, b, c);
}

START_TEST(unreachable_and_capacity)
{
    amigo_coord_params p = amigo_coord_params_default();
    static amigo_coord_plan P;
    double rr[3] = {0, 0, 0}, rs[9] = {100, 0, 0, 400, 0, 0, 200, 0, 0};
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 3, rs, NULL, wall_cost, NULL, &W, &P), AMIGO_OK);
    ck_assert_uint_eq(P.route_len[0], 2);
    ck_assert_uint_eq(P.n_unassigned, 1);
    ck_assert_int_eq(P.unassigned[0], 1);
    ck_assert_int_eq(P.route[0][0], 0);
    ck_assert_int_eq(P.route[0][1], 2);
    ck_close(P.total_cost, 200.0, 1e-15, 0);
    p.max_sites_per_robot = 1;
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 3, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_OK);
    ck_assert_uint_eq(P.route_len[0], 1);
    ck_assert_uint_eq(P.n_unassigned, 2);
}
END_TEST

START_TEST(replan_after_failure)
{
    amigo_swarm_rng rng;
    amigo_swarm_rng_init(&rng, 33);
    amigo_coord_params p = amigo_coord_params_default();
    static amigo_coord_plan P, Q;
    double rr[3 * 4], rs[3 * 16];
    random_instance(&rng, 4, 16, p.min_separation_m, rr, rs);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 4, rr, NULL, 16, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_OK);
    ck_assert_uint_eq(P.n_unassigned, 0);
    /* every robot reached its first site; robot 2 then fails */
    size_t progress[4] = {1, 1, 1, 1};
    double now[12];
    for (size_t i = 0; i < 4; ++i) amigo_v3_copy(&now[3 * i], &rs[3 * (size_t)P.route[i][0]]);
    ck_assert_int_eq(amigo_coord_replan(&p, &P, progress, 2, now, rs, amigo_coord_euclidean_cost, NULL, &W, &Q), AMIGO_OK);
    ck_assert_int_eq(Q.active[2], 0);
    ck_assert_uint_eq(Q.route_len[2], 0);
    int count[16] = {0};
    for (size_t i = 0; i < 4; ++i) {
        count[P.route[i][0]] += 1; /* reached before the failure */
        for (size_t k = 0; k < Q.route_len[i]; ++k) count[Q.route[i][k]]++;
    }
    for (size_t k = 0; k < Q.n_unassigned; ++k) count[Q.unassigned[k]]++;
    for (size_t j = 0; j < 16; ++j) ck_assert_int_eq(count[j], 1);
    ck_assert_uint_eq(Q.n_unassigned, 0);
    check_separation(&Q, now, rs, p.min_separation_m);
    for (size_t i = 0; i < 4; ++i) ck_assert_int_eq(Q.site_done[P.route[i][0]], 1);
    /* errors */
    ck_assert_int_eq(amigo_coord_replan(&p, &P, progress, 4, now, rs, amigo_coord_euclidean_cost, NULL, &W, &Q), AMIGO_ERR_RANGE);
    progress[1] = 99;
    ck_assert_int_eq(amigo_coord_replan(&p, &P, progress, 0, now, rs, amigo_coord_euclidean_cost, NULL, &W, &Q), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_coord_replan(NULL, &P, progress, 0, now, rs, amigo_coord_euclidean_cost, NULL, &W, &Q), AMIGO_ERR_NULL);
}
END_TEST

static amigo_status failing_cost(void *u, size_t r, const double *a, const double *b, double *c)
{
    (void)u; (void)r; (void)a; (void)b; (void)c;
    return AMIGO_ERR_UNREACHABLE;
}
static amigo_status negative_cost(void *u, size_t r, const double *a, const double *b, double *c)
{
    (void)u; (void)r; (void)a; (void)b;
    *c = -1.0;
    return AMIGO_OK;
}

START_TEST(errors)
{
    amigo_coord_params p = amigo_coord_params_default(), b;
    static amigo_coord_plan P;
    double rr[3] = {0, 0, 0}, rs[3] = {100, 0, 0};
    ck_assert_int_eq(amigo_coord_params_validate(NULL), AMIGO_ERR_NULL);
    b = p; b.min_separation_m = -1; ck_assert_int_eq(amigo_coord_params_validate(&b), AMIGO_ERR_PARAM);
    b = p; b.max_sites_per_robot = AMIGO_COORD_MAX_SITES + 1; ck_assert_int_eq(amigo_coord_params_validate(&b), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_coord_plan_routes(&b, 1, rr, NULL, 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, NULL, NULL, 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 1, NULL, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 0, rr, NULL, 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_PARAM);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, AMIGO_COORD_MAX_ROBOTS + 1, rr, NULL, 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, AMIGO_COORD_MAX_SITES + 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_CAPACITY);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 1, rs, NULL, failing_cost, NULL, &W, &P), AMIGO_ERR_UNREACHABLE);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 1, rs, NULL, negative_cost, NULL, &W, &P), AMIGO_ERR_RANGE);
    double bad[3] = {NAN, 0, 0};
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, bad, NULL, 1, rs, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_NONFINITE);
    ck_assert_int_eq(amigo_coord_plan_routes(&p, 1, rr, NULL, 1, bad, NULL, amigo_coord_euclidean_cost, NULL, &W, &P), AMIGO_ERR_NONFINITE);
    double c[4] = {1, 2, NAN, 3}, cn[1] = {-1};
    int col[2];
    ck_assert_int_eq(amigo_coord_assign(2, 2, c, col, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_coord_assign(1, 1, cn, col, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_coord_assign(2, 2, NULL, col, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_assign(2, 2, c, NULL, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_assign(AMIGO_COORD_MAX_SITES + 1, 1, c, col, NULL), AMIGO_ERR_CAPACITY);
    int order[2];
    ck_assert_int_eq(amigo_coord_order(1, NULL, &W, order, NULL), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_order(1, c, &W, order, NULL), AMIGO_ERR_RANGE);
    ck_assert_int_eq(amigo_coord_order(AMIGO_COORD_MAX_SITES + 1, c, &W, order, NULL), AMIGO_ERR_CAPACITY);
    double cost;
    ck_assert_int_eq(amigo_coord_euclidean_cost(NULL, 0, NULL, rs, &cost), AMIGO_ERR_NULL);
    ck_assert_int_eq(amigo_coord_euclidean_cost(NULL, 0, bad, rs, &cost), AMIGO_ERR_NONFINITE);
}
END_TEST

/* The hop-cost adapter on the coarse Itokawa mesh: a ~25 m hop costs what amigo_planner_hop_plan()
 * reports (same call, bit-identical), coincident points cost 0, pairs beyond max_hop_m are +INFINITY
 * without planning, and a plan over such costs assigns only the reachable site. */
START_TEST(hop_cost_adapter)
{
    const amigo_body_info *bi = amigo_body_find("itokawa_1622");
    ck_assert_ptr_nonnull(bi);
    amigo_shape sh;
    ck_assert_int_eq(amigo_body_load_shape(bi, NULL, &sh, NULL), AMIGO_OK);
    double rho;
    ck_assert_int_eq(amigo_polygrav_density_for_gm(&sh, bi->gm_m3s2, &rho), AMIGO_OK);
    amigo_polygrav *g = NULL;
    amigo_bvh *b = NULL;
    amigo_planner *pl = NULL;
    ck_assert_int_eq(amigo_polygrav_create(&sh, rho, &g), AMIGO_OK);
    ck_assert_int_eq(amigo_bvh_create(&sh, &b), AMIGO_OK);
    amigo_planner_params pp = amigo_planner_params_default();
    pp.period_s = bi->period_s;
    ck_assert_int_eq(amigo_planner_create(&pp, g, b, &pl), AMIGO_OK);
    /* two surface points ~25 m apart on the +x end */
    double far1[3] = {1000, 0, 0}, far2[3] = {1000, 25, 0}, pts[9];
    amigo_surface_point sp;
    ck_assert_int_eq(amigo_surface_closest(b, far1, &sp), AMIGO_OK);
    amigo_v3_copy(&pts[0], sp.p_PO_A_m);
    ck_assert_int_eq(amigo_surface_closest(b, far2, &sp), AMIGO_OK);
    amigo_v3_copy(&pts[3], sp.p_PO_A_m);
    double far3[3] = {-1000, 0, 0};
    ck_assert_int_eq(amigo_surface_closest(b, far3, &sp), AMIGO_OK);
    amigo_v3_copy(&pts[6], sp.p_PO_A_m); /* the other end of the body: > 300 m away */
    amigo_coord_hop_cost_ctx ctx = {pl, 0, 150.0, 0, 0};
    double c = -1;
    ck_assert_int_eq(amigo_coord_hop_cost(&ctx, 0, &pts[0], &pts[3], &c), AMIGO_OK);
    amigo_planner_hop h;
    ck_assert_int_eq(amigo_planner_hop_plan(pl, &pts[0], &pts[3], 0.0, &h), AMIGO_OK);
    ck_assert(c == h.dv_mps);
    ck_assert(c > 0.0 && c < 1.0); /* a 25 m hop at Itokawa: cm/s */
    ck_assert_int_eq(amigo_coord_hop_cost(&ctx, 0, &pts[0], &pts[0], &c), AMIGO_OK);
    ck_assert(c == 0.0);
    unsigned long planned = ctx.n_planned;
    ck_assert_int_eq(amigo_coord_hop_cost(&ctx, 0, &pts[0], &pts[6], &c), AMIGO_OK);
    ck_assert(c == INFINITY);
    ck_assert_uint_eq(ctx.n_planned, planned); /* not planned */
    /* plan: robot at pts[0], sites pts[3] (reachable) and pts[6] (not) */
    static amigo_coord_plan P;
    amigo_coord_params cp = amigo_coord_params_default();
    ck_assert_int_eq(amigo_coord_plan_routes(&cp, 1, &pts[0], NULL, 2, &pts[3], NULL, amigo_coord_hop_cost, &ctx, &W, &P),
                     AMIGO_OK);
    ck_assert_uint_eq(P.route_len[0], 1);
    ck_assert_int_eq(P.route[0][0], 0);
    ck_assert_uint_eq(P.n_unassigned, 1);
    ck_assert_int_eq(P.unassigned[0], 1);
    ck_assert(P.total_cost == h.dv_mps);
    /* errors */
    ck_assert_int_eq(amigo_coord_hop_cost(NULL, 0, &pts[0], &pts[3], &c), AMIGO_ERR_NULL);
    double bad[3] = {NAN, 0, 0};
    ck_assert_int_eq(amigo_coord_hop_cost(&ctx, 0, bad, &pts[3], &c), AMIGO_ERR_NONFINITE);
    ctx.max_hop_m = 0.0;
    ck_assert_int_eq(amigo_coord_hop_cost(&ctx, 0, &pts[0], &pts[3], &c), AMIGO_ERR_PARAM);
    amigo_planner_destroy(pl);
    amigo_bvh_destroy(b);
    amigo_polygrav_destroy(g);
    amigo_shape_free(&sh);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("coord");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, assignment_vs_brute_force);
    tcase_add_test(tc, route_order_vs_brute_force);
    tcase_add_test(tc, plan_covers_sites_and_keeps_apart);
    tcase_add_test(tc, unreachable_and_capacity);
    tcase_add_test(tc, replan_after_failure);
    tcase_add_test(tc, errors);
    tcase_add_test(tc, hop_cost_adapter);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int nf = srunner_ntests_failed(sr);
    srunner_free(sr);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
