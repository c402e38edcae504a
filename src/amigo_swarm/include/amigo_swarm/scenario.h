/**
 * @file scenario.h
 * @brief Mission scenarios: a YAML file (libyaml) that names the body, the robots with their start
 *        points and science sites (or a site pool the swarm coordinator assigns), the physical and
 *        numerical parameters, the seed and the Monte Carlo dispersions. SI throughout.
 *
 * Defaults then validate (Box2D style): amigo_scenario_default() fills every optional value,
 * amigo_scenario_load() overwrites what the file gives and rejects what it cannot accept, naming the
 * file, the line and the key: an unknown key, a missing required value, a wrong type, a value out of
 * its range. Geometric checks that need the shape model (a site inside the body, an unreachable site)
 * are done by amigo_mission_create() (mission.h) with the same "file:line: key: problem" message,
 * from the line numbers kept here.
 *
 * File layout (every key listed; `*` = required):
 * @code
 * scenario: default_swarm               # name (default: the file's stem)
 * seed: 1                               # [-] rng seed (Monte Carlo run k uses seed + k)
 * body:
 *   name: itokawa                       # * label
 *   shape: shapes/itokawa_....obj       # * mesh for contact and the surface (relative to the
 *                                       #   scenario's directory, then to the data dir)
 *   gravity_shape: shapes/....obj       #   mesh for the polyhedral gravity (default: shape)
 *   units: km                           #   km | m (default km)
 *   zero_based: false                   #   face indices start at 0 (default false)
 *   gm_m3s2: 2.34268                    # * [m^3/s^2] GM (the gravity mesh's density is fitted to it)
 *   period_s: 43676.6                   # * [s] spin period about +z
 * robots:                               # * 1..AMIGO_SCENARIO_MAX_ROBOTS
 *   - name: amigo1                      # * unique
 *     start_m: [x, y, z]                # * [m] start point, asteroid_fixed (projected onto the surface)
 *     sites_m: [[x, y, z], ...]         #   [m] science sites in visiting order (projected)
 * site_pool_m: [[x, y, z], ...]         #   [m] sites assigned to robots by hop cost (coord.h) when no
 *                                       #   robot has sites_m of its own
 * params: { ... }                       #   amigo_scenario_params (keys = field names below)
 * dispersions: { ... }                  #   amigo_scenario_dispersions (keys = field names below)
 * @endcode
 * A site "on the surface" is a point within site_surface_tol_m of the mesh (it is then projected
 * onto it); deeper than that is "inside the body", higher is "above the surface".
 */
#ifndef AMIGO_SWARM_SCENARIO_H
#define AMIGO_SWARM_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"
#include "amigo_gnc/asmc.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AMIGO_SCENARIO_MAX_ROBOTS 16  /**< robots per scenario */
#define AMIGO_SCENARIO_MAX_SITES 16   /**< sites per robot */
#define AMIGO_SCENARIO_MAX_POOL 64    /**< sites in the pool */
#define AMIGO_SCENARIO_NAME_LEN 64    /**< names, NUL included */
#define AMIGO_SCENARIO_PATH_LEN 512   /**< paths, NUL included */

/** The asteroid. */
typedef struct amigo_scenario_body {
    char name[AMIGO_SCENARIO_NAME_LEN];          /**< label (required) */
    char shape_path[AMIGO_SCENARIO_PATH_LEN];    /**< resolved path of the surface / contact mesh (required) */
    char gravity_path[AMIGO_SCENARIO_PATH_LEN];  /**< resolved path of the gravity mesh ("" = shape_path) */
    amigo_shape_units units;                     /**< unit of both files (default km) */
    int zero_based;                              /**< 1: zero-based face indices (default 0) */
    double gm_m3s2;                              /**< [m^3/s^2] > 0 (required) */
    double period_s;                             /**< [s] spin period about +z of asteroid_fixed, > 0 (required) */
} amigo_scenario_body;

/** One robot: start and its own sites. */
typedef struct amigo_scenario_robot {
    char name[AMIGO_SCENARIO_NAME_LEN];                 /**< unique name (required) */
    double start_A_m[3];                                /**< [m] start point, asteroid_fixed (required) */
    size_t n_sites;                                     /**< [-] sites in sites_A_m */
    double sites_A_m[AMIGO_SCENARIO_MAX_SITES][3];      /**< [m] science sites in visiting order, asteroid_fixed */
    int line;                                           /**< [-] line of the robot's entry in the file */
    int start_line;                                     /**< [-] line of start_m */
    int site_line[AMIGO_SCENARIO_MAX_SITES];            /**< [-] line of each site */
} amigo_scenario_robot;

