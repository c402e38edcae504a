/**
 * @file polygrav_avx2.c
 * @brief AVX2 + FMA kernels of the Werner-Scheeres polyhedron gravity.
 *
 * amigo_polygrav_kernel4_avx2 (batches): four field points per pass, one point per SIMD lane, so every
 * face/edge constant is a broadcast load and no gathers are needed:
 *  1. vertex pass: r_i = v_i - P and |r_i| for every vertex, into the workspace (x,y,z,|r| x 4 lanes);
 *  2. edge pass: one log per edge: L_e = 2 atanh(e/(r1+r2)) (fast path, accurate for distant edges)
 *     or the well-conditioned log of polygrav.c's edge_L() (cross-product form when a lane projects
 *     inside the edge), pg_log_ratio() computing ln(num/den) with a single division;
 *  3. face pass: one atan per face: atan(N/D) when the face subtends a small angle (fast path), the
 *     full pg_atan2() otherwise, one division either way.
 * amigo_polygrav_kernel1_avx2 (single points): the same math with four consecutive faces/edges per
 * lane group, reading structure-of-arrays copies and the per-point vertex offsets through 4x4
 * transposes.
 * The elementary functions are this file's own (fdlibm's minimax polynomials in Estrin form, 1-2 ulp;
 * checked against libm by amigo_polygrav_avx2_math_check(), called from the unit tests). They replaced
 * SLEEF's Sleef_logd4_u10avx2 / Sleef_atan2d4_u10avx2 (24 ns per face-point, ~3/4 of the time in the
 * two out-of-line calls) and _u35 (17 ns); with the fast paths the kernel takes ~9.6 ns.
 * Formulas and branch conditions follow the scalar reference (polygrav.c) term by term, so the kernels
 * agree with it to rounding (tested at 1e-12 relative). This file is compiled with -mavx2 -mfma
 * (cmake/core.cmake); the library calls it only when amigo_polygrav_avx2_available().
 */
#include "polygrav_internal.h"

#if defined(__AVX2__) && defined(__FMA__) && (defined(__x86_64__) || defined(__i386__))

#include <immintrin.h>
#include <math.h>

int amigo_polygrav_avx2_available(void)
{
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

#define BC(p) _mm256_broadcast_sd(p)

/** Exponent field of positive normal doubles as doubles (e + 1023), and the mantissa in [1, 2). */
static inline __m256d pg_frexp(__m256d x, __m256d *m)
{
    const __m256i mant = _mm256_set1_epi64x(0x000fffffffffffffLL);
    const __m256i one_bits = _mm256_set1_epi64x(0x3ff0000000000000LL);
    const __m256i magic = _mm256_set1_epi64x(0x4330000000000000LL); /* 2^52 */
    __m256i b = _mm256_castpd_si256(x);
    *m = _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(b, mant), one_bits));
    __m256i e = _mm256_srli_epi64(b, 52);
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(e, magic)), _mm256_set1_pd(4503599627370496.0));
}

/**
 * fdlibm e_log.c minimax: R(s) with 2 atanh(s) = ln((1+s)/(1-s)) = 2 s + s R(s), |s| <= 0.1716
 * (error < 1 ulp). Estrin's scheme (short dependency chain).
 */
static inline __m256d pg_log_R(__m256d s)
{
    __m256d z = _mm256_mul_pd(s, s);
    __m256d z2 = _mm256_mul_pd(z, z);
    __m256d z4 = _mm256_mul_pd(z2, z2);
    __m256d p12 = _mm256_fmadd_pd(_mm256_set1_pd(3.999999999940941908e-01), z, _mm256_set1_pd(6.666666666666735130e-01));
    __m256d p34 = _mm256_fmadd_pd(_mm256_set1_pd(2.222219843214978396e-01), z, _mm256_set1_pd(2.857142874366239149e-01));
    __m256d p56 = _mm256_fmadd_pd(_mm256_set1_pd(1.531383769920937332e-01), z, _mm256_set1_pd(1.818357216161805012e-01));
    __m256d q0 = _mm256_fmadd_pd(p34, z2, p12);
    __m256d q1 = _mm256_fmadd_pd(_mm256_set1_pd(1.479819860511658591e-01), z2, p56);
    return _mm256_mul_pd(z, _mm256_fmadd_pd(q1, z4, q0));
}

/** 2 atanh(s) = ln((1+s)/(1-s)) for 0 <= s <= 0.1716: 2 s + s R(s). */
static inline __m256d pg_2atanh(__m256d s)
{
    return _mm256_fmadd_pd(s, pg_log_R(s), _mm256_add_pd(s, s));
}

