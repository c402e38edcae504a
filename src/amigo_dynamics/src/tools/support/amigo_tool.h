/**
 * @file amigo_tool.h
 * @brief Shared command-line support of the AMIGO tools (not a core module: these functions print
 *        to stderr). Built as the static library amigo_dynamics_toolsupport, which every tool of
 *        every package links (amigo_add_tools in cmake/amigo_common.cmake).
 *
 * One implementation of what the tools had each written again: number and vector parsing, clocks,
 * and the body options `--shape NAME|FILE [--units km|m] [--zero-based] [--flip-inward]
 * [--gm GM | --density RHO] [--period-h P] [--data-dir DIR]` with the loading of the mesh.
 */
#ifndef AMIGO_DYNAMICS_TOOL_H
#define AMIGO_DYNAMICS_TOOL_H

#include <stddef.h>
#include <stdio.h>

#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/shape.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Parse a whole string as one finite double. @return 0 ok (*x set), -1 otherwise (*x untouched). */
int amigo_tool_parse_double(const char *s, double *x);

/** Parse exactly @p n comma-separated finite doubles ("x,y,z"). @return 0 ok (v set), -1 otherwise. */
int amigo_tool_parse_vec(const char *s, size_t n, double *v);

/** [s] CLOCK_MONOTONIC wall time. */
double amigo_tool_wall_s(void);

/** [s] CPU time of the calling thread (immune to time-slicing on a loaded machine). */
double amigo_tool_thread_cpu_s(void);

/** [s] CPU time of the whole process (all threads). */
double amigo_tool_process_cpu_s(void);

/** Which body options a tool accepts (bit mask for amigo_tool_body_arg()). */
enum {
    AMIGO_TOOL_OPT_SHAPE = 1u << 0,    /**< --shape NAME|FILE, --units km|m, --zero-based, --data-dir DIR */
    AMIGO_TOOL_OPT_FLIP = 1u << 1,     /**< --flip-inward */
    AMIGO_TOOL_OPT_GM = 1u << 2,       /**< --gm GM [m^3/s^2] */
    AMIGO_TOOL_OPT_DENSITY = 1u << 3,  /**< --density RHO [kg/m^3] */
    AMIGO_TOOL_OPT_PERIOD = 1u << 4    /**< --period-h P [h] */
};

/** The body options as given on the command line (NULL / NAN / 0 = not given). */
typedef struct amigo_tool_body_opts {
    const char *shape;    /**< --shape: a named body of bodies.h or a shape file */
    const char *units;    /**< --units: "km" or "m" (checked when parsed) */
    const char *data_dir; /**< --data-dir: data directory of the named bodies (NULL = default) */
    int zero_based;       /**< --zero-based given */
    int flip_inward;      /**< --flip-inward given */
    double gm_m3s2;       /**< [m^3/s^2] --gm (> 0), NAN when not given */
    double density_kgm3;  /**< [kg/m^3] --density (> 0), NAN when not given */
    double period_h;      /**< [h] --period-h (> 0), NAN when not given */
} amigo_tool_body_opts;

/** Nothing given. */
amigo_tool_body_opts amigo_tool_body_opts_init(void);

/**
 * Consume argv[*i] (and its value argv[*i + 1], advancing *i) when it is one of the body options in
 * @p accept. Values are checked (units km|m; GM, density and period finite and > 0).
 * @param prog  message prefix, e.g. "amigo_gravity"
 * @return 1 consumed, 0 not a body option (nothing changed), -1 bad or missing value (message on
 *         stderr; the tool exits 2)
 */
int amigo_tool_body_arg(const char *prog, int argc, char **argv, int *i, unsigned accept, amigo_tool_body_opts *o);

/** A loaded body: its mesh and resolved constants. Release with amigo_tool_body_free(). */
typedef struct amigo_tool_body {
    amigo_shape shape;               /**< the mesh (SI, asteroid_fixed = file frame) */
    const amigo_body_info *info;     /**< the named body, NULL for a shape file */
    const char *name;                /**< body name, or the file as given */
    double gm_m3s2;                  /**< [m^3/s^2] given or the named body's; NAN when neither */
    double period_h;                 /**< [h] given or the named body's; NAN when neither */
    int flipped;                     /**< 1: an inward mesh was flipped (--flip-inward) */
} amigo_tool_body;

/** Result of amigo_tool_body_load(). */
typedef enum amigo_tool_load_result {
    AMIGO_TOOL_LOADED = 0,      /**< loaded */
    AMIGO_TOOL_BAD_ARGS = -2,   /**< no --shape, unknown name and no such file, --units/--zero-based on a named body */
    AMIGO_TOOL_BAD_SHAPE = -1   /**< the file was found but refused (message names file, line, problem) */
} amigo_tool_load_result;

/**
 * Resolve --shape (an existing file first, else a named body, whose units, index base, GM and
 * period apply unless given) and load the mesh. --units / --zero-based with a named body are
 * refused (the body brings its own), and so are --gm with --density. Messages go to stderr prefixed with @p prog.
 * @return AMIGO_TOOL_LOADED (out filled), AMIGO_TOOL_BAD_ARGS or AMIGO_TOOL_BAD_SHAPE (out untouched)
 */
amigo_tool_load_result amigo_tool_body_load(const char *prog, const amigo_tool_body_opts *o, amigo_tool_body *out);

/**
 * Density [kg/m^3]: --density when given, else GM / (G V) from the body's GM (given or named).
 * @return 0 ok, -1 neither is known or the density cannot be derived (message on stderr)
 */
int amigo_tool_body_density(const char *prog, const amigo_tool_body_opts *o, const amigo_tool_body *b, double *rho_kgm3);

/** Free the mesh of a loaded body. */
void amigo_tool_body_free(amigo_tool_body *b);

/** Print the named bodies (name, GM, period, file) to @p f, one a line, indented by two blanks. */
void amigo_tool_list_bodies(FILE *f);

#ifdef __cplusplus
}
#endif
#endif
