/**
 * @file asmc_yaml.h
 * @brief ASMC gains (asmc.h, paper eqs 8-15) from a YAML gains file such as config/asmc.yaml, read with
 *        libyaml: the one gains-file reader of the project (amigo_attitude --gains uses it).
 *
 * Format: one YAML document whose top level is a flat mapping from the field names of amigo_asmc_params
 * to numbers (SI, as the struct documents them); the 3-vectors tau, sigma and u_levels_xy are flow or
 * block sequences of exactly 3 numbers. Keys: k1, tau, sigma, beta, p, k2_0, k3_0, k2_max, k3_max,
 * adapt_deadzone, omega_slew_max, u_levels_xy, u_max_z, dt_s. Every key is optional: a key that is absent
 * keeps the value the caller passed in (defaults, then the file, then validation). Numbers are plain
 * (unquoted) scalars that strtod() reads completely; they must be finite.
 */
#ifndef AMIGO_GNC_ASMC_YAML_H
#define AMIGO_GNC_ASMC_YAML_H

#include "amigo_dynamics/status.h"
#include "amigo_gnc/asmc.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Read ASMC gains from the YAML file @p path on top of the values in @p p, then check the result with
 * amigo_asmc_params_validate().
 * @param path gains file (format in the file comment above)
 * @param p    in: the values a key that the file does not set keeps (e.g. amigo_asmc_params_default());
 *             out: the gains read. Untouched on any failure.
 * @param err  optional (may be NULL): on failure "<path>:<line>: <key>: <problem>" (line 1-based), e.g.
 *             "asmc.yaml:7: tua: unknown key", "asmc.yaml:3: k1: missing value (expected a number)",
 *             "asmc.yaml:4: tau: expected a list of 3 numbers"; "<path>: ..." for I/O and validation.
 * @return AMIGO_OK; AMIGO_ERR_NULL (@p path or @p p NULL); AMIGO_ERR_IO (the file cannot be opened or
 *         read); AMIGO_ERR_NOMEM (libyaml could not allocate); AMIGO_ERR_PARSE (YAML syntax error, no
 *         document or more than one, top level not a mapping, unknown or duplicated key, missing value,
 *         wrong type: not a number, a quoted number, a list where a number belongs or a number where a
 *         list of 3 belongs, a list of the wrong length, non-finite number); AMIGO_ERR_PARAM (the merged
 *         gains fail amigo_asmc_params_validate()).
 */
amigo_status amigo_asmc_params_load_yaml(const char *path, amigo_asmc_params *p, amigo_errbuf *err);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_GNC_ASMC_YAML_H */
