/**
 * @file shape.h
 * @brief Asteroid shape models: loading (OBJ, PDS v/f .tab, bare "nv nf" format), validation
 *        (closed 2-manifold, outward winding, no degenerate/duplicate faces, positive volume) and
 *        constant-density mass properties including the degree-2 harmonic coefficients.
 *
 * The asteroid-fixed frame A is the shape file's own frame (no recentring); positions are r_PO_A
 * (relative to the file origin O, A components, metres).
 */
#ifndef AMIGO_DYNAMICS_SHAPE_H
#define AMIGO_DYNAMICS_SHAPE_H

#include <stddef.h>
#include <stdint.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Length unit of the numbers in a shape file. */
typedef enum amigo_shape_units {
    AMIGO_SHAPE_UNITS_KM = 0, /**< kilometres (the PDS default) */
    AMIGO_SHAPE_UNITS_M = 1   /**< metres */
} amigo_shape_units;

/** How to read and repair a shape file. Start from amigo_shape_load_opts_default(). */
typedef struct amigo_shape_load_opts {
    amigo_shape_units units; /**< unit of the file's coordinates */
    int zero_based;          /**< 1: face indices in the file start at 0; 0: at 1 (default) */
    int flip_inward;         /**< 1: an inward-wound mesh is flipped (status AMIGO_INFO_FLIPPED); 0: refused */
} amigo_shape_load_opts;

/** A closed, outward-wound triangle mesh in SI. Owns its arrays (free with amigo_shape_free()). */
typedef struct amigo_shape {
    size_t n_vertices;   /**< number of vertices */
    size_t n_faces;      /**< number of triangular faces */
    double *v_PO_A_m;    /**< [m] vertex positions, 3*n_vertices, asteroid_fixed (file frame) */
    uint32_t *faces;     /**< zero-based vertex indices, 3*n_faces, counter-clockwise seen from outside */
} amigo_shape;

/** @return defaults: km, one-based, no flipping. */
amigo_shape_load_opts amigo_shape_load_opts_default(void);

/**
 * Load and validate a shape file (format detected from its content: `v`/`f` lines for OBJ and PDS
 * .tab, or a first line "nv nf" followed by bare xyz rows and index rows).
 * @param path  file to read
 * @param opts  options (NULL = defaults)
 * @param out   the mesh (written only on success; caller frees with amigo_shape_free())
 * @param err   optional; on failure gets "<file>:<line>: <problem>"
 * @return AMIGO_OK, AMIGO_INFO_FLIPPED, AMIGO_ERR_NULL, AMIGO_ERR_IO, AMIGO_ERR_PARSE, AMIGO_ERR_MESH, AMIGO_ERR_NOMEM
 */
amigo_status amigo_shape_load(const char *path, const amigo_shape_load_opts *opts, amigo_shape *out,
                              amigo_errbuf *err);

/**
 * Build and validate a mesh from arrays (copied). Vertices in metres; faces zero-based.
 * Messages read "<arrays>:face <k>: <problem>" (k one-based).
 * @return as amigo_shape_load(), plus AMIGO_ERR_NONFINITE (a coordinate) and AMIGO_ERR_RANGE (an index
 *         >= n_vertices, or more than 2^32 - 1 vertices)
 */
amigo_status amigo_shape_from_arrays(size_t n_vertices, const double *v_PO_A_m, size_t n_faces,
                                     const uint32_t *faces, int flip_inward, amigo_shape *out,
                                     amigo_errbuf *err);

/** Release a mesh's arrays (NULL-safe); the struct is zeroed. */
void amigo_shape_free(amigo_shape *s);

/** Constant-density mass properties of a mesh. */
typedef struct amigo_shape_massprops {
    double volume_m3;           /**< [m^3] enclosed volume, > 0 */
    double com_PO_A_m[3];       /**< [m] centre of mass relative to the file origin, asteroid_fixed */
    double inertia_C_A_kgm2[9]; /**< [kg m^2] inertia tensor about the centre of mass, A axes, row-major */
    double mass_kg;             /**< [kg] density * volume */
} amigo_shape_massprops;

/**
 * Volume, centre of mass and inertia at constant density (sum of signed tetrahedra).
 * @param density_kgm3 [kg/m^3] > 0
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (density), AMIGO_ERR_RANGE (density <= 0 or
 *         volume <= 0), AMIGO_ERR_PARAM (fewer than 4 vertices or faces)
 */
amigo_status amigo_shape_massprops_compute(const amigo_shape *s, double density_kgm3, amigo_shape_massprops *out);

/** Unnormalised degree-2 Stokes coefficients about the centre of mass, A axes. */
typedef struct amigo_shape_degree2 {
    double r_ref_m;               /**< [m] reference radius they are scaled with */
    double C20, C21, S21, C22, S22; /**< [-] unnormalised coefficients */
} amigo_shape_degree2;

/**
 * Degree-2 coefficients of the constant-density mesh for reference radius @p r_ref_m (> 0), from the
 * second moments about the centre of mass: C20 = (<z^2> - (<x^2> + <y^2>)/2)/R^2, C21 = <xz>/R^2,
 * S21 = <yz>/R^2, C22 = (<x^2> - <y^2>)/(4 R^2), S22 = <xy>/(2 R^2) (Kaula's unnormalised convention).
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_NONFINITE (radius), AMIGO_ERR_RANGE (radius <= 0 or
 *         volume <= 0), AMIGO_ERR_PARAM (fewer than 4 vertices or faces)
 */
amigo_status amigo_shape_degree2_compute(const amigo_shape *s, double r_ref_m, amigo_shape_degree2 *out);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_SHAPE_H */