/**
 * ln(num/den) for positive normal num, den with one division: num = 2^k1 m1, den = 2^k2 m2,
 * m1/m2 brought into [1/sqrt2, sqrt2] by a factor 2, s = (m1 - m2)/(m1 + m2) (m1 - m2 exact), and
 * ln(m1/m2) = 2 s + s R(s^2) with fdlibm's e_log.c minimax R (|s| <= 0.1716, error < 1 ulp).
 */
static inline __m256d pg_log_ratio(__m256d num, __m256d den)
{
    const __m256d sqrt2 = _mm256_set1_pd(1.41421356237309504880);
    const __m256d ln2_hi = _mm256_set1_pd(6.93147180369123816490e-01);
    const __m256d ln2_lo = _mm256_set1_pd(1.90821492927058770002e-10);
    __m256d m1, m2;
    __m256d k = _mm256_sub_pd(pg_frexp(num, &m1), pg_frexp(den, &m2));
    __m256d up = _mm256_cmp_pd(m1, _mm256_mul_pd(sqrt2, m2), _CMP_GT_OQ);
    __m256d dn = _mm256_cmp_pd(_mm256_mul_pd(sqrt2, m1), m2, _CMP_LT_OQ);
    const __m256d onev = _mm256_set1_pd(1.0), twov = _mm256_set1_pd(2.0);
    m2 = _mm256_mul_pd(m2, _mm256_blendv_pd(onev, twov, up));
    m1 = _mm256_mul_pd(m1, _mm256_blendv_pd(onev, twov, dn));
    k = _mm256_add_pd(k, _mm256_and_pd(up, onev));
    k = _mm256_sub_pd(k, _mm256_and_pd(dn, onev));
    __m256d s = _mm256_div_pd(_mm256_sub_pd(m1, m2), _mm256_add_pd(m1, m2));
    __m256d R = pg_log_R(s);
    /* k ln2_hi + (2 s + (s R + k ln2_lo)) */
    __m256d lo = _mm256_fmadd_pd(s, R, _mm256_mul_pd(k, ln2_lo));
    return _mm256_fmadd_pd(k, ln2_hi, _mm256_add_pd(_mm256_add_pd(s, s), lo));
}

/** atan(t) for |t| <= 7/16: t - t z Q(z), z = t^2, fdlibm s_atan.c minimax Q (Estrin's scheme). */
static inline __m256d pg_atan_small(__m256d t)
{
    __m256d z = _mm256_mul_pd(t, t);
    /* Q(z) = sum c_i z^i, i = 0..10, Estrin's scheme */
    __m256d z2 = _mm256_mul_pd(z, z);
    __m256d z4 = _mm256_mul_pd(z2, z2);
    __m256d z8 = _mm256_mul_pd(z4, z4);
    __m256d p01 = _mm256_fmadd_pd(_mm256_set1_pd(-1.99999999998764832476e-01), z, _mm256_set1_pd(3.33333333333329318027e-01));
    __m256d p23 = _mm256_fmadd_pd(_mm256_set1_pd(-1.11111104054623557880e-01), z, _mm256_set1_pd(1.42857142725034663711e-01));
    __m256d p45 = _mm256_fmadd_pd(_mm256_set1_pd(-7.69187620504482999495e-02), z, _mm256_set1_pd(9.09088713343650656196e-02));
    __m256d p67 = _mm256_fmadd_pd(_mm256_set1_pd(-5.83357013379057348645e-02), z, _mm256_set1_pd(6.66107313738753120669e-02));
    __m256d p89 = _mm256_fmadd_pd(_mm256_set1_pd(-3.65315727442169155270e-02), z, _mm256_set1_pd(4.97687799461593236017e-02));
    __m256d q0 = _mm256_fmadd_pd(p23, z2, p01);
    __m256d q1 = _mm256_fmadd_pd(p67, z2, p45);
    __m256d q2 = _mm256_fmadd_pd(_mm256_set1_pd(1.62858201153657823623e-02), z2, p89);
    __m256d Q = _mm256_fmadd_pd(q2, z8, _mm256_fmadd_pd(q1, z4, q0));
    __m256d a = _mm256_fnmadd_pd(_mm256_mul_pd(t, z), Q, t);                /* atan(t) */
    return a;
}

/**
 * atan2(y, x) with one division: t = min/max of |x|, |y| (or (min - max)/(min + max) + pi/4 when
 * min/max > tan(pi/8)), |t| <= 0.4142, atan(t) = t - t z Q(z) with fdlibm's s_atan.c minimax Q
 * (valid for |t| < 7/16, error < 1 ulp), then the octant. atan2(+-0, +-0) = +-0.
 */
