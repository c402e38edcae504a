/**
 * @file swarm_rng.h
 * @brief Small deterministic random number generator for the swarm core (measurement noise,
 *        Monte Carlo tests): xoshiro256** (Blackman & Vigna 2018) seeded by splitmix64, uniform
 *        doubles from the top 53 bits and normal deviates by the Box-Muller transform.
 *
 * The state is a plain struct owned by the caller (GUIDE.md 2: randomness comes from an rng state
 * passed in). Same seed -> same sequence on every platform (integer arithmetic only, then libm
 * log/sqrt/cos/sin for the normal deviates).
 */
#ifndef AMIGO_SWARM_SWARM_RNG_H
#define AMIGO_SWARM_SWARM_RNG_H

#include <stdint.h>

#include "amigo_dynamics/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** xoshiro256** state plus the spare Box-Muller deviate. */
typedef struct amigo_swarm_rng {
    uint64_t s[4];     /**< [-] generator state (never all zero) */
    double spare;      /**< [-] cached second normal deviate */
    int has_spare;     /**< [-] 1 when spare is valid */
} amigo_swarm_rng;

/**
 * Seed the generator (splitmix64 expansion of @p seed, so any seed, 0 included, is valid).
 * @param rng  state to initialise
 * @param seed [-] seed
 * @return AMIGO_OK, AMIGO_ERR_NULL when @p rng is NULL.
 */
amigo_status amigo_swarm_rng_init(amigo_swarm_rng *rng, uint64_t seed);

/** @return the next 64-bit output of xoshiro256** (@p rng must be non-NULL and initialised). */
uint64_t amigo_swarm_rng_next(amigo_swarm_rng *rng);

/** @return a uniform deviate in [0, 1) with 53 random bits. */
double amigo_swarm_rng_uniform(amigo_swarm_rng *rng);

/** @return a standard normal deviate N(0, 1) (Box-Muller, the pair's second value cached). */
double amigo_swarm_rng_normal(amigo_swarm_rng *rng);

#ifdef __cplusplus
}
#endif
#endif /* AMIGO_SWARM_SWARM_RNG_H */
