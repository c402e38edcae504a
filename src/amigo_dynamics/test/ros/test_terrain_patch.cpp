// gtest of the dynamics node's terrain patch (src/ros/terrain_patch.h): the contact the core computes
// (amigo_contact_eval) on the patch equals the contact on the full 49152-face Itokawa tree.
// Reference: the full mesh itself (same core function). Tolerance: the closest point is computed by the
// same code on the same triangles, so results agree to round-off; 1e-12 relative + 1e-18 absolute.
// Also: far from the surface the patch selects no terrain (contact impossible), and a rebuild happens
// only after the CoM moved rebuild_m.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "terrain_patch.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/contact.h"
#include "amigo_dynamics/robot.h"
}

namespace {
struct World {
    amigo_shape shape{};
    amigo_bvh *bvh = nullptr;
    World() {
        const amigo_body_info *b = amigo_body_find("itokawa");
        EXPECT_NE(b, nullptr);
        amigo_errbuf eb{};
        EXPECT_EQ(amigo_body_load_shape(b, nullptr, &shape, &eb), AMIGO_OK) << eb.msg;
        EXPECT_EQ(amigo_bvh_create(&shape, &bvh), AMIGO_OK);
    }
    ~World() {
        amigo_bvh_destroy(bvh);
        amigo_shape_free(&shape);
    }
};

double bound_of(const amigo_contact_shape &g) {
    double b = std::sqrt(g.r_sphere_B_m[0] * g.r_sphere_B_m[0] + g.r_sphere_B_m[1] * g.r_sphere_B_m[1] +
                         g.r_sphere_B_m[2] * g.r_sphere_B_m[2]) + g.sphere_radius_m;
    for (size_t k = 0; k < g.n_corners; ++k)
        b = std::max(b, std::sqrt(g.r_corner_B_m[k][0] * g.r_corner_B_m[k][0] + g.r_corner_B_m[k][1] * g.r_corner_B_m[k][1] +
                                  g.r_corner_B_m[k][2] * g.r_corner_B_m[k][2]));
    return b;
}
}  // namespace

TEST(TerrainPatch, SameContactAsFullMesh) {
    World w;
    const amigo_robot_params rp = amigo_robot_params_default();
    const amigo_contact_params cp = amigo_contact_params_default();
    const double bound = bound_of(rp.contact_shape);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double sites[4][3] = {{20, 0, 200}, {-150, 30, 0}, {0, -80, 60}, {250, 0, 0}};
    int compared_active = 0;
    for (const auto &site : sites) {
        double q_AS[4];
        amigo_surface_point sp;
        ASSERT_EQ(amigo_surface_frame(w.bvh, site, q_AS, &sp), AMIGO_OK);
        amigo_ros::TerrainPatch patch;
        patch.init(&w.shape, w.bvh, bound, 0.25, 0.5);
        for (int trial = 0; trial < 20; ++trial) {
            amigo_contact_pose pose{};
            // CoM 0 .. 12 cm above the surface along the normal (corners penetrate for the lower ones),
            // tilted randomly, moving
            const double h = 0.0876 + 0.03 * u(rng);
            for (int k = 0; k < 3; ++k) pose.r_BO_A_m[k] = sp.p_PO_A_m[k] + sp.n_A[k] * h + 0.2 * u(rng);
            double q[4] = {q_AS[0] + 0.2 * u(rng), q_AS[1] + 0.2 * u(rng), q_AS[2] + 0.2 * u(rng), q_AS[3]};
            const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            for (int k = 0; k < 4; ++k) pose.q_AB[k] = q[k] / n;
            for (int k = 0; k < 3; ++k) { pose.v_BO_A_mps[k] = 0.01 * u(rng); pose.omega_BA_B_radps[k] = 0.01 * u(rng); }
            const amigo_bvh *terrain = nullptr;
            ASSERT_EQ(patch.select(pose.r_BO_A_m, &terrain), AMIGO_OK);
            ASSERT_NE(terrain, nullptr);
            double s[AMIGO_CONTACT_MAX_POINTS][3] = {{0}};
            amigo_contact_output full, loc;
            const amigo_status sf = amigo_contact_eval(&cp, &rp.contact_shape, w.bvh, &pose, s, &full);
            const amigo_status sl = amigo_contact_eval(&cp, &rp.contact_shape, terrain, &pose, s, &loc);
            ASSERT_GE(sf, 0);
            ASSERT_EQ(sl, sf);  // AMIGO_OK or AMIGO_INFO_CONTACT alike
            ASSERT_EQ(full.n_active, loc.n_active);
            compared_active += full.n_active > 0;
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(loc.F_A_n[k], full.F_A_n[k], 1e-12 * std::fabs(full.F_A_n[k]) + 1e-18);
                EXPECT_NEAR(loc.L_B_nm[k], full.L_B_nm[k], 1e-12 * std::fabs(full.L_B_nm[k]) + 1e-18);
            }
            for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i)
                EXPECT_NEAR(loc.depth_m[i], full.depth_m[i], 1e-12);
        }
        EXPECT_LT(patch.patch_faces(), 2000u);  // small: the point of the patch
        EXPECT_GE(patch.rebuilds(), 1);
    }
    EXPECT_GT(compared_active, 10);  // the comparison covered real contacts, not only misses
}

TEST(TerrainPatch, NoTerrainFarAboveAndLazyRebuild) {
    World w;
    amigo_ros::TerrainPatch patch;
    patch.init(&w.shape, w.bvh, 1.0, 0.25, 0.5);
    const double far[3] = {0, 0, 2000};
    const amigo_bvh *t = w.bvh;
    ASSERT_EQ(patch.select(far, &t), AMIGO_OK);
    EXPECT_EQ(t, nullptr);
    double q_AS[4];
    amigo_surface_point sp;
    const double site[3] = {20, 0, 200};
    ASSERT_EQ(amigo_surface_frame(w.bvh, site, q_AS, &sp), AMIGO_OK);
    double r[3] = {sp.p_PO_A_m[0] + 0.1 * sp.n_A[0], sp.p_PO_A_m[1] + 0.1 * sp.n_A[1], sp.p_PO_A_m[2] + 0.1 * sp.n_A[2]};
    ASSERT_EQ(patch.select(r, &t), AMIGO_OK);
    EXPECT_NE(t, nullptr);
    EXPECT_EQ(patch.rebuilds(), 1);
    r[0] += 0.3;  // within rebuild_m: same patch
    ASSERT_EQ(patch.select(r, &t), AMIGO_OK);
    EXPECT_EQ(patch.rebuilds(), 1);
}

int main(int argc, char **argv) {
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