static inline __m256d pg_atan2(__m256d y, __m256d x)
{
    const __m256d absmask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    const __m256d signmask = _mm256_castsi256_pd(_mm256_set1_epi64x((long long)0x8000000000000000ULL));
    const __m256d zero = _mm256_setzero_pd();
    __m256d ax = _mm256_and_pd(x, absmask), ay = _mm256_and_pd(y, absmask);
    __m256d swap = _mm256_cmp_pd(ay, ax, _CMP_GT_OQ);
    __m256d lo = _mm256_min_pd(ax, ay), hi = _mm256_max_pd(ax, ay);
    __m256d big = _mm256_cmp_pd(lo, _mm256_mul_pd(_mm256_set1_pd(0.41421356237309504880), hi), _CMP_GT_OQ);
    __m256d n = _mm256_blendv_pd(lo, _mm256_sub_pd(lo, hi), big);
    __m256d d = _mm256_blendv_pd(hi, _mm256_add_pd(lo, hi), big);
    d = _mm256_blendv_pd(d, _mm256_set1_pd(1.0), _mm256_cmp_pd(d, zero, _CMP_EQ_OQ));
    __m256d t = _mm256_div_pd(n, d);
    __m256d a = pg_atan_small(t);
    a = _mm256_add_pd(a, _mm256_and_pd(big, _mm256_set1_pd(0.78539816339744830962))); /* + pi/4 */
    /* |y| > |x|: pi/2 - a (hi/lo split of pi/2) */
    __m256d a_sw = _mm256_add_pd(_mm256_sub_pd(_mm256_set1_pd(1.57079632679489655800e+00), a),
                                 _mm256_set1_pd(6.12323399573676603587e-17));
    a = _mm256_blendv_pd(a, a_sw, swap);
    /* x < 0: pi - a */
    __m256d a_neg = _mm256_add_pd(_mm256_sub_pd(_mm256_set1_pd(3.14159265358979311600e+00), a),
                                  _mm256_set1_pd(1.22464679914735317720e-16));
    a = _mm256_blendv_pd(a, a_neg, _mm256_cmp_pd(x, zero, _CMP_LT_OQ));
    return _mm256_or_pd(a, _mm256_and_pd(y, signmask)); /* sign of y */
}

/** L_e of four (edge, point) pairs from the vertex offsets and norms (see edge_L() in polygrav.c). */
static inline __m256d pg_edge_L(__m256d x1, __m256d y1, __m256d z1, __m256d R1, __m256d x2, __m256d y2, __m256d z2,
                                __m256d R2, __m256d len)
{
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0);
    const __m256d tol = _mm256_set1_pd(PG_ON_TOL), satmax = _mm256_set1_pd(PG_ATANH_MAX);
    __m256d sum = _mm256_add_pd(R1, R2);
    __m256d a = _mm256_add_pd(sum, len);
    __m256d b = _mm256_sub_pd(sum, len);
    /* far from the edge: L = 2 atanh(len / (r1 + r2)), accurate when L is small. A lane that
     * projects inside the edge (r1.r2 < 0) has len/(r1+r2) > 1/sqrt2, so it is never on this path. */
    __m256d sat = _mm256_div_pd(len, sum);
    __m256d big = _mm256_cmp_pd(sat, satmax, _CMP_GT_OQ);
    __m256d L = pg_2atanh(_mm256_min_pd(sat, satmax));
    if (_mm256_movemask_pd(big)) {
        __m256d on = _mm256_cmp_pd(b, _mm256_mul_pd(tol, a), _CMP_LE_OQ);
        __m256d dot = _mm256_fmadd_pd(z1, z2, _mm256_fmadd_pd(y1, y2, _mm256_mul_pd(x1, x2)));
        __m256d neg = _mm256_cmp_pd(dot, zero, _CMP_LT_OQ);
        __m256d num = a, den = b;
        if (_mm256_movemask_pd(neg)) {
            /* some lane projects inside the edge: r1 + r2 - e = 2|r1 x r2|^2 / ((R1R2 - r1.r2)(r1 + r2 + e)) */
            __m256d cx = _mm256_fmsub_pd(y1, z2, _mm256_mul_pd(z1, y2));
            __m256d cy = _mm256_fmsub_pd(z1, x2, _mm256_mul_pd(x1, z2));
            __m256d cz = _mm256_fmsub_pd(x1, y2, _mm256_mul_pd(y1, x2));
            __m256d c2 = _mm256_fmadd_pd(cz, cz, _mm256_fmadd_pd(cy, cy, _mm256_mul_pd(cx, cx)));
            __m256d R12 = _mm256_mul_pd(R1, R2);
            __m256d t = _mm256_mul_pd(tol, R12);
            __m256d on_c = _mm256_cmp_pd(c2, _mm256_mul_pd(t, t), _CMP_LE_OQ);
            __m256d num_c = _mm256_mul_pd(_mm256_mul_pd(a, a), _mm256_sub_pd(R12, dot));
            __m256d den_c = _mm256_mul_pd(two, c2);
            num = _mm256_blendv_pd(num, num_c, neg);
            den = _mm256_blendv_pd(den, den_c, neg);
            on = _mm256_blendv_pd(on, on_c, neg);
        }
        num = _mm256_blendv_pd(num, one, on);
        den = _mm256_blendv_pd(den, one, on);
        L = _mm256_blendv_pd(L, pg_log_ratio(num, den), big);
        L = _mm256_andnot_pd(on, L);
    }
    return L;
}

