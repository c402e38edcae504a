/**
 * @file coord.h
 * @brief Swarm coordination (paper: concept of operations -- several robots share the science
 *        sites, each hops through its sequence): assign sites to robots by hop cost with an optimal
 *        assignment, order each robot's route, keep robots apart, re-plan when a robot fails.
 *
 * Method (the paper is silent; our choice, documented):
 * 1. Assignment in rounds: in each round every active robot with spare capacity gets at most one
 *    of the remaining sites, by an optimal (minimum total cost) assignment -- Kuhn-Munkres with
 *    potentials, O(n^3) -- of the robots' current positions (start, then the site taken in the
 *    previous round) to the remaining sites. Unreachable pairs (cost = +INFINITY) are never
 *    assigned; sites nobody can reach are reported as unassigned.
 * 2. Route order: each robot's set of sites is then ordered as an open path from its start of
 *    minimum total hop cost: exact (Held-Karp dynamic programme) up to AMIGO_COORD_EXACT_MAX
 *    sites, cheapest insertion above that (never worse than the round order, which is kept if
 *    cheaper).
 * 3. Separation schedule: hops happen in synchronous slots (hop k of every robot nominally in slot k).
 *    A robot lands in a slot only if its target is at least min_separation_m from the targets of
 *    the robots landing in the same slot and from the positions of the robots resting during it;
 *    otherwise it waits a slot. A site that stays blocked (another robot rests near it for good) is
 *    dropped and reported as unassigned rather than violating the separation.
 * 4. Re-plan after a failure: the failed robot is deactivated, the sites already reached stay done,
 *    and steps 1-3 run again on the remaining sites from the robots' current positions.
 *
 * The hop cost comes from a callback (the hop planner's delta-v or propellant); amigo_coord_euclidean_cost()
 * is a distance proxy. No allocation: the caller owns the plan and the workspace (both fixed size).
 */
#ifndef AMIGO_SWARM_COORD_H
#define AMIGO_SWARM_COORD_H

#include <stddef.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_COORD_MAX_ROBOTS 32  /**< robots per plan */
#define AMIGO_COORD_MAX_SITES 128  /**< science sites per plan */
#define AMIGO_COORD_EXACT_MAX 10   /**< route ordering is exact (Held-Karp) up to this many sites per robot */

/** Coordination parameters. Validate with amigo_coord_params_validate(). */
typedef struct amigo_coord_params {
    double min_separation_m;     /**< [m] minimum distance between simultaneous landing targets and
                                      between a landing target and a resting robot, >= 0 */
    size_t max_sites_per_robot;  /**< [-] capacity of each robot's route, 0 = unlimited */
} amigo_coord_params;

/**
 * Hop cost of robot @p robot from @p from_A_m to @p to_A_m (e.g. delta-v [m/s] or propellant [kg]).
 * @param cost out: >= 0, +INFINITY when the hop is impossible
 * @return AMIGO_OK or a negative status (propagated by the planner).
 */
typedef amigo_status (*amigo_coord_cost_fn)(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3],
                                            double *cost);

/** amigo_coord_cost_fn: straight-line distance [m] (user ignored). @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE. */
amigo_status amigo_coord_euclidean_cost(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3],
                                        double *cost);

/** Context of amigo_coord_hop_cost(): the GNC hop planner (amigo_gnc/planner.h) and the cost wanted. */
typedef struct amigo_coord_hop_cost_ctx {
    struct amigo_planner *planner; /**< the hop planner (not owned) */
    int use_propellant;            /**< [-] 1: cost = propellant [kg]; 0: cost = delta-v [m/s] */
    double max_hop_m;              /**< [m] pairs farther apart than this are unreachable without planning (> 0) */
    unsigned long n_planned;       /**< [-] hops planned so far (statistics) */
    unsigned long n_unreachable;   /**< [-] pairs found unreachable */
} amigo_coord_hop_cost_ctx;

/**
 * amigo_coord_cost_fn on the hop planner (@p user = amigo_coord_hop_cost_ctx *): the finite-burn hop
 * of amigo_planner_hop_plan() (least-propellant time of flight), its delta-v or propellant. Pairs the
 * planner cannot fly (AMIGO_ERR_UNREACHABLE, _ESCAPE, _TERRAIN, _CONVERGENCE) or farther than
 * max_hop_m cost +INFINITY; coincident points cost 0.
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM (max_hop_m), or the
 *         planner's other negative status (e.g. AMIGO_ERR_INTEGRATOR).
 */
amigo_status amigo_coord_hop_cost(void *user, size_t robot, const double from_A_m[3], const double to_A_m[3],
                                  double *cost);

