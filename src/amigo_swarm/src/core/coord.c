/* Swarm coordination: optimal assignment in rounds, route ordering, separation schedule, re-plan. */
#include "amigo_swarm/coord.h"

#include <math.h>
#include <string.h>

#include "amigo_dynamics/vec.h"
#include "amigo_gnc/planner.h"

amigo_coord_params amigo_coord_params_default(void)
{
    amigo_coord_params p;
    p.min_separation_m = 20.0;
    p.max_sites_per_robot = 0;
    return p;
}

amigo_status amigo_coord_params_validate(const amigo_coord_params *p)
{
    if (p == NULL) return AMIGO_ERR_NULL;
    if (!(p->min_separation_m >= 0.0 && isfinite(p->min_separation_m))) return AMIGO_ERR_PARAM;
    if (p->max_sites_per_robot > AMIGO_COORD_MAX_SITES) return AMIGO_ERR_PARAM;
    return AMIGO_OK;
}

amigo_status amigo_coord_euclidean_cost(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3],
                                        double *cost)
{
    (void)user;
    (void)robot;
    if (from_A_m == NULL || to_A_m == NULL || cost == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(from_A_m) || !amigo_v3_isfinite(to_A_m)) return AMIGO_ERR_NONFINITE;
    double d[3];
    amigo_v3_sub(d, to_A_m, from_A_m);
    *cost = amigo_v3_norm(d);
    return AMIGO_OK;
}

amigo_status amigo_coord_hop_cost(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3],
                                  double *cost)
{
    (void)robot;
    amigo_coord_hop_cost_ctx *c = (amigo_coord_hop_cost_ctx *)user;
    if (c == NULL || c->planner == NULL || from_A_m == NULL || to_A_m == NULL || cost == NULL) return AMIGO_ERR_NULL;
    if (!amigo_v3_isfinite(from_A_m) || !amigo_v3_isfinite(to_A_m)) return AMIGO_ERR_NONFINITE;
    if (!(c->max_hop_m > 0.0)) return AMIGO_ERR_PARAM;
    double d[3];
    amigo_v3_sub(d, to_A_m, from_A_m);
    double dist = amigo_v3_norm(d);
    if (dist == 0.0) { *cost = 0.0; return AMIGO_OK; }
    if (dist > c->max_hop_m) { c->n_unreachable++; *cost = INFINITY; return AMIGO_OK; }
    amigo_planner_hop h;
    amigo_status st = amigo_planner_hop_plan(c->planner, from_A_m, to_A_m, 0.0, &h);
    c->n_planned++;
    if (st == AMIGO_ERR_UNREACHABLE || st == AMIGO_ERR_ESCAPE || st == AMIGO_ERR_TERRAIN || st == AMIGO_ERR_CONVERGENCE ||
        st == AMIGO_ERR_RANGE) {
        c->n_unreachable++;
        *cost = INFINITY;
        return AMIGO_OK;
    }
    if (st < 0) return st;
    *cost = c->use_propellant ? h.propellant_kg : h.dv_mps;
    return AMIGO_OK;
}

static int cost_ok(double c) { return c == INFINITY || (c >= 0.0 && isfinite(c)); }

