/**
 * @file bodies.h
 * @brief Named asteroid bodies shipped with the project (shape file, units, index base, GM, spin
 *        period, provenance), for the tools, the simulator and the tests.
 *
 * Values come from data/oracles/body_constants.csv and data/PROVENANCE.md (the files under data/ are
 * unchanged copies of the shared data set). Shape files are relative to the data directory
 * (AMIGO_DATA_DIR, the package's data/ folder, unless the caller passes another one).
 *
 * | name          | mesh                                  | GM [m^3/s^2]     | period [h] |
 * |---------------|---------------------------------------|------------------|------------|
 * | itokawa       | Gaskell Q64, 24578 v / 49152 f, km    | 2.34268          | 12.132     |
 * | itokawa_16220 | geodesyNets 8112 v / 16220 f, km      | 2.34268          | 12.132     |
 * | itokawa_1622  | geodesyNets 813 v / 1622 f, km (coarse)| 2.34268         | 12.132     |
 * | bennu         | geodesyNets 7374 v / 14744 f, km      | 4.892            | 4.296057   |
 * | bennu_1474    | geodesyNets 739 v / 1474 f, km (coarse)| 4.892           | 4.296057   |
 * | eros          | Basilisk 856 v / 1708 f, km           | 4.46275472004e5  | 5.27       |
 * | eros_7790     | Basilisk 3897 v / 7790 f, km, 0-based | 4.46275472004e5  | 5.27       |
 */
#ifndef AMIGO_DYNAMICS_BODIES_H
#define AMIGO_DYNAMICS_BODIES_H

#include <stddef.h>

#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A named body (entries of a constant table). */
typedef struct amigo_body_info {
    const char *name;         /**< lower-case name, e.g. "itokawa" */
    const char *shape_file;   /**< shape file relative to the data dir, e.g. "shapes/itokawa_...obj" */
    amigo_shape_units units;  /**< unit of the file's coordinates */
    int zero_based;           /**< 1: zero-based face indices in the file */
    double gm_m3s2;           /**< [m^3/s^2] gravitational parameter G M */
    double period_s;          /**< [s] spin period about +z of asteroid_fixed */
    const char *provenance;   /**< where the mesh, GM and period come from */
} amigo_body_info;

/** @return the body called @p name (exact, lower case), NULL when unknown or @p name is NULL. */
const amigo_body_info *amigo_body_find(const char *name);

/** @return the number of named bodies. */
size_t amigo_body_count(void);

/** @return body number @p i (0 <= i < amigo_body_count()), NULL otherwise. */
const amigo_body_info *amigo_body_at(size_t i);

/** @return the compiled-in data directory (AMIGO_DATA_DIR). */
const char *amigo_body_data_dir(void);

/**
 * Full path of a body's shape file.
 * @param data_dir data directory (NULL = amigo_body_data_dir())
 * @param buf      output buffer of @p len bytes
 * @return AMIGO_OK, AMIGO_ERR_NULL, AMIGO_ERR_CAPACITY (path longer than @p len - 1)
 */
amigo_status amigo_body_shape_path(const amigo_body_info *b, const char *data_dir, char *buf, size_t len);

/**
 * Load and validate a body's shape with its units and index base.
 * @param data_dir data directory (NULL = amigo_body_data_dir())
 * @param out      the mesh (caller frees with amigo_shape_free())
 * @param err      optional message "<file>:<line>: <problem>"
 * @return as amigo_shape_load(), plus AMIGO_ERR_CAPACITY (path too long)
 */
amigo_status amigo_body_load_shape(const amigo_body_info *b, const char *data_dir, amigo_shape *out, amigo_errbuf *err);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_DYNAMICS_BODIES_H */
