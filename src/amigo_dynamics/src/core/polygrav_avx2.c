/**
 * @file polygrav_avx2.c
 * @brief AVX2 + FMA kernel of the polyhedron gravity (placeholder: not built yet).
 */
#include "polygrav_internal.h"

int amigo_polygrav_avx2_available(void) { return 0; }

void amigo_polygrav_kernel4_avx2(const struct amigo_polygrav *g, const double *P4, double *ws,
                                 amigo_field_sample out[4])
{
    (void)g; (void)P4; (void)ws; (void)out;
}