/** Where the robot's planner takes its own position from (params.navigation). */
typedef enum amigo_scenario_navigation {
    AMIGO_SCENARIO_NAV_TRUTH = 0,    /**< `truth`: the true state (default) */
    AMIGO_SCENARIO_NAV_TRACKING = 1  /**< `tracking`: the mothership's track estimate delivered over the link */
} amigo_scenario_navigation;

/** Cost of a robot -> site leg when a site pool is assigned (params.assignment_cost). */
typedef enum amigo_scenario_assignment_cost {
    AMIGO_SCENARIO_COST_DISTANCE = 0, /**< `distance`: straight-line distance [m] (default, cheap) */
    AMIGO_SCENARIO_COST_HOP = 1       /**< `hop`: the runner's burn planner's delta-v [m/s] of the hop(s) */
} amigo_scenario_assignment_cost;

/** Physical and numerical parameters (the `params:` mapping; keys are the field names). */
typedef struct amigo_scenario_params {
    /* regolith (contact.h) */
    double K_cube_npm;        /**< [N/m] corner stiffness, > 0 (default: amigo_contact_params_default) */
    double C_cube_nspm;       /**< [N s/m] corner damping, >= 0 */
    double K_sphere_npm;      /**< [N/m] sphere stiffness, > 0 */
    double C_sphere_nspm;     /**< [N s/m] sphere damping, >= 0 */
    double mu;                /**< [-] Coulomb friction, >= 0 */
    /* actuators (actuators.h) */
    double thrust_n;          /**< [N] per nozzle, > 0 (default 30e-6, NOTES.md) */
    double isp_s;             /**< [s] > 0 (default 60, assumed) */
    double propellant_kg;     /**< [kg] tank load per robot, > 0 (default 0.010) */
    char gains_file[AMIGO_SCENARIO_PATH_LEN]; /**< ASMC gains YAML ("" = amigo_asmc_params_default) */
    /* numerics */
    double dt_s;              /**< [s] outer (lockstep) step = control and valve period, > 0 (default 0.5) */
    double h_flight_s;        /**< [s] RK4 step away from the terrain, 0 < h <= dt (default 0.5) */
    double h_contact_s;       /**< [s] RK4 step near / in contact, 0 < h <= h_flight (default 0.02) */
    double gravity_refresh_m; /**< [m] the field is re-evaluated when the robot moved this far from the
                                   last evaluation and linearised with H in between; 0 = exact at every
                                   right-hand side (default 0.5) */
    double t_max_s;           /**< [s] simulated time limit, > 0 (default 43200) */
    /* mission */
    double dwell_s;           /**< [s] science dwell at each site, >= 0 (default 600) */
    double popup_apex_s;      /**< [s] time from lift-off to the apex of the pop-up in which the robot turns
                                   to its launch attitude (mission.h), > 0 (default 300) */
    double tof_factor;        /**< [-] coast time = tof_factor sqrt(2 D / g), > 0.5 (default 2.0) */
    double cone_rad;          /**< [rad] launch direction within this of the local normal, in (0, pi/2) (default 0.7) */
    double max_hop_m;         /**< [m] longer legs are split into hops, > 0 (default 80) */
    double escape_fraction;   /**< [-] launch speed at most this fraction of the local escape speed, (0, 1] (default 0.7) */
    double site_tolerance_m;  /**< [m] a site is reached when the robot rests within this, > 0 (default 5) */
    int max_correction_hops;  /**< [-] extra hops toward a missed site, >= 0 (default 2) */
    double site_surface_tol_m;/**< [m] a site must lie within this of the surface, > 0 (default 5) */
    double upright_tilt_rad;  /**< [rad] at rest, tipped when body z is further than this from the normal (default 0.6) */
    double upright_ok_rad;    /**< [rad] an up-righting is done when the robot rests within this of the normal, in
                                   (0, upright_tilt_rad] (default 0.35 = 20 deg: a robot resting upright on its
                                   four corners on the rough mesh shows 5-17 deg to the closest facet's normal,
                                   a tipped one, on a cube edge and the sphere, 38-50 deg; the former 0.1 rad
                                   lifted upright robots off again) */
    double csv_every_s;       /**< [s] CSV sample period, >= dt (default 5) */
    int upright_mode;         /**< [-] 0: pop-up glue (lift-off along body +z, ASMC in flight); 1: the
                                   up-righting controller of amigo_gnc/upright.h (eq 47) on both chip
                                   axes while in contact (default 0) */
    amigo_scenario_navigation navigation; /**< YAML `navigation: truth | tracking`: the position each hop is
                                   planned from (mission.h "Navigation"; default truth) */
    amigo_scenario_assignment_cost assignment_cost; /**< YAML `assignment_cost: distance | hop`: the cost by
                                   which site_pool_m is assigned and ordered (coord.h; default distance) */
} amigo_scenario_params;