amigo_status amigo_coord_assign(size_t n_rows, size_t n_cols, const double *cost, int *col_of_row, double *total)
{
    if ((n_rows > 0 && col_of_row == NULL) || (n_rows > 0 && n_cols > 0 && cost == NULL)) return AMIGO_ERR_NULL;
    if (n_rows > AMIGO_COORD_MAX_SITES || n_cols > AMIGO_COORD_MAX_SITES) return AMIGO_ERR_CAPACITY;
    double big = 1.0;
    for (size_t i = 0; i < n_rows * n_cols; ++i) {
        if (!cost_ok(cost[i])) return AMIGO_ERR_RANGE;
        if (cost[i] != INFINITY) big += cost[i];
    }
    /* square N x N problem: dummy rows/columns cost 0, forbidden entries cost 'big' (more than any
     * sum of finite entries, so the optimum first minimises the number of forbidden matches) */
    const size_t N = n_rows > n_cols ? n_rows : n_cols;
    enum { M = AMIGO_COORD_MAX_SITES + 1 };
    double u[M], v[M], minv[M];
    int p[M], way[M];
    char used[M];
    for (size_t j = 0; j <= N; ++j) { u[j] = 0.0; v[j] = 0.0; p[j] = 0; way[j] = 0; }
    for (size_t i = 1; i <= N; ++i) {
        p[0] = (int)i;
        size_t j0 = 0;
        for (size_t j = 0; j <= N; ++j) { minv[j] = INFINITY; used[j] = 0; }
        do {
            used[j0] = 1;
            size_t i0 = (size_t)p[j0], j1 = 0;
            double delta = INFINITY;
            for (size_t j = 1; j <= N; ++j) {
                if (used[j]) continue;
                double a = 0.0;
                if (i0 <= n_rows && j <= n_cols) {
                    a = cost[(i0 - 1) * n_cols + (j - 1)];
                    if (a == INFINITY) a = big;
                }
                double cur = a - u[i0] - v[j];
                if (cur < minv[j]) { minv[j] = cur; way[j] = (int)j0; }
                if (minv[j] < delta) { delta = minv[j]; j1 = j; }
            }
            for (size_t j = 0; j <= N; ++j) {
                if (used[j]) { u[p[j]] += delta; v[j] -= delta; }
                else minv[j] -= delta;
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            size_t j1 = (size_t)way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    double tot = 0.0;
    for (size_t i = 0; i < n_rows; ++i) col_of_row[i] = -1;
    for (size_t j = 1; j <= n_cols; ++j) {
        size_t i = (size_t)p[j];
        if (i >= 1 && i <= n_rows) {
            double c = cost[(i - 1) * n_cols + (j - 1)];
            if (c != INFINITY) {
                col_of_row[i - 1] = (int)(j - 1);
                tot += c;
            }
        }
    }
    if (total) *total = tot;
    return AMIGO_OK;
}

static double path_cost(size_t n, const double *d, const int *order)
{
    double c = 0.0;
    size_t prev = 0;
    for (size_t k = 0; k < n; ++k) {
        c += d[prev * (n + 1) + (size_t)order[k] + 1];
        prev = (size_t)order[k] + 1;
    }
    return c;
}

amigo_status amigo_coord_order(size_t n, const double *d, amigo_coord_work *w, int *order, double *total)
{
    if (n == 0) {
        if (total) *total = 0.0;
        return AMIGO_OK;
    }
    if (d == NULL || w == NULL || order == NULL) return AMIGO_ERR_NULL;
    if (n > AMIGO_COORD_MAX_SITES) return AMIGO_ERR_CAPACITY;
    for (size_t i = 0; i < (n + 1) * (n + 1); ++i)
        if (!cost_ok(d[i])) return AMIGO_ERR_RANGE;
    const size_t S = n + 1;
    if (n <= AMIGO_COORD_EXACT_MAX) {
        /* Held-Karp: hk[mask][j] = cheapest path from the start through 'mask', ending at point j */
        const size_t full = ((size_t)1 << n) - 1;
        for (size_t m = 0; m <= full; ++m)
            for (size_t j = 0; j < n; ++j) { w->hk[m * n + j] = INFINITY; w->hk_parent[m * n + j] = -1; }
        for (size_t j = 0; j < n; ++j) w->hk[((size_t)1 << j) * n + j] = d[j + 1];
        for (size_t m = 1; m <= full; ++m)
            for (size_t j = 0; j < n; ++j) {
                if (!(m & ((size_t)1 << j))) continue;
                double cj = w->hk[m * n + j];
                if (cj == INFINITY) continue;
                for (size_t k = 0; k < n; ++k) {
                    if (m & ((size_t)1 << k)) continue;
                    size_t m2 = m | ((size_t)1 << k);
                    double c = cj + d[(j + 1) * S + k + 1];
                    if (c < w->hk[m2 * n + k]) { w->hk[m2 * n + k] = c; w->hk_parent[m2 * n + k] = (signed char)j; }
                }
            }
        size_t best = 0;
        for (size_t j = 1; j < n; ++j)
            if (w->hk[full * n + j] < w->hk[full * n + best]) best = j;
        if (w->hk[full * n + best] == INFINITY) {
            for (size_t k = 0; k < n; ++k) order[k] = (int)k; /* no finite path: identity order */
        } else {
            size_t m = full, j = best;
            for (size_t k = n; k-- > 0;) {
                order[k] = (int)j;
                int pj = w->hk_parent[m * n + j];
                m &= ~((size_t)1 << j);
                j = pj >= 0 ? (size_t)pj : 0;
            }
        }
    } else {
        /* cheapest insertion into an open path from the start */
        int in_route[AMIGO_COORD_MAX_SITES];
        size_t len = 0;
        memset(in_route, 0, sizeof in_route);
        for (size_t it = 0; it < n; ++it) {
            double best_c = INFINITY;
            size_t best_k = 0, best_pos = 0;
            int found = 0;
            for (size_t k = 0; k < n; ++k) {
                if (in_route[k]) continue;
                for (size_t pos = 0; pos <= len; ++pos) {
                    size_t a = pos == 0 ? 0 : (size_t)order[pos - 1] + 1;
                    double c = d[a * S + k + 1];
                    if (pos < len) {
                        size_t b = (size_t)order[pos] + 1;
                        c += d[(k + 1) * S + b] - d[a * S + b];
                    }
                    if (!found || c < best_c) { best_c = c; best_k = k; best_pos = pos; found = 1; }
                }
            }
            for (size_t q = len; q > best_pos; --q) order[q] = order[q - 1];
            order[best_pos] = (int)best_k;
            in_route[best_k] = 1;
            ++len;
        }
    }
    if (total) *total = path_cost(n, d, order);
    return AMIGO_OK;
}

static double dist3(const double *a, const double *b)
{
    double d[3];
    amigo_v3_sub(d, a, b);
    return amigo_v3_norm(d);
}

amigo_status amigo_coord_plan_routes(const amigo_coord_params *p, size_t n_robots, const double *r_robot_A_m,
                                     const int *active, size_t n_sites, const double *r_site_A_m, const int *site_done,
                                     amigo_coord_cost_fn cost, void *user, amigo_coord_work *w, amigo_coord_plan *out)
{
    if (p == NULL || r_robot_A_m == NULL || cost == NULL || w == NULL || out == NULL) return AMIGO_ERR_NULL;
    if (n_sites > 0 && r_site_A_m == NULL) return AMIGO_ERR_NULL;
    amigo_status st = amigo_coord_params_validate(p);
    if (st != AMIGO_OK) return st;
    if (n_robots == 0) return AMIGO_ERR_PARAM;
    if (n_robots > AMIGO_COORD_MAX_ROBOTS || n_sites > AMIGO_COORD_MAX_SITES) return AMIGO_ERR_CAPACITY;
    for (size_t i = 0; i < n_robots; ++i)
        if (!amigo_v3_isfinite(&r_robot_A_m[3 * i])) return AMIGO_ERR_NONFINITE;
    for (size_t j = 0; j < n_sites; ++j)
        if (!amigo_v3_isfinite(&r_site_A_m[3 * j])) return AMIGO_ERR_NONFINITE;

    /* everything is built in locals (and the workspace); *out is written only at the end */
    amigo_coord_plan *P = out;
    int taken[AMIGO_COORD_MAX_SITES], row_robot[AMIGO_COORD_MAX_ROBOTS], col_site[AMIGO_COORD_MAX_SITES];
    int col_of_row[AMIGO_COORD_MAX_ROBOTS];
    size_t len[AMIGO_COORD_MAX_ROBOTS];
    size_t cap = p->max_sites_per_robot ? p->max_sites_per_robot : AMIGO_COORD_MAX_SITES;
    int routes[AMIGO_COORD_MAX_ROBOTS][AMIGO_COORD_MAX_SITES];
    int act[AMIGO_COORD_MAX_ROBOTS];
    for (size_t i = 0; i < n_robots; ++i) { act[i] = active ? (active[i] != 0) : 1; len[i] = 0; }
    for (size_t j = 0; j < n_sites; ++j) taken[j] = site_done ? (site_done[j] != 0) : 0;

    /* 1. rounds of optimal assignment */
    for (;;) {
        size_t nr = 0, nc = 0;
        for (size_t i = 0; i < n_robots; ++i)
            if (act[i] && len[i] < cap) row_robot[nr++] = (int)i;
        for (size_t j = 0; j < n_sites; ++j)
            if (!taken[j]) col_site[nc++] = (int)j;
        if (nr == 0 || nc == 0) break;
        for (size_t a = 0; a < nr; ++a) {
            size_t i = (size_t)row_robot[a];
            const double *from = len[i] ? &r_site_A_m[3 * (size_t)routes[i][len[i] - 1]] : &r_robot_A_m[3 * i];
            for (size_t b = 0; b < nc; ++b) {
                double c = NAN;
                st = cost(user, i, from, &r_site_A_m[3 * (size_t)col_site[b]], &c);
                if (st < 0) return st;
                if (!cost_ok(c)) return AMIGO_ERR_RANGE;
                w->cost[a * nc + b] = c;
            }
        }
        if ((st = amigo_coord_assign(nr, nc, w->cost, col_of_row, NULL)) != AMIGO_OK) return st;
        size_t got = 0;
        for (size_t a = 0; a < nr; ++a) {
            if (col_of_row[a] < 0) continue;
            size_t i = (size_t)row_robot[a];
            int j = col_site[col_of_row[a]];
            routes[i][len[i]++] = j;
            taken[j] = 1;
            ++got;
        }
        if (got == 0) break; /* the rest is unreachable */
    }

    /* 2. order each route */
    double rcost[AMIGO_COORD_MAX_ROBOTS];
    for (size_t i = 0; i < n_robots; ++i) {
        size_t n = len[i];
        rcost[i] = 0.0;
        if (n == 0) continue;
        const size_t S = n + 1;
        if (S * S > sizeof w->cost / sizeof w->cost[0]) return AMIGO_ERR_CAPACITY;
        for (size_t a = 0; a < S; ++a)
            for (size_t b = 0; b < S; ++b) {
                double c = 0.0;
                if (a != b && b != 0) {
                    const double *from = a == 0 ? &r_robot_A_m[3 * i] : &r_site_A_m[3 * (size_t)routes[i][a - 1]];
                    st = cost(user, i, from, &r_site_A_m[3 * (size_t)routes[i][b - 1]], &c);
                    if (st < 0) return st;
                    if (!cost_ok(c)) return AMIGO_ERR_RANGE;
                }
                w->cost[a * S + b] = c;
            }
        int order[AMIGO_COORD_MAX_SITES], round_order[AMIGO_COORD_MAX_SITES];
        double c_opt = 0.0;
        if ((st = amigo_coord_order(n, w->cost, w, order, &c_opt)) != AMIGO_OK) return st;
        for (size_t k = 0; k < n; ++k) round_order[k] = (int)k;
        double c_round = path_cost(n, w->cost, round_order);
        const int *use = (c_round < c_opt) ? round_order : order;
        int reordered[AMIGO_COORD_MAX_SITES];
        for (size_t k = 0; k < n; ++k) reordered[k] = routes[i][use[k]];
        memcpy(routes[i], reordered, n * sizeof(int));
    }

    /* 3. separation schedule */
    int slots[AMIGO_COORD_MAX_ROBOTS][AMIGO_COORD_MAX_SITES];
    size_t next[AMIGO_COORD_MAX_ROBOTS];
    const double *pos[AMIGO_COORD_MAX_ROBOTS];
    int dropped[AMIGO_COORD_MAX_SITES];
    size_t n_dropped = 0;
    for (size_t i = 0; i < n_robots; ++i) { next[i] = 0; pos[i] = &r_robot_A_m[3 * i]; }
    const double dmin = p->min_separation_m;
    size_t slot = 0;
    for (;;) {
        int remaining = 0, moved_any = 0;
        int moving[AMIGO_COORD_MAX_ROBOTS];
        const double *landing[AMIGO_COORD_MAX_ROBOTS];
        size_t n_land = 0;
        for (size_t i = 0; i < n_robots; ++i) moving[i] = 0;
        for (size_t i = 0; i < n_robots; ++i) {
            if (next[i] >= len[i]) continue;
            remaining = 1;
            const double *tgt = &r_site_A_m[3 * (size_t)routes[i][next[i]]];
            int ok = 1;
            for (size_t l = 0; l < n_land && ok; ++l)
                if (dist3(tgt, landing[l]) < dmin) ok = 0;
            for (size_t k = 0; k < n_robots && ok; ++k)
                if (k != i && !moving[k] && dist3(tgt, pos[k]) < dmin) ok = 0; /* k rests (or is undecided) */
            if (ok) {
                moving[i] = 1;
                landing[n_land++] = tgt;
                slots[i][next[i]] = (int)slot;
                moved_any = 1;
            }
        }
        if (!remaining) break;
        if (!moved_any) {
            /* blocked for good: drop the first blocked robot's next site */
            for (size_t i = 0; i < n_robots; ++i) {
                if (next[i] >= len[i]) continue;
                dropped[n_dropped++] = routes[i][next[i]];
                for (size_t k = next[i]; k + 1 < len[i]; ++k) routes[i][k] = routes[i][k + 1];
                --len[i];
                break;
            }
            continue;
        }
        for (size_t i = 0; i < n_robots; ++i)
            if (moving[i]) { pos[i] = &r_site_A_m[3 * (size_t)routes[i][next[i]]]; ++next[i]; }
        ++slot;
    }
    /* final route costs */
    for (size_t i = 0; i < n_robots; ++i) {
        const double *from = &r_robot_A_m[3 * i];
        for (size_t k = 0; k < len[i]; ++k) {
            double c = 0.0;
            const double *to = &r_site_A_m[3 * (size_t)routes[i][k]];
            if ((st = cost(user, i, from, to, &c)) < 0) return st;
            if (!cost_ok(c)) return AMIGO_ERR_RANGE;
            rcost[i] += c;
            from = to;
        }
    }
    /* write the plan */
    memset(P, 0, sizeof *P);
    P->n_robots = n_robots;
    P->n_sites = n_sites;
    P->n_slots = slot;
    for (size_t i = 0; i < n_robots; ++i) {
        P->active[i] = act[i];
        P->route_len[i] = len[i];
        memcpy(P->route[i], routes[i], len[i] * sizeof(int));
        memcpy(P->slot[i], slots[i], len[i] * sizeof(int));
        P->route_cost[i] = rcost[i];
        P->total_cost += rcost[i];
    }
    for (size_t j = 0; j < n_sites; ++j) {
        P->site_done[j] = site_done ? (site_done[j] != 0) : 0;
        if (!taken[j]) P->unassigned[P->n_unassigned++] = (int)j;
    }
    for (size_t k = 0; k < n_dropped; ++k) P->unassigned[P->n_unassigned++] = dropped[k];
    return AMIGO_OK;
}

amigo_status amigo_coord_replan(const amigo_coord_params *p, const amigo_coord_plan *prev, const size_t *progress,
                                size_t failed, const double *r_robot_A_m, const double *r_site_A_m,
                                amigo_coord_cost_fn cost, void *user, amigo_coord_work *w, amigo_coord_plan *out)
{
    if (p == NULL || prev == NULL || progress == NULL || r_robot_A_m == NULL || w == NULL || out == NULL)
        return AMIGO_ERR_NULL;
    if (prev->n_robots == 0 || prev->n_robots > AMIGO_COORD_MAX_ROBOTS || prev->n_sites > AMIGO_COORD_MAX_SITES)
        return AMIGO_ERR_RANGE;
    if (failed >= prev->n_robots) return AMIGO_ERR_RANGE;
    int done[AMIGO_COORD_MAX_SITES], act[AMIGO_COORD_MAX_ROBOTS];
    for (size_t j = 0; j < prev->n_sites; ++j) done[j] = prev->site_done[j];
    for (size_t i = 0; i < prev->n_robots; ++i) {
        if (progress[i] > prev->route_len[i]) return AMIGO_ERR_RANGE;
        for (size_t k = 0; k < progress[i]; ++k) done[prev->route[i][k]] = 1;
        act[i] = prev->active[i] && i != failed;
    }
    return amigo_coord_plan_routes(p, prev->n_robots, r_robot_A_m, act, prev->n_sites, r_site_A_m, done, cost, user, w,
                                   out);
}
