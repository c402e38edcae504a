/**
 * @file bodies.c
 * @brief The table of named bodies (see bodies.h); values from data/oracles/body_constants.csv and
 *        data/PROVENANCE.md.
 */
#include "amigo_dynamics/bodies.h"

#include <stdio.h>
#include <string.h>

#ifndef AMIGO_DATA_DIR
#define AMIGO_DATA_DIR "data"
#endif

#define H_TO_S 3600.0

#define ITOKAWA_GM_PERIOD                                                                                 \
    "GM 2.34268 m^3/s^2 (= G * 3.51e10 kg, Fujiwara et al. 2006; as used in AVSLab/basilisk "             \
    "examples/scenarioCustomGravBody.py); spin period 12.132 h (as used in skulumani/asteroid_dumbbell and " \
    "MuSCAT; 12.13238 h from Gaskell's prime-meridian rate)"
#define BENNU_GM_PERIOD                                                                                   \
    "GM 4.892 m^3/s^2 (attributed to Scheeres et al. 2019 Nat. Astron. 3:352, OSIRIS-REx; via a PCK patch); " \
    "spin period 4.296057 h (Barnouin et al. 2019 via Daly et al. 2020 Sci. Adv. 6:eabd3649)"
#define EROS_GM_PERIOD                                                                                    \
    "GM 4.46275472004e5 m^3/s^2 and spin period 5.27 h as used in the AVSLab/basilisk polyhedral test "  \
    "(test_gravitySpacecraft.py)"

static const amigo_body_info k_bodies[] = {
    { "itokawa", "shapes/itokawa_gaskell_q64_24578v_49152f_km_clean.obj", AMIGO_SHAPE_UNITS_KM, 0, 2.34268,
      12.132 * H_TO_S,
      "25143 Itokawa, Gaskell ICQ Q=64 shape (PDS HAY-A-AMICA-5-ITOKAWASHAPE-V1.0, Gaskell et al. 2008) via "
      "AVSLab/basilisk examples (ISC), unreferenced duplicate vertices removed; z = spin pole. " ITOKAWA_GM_PERIOD },
    { "itokawa_16220", "shapes/itokawa_geodesynets_8112v_16220f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 2.34268,
      12.132 * H_TO_S,
      "25143 Itokawa, decimated mesh from darioizzo/geodesyNets 3dmeshes/itokawa_raw.pk (GPL-3.0 repo), units "
      "inferred. " ITOKAWA_GM_PERIOD },
    { "itokawa_1622", "shapes/itokawa_geodesynets_813v_1622f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 2.34268,
      12.132 * H_TO_S,
      "25143 Itokawa, coarse mesh (~1/10 decimation) from darioizzo/geodesyNets 3dmeshes/itokawa_raw_lp.pk "
      "(GPL-3.0 repo); for fast tests. " ITOKAWA_GM_PERIOD },
    { "bennu", "shapes/bennu_osirisrex_geodesynets_7374v_14744f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 4.892,
      4.296057 * H_TO_S,
      "101955 Bennu, OSIRIS-REx-era decimated mesh from darioizzo/geodesyNets 3dmeshes/bennu_raw.pk (GPL-3.0 "
      "repo; volume 0.0615479 km^3, matches Barnouin et al. 2019); z = spin axis. " BENNU_GM_PERIOD },
    { "bennu_1474", "shapes/bennu_osirisrex_geodesynets_739v_1474f_km.obj", AMIGO_SHAPE_UNITS_KM, 0, 4.892,
      4.296057 * H_TO_S,
      "101955 Bennu, coarse mesh (~1/10 decimation) from darioizzo/geodesyNets 3dmeshes/bennu_raw_lp.pk "
      "(GPL-3.0 repo); for fast tests. " BENNU_GM_PERIOD },
    { "eros", "shapes/eros_856v_1708f_km_basilisk.txt", AMIGO_SHAPE_UNITS_KM, 0, 4.46275472004e5, 5.27 * H_TO_S,
      "433 Eros, 856-vertex mesh of the AVSLab/basilisk unit-test data (ISC), bare \"nv nf\" format. " EROS_GM_PERIOD },
    { "eros_7790", "shapes/eros_basilisk_3897v_7790f_km_0based.tab", AMIGO_SHAPE_UNITS_KM, 1, 4.46275472004e5,
      5.27 * H_TO_S,
      "433 Eros, 3897-vertex mesh of AVSLab/basilisk supportData (ISC), zero-based v/f lines. " EROS_GM_PERIOD },
};

#define N_BODIES (sizeof k_bodies / sizeof k_bodies[0])

const amigo_body_info *amigo_body_find(const char *name)
{
    if (name == NULL) return NULL;
    for (size_t i = 0; i < N_BODIES; ++i)
        if (strcmp(k_bodies[i].name, name) == 0) return &k_bodies[i];
    return NULL;
}

size_t amigo_body_count(void) { return N_BODIES; }

const amigo_body_info *amigo_body_at(size_t i) { return i < N_BODIES ? &k_bodies[i] : NULL; }

const char *amigo_body_data_dir(void) { return AMIGO_DATA_DIR; }

amigo_status amigo_body_shape_path(const amigo_body_info *b, const char *data_dir, char *buf, size_t len)
{
    if (b == NULL || buf == NULL || b->shape_file == NULL) return AMIGO_ERR_NULL;
    if (len == 0) return AMIGO_ERR_CAPACITY;
    const char *dir = data_dir ? data_dir : AMIGO_DATA_DIR;
    int n = snprintf(buf, len, "%s/%s", dir, b->shape_file);
    if (n < 0 || (size_t)n >= len) {
        buf[0] = '\0';
        return AMIGO_ERR_CAPACITY;
    }
    return AMIGO_OK;
}

amigo_status amigo_body_load_shape(const amigo_body_info *b, const char *data_dir, amigo_shape *out, amigo_errbuf *err)
{
    if (b == NULL || out == NULL) return amigo_errbuf_set(err, AMIGO_ERR_NULL, "amigo_body_load_shape: NULL argument");
    char path[4096];
    amigo_status st = amigo_body_shape_path(b, data_dir, path, sizeof path);
    if (st != AMIGO_OK) return amigo_errbuf_set(err, st, "%s: shape path too long", b->name);
    amigo_shape_load_opts o = amigo_shape_load_opts_default();
    o.units = b->units;
    o.zero_based = b->zero_based;
    return amigo_shape_load(path, &o, out, err);
}