/** A swarm plan: routes, landing slots, costs. */
typedef struct amigo_coord_plan {
    size_t n_robots;                                         /**< robots in the plan */
    size_t n_sites;                                          /**< sites in the plan */
    int active[AMIGO_COORD_MAX_ROBOTS];                      /**< 1 when the robot takes part */
    size_t route_len[AMIGO_COORD_MAX_ROBOTS];                /**< sites in each route */
    int route[AMIGO_COORD_MAX_ROBOTS][AMIGO_COORD_MAX_SITES];/**< site indices in visiting order */
    int slot[AMIGO_COORD_MAX_ROBOTS][AMIGO_COORD_MAX_SITES]; /**< landing slot of each hop (increasing; waits make gaps) */
    double route_cost[AMIGO_COORD_MAX_ROBOTS];               /**< total hop cost of each route (cost-function units) */
    double total_cost;                                       /**< sum of the route costs */
    size_t n_slots;                                          /**< slots until the last landing */
    size_t n_unassigned;                                     /**< sites left out (unreachable or blocked) */
    int unassigned[AMIGO_COORD_MAX_SITES];                   /**< their indices */
    int site_done[AMIGO_COORD_MAX_SITES];                    /**< 1 for sites reached before this plan (re-plans) */
} amigo_coord_plan;

/** Scratch memory of the planner (large: allocate once, e.g. static or malloc'd by the caller). */
typedef struct amigo_coord_work {
    double cost[AMIGO_COORD_MAX_ROBOTS * AMIGO_COORD_MAX_SITES];   /**< round cost matrix */
    double d[(AMIGO_COORD_EXACT_MAX + 1) * (AMIGO_COORD_EXACT_MAX + 1)]; /**< route distance table */
    double hk[(1u << AMIGO_COORD_EXACT_MAX) * AMIGO_COORD_EXACT_MAX];    /**< Held-Karp costs */
    signed char hk_parent[(1u << AMIGO_COORD_EXACT_MAX) * AMIGO_COORD_EXACT_MAX]; /**< Held-Karp parents */
} amigo_coord_work;

/** @return defaults: 20 m separation, unlimited capacity. */
amigo_coord_params amigo_coord_params_default(void);
/** @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM. */
amigo_status amigo_coord_params_validate(const amigo_coord_params *p);

/**
 * Optimal assignment (Kuhn-Munkres): minimise the total cost of matching rows to distinct columns;
 * with n_rows > n_cols some rows stay unmatched, with n_rows < n_cols some columns. Entries
 * +INFINITY are forbidden (such rows stay unmatched when nothing finite is left).
 * @param cost   [any] n_rows x n_cols row-major, finite >= 0 or +INFINITY
 * @param col_of_row out: n_rows column indices, -1 for unmatched rows
 * @param total  out (may be NULL): sum of the matched costs
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (a negative or NaN cost), AMIGO_ERR_CAPACITY
 *         (n_rows > AMIGO_COORD_MAX_SITES or n_cols > AMIGO_COORD_MAX_SITES).
 */
amigo_status amigo_coord_assign(size_t n_rows, size_t n_cols, const double *cost, int *col_of_row, double *total);

/**
 * Best open path from a start through all of n points (cost table d: (n+1) x (n+1) row-major,
 * index 0 = the start, 1..n the points; d[i][j] = cost from i to j, may be asymmetric).
 * Exact for n <= AMIGO_COORD_EXACT_MAX (Held-Karp), cheapest insertion above.
 * @param order out: n point indices (0-based, i.e. table index - 1) in visiting order
 * @param total out (may be NULL)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_RANGE (negative or NaN cost), AMIGO_ERR_CAPACITY (n > AMIGO_COORD_MAX_SITES).
 */
amigo_status amigo_coord_order(size_t n, const double *d, amigo_coord_work *w, int *order, double *total);

/**
 * Plan the swarm (steps 1-3 of the file comment).
 * @param n_robots     robots, 1..AMIGO_COORD_MAX_ROBOTS
 * @param r_robot_A_m  [m] 3 n_robots current positions, asteroid_fixed
 * @param active       n_robots flags (1 = available), NULL = all
 * @param n_sites      sites, 0..AMIGO_COORD_MAX_SITES
 * @param r_site_A_m   [m] 3 n_sites site positions, asteroid_fixed
 * @param site_done    n_sites flags (1 = already reached, skip), NULL = none
 * @param cost         hop cost callback; @param user its context
 * @param w            scratch; @param out the plan (written only on success)
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE, AMIGO_ERR_PARAM, AMIGO_ERR_CAPACITY,
 *         AMIGO_ERR_RANGE (a negative or NaN hop cost), or the callback's negative status.
 */
amigo_status amigo_coord_plan_routes(const amigo_coord_params *p, size_t n_robots, const double *r_robot_A_m,
                                     const int *active, size_t n_sites, const double *r_site_A_m, const int *site_done,
                                     amigo_coord_cost_fn cost, void *user, amigo_coord_work *w, amigo_coord_plan *out);

/**
 * Re-plan after robot @p failed stops (step 4): sites that robots reached (the first progress[i]
 * of route i of @p prev) stay done, the failed robot (and robots inactive in @p prev) take no more
 * sites, the rest is planned again from the robots' current positions.
 * @param progress n_robots counts of sites each robot has reached so far in @p prev
 * @return as amigo_coord_plan_routes(); AMIGO_ERR_RANGE when @p failed or a progress count is out of range.
 */
amigo_status amigo_coord_replan(const amigo_coord_params *p, const amigo_coord_plan *prev, const size_t *progress,
                                size_t failed, const double *r_robot_A_m, const double *r_site_A_m,
                                amigo_coord_cost_fn cost, void *user, amigo_coord_work *w, amigo_coord_plan *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_COORD_H */
