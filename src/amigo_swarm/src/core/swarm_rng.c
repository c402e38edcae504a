/* Deterministic rng of the swarm core: xoshiro256** + splitmix64 seeding + Box-Muller. */
#include "amigo_swarm/swarm_rng.h"

#include <math.h>
#include <stddef.h>

#include "amigo_dynamics/vec.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

amigo_status amigo_swarm_rng_init(amigo_swarm_rng *rng, uint64_t seed)
{
    if (rng == NULL) return AMIGO_ERR_NULL;
    uint64_t x = seed;
    for (int i = 0; i < 4; ++i) rng->s[i] = splitmix64(&x);
    rng->spare = 0.0;
    rng->has_spare = 0;
    return AMIGO_OK;
}

uint64_t amigo_swarm_rng_next(amigo_swarm_rng *rng)
{
    uint64_t *s = rng->s;
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double amigo_swarm_rng_uniform(amigo_swarm_rng *rng)
{
    return (double)(amigo_swarm_rng_next(rng) >> 11) * 0x1.0p-53;
}

double amigo_swarm_rng_normal(amigo_swarm_rng *rng)
{
    if (rng->has_spare) {
        rng->has_spare = 0;
        return rng->spare;
    }
    double u1 = 1.0 - amigo_swarm_rng_uniform(rng); /* (0, 1]: log is finite */
    double u2 = amigo_swarm_rng_uniform(rng);
    double r = sqrt(-2.0 * log(u1));
    double a = 2.0 * AMIGO_PI * u2;
    rng->spare = r * sin(a);
    rng->has_spare = 1;
    return r * cos(a);
}