/** Signed solid angle w_f of four (face, point) pairs (see face_omega() in polygrav.c). */
static inline __m256d pg_face_w(__m256d x1, __m256d y1, __m256d z1, __m256d R1, __m256d x2, __m256d y2, __m256d z2,
                                __m256d R2, __m256d x3, __m256d y3, __m256d z3, __m256d R3)
{
    const __m256d zero = _mm256_setzero_pd(), two = _mm256_set1_pd(2.0), tol = _mm256_set1_pd(PG_ON_TOL);
    const __m256d absmask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    const __m256d tan8 = _mm256_set1_pd(0.41421356237309504880); /* tan(pi/8) */
    __m256d cx = _mm256_fmsub_pd(y2, z3, _mm256_mul_pd(z2, y3));
    __m256d cy = _mm256_fmsub_pd(z2, x3, _mm256_mul_pd(x2, z3));
    __m256d cz = _mm256_fmsub_pd(x2, y3, _mm256_mul_pd(y2, x3));
    __m256d N = _mm256_fmadd_pd(z1, cz, _mm256_fmadd_pd(y1, cy, _mm256_mul_pd(x1, cx)));
    __m256d d23 = _mm256_fmadd_pd(z2, z3, _mm256_fmadd_pd(y2, y3, _mm256_mul_pd(x2, x3)));
    __m256d d31 = _mm256_fmadd_pd(z3, z1, _mm256_fmadd_pd(y3, y1, _mm256_mul_pd(x3, x1)));
    __m256d d12 = _mm256_fmadd_pd(z1, z2, _mm256_fmadd_pd(y1, y2, _mm256_mul_pd(x1, x2)));
    __m256d Pr = _mm256_mul_pd(_mm256_mul_pd(R1, R2), R3);
    __m256d D = _mm256_fmadd_pd(R3, d12, _mm256_fmadd_pd(R2, d31, _mm256_fmadd_pd(R1, d23, Pr)));
    /* most faces subtend a small solid angle: D > 0 and |N| < tan(pi/8) D, atan2 = atan(N/D) */
    __m256d aN = _mm256_and_pd(N, absmask);
    __m256d small = _mm256_cmp_pd(aN, _mm256_mul_pd(tan8, D), _CMP_LT_OQ); /* false for D <= 0 */
    __m256d w;
    if (_mm256_movemask_pd(small) == 0xf) {
        w = _mm256_mul_pd(two, pg_atan_small(_mm256_div_pd(N, D)));
    } else {
        w = _mm256_mul_pd(two, pg_atan2(N, D));
        __m256d onf = _mm256_and_pd(_mm256_cmp_pd(D, zero, _CMP_LT_OQ),
                                    _mm256_cmp_pd(aN, _mm256_mul_pd(tol, Pr), _CMP_LE_OQ));
        w = _mm256_andnot_pd(onf, w);
    }
    return w;
}

int amigo_polygrav_avx2_math_check(double *max_rel_log, double *max_rel_atan2)
{
    if (!amigo_polygrav_avx2_available()) return 0;
    double el = 0.0, ea = 0.0;
    unsigned long long st = 88172645463325252ULL;
    for (int i = 0; i < 200000; ++i) {
        double nu[4], de[4], yy[4], xx[4], L[4], A[4];
        for (int l = 0; l < 4; ++l) {
            st ^= st << 13; st ^= st >> 7; st ^= st << 17;
            double u1 = (double)(st >> 11) / 9007199254740992.0;
            st ^= st << 13; st ^= st >> 7; st ^= st << 17;
            double u2 = (double)(st >> 11) / 9007199254740992.0;
            /* ratios from 1 to 1e30 (edge logs are >= 0), log-uniform, random scales */
            de[l] = ldexp(0.5 + u2, (int)(u1 * 200.0) - 100);
            nu[l] = de[l] * (i % 3 == 0 ? 1.0 + u1 * 1e-6 : exp(u1 * 69.0 * u2));
            double ang = (2.0 * u1 - 1.0) * 3.14159265358979323846;
            double rr = ldexp(1.0, (int)(u2 * 80.0) - 40);
            yy[l] = rr * sin(ang);
            xx[l] = rr * cos(ang);
        }
        _mm256_storeu_pd(L, pg_log_ratio(_mm256_loadu_pd(nu), _mm256_loadu_pd(de)));
        _mm256_storeu_pd(A, pg_atan2(_mm256_loadu_pd(yy), _mm256_loadu_pd(xx)));
        double sa[4], La[4];
        for (int l = 0; l < 4; ++l) sa[l] = PG_ATANH_MAX * (double)((i * 4 + l) % 1000) / 999.0;
        _mm256_storeu_pd(La, pg_2atanh(_mm256_loadu_pd(sa)));
        for (int l = 0; l < 4; ++l) {
            /* reference: log1p of the exact difference near 1 (nu - de exact by Sterbenz) */
            double rl = nu[l] < 2.0 * de[l] ? log1p((nu[l] - de[l]) / de[l]) : log(nu[l] / de[l]);
            el = fmax(el, fabs(L[l] - rl) / fmax(fabs(rl), 1e-300));
            double rs = 2.0 * atanh(sa[l]);
            el = fmax(el, fabs(La[l] - rs) / fmax(fabs(rs), 1e-300));
            double ra = atan2(yy[l], xx[l]);
            ea = fmax(ea, fabs(A[l] - ra) / fabs(ra));
        }
    }
    if (max_rel_log) *max_rel_log = el;
    if (max_rel_atan2) *max_rel_atan2 = ea;
    return 1;
}

