// Gravity cache of the dynamics node: a second-order Taylor expansion of the core's exact field
// (amigo_field, e.g. polygrav.h) about a centre r0, re-centred (one exact evaluation) whenever the
// evaluation point is more than recenter_m from r0:
//   g(r) = g0 + H0 d,   U(r) = U0 + g0.d + 1/2 d.H0 d,   H(r) = H0,   d = r - r0.
// Why: the exact polyhedron costs ~0.5 ms per point on the 49152-face Itokawa mesh, and the RK4 of
// every robot evaluates gravity 4 times per substep; a robot moves millimetres per step. Error: the
// neglected term is 1/2 |grad H| |d|^2; near a face |grad H| ~ G rho / distance, so at 10 cm from the
// surface and recenter_m = 0.05 it is ~2e-9 m/s^2 against |g| ~ 1e-4 (2e-5 relative); far from the
// surface much smaller. Tested in test/ros/test_gravity_cache.cpp. Not thread-safe (one per robot).
#ifndef AMIGO_DYNAMICS_ROS_GRAVITY_CACHE_H
#define AMIGO_DYNAMICS_ROS_GRAVITY_CACHE_H

#include <cmath>

extern "C" {
#include "amigo_dynamics/field.h"
}

namespace amigo_ros {

class GravityCache {
public:
    void init(const amigo_field &exact, double recenter_m) {
        exact_ = exact;
        recenter_m_ = recenter_m;
        valid_ = false;
        n_exact_ = 0;
    }
    /** The cached field (ctx = this: the object must outlive the field and stay at its address). */
    amigo_field field() const {
        amigo_field f;
        f.eval = &GravityCache::eval_cb;
        f.ctx = this;
        return f;
    }
    long n_exact() const { return n_exact_; }

    amigo_status eval(const double r[3], amigo_field_sample *out) {
        if (!r || !out) return AMIGO_ERR_NULL;
        if (!(std::isfinite(r[0]) && std::isfinite(r[1]) && std::isfinite(r[2]))) return AMIGO_ERR_NONFINITE;
        double d[3] = {r[0] - r0_[0], r[1] - r0_[1], r[2] - r0_[2]};
        if (!valid_ || d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > recenter_m_ * recenter_m_) {
            amigo_field_sample s;
            const amigo_status st = amigo_field_eval(&exact_, r, &s);
            if (st < 0) return st;
            s0_ = s;
            for (int i = 0; i < 3; ++i) { r0_[i] = r[i]; d[i] = 0; }
            valid_ = true;
            ++n_exact_;
        }
        const double *H = s0_.H_A_ps2;  // xx xy xz yy yz zz
        const double Hd[3] = {H[0] * d[0] + H[1] * d[1] + H[2] * d[2], H[1] * d[0] + H[3] * d[1] + H[4] * d[2],
                              H[2] * d[0] + H[4] * d[1] + H[5] * d[2]};
        amigo_field_sample o = s0_;
        double gd = 0, dHd = 0;
        for (int i = 0; i < 3; ++i) {
            o.g_A_mps2[i] = s0_.g_A_mps2[i] + Hd[i];
            gd += s0_.g_A_mps2[i] * d[i];
            dHd += d[i] * Hd[i];
        }
        o.U_m2ps2 = s0_.U_m2ps2 + gd + 0.5 * dHd;
        *out = o;
        return AMIGO_OK;
    }

private:
    static amigo_status eval_cb(const void *ctx, const double r[3], amigo_field_sample *out) {
        // the cache is this shim's own mutable object behind the field's const context
        return const_cast<GravityCache *>(static_cast<const GravityCache *>(ctx))->eval(r, out);
    }
    amigo_field exact_{};
    double recenter_m_ = 0;
    bool valid_ = false;
    double r0_[3] = {0, 0, 0};
    amigo_field_sample s0_{};
    long n_exact_ = 0;
};

}  // namespace amigo_ros
#endif