/** Monte Carlo dispersions (the `dispersions:` mapping). Each run draws from them with its own seed. */
typedef struct amigo_scenario_dispersions {
    double attitude_rad;      /**< [rad] sigma of the initial attitude error about a random axis, >= 0 */
    double inertia_frac;      /**< [-] inertia scaled by U(1 - f, 1 + f) per axis, in [0, 0.9] (issue: 0.2) */
    double regolith_frac;     /**< [-] K, C, mu scaled by U(1 - f, 1 + f), in [0, 0.9] */
    double misalign_rad;      /**< [rad] sigma of each nozzle's thrust-axis misalignment, >= 0 */
    double nozzle_fail_prob;  /**< [-] probability that a robot has one nozzle stuck closed, [0, 1] */
} amigo_scenario_dispersions;

/** A whole scenario. Large (keep it static or on the heap). */
typedef struct amigo_scenario {
    char name[AMIGO_SCENARIO_NAME_LEN];         /**< scenario name */
    char path[AMIGO_SCENARIO_PATH_LEN];         /**< the file it came from ("" when built in code) */
    uint64_t seed;                              /**< [-] rng seed */
    amigo_scenario_body body;                   /**< asteroid */
    size_t n_robots;                            /**< [-] robots */
    amigo_scenario_robot robots[AMIGO_SCENARIO_MAX_ROBOTS]; /**< robots */
    size_t n_pool;                              /**< [-] sites in the pool */
    double pool_A_m[AMIGO_SCENARIO_MAX_POOL][3];/**< [m] pool sites, asteroid_fixed */
    int pool_line[AMIGO_SCENARIO_MAX_POOL];     /**< [-] line of each pool site */
    amigo_scenario_params params;               /**< parameters */
    amigo_scenario_dispersions disp;            /**< dispersions (all 0 by default) */
    amigo_asmc_params asmc;                     /**< gains (from gains_file, else the defaults) */
} amigo_scenario;

/** Fill @p sc with every default (no robots, no body). @return AMIGO_OK, AMIGO_ERR_NULL */
amigo_status amigo_scenario_default(amigo_scenario *sc);

/** @return the default parameters listed in amigo_scenario_params. */
amigo_scenario_params amigo_scenario_params_default(void);

/**
 * Range checks of the parameters and dispersions (the ones that need no file).
 * @param err optional message "params: <key>: <problem>"
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_PARAM
 */
amigo_status amigo_scenario_validate(const amigo_scenario *sc, amigo_errbuf *err);

/**
 * Load a scenario file: defaults, then the file's values, then amigo_scenario_validate() and the
 * gains file. Paths in the file are resolved against the scenario's directory first, then against
 * @p data_dir (NULL = the AMIGO_DATA_DIR compile definition), then the repository root above it.
 * @param path     the YAML file
 * @param data_dir directory of the shape models (NULL = default)
 * @param sc       out (contents undefined on failure)
 * @param err      optional: "<file>:<line>: <key>: <problem>"
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO (file or a referenced file missing), AMIGO_ERR_PARSE
 *         (YAML syntax, unknown key, wrong type, missing value), AMIGO_ERR_PARAM (a value out of range)
 */
amigo_status amigo_scenario_load(const char *path, const char *data_dir, amigo_scenario *sc, amigo_errbuf *err);

/**
 * Read ASMC gains from a flat YAML mapping (the keys of config/asmc.yaml: k1, tau, sigma, beta, p, k2_0,
 * k3_0, k2_max, k3_max, adapt_deadzone, omega_slew_max, u_levels_xy, u_max_z, dt_s), on top of @p a's
 * values, then amigo_asmc_params_validate().
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_IO, AMIGO_ERR_PARSE, AMIGO_ERR_PARAM
 */
amigo_status amigo_scenario_load_gains(const char *path, amigo_asmc_params *a, amigo_errbuf *err);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_SCENARIO_H */