void amigo_polygrav_kernel4_avx2(const struct amigo_polygrav *g, const double *P4, double *ws,
                                 amigo_field_sample out[4])
{
    const __m256d px = _mm256_setr_pd(P4[0], P4[3], P4[6], P4[9]);
    const __m256d py = _mm256_setr_pd(P4[1], P4[4], P4[7], P4[10]);
    const __m256d pz = _mm256_setr_pd(P4[2], P4[5], P4[8], P4[11]);
    const __m256d zero = _mm256_setzero_pd();

    /* 1. vertex pass */
    const double *v = g->v;
    for (size_t i = 0; i < g->nv; ++i) {
        __m256d rx = _mm256_sub_pd(BC(v + 3 * i), px);
        __m256d ry = _mm256_sub_pd(BC(v + 3 * i + 1), py);
        __m256d rz = _mm256_sub_pd(BC(v + 3 * i + 2), pz);
        /* same association as amigo_v3_dot: (x*x + y*y) + z*z, no contraction */
        __m256d r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)), _mm256_mul_pd(rz, rz));
        double *w = ws + PG_WS_STRIDE * i;
        _mm256_store_pd(w, rx);
        _mm256_store_pd(w + 4, ry);
        _mm256_store_pd(w + 8, rz);
        _mm256_store_pd(w + 12, _mm256_sqrt_pd(r2));
    }

    /* 2. edge pass */
    __m256d Ue = zero, gex = zero, gey = zero, gez = zero;
    __m256d He0 = zero, He1 = zero, He2 = zero, He3 = zero, He4 = zero, He5 = zero;
    const pg_edge *E = g->edges;
    for (size_t e = 0; e < g->ne; ++e, ++E) {
        const double *wa = ws + PG_WS_STRIDE * E->a, *wb = ws + PG_WS_STRIDE * E->b;
        __m256d x1 = _mm256_load_pd(wa), y1 = _mm256_load_pd(wa + 4), z1 = _mm256_load_pd(wa + 8), R1 = _mm256_load_pd(wa + 12);
        __m256d x2 = _mm256_load_pd(wb), y2 = _mm256_load_pd(wb + 4), z2 = _mm256_load_pd(wb + 8), R2 = _mm256_load_pd(wb + 12);
        __m256d L = pg_edge_L(x1, y1, z1, R1, x2, y2, z2, R2, BC(&E->len));
        __m256d E0 = BC(&E->E[0]), E1 = BC(&E->E[1]), E2 = BC(&E->E[2]);
        __m256d E3 = BC(&E->E[3]), E4 = BC(&E->E[4]), E5 = BC(&E->E[5]);
        __m256d Erx = _mm256_fmadd_pd(E2, z1, _mm256_fmadd_pd(E1, y1, _mm256_mul_pd(E0, x1)));
        __m256d Ery = _mm256_fmadd_pd(E4, z1, _mm256_fmadd_pd(E3, y1, _mm256_mul_pd(E1, x1)));
        __m256d Erz = _mm256_fmadd_pd(E5, z1, _mm256_fmadd_pd(E4, y1, _mm256_mul_pd(E2, x1)));
        __m256d rEr = _mm256_fmadd_pd(z1, Erz, _mm256_fmadd_pd(y1, Ery, _mm256_mul_pd(x1, Erx)));
        Ue = _mm256_fmadd_pd(L, rEr, Ue);
        gex = _mm256_fmadd_pd(L, Erx, gex);
        gey = _mm256_fmadd_pd(L, Ery, gey);
        gez = _mm256_fmadd_pd(L, Erz, gez);
        He0 = _mm256_fmadd_pd(L, E0, He0);
        He1 = _mm256_fmadd_pd(L, E1, He1);
        He2 = _mm256_fmadd_pd(L, E2, He2);
        He3 = _mm256_fmadd_pd(L, E3, He3);
        He4 = _mm256_fmadd_pd(L, E4, He4);
        He5 = _mm256_fmadd_pd(L, E5, He5);
    }

    /* 3. face pass */
    __m256d Uf = zero, gfx = zero, gfy = zero, gfz = zero, wsum = zero;
    __m256d Hf0 = zero, Hf1 = zero, Hf2 = zero, Hf3 = zero, Hf4 = zero, Hf5 = zero;
    const pg_face *F = g->faces;
    for (size_t k = 0; k < g->nf; ++k, ++F) {
        const double *w1 = ws + PG_WS_STRIDE * F->v[0], *w2 = ws + PG_WS_STRIDE * F->v[1], *w3 = ws + PG_WS_STRIDE * F->v[2];
        __m256d x1 = _mm256_load_pd(w1), y1 = _mm256_load_pd(w1 + 4), z1 = _mm256_load_pd(w1 + 8), R1 = _mm256_load_pd(w1 + 12);
        __m256d x2 = _mm256_load_pd(w2), y2 = _mm256_load_pd(w2 + 4), z2 = _mm256_load_pd(w2 + 8), R2 = _mm256_load_pd(w2 + 12);
        __m256d x3 = _mm256_load_pd(w3), y3 = _mm256_load_pd(w3 + 4), z3 = _mm256_load_pd(w3 + 8), R3 = _mm256_load_pd(w3 + 12);
        __m256d w = pg_face_w(x1, y1, z1, R1, x2, y2, z2, R2, x3, y3, z3, R3);
        __m256d nx = BC(&F->n[0]), ny = BC(&F->n[1]), nz = BC(&F->n[2]);
        __m256d s = _mm256_fmadd_pd(nz, z1, _mm256_fmadd_pd(ny, y1, _mm256_mul_pd(nx, x1)));
        __m256d wsv = _mm256_mul_pd(w, s);
        Uf = _mm256_fmadd_pd(wsv, s, Uf);
        gfx = _mm256_fmadd_pd(wsv, nx, gfx);
        gfy = _mm256_fmadd_pd(wsv, ny, gfy);
        gfz = _mm256_fmadd_pd(wsv, nz, gfz);
        Hf0 = _mm256_fmadd_pd(w, BC(&F->F[0]), Hf0);
        Hf1 = _mm256_fmadd_pd(w, BC(&F->F[1]), Hf1);
        Hf2 = _mm256_fmadd_pd(w, BC(&F->F[2]), Hf2);
        Hf3 = _mm256_fmadd_pd(w, BC(&F->F[3]), Hf3);
        Hf4 = _mm256_fmadd_pd(w, BC(&F->F[4]), Hf4);
        Hf5 = _mm256_fmadd_pd(w, BC(&F->F[5]), Hf5);
        wsum = _mm256_add_pd(wsum, w);
    }

    /* combine */
    const __m256d Gr = _mm256_set1_pd(g->Grho);
    double U[4], gx[4], gy[4], gz[4], H[6][4], lap[4];
    _mm256_storeu_pd(U, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(0.5), Gr), _mm256_sub_pd(Ue, Uf)));
    _mm256_storeu_pd(gx, _mm256_mul_pd(Gr, _mm256_sub_pd(gfx, gex)));
    _mm256_storeu_pd(gy, _mm256_mul_pd(Gr, _mm256_sub_pd(gfy, gey)));
    _mm256_storeu_pd(gz, _mm256_mul_pd(Gr, _mm256_sub_pd(gfz, gez)));
    _mm256_storeu_pd(H[0], _mm256_mul_pd(Gr, _mm256_sub_pd(He0, Hf0)));
    _mm256_storeu_pd(H[1], _mm256_mul_pd(Gr, _mm256_sub_pd(He1, Hf1)));
    _mm256_storeu_pd(H[2], _mm256_mul_pd(Gr, _mm256_sub_pd(He2, Hf2)));
    _mm256_storeu_pd(H[3], _mm256_mul_pd(Gr, _mm256_sub_pd(He3, Hf3)));
    _mm256_storeu_pd(H[4], _mm256_mul_pd(Gr, _mm256_sub_pd(He4, Hf4)));
    _mm256_storeu_pd(H[5], _mm256_mul_pd(Gr, _mm256_sub_pd(He5, Hf5)));
    _mm256_storeu_pd(lap, _mm256_mul_pd(_mm256_sub_pd(zero, Gr), wsum));
    for (int l = 0; l < 4; ++l) {
        out[l].U_m2ps2 = U[l];
        out[l].g_A_mps2[0] = gx[l];
        out[l].g_A_mps2[1] = gy[l];
        out[l].g_A_mps2[2] = gz[l];
        for (int j = 0; j < 6; ++j) out[l].H_A_ps2[j] = H[j][l];
        out[l].laplacian_ps2 = lap[l];
    }
}

