// URDF mass-properties adapter (amigo_dynamics/urdf_model.h): urdfdom -> plain C struct.
// C++17; the only file of the project that includes urdfdom. See the header for the method.
#include "amigo_dynamics/urdf_model.h"

#include "amigo_dynamics/robot.h"

#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <cstddef>

namespace {

using M3 = std::array<double, 9>;  // row-major
using V3 = std::array<double, 3>;

struct Tf {  // pose of a frame F in B: p_B = R * p_F + t
    M3 R{1, 0, 0, 0, 1, 0, 0, 0, 1};
    V3 t{0, 0, 0};
};

M3 rot_from_quat(const urdf::Rotation &q) {
    // unit quaternion (x, y, z, w) -> rotation matrix mapping child components into parent components
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    const double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
    return M3{1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
              2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
              2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}

M3 mul(const M3 &a, const M3 &b) {
    M3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    return c;
}

M3 transpose(const M3 &a) { return M3{a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }

V3 mulv(const M3 &a, const V3 &v) {
    return V3{a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
              a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

Tf compose(const Tf &a, const Tf &b) {  // a * b
    Tf c;
    c.R = mul(a.R, b.R);
    V3 bt = mulv(a.R, b.t);
    for (int i = 0; i < 3; ++i) c.t[i] = bt[i] + a.t[i];
    return c;
}

Tf from_pose(const urdf::Pose &p) {
    Tf t;
    t.R = rot_from_quat(p.rotation);
    t.t = V3{p.position.x, p.position.y, p.position.z};
    return t;
}

void quat_from_rot(const M3 &m, double q[4]) {  // scalar last, Shepperd's method
    const double tr = m[0] + m[4] + m[8];
    if (tr > 0) {
        double s = 2.0 * std::sqrt(tr + 1.0);
        q[3] = 0.25 * s; q[0] = (m[7] - m[5]) / s; q[1] = (m[2] - m[6]) / s; q[2] = (m[3] - m[1]) / s;
    } else if (m[0] > m[4] && m[0] > m[8]) {
        double s = 2.0 * std::sqrt(1.0 + m[0] - m[4] - m[8]);
        q[3] = (m[7] - m[5]) / s; q[0] = 0.25 * s; q[1] = (m[1] + m[3]) / s; q[2] = (m[2] + m[6]) / s;
    } else if (m[4] > m[8]) {
        double s = 2.0 * std::sqrt(1.0 + m[4] - m[0] - m[8]);
        q[3] = (m[2] - m[6]) / s; q[0] = (m[1] + m[3]) / s; q[1] = 0.25 * s; q[2] = (m[5] + m[7]) / s;
    } else {
        double s = 2.0 * std::sqrt(1.0 + m[8] - m[0] - m[4]);
        q[3] = (m[3] - m[1]) / s; q[0] = (m[2] + m[6]) / s; q[1] = (m[5] + m[7]) / s; q[2] = 0.25 * s;
    }
    if (q[3] < 0) for (int i = 0; i < 4; ++i) q[i] = -q[i];
}

bool finite_all(const double *a, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (!std::isfinite(a[i])) return false;
    return true;
}

// Pose of link in the root (base_link) frame, walking the joint chain at zero joint positions.
Tf link_pose(const urdf::LinkConstSharedPtr &link) {
    Tf T;  // identity for the root
    for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent())
        T = compose(from_pose(l->parent_joint->parent_to_joint_origin_transform), T);
    return T;
}

struct Err {
    amigo_errbuf *eb;
    amigo_status set(amigo_status s, const std::string &m) const {
        return amigo_errbuf_set(eb, s, "%s", m.c_str());
    }
};

amigo_status compute(const urdf::ModelInterfaceSharedPtr &model, const std::string &prefix, amigo_urdf_model *out,
                     amigo_errbuf *eb) {
    const Err e{eb};
    const urdf::LinkConstSharedPtr root = model->getRoot();
    if (!root || root->name != prefix + "base_link")
        return e.set(AMIGO_ERR_PARAM, "urdf: root link is '" + (root ? root->name : std::string("(none)")) +
                                          "', expected '" + prefix + "base_link'");
    amigo_urdf_model m;
    std::memset(&m, 0, sizeof m);

    // 1. total mass and CoM; 2. inertia about the CoM (second pass, parallel-axis theorem)
    struct Part { double m; V3 r; M3 I_B; };
    std::vector<Part> parts;
    for (const auto &kv : model->links_) {
        const urdf::LinkConstSharedPtr &l = kv.second;
        if (!l->inertial) continue;
        const urdf::Inertial &in = *l->inertial;
        if (!(std::isfinite(in.mass) && in.mass >= 0.0))
            return e.set(AMIGO_ERR_PARAM, "urdf: link '" + l->name + "' has a negative or non-finite mass");
        const Tf T = compose(link_pose(l), from_pose(in.origin));
        const M3 I_I{in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz};
        if (!finite_all(I_I.data(), 9)) return e.set(AMIGO_ERR_NONFINITE, "urdf: link '" + l->name + "' inertia");
        parts.push_back(Part{in.mass, T.t, mul(mul(T.R, I_I), transpose(T.R))});
    }
    double mass = 0.0;
    V3 mr{0, 0, 0};
    for (const Part &p : parts) {
        mass += p.m;
        for (int i = 0; i < 3; ++i) mr[i] += p.m * p.r[i];
    }
    if (!(mass > 0.0)) return e.set(AMIGO_ERR_PARAM, "urdf: total mass is not positive");
    V3 c{mr[0] / mass, mr[1] / mass, mr[2] / mass};
    M3 J{};
    for (const Part &p : parts) {
        const V3 d{p.r[0] - c[0], p.r[1] - c[1], p.r[2] - c[2]};
        const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                J[3 * i + j] += p.I_B[3 * i + j] + p.m * ((i == j ? d2 : 0.0) - d[i] * d[j]);
    }
    // positive definite (Sylvester) after symmetrising round-off
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) J[3 * i + j] = J[3 * j + i] = 0.5 * (J[3 * i + j] + J[3 * j + i]);
    const double m1 = J[0], m2 = J[0] * J[4] - J[1] * J[3];
    const double m3 = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
                      J[2] * (J[3] * J[7] - J[4] * J[6]);
    if (!(m1 > 0 && m2 > 0 && m3 > 0)) return e.set(AMIGO_ERR_PARAM, "urdf: inertia is not positive definite");
    m.mass_kg = mass;
    for (int i = 0; i < 3; ++i) m.r_CM_B_m[i] = c[i];
    for (int i = 0; i < 9; ++i) m.J_C_B_kgm2[i] = J[i];
    m.n_links_with_mass = parts.size();

    auto find = [&](const std::string &name) { return model->getLink(prefix + name); };

    // nozzles: origin and +z axis
    for (int i = 0; i < AMIGO_URDF_N_NOZZLES; ++i) {
        const auto l = find("nozzle_" + std::to_string(i));
        if (!l) return e.set(AMIGO_ERR_PARAM, "urdf: missing link '" + prefix + "nozzle_" + std::to_string(i) + "'");
        const Tf T = link_pose(l);
        for (int k = 0; k < 3; ++k) {
            m.r_nozzle_B_m[i][k] = T.t[k];
            m.thrust_axis_B[i][k] = T.R[3 * k + 2];  // third column = frame +z in B
        }
    }
    // sphere: collision sphere centre and radius
    {
        const auto l = find("sphere_link");
        if (!l || !l->collision || !l->collision->geometry || l->collision->geometry->type != urdf::Geometry::SPHERE)
            return e.set(AMIGO_ERR_PARAM, "urdf: '" + prefix + "sphere_link' with a <sphere> collision is required");
        const Tf T = compose(link_pose(l), from_pose(l->collision->origin));
        for (int k = 0; k < 3; ++k) m.r_sphere_B_m[k] = T.t[k];
        m.sphere_radius_m = std::static_pointer_cast<urdf::Sphere>(l->collision->geometry)->radius;
        if (!(m.sphere_radius_m > 0)) return e.set(AMIGO_ERR_PARAM, "urdf: sphere radius must be > 0");
    }
    // cube: collision box centre, size and corners
    {
        const auto l = find("cube_link");
        if (!l || !l->collision || !l->collision->geometry || l->collision->geometry->type != urdf::Geometry::BOX)
            return e.set(AMIGO_ERR_PARAM, "urdf: '" + prefix + "cube_link' with a <box> collision is required");
        const Tf T = compose(link_pose(l), from_pose(l->collision->origin));
        const auto &dim = std::static_pointer_cast<urdf::Box>(l->collision->geometry)->dim;
        const V3 s{dim.x, dim.y, dim.z};
        if (!(s[0] > 0 && s[1] > 0 && s[2] > 0)) return e.set(AMIGO_ERR_PARAM, "urdf: cube box size must be > 0");
        for (int k = 0; k < 3; ++k) { m.r_cube_B_m[k] = T.t[k]; m.cube_size_m[k] = s[k]; }
        for (int k = 0; k < 8; ++k) {
            const V3 local{(k & 1 ? 0.5 : -0.5) * s[0], (k & 2 ? 0.5 : -0.5) * s[1], (k & 4 ? 0.5 : -0.5) * s[2]};
            const V3 p = mulv(T.R, local);
            for (int j = 0; j < 3; ++j) m.cube_corners_B_m[k][j] = p[j] + T.t[j];
        }
    }
    // wheel: joint axis in B and the rotor's axial inertia a^T I a (about the rotor's own CoM)
    {
        const auto l = find("wheel_link");
        const auto jt = model->getJoint(prefix + "wheel_joint");
        if (!l || !l->inertial || !jt || jt->child_link_name != l->name)
            return e.set(AMIGO_ERR_PARAM, "urdf: '" + prefix + "wheel_link' with an <inertial> and '" + prefix +
                                              "wheel_joint' are required");
        const Tf TL = link_pose(l);
        V3 a_L{jt->axis.x, jt->axis.y, jt->axis.z};
        const double n = std::sqrt(a_L[0] * a_L[0] + a_L[1] * a_L[1] + a_L[2] * a_L[2]);
        if (!(n > 0)) return e.set(AMIGO_ERR_PARAM, "urdf: wheel_joint axis is zero");
        for (double &v : a_L) v /= n;
        const V3 a_B = mulv(TL.R, a_L);  // the joint axis is expressed in the joint (= child link) frame
        const urdf::Inertial &in = *l->inertial;
        const M3 RI = rot_from_quat(in.origin.rotation);
        const M3 I_I{in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz};
        const M3 I_L = mul(mul(RI, I_I), transpose(RI));
        const V3 Ia = mulv(I_L, a_L);
        m.J_wheel_kgm2 = a_L[0] * Ia[0] + a_L[1] * Ia[1] + a_L[2] * Ia[2];
        if (!(m.J_wheel_kgm2 > 0)) return e.set(AMIGO_ERR_PARAM, "urdf: wheel axial inertia must be > 0");
        const Tf TC = compose(TL, from_pose(in.origin));
        for (int k = 0; k < 3; ++k) { m.wheel_axis_B[k] = a_B[k]; m.r_wheel_B_m[k] = TC.t[k]; }
        m.wheel_max_speed_radps = jt->limits ? jt->limits->velocity : 0.0;
    }
    // cameras: optical frames
    const char *cams[AMIGO_URDF_N_CAMERAS] = {"camera_left_optical_frame", "camera_right_optical_frame"};
    for (int i = 0; i < AMIGO_URDF_N_CAMERAS; ++i) {
        const auto l = find(cams[i]);
        if (!l) return e.set(AMIGO_ERR_PARAM, "urdf: missing link '" + prefix + cams[i] + "'");
        const Tf T = link_pose(l);
        for (int k = 0; k < 3; ++k) m.r_camera_B_m[i][k] = T.t[k];
        quat_from_rot(T.R, m.q_B_camera[i]);
    }
    if (!finite_all(reinterpret_cast<const double *>(&m), offsetof(amigo_urdf_model, n_links_with_mass) / sizeof(double)))
        return e.set(AMIGO_ERR_NONFINITE, "urdf: a computed value is not finite");
    *out = m;
    return AMIGO_OK;
}

amigo_status load(const std::string &xml, const char *prefix, amigo_urdf_model *out, amigo_errbuf *eb) {
    urdf::ModelInterfaceSharedPtr model;
    try {
        model = urdf::parseURDF(xml);
    } catch (const std::exception &ex) {
        return amigo_errbuf_set(eb, AMIGO_ERR_PARSE, "urdf: %s", ex.what());
    }
    if (!model) return amigo_errbuf_set(eb, AMIGO_ERR_PARSE, "urdf: urdfdom could not parse the model");
    try {
        return compute(model, prefix ? prefix : "", out, eb);
    } catch (const std::exception &ex) {
        return amigo_errbuf_set(eb, AMIGO_ERR_INTERNAL, "urdf: %s", ex.what());
    }
}

}  // namespace

extern "C" amigo_status amigo_urdf_model_load_string(const char *xml, const char *prefix, amigo_urdf_model *out,
                                                     amigo_errbuf *eb) {
    if (!xml || !out) return amigo_errbuf_set(eb, AMIGO_ERR_NULL, "urdf: NULL argument");
    return load(std::string(xml), prefix, out, eb);
}

extern "C" amigo_status amigo_urdf_model_load_file(const char *path, const char *prefix, amigo_urdf_model *out,
                                                   amigo_errbuf *eb) {
    if (!path || !out) return amigo_errbuf_set(eb, AMIGO_ERR_NULL, "urdf: NULL argument");
    std::ifstream f(path);
    if (!f) return amigo_errbuf_set(eb, AMIGO_ERR_IO, "urdf: cannot open '%s'", path);
    std::stringstream ss;
    ss << f.rdbuf();
    if (f.bad()) return amigo_errbuf_set(eb, AMIGO_ERR_IO, "urdf: cannot read '%s'", path);
    return load(ss.str(), prefix, out, eb);
}

extern "C" amigo_status amigo_urdf_model_fill_robot_params(const amigo_urdf_model *m, amigo_robot_params *p) {
    if (!m || !p) return AMIGO_ERR_NULL;
    auto rel = [&](const double a[3], double out[3]) {
        for (int k = 0; k < 3; ++k) out[k] = a[k] - m->r_CM_B_m[k];
    };
    p->mass_kg = m->mass_kg;
    for (int i = 0; i < 9; ++i) p->J_B_kgm2[i] = m->J_C_B_kgm2[i];
    p->J_wheel_kgm2 = m->J_wheel_kgm2;
    for (int k = 0; k < 3; ++k) p->wheel_axis_B[k] = m->wheel_axis_B[k];
    if (m->wheel_max_speed_radps > 0) p->wheel_speed_max_radps = m->wheel_max_speed_radps;
    static_assert(AMIGO_ROBOT_N_NOZZLES == AMIGO_URDF_N_NOZZLES, "nozzle count");
    for (int i = 0; i < AMIGO_URDF_N_NOZZLES; ++i) {
        rel(m->r_nozzle_B_m[i], p->r_nozzle_B_m[i]);
        for (int k = 0; k < 3; ++k) p->thrust_axis_B[i][k] = m->thrust_axis_B[i][k];
    }
    p->contact_shape.n_corners = 8;
    for (int i = 0; i < 8; ++i) rel(m->cube_corners_B_m[i], p->contact_shape.r_corner_B_m[i]);
    rel(m->r_sphere_B_m, p->contact_shape.r_sphere_B_m);
    p->contact_shape.sphere_radius_m = m->sphere_radius_m;
    return AMIGO_OK;
}
