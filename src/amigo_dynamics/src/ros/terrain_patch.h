// Terrain patch of the dynamics node: the contact model's closest-point queries run on a small BVH over
// the faces near the robot instead of the whole asteroid mesh (perf: ~80 % of the node's time went to
// amigo_bvh_closest on the 49152-face Itokawa tree, ten queries per RK4 stage of every robot at rest).
//
// Exactness argument (why the contact is the same as on the full mesh): every contact query point (cube
// corners, sphere centre) lies within `bound` (the contact shape's reach from the CoM) of the CoM, and
// the CoM stays within `rebuild_m` of the patch centre c until the next rebuild. The nearest surface
// point of a query q is at most d(q) <= d(CoM) + bound away, so it lies within
// |q - c| + d(q) <= 2 bound + rebuild_m + d(CoM) of c, and within one step the CoM moves at most
// margin_m more. The patch holds every face that comes within radius
// P = 2 bound + 2 rebuild_m + d_on + 2 margin_m of c (d_on = bound + margin_m: the CoM distance below
// which contact is possible within the step), so the nearest face of every query is in the patch, and amigo_bvh_closest returns the
// same point, distance and (away from the patch boundary, which no query's nearest point reaches)
// pseudo-normal. Farther than d_on from the surface nothing can touch within the step and the terrain is
// omitted (robot.h: terrain NULL = no contact). Allocation happens only on a rebuild (outside the core
// step, in the shim). Tested against the full mesh in test/ros/test_terrain_patch.cpp.
#ifndef AMIGO_DYNAMICS_ROS_TERRAIN_PATCH_H
#define AMIGO_DYNAMICS_ROS_TERRAIN_PATCH_H

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

extern "C" {
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
}

namespace amigo_ros {

class TerrainPatch {
public:
    TerrainPatch() = default;
    TerrainPatch(const TerrainPatch &) = delete;
    TerrainPatch &operator=(const TerrainPatch &) = delete;
    ~TerrainPatch() { amigo_bvh_destroy(patch_); }

    /** @param full the asteroid mesh and its tree (borrowed); @param bound_m contact reach from the CoM
     *  [m]; @param margin_m [m] distance the CoM may approach the surface within one node step (> v dt);
     *  @param rebuild_m [m] CoM travel from the patch centre that triggers a rebuild. */
    void init(const amigo_shape *full, const amigo_bvh *full_bvh, double bound_m, double margin_m, double rebuild_m) {
        full_ = full;
        full_bvh_ = full_bvh;
        bound_m_ = bound_m;
        margin_m_ = margin_m;
        rebuild_m_ = rebuild_m;
    }

    /** The terrain for the next step with the CoM at @p r_BO_A_m: NULL (contact impossible), or the patch.
     *  @return AMIGO_OK or a core error (full-mesh query, patch build). */
    amigo_status select(const double r_BO_A_m[3], const amigo_bvh **terrain) {
        amigo_surface_point sp;
        const amigo_status s = amigo_surface_closest(full_bvh_, r_BO_A_m, &sp);
        if (s != AMIGO_OK) return s;
        const double d_on = bound_m_ + margin_m_;
        if (sp.signed_distance_m > d_on) {
            *terrain = nullptr;
            return AMIGO_OK;
        }
        const double dc[3] = {r_BO_A_m[0] - c_[0], r_BO_A_m[1] - c_[1], r_BO_A_m[2] - c_[2]};
        if (!patch_ || dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2] > rebuild_m_ * rebuild_m_) {
            const amigo_status sb = rebuild(r_BO_A_m, 2.0 * bound_m_ + 2.0 * rebuild_m_ + d_on + 2.0 * margin_m_);
            if (sb != AMIGO_OK) return sb;
        }
        *terrain = patch_;
        return AMIGO_OK;
    }

    size_t patch_faces() const { return f_.size() / 3; }
    long rebuilds() const { return n_rebuilds_; }

private:
    amigo_status rebuild(const double c[3], double P) {
        std::vector<double> v;
        std::vector<uint32_t> f;
        std::unordered_map<uint32_t, uint32_t> map;
        const double *V = full_->v_PO_A_m;
        for (size_t k = 0; k < full_->n_faces; ++k) {
            const uint32_t *t = full_->faces + 3 * k;
            double g[3] = {0, 0, 0};
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) g[i] += V[3 * t[j] + i] / 3.0;
            double rad = 0;  // bounding sphere of the triangle about its centroid
            for (int j = 0; j < 3; ++j) {
                const double e[3] = {V[3 * t[j]] - g[0], V[3 * t[j] + 1] - g[1], V[3 * t[j] + 2] - g[2]};
                rad = std::max(rad, std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
            }
            const double dg[3] = {g[0] - c[0], g[1] - c[1], g[2] - c[2]};
            if (std::sqrt(dg[0] * dg[0] + dg[1] * dg[1] + dg[2] * dg[2]) - rad > P) continue;
            for (int j = 0; j < 3; ++j) {
                auto it = map.find(t[j]);
                if (it == map.end()) {
                    it = map.emplace(t[j], static_cast<uint32_t>(v.size() / 3)).first;
                    for (int i = 0; i < 3; ++i) v.push_back(V[3 * t[j] + i]);
                }
                f.push_back(it->second);
            }
        }
        if (f.empty()) return AMIGO_ERR_INTERNAL;  // the CoM is within d_on of the surface: faces exist
        amigo_shape s;
        s.n_vertices = v.size() / 3;
        s.n_faces = f.size() / 3;
        s.v_PO_A_m = v.data();
        s.faces = f.data();
        amigo_bvh *b = nullptr;
        const amigo_status st = amigo_bvh_create(&s, &b);
        if (st != AMIGO_OK) return st;
        amigo_bvh_destroy(patch_);
        patch_ = b;
        v_.swap(v);  // the tree may reference the arrays: keep them with it
        f_.swap(f);
        for (int i = 0; i < 3; ++i) c_[i] = c[i];
        ++n_rebuilds_;
        return AMIGO_OK;
    }

    const amigo_shape *full_ = nullptr;
    const amigo_bvh *full_bvh_ = nullptr;
    double bound_m_ = 0, margin_m_ = 0, rebuild_m_ = 0;
    amigo_bvh *patch_ = nullptr;
    std::vector<double> v_;
    std::vector<uint32_t> f_;
    double c_[3] = {0, 0, 0};
    long n_rebuilds_ = 0;
};

}  // namespace amigo_ros
#endif