/** 4x4 transpose: rows r0..r3 (x y z R of four vertices) -> x, y, z, R vectors over the four. */
static inline void pg_transpose(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d *x, __m256d *y, __m256d *z,
                                __m256d *R)
{
    __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    *x = _mm256_permute2f128_pd(t0, t2, 0x20);
    *y = _mm256_permute2f128_pd(t1, t3, 0x20);
    *z = _mm256_permute2f128_pd(t0, t2, 0x31);
    *R = _mm256_permute2f128_pd(t1, t3, 0x31);
}

static inline double pg_hsum(__m256d v)
{
    double a[4];
    _mm256_storeu_pd(a, v);
    return (a[0] + a[1]) + (a[2] + a[3]);
}

#define LD4(ws, idx, k) pg_transpose(_mm256_load_pd(ws + 4 * (size_t)idx[k]), _mm256_load_pd(ws + 4 * (size_t)idx[k + 1]), \
                                     _mm256_load_pd(ws + 4 * (size_t)idx[k + 2]), _mm256_load_pd(ws + 4 * (size_t)idx[k + 3]), \
                                     &x##idx, &y##idx, &z##idx, &R##idx)

void amigo_polygrav_kernel1_avx2(const struct amigo_polygrav *g, const double *P, double *ws, amigo_field_sample *out)
{
    const __m256d px = _mm256_set1_pd(P[0]), py = _mm256_set1_pd(P[1]), pz = _mm256_set1_pd(P[2]);
    const __m256d zero = _mm256_setzero_pd();
    /* 1. vertex pass, four vertices at a time, stored as (x y z |r|) per vertex */
    for (size_t i = 0; i < g->nv4; i += 4) {
        __m256d rx = _mm256_sub_pd(_mm256_load_pd(g->sv[0] + i), px);
        __m256d ry = _mm256_sub_pd(_mm256_load_pd(g->sv[1] + i), py);
        __m256d rz = _mm256_sub_pd(_mm256_load_pd(g->sv[2] + i), pz);
        __m256d R = _mm256_sqrt_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)), _mm256_mul_pd(rz, rz)));
        __m256d a, b, c, d;
        pg_transpose(rx, ry, rz, R, &a, &b, &c, &d); /* the transpose is its own inverse */
        _mm256_store_pd(ws + 4 * i, a);
        _mm256_store_pd(ws + 4 * i + 4, b);
        _mm256_store_pd(ws + 4 * i + 8, c);
        _mm256_store_pd(ws + 4 * i + 12, d);
    }
    /* 2. edges, four per lane group */
    __m256d Ue = zero, gex = zero, gey = zero, gez = zero;
    __m256d He0 = zero, He1 = zero, He2 = zero, He3 = zero, He4 = zero, He5 = zero;
    const uint32_t *ea = g->sea, *eb = g->seb;
    for (size_t e = 0; e < g->ne4; e += 4) {
        __m256d xea, yea, zea, Rea, xeb, yeb, zeb, Reb;
        LD4(ws, ea, e);
        LD4(ws, eb, e);
        __m256d L = pg_edge_L(xea, yea, zea, Rea, xeb, yeb, zeb, Reb, _mm256_load_pd(g->selen + e));
        __m256d E0 = _mm256_load_pd(g->seE[0] + e), E1 = _mm256_load_pd(g->seE[1] + e), E2 = _mm256_load_pd(g->seE[2] + e);
        __m256d E3 = _mm256_load_pd(g->seE[3] + e), E4 = _mm256_load_pd(g->seE[4] + e), E5 = _mm256_load_pd(g->seE[5] + e);
        __m256d Erx = _mm256_fmadd_pd(E2, zea, _mm256_fmadd_pd(E1, yea, _mm256_mul_pd(E0, xea)));
        __m256d Ery = _mm256_fmadd_pd(E4, zea, _mm256_fmadd_pd(E3, yea, _mm256_mul_pd(E1, xea)));
        __m256d Erz = _mm256_fmadd_pd(E5, zea, _mm256_fmadd_pd(E4, yea, _mm256_mul_pd(E2, xea)));
        __m256d rEr = _mm256_fmadd_pd(zea, Erz, _mm256_fmadd_pd(yea, Ery, _mm256_mul_pd(xea, Erx)));
        Ue = _mm256_fmadd_pd(L, rEr, Ue);
        gex = _mm256_fmadd_pd(L, Erx, gex);
        gey = _mm256_fmadd_pd(L, Ery, gey);
        gez = _mm256_fmadd_pd(L, Erz, gez);
        He0 = _mm256_fmadd_pd(L, E0, He0);
        He1 = _mm256_fmadd_pd(L, E1, He1);
        He2 = _mm256_fmadd_pd(L, E2, He2);
        He3 = _mm256_fmadd_pd(L, E3, He3);
        He4 = _mm256_fmadd_pd(L, E4, He4);
        He5 = _mm256_fmadd_pd(L, E5, He5);
    }
    /* 3. faces, four per lane group */
    __m256d Uf = zero, gfx = zero, gfy = zero, gfz = zero, wsum = zero;
    __m256d Hf0 = zero, Hf1 = zero, Hf2 = zero, Hf3 = zero, Hf4 = zero, Hf5 = zero;
    const uint32_t *f0 = g->sf[0], *f1 = g->sf[1], *f2 = g->sf[2];
    for (size_t k = 0; k < g->nf4; k += 4) {
        __m256d xf0, yf0, zf0, Rf0, xf1, yf1, zf1, Rf1, xf2, yf2, zf2, Rf2;
        LD4(ws, f0, k);
        LD4(ws, f1, k);
        LD4(ws, f2, k);
        __m256d w = pg_face_w(xf0, yf0, zf0, Rf0, xf1, yf1, zf1, Rf1, xf2, yf2, zf2, Rf2);
        __m256d nx = _mm256_load_pd(g->sfn[0] + k), ny = _mm256_load_pd(g->sfn[1] + k), nz = _mm256_load_pd(g->sfn[2] + k);
        __m256d s = _mm256_fmadd_pd(nz, zf0, _mm256_fmadd_pd(ny, yf0, _mm256_mul_pd(nx, xf0)));
        __m256d wsv = _mm256_mul_pd(w, s);
        Uf = _mm256_fmadd_pd(wsv, s, Uf);
        gfx = _mm256_fmadd_pd(wsv, nx, gfx);
        gfy = _mm256_fmadd_pd(wsv, ny, gfy);
        gfz = _mm256_fmadd_pd(wsv, nz, gfz);
        Hf0 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[0] + k), Hf0);
        Hf1 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[1] + k), Hf1);
        Hf2 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[2] + k), Hf2);
        Hf3 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[3] + k), Hf3);
        Hf4 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[4] + k), Hf4);
        Hf5 = _mm256_fmadd_pd(w, _mm256_load_pd(g->sfF[5] + k), Hf5);
        wsum = _mm256_add_pd(wsum, w);
    }
    const double Gr = g->Grho;
    out->U_m2ps2 = 0.5 * Gr * (pg_hsum(Ue) - pg_hsum(Uf));
    out->g_A_mps2[0] = Gr * (pg_hsum(gfx) - pg_hsum(gex));
    out->g_A_mps2[1] = Gr * (pg_hsum(gfy) - pg_hsum(gey));
    out->g_A_mps2[2] = Gr * (pg_hsum(gfz) - pg_hsum(gez));
    out->H_A_ps2[0] = Gr * (pg_hsum(He0) - pg_hsum(Hf0));
    out->H_A_ps2[1] = Gr * (pg_hsum(He1) - pg_hsum(Hf1));
    out->H_A_ps2[2] = Gr * (pg_hsum(He2) - pg_hsum(Hf2));
    out->H_A_ps2[3] = Gr * (pg_hsum(He3) - pg_hsum(Hf3));
    out->H_A_ps2[4] = Gr * (pg_hsum(He4) - pg_hsum(Hf4));
    out->H_A_ps2[5] = Gr * (pg_hsum(He5) - pg_hsum(Hf5));
    out->laplacian_ps2 = -Gr * pg_hsum(wsum);
}

#else /* no AVX2/FMA compiler support: the library uses the scalar reference kernel */

int amigo_polygrav_avx2_available(void) { return 0; }

void amigo_polygrav_kernel1_avx2(const struct amigo_polygrav *g, const double *P, double *ws, amigo_field_sample *out)
{
    (void)g;
    (void)P;
    (void)ws;
    (void)out;
}

int amigo_polygrav_avx2_math_check(double *max_rel_log, double *max_rel_atan2)
{
    (void)max_rel_log;
    (void)max_rel_atan2;
    return 0;
}

void amigo_polygrav_kernel4_avx2(const struct amigo_polygrav *g, const double *P4, double *ws,
                                 amigo_field_sample out[4])
{
    (void)g;
    (void)P4;
    (void)ws;
    (void)out;
}

#endif
