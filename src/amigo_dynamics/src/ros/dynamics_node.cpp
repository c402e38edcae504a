// The dynamics (world simulator) node: N robots on one asteroid (issue 4 item 6).
//
// A shim (GUIDE.md 4): the physics is the amigo_dynamics core's (robot.h: rotating-frame translation,
// gyrostat attitude, the 8 nozzles, gravity-gradient torque, regolith contact; integrator.h: RK4;
// polygrav.h gravity; bvh.h + terrain_patch.h terrain; bodies.h the asteroid). This file reads the
// parameters, builds the world once, validates every input, holds the latest valid command over each
// step, steps the core on a wall timer (faster than real time by ~real_time_factor) and publishes /clock,
// per robot odom / wheel_state / nozzle_state / contact / joint_states, TF asteroid_inertial ->
// asteroid_fixed -> <robot>/base_link, /diagnostics, and the loaded mesh once (latched /asteroid/mesh,
// for rviz). Topics and parameters: docs/ros_api.md; the performance choices: docs/performance.md.
//
// Timing (sim time): each wall tick (every clock_period_s / real_time_factor wall seconds) runs
// clock_period_s / dt_s node steps and then publishes /clock once; commands arriving between ticks are
// applied from the next tick on. clock_period_s is at most the smallest control period of the robots'
// nodes (attitude_controller/dt_s, actuator_bridge/valve_period_s, sequencer/hopexec/dt_s or
// sequencer/step_period_s, read from the parameter server when present): every control timer fires
// once per /clock message. Within a node step the core integrates with RK4 at integrator/h_s (contact
// stiffness) while a terrain patch is in reach, at integrator/h_free_s when no contact is possible over
// the step, and not at all while the robot sleeps (at rest in contact, no thrust, no wheel torque: the
// batch runner's rule, mission.c).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/Marker.h>

#include "dynamics_convert.h"
#include "shim_util.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/field_cache.h"
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_dynamics/terrain_patch.h"
#include "amigo_dynamics/urdf_model.h"
}

namespace amigo_ros {

/** One simulated robot: core parameters, held input, integrator, latest validated commands, pubs/subs. */
struct SimRobot {
    std::string name, base;  // "amigo_1", "amigo_1/base_link"
    amigo_robot_params p{};
    amigo_robot_input u{};
    amigo_field_cache gravity{};  // Taylor cache of the exact field (field_cache.h), updated once per step
    std::unique_ptr<amigo_terrain_patch, void (*)(amigo_terrain_patch *)> terrain{nullptr, amigo_terrain_patch_destroy};
    amigo_robot_world w_local{};  // the world with this robot's gravity cache
    // RK4 at integrator/h_s (terrain in reach) and at integrator/h_free_s (no contact possible)
    std::unique_ptr<amigo_ode, void (*)(amigo_ode *)> ode{nullptr, amigo_ode_destroy};
    std::unique_ptr<amigo_ode, void (*)(amigo_ode *)> ode_free{nullptr, amigo_ode_destroy};
    double y[AMIGO_ROBOT_NY] = {0};
    // written by the right-hand side (RK4 stages of the current step): contact force applied at any
    // stage, and the largest gravity magnitude seen [m/s^2] (the travel bound of the next step)
    mutable bool contact_seen = false;
    mutable double g_max_mps2 = 0;
    bool asleep = false;
    double wheel_angle_rad = 0;  // visualisation only (wheel_joint); not a dynamic state
    Latest<amigo_msgs::WheelState> wheel_cmd;
    Latest<amigo_msgs::NozzleState> nozzle_cmd;
    bool stale = true;
    bool step_ok = true;  // false after a failed step: nothing is published for the robot until one succeeds
    bool was_in_contact = false;
    uint32_t touchdowns = 0;
    double t_last_contact_s = -1e300;
    ros::Subscriber sub_wheel, sub_nozzle;
    ros::Publisher pub_odom, pub_wheel, pub_nozzle, pub_contact, pub_joint;
};

namespace {
int robot_rhs(double, const double *y, double *ydot, void *user) {
    const SimRobot *r = static_cast<const SimRobot *>(user);
    amigo_robot_output o;
    if (amigo_robot_deriv(&r->p, &r->w_local, &r->u, y, ydot, &o) < 0) return -1;
    if (o.contact.n_active > 0) r->contact_seen = true;
    const double *g = o.gravity.g_A_mps2;
    r->g_max_mps2 = std::max(r->g_max_mps2, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
    return 0;
}
void robot_project(double, double *y, void *user) {
    const SimRobot *r = static_cast<const SimRobot *>(user);
    amigo_robot_project(&r->p, &r->w_local, y);
}
}  // namespace

class DynamicsShim {
public:
    DynamicsShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        // ---- parameters and the world (all before anything is advertised) ----
        const int n = param_int(pnh, "n_robots", 1, 64);
        std::string prefix = "amigo_";
        pnh.getParam("robot_name_prefix", prefix);  // a naming convention, not a physical parameter
        dt_s_ = param_positive(pnh, "dt_s");
        rtf_ = param_positive(pnh, "real_time_factor");
        const double clock_req_s = param_positive(pnh, "clock_period_s");
        publish_period_s_ = param_positive(pnh, "publish_period_s");
        joint_state_period_s_ = param_positive(pnh, "joint_state_period_s");
        cmd_timeout_s_ = param_positive(pnh, "cmd_timeout_s");
        h_s_ = param_positive(pnh, "integrator/h_s");
        h_free_s_ = param_positive(pnh, "integrator/h_free_s");
        recenter_m_ = param_positive(pnh, "gravity/recenter_m");
        patch_margin_m_ = param_positive(pnh, "terrain/margin_m");
        patch_rebuild_m_ = param_positive(pnh, "terrain/rebuild_m");
        patch_max_faces_ = param_int(pnh, "terrain/max_faces", 1, 1 << 24);
        sleep_speed_mps_ = param_double(pnh, "sleep/speed_mps");
        sleep_rate_radps_ = param_double(pnh, "sleep/rate_radps");
        if (!(sleep_speed_mps_ >= 0) || !(sleep_rate_radps_ >= 0))
            fatal(pnh, "sleep/speed_mps and sleep/rate_radps must be >= 0 (0: robots never sleep)");
        gravity_gradient_ = param_bool(pnh, "gravity/gradient_torque");
        // /clock: every clock_period_s of sim time (a whole number of node steps), never coarser than the
        // smallest control period of the robots' nodes
        const std::string names[4] = {"attitude_controller/dt_s", "actuator_bridge/valve_period_s", "sequencer/hopexec/dt_s",
                                      "sequencer/step_period_s"};
        double control_min_s = clock_req_s;
        std::string control_min_key;
        for (int i = 0; i < n; ++i)
            for (const auto &k : names) {
                const std::string key = "/" + prefix + std::to_string(i + 1) + "/" + k;
                double v = 0;
                if (nh.getParam(key, v) && std::isfinite(v) && v > 0 && v < control_min_s) {
                    control_min_s = v;
                    control_min_key = key;
                }
            }
        steps_per_tick_ = std::max(1L, static_cast<long>(std::floor(control_min_s / dt_s_ + 1e-9)));
        if (steps_per_tick_ * dt_s_ > control_min_s * (1 + 1e-9))
            ROS_WARN("dynamics: dt_s %.4g s exceeds the clock period %.4g s: /clock every dt_s (coarser than a control period)",
                     dt_s_, control_min_s);
        else if (!control_min_key.empty())
            ROS_WARN("dynamics: clock_period_s %.4g s > %s = %.4g s: /clock every %.4g s", clock_req_s,
                     control_min_key.c_str(), control_min_s, steps_per_tick_ * dt_s_);
        else if (std::fabs(steps_per_tick_ * dt_s_ - clock_req_s) > 1e-9 * clock_req_s)
            ROS_WARN("dynamics: clock_period_s %.4g s is not a multiple of dt_s %.4g s: /clock every %.4g s", clock_req_s,
                     dt_s_, steps_per_tick_ * dt_s_);
        make_world(pnh);
        for (int i = 0; i < n; ++i) robots_.emplace_back(make_robot(nh, pnh, prefix + std::to_string(i + 1)));

        // ---- advertise, subscribe, start ----
        diag_.init(nh, "amigo_dynamics", "world");
        diag_.note("body", body_);
        clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
        mesh_pub_ = nh.advertise<visualization_msgs::Marker>("/asteroid/mesh", 1, true);
        mesh_pub_.publish(mesh_marker());
        tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
        for (auto &r : robots_) connect(nh, *r);
        wall0_ = std::chrono::steady_clock::now();
        lockstep_ = pnh.param("lockstep", false);
        lockstep_timeout_s_ = pnh.param("lockstep_timeout_s", 2.0);
        if (!std::isfinite(lockstep_timeout_s_) || !(lockstep_timeout_s_ > 0)) fatal(pnh, "lockstep_timeout_s must be > 0");
        // lockstep polls for the commands every millisecond (at most the free-running period) and paces itself
        const double tick_wall_s = steps_per_tick_ * dt_s_ / rtf_;
        timer_ = nh.createWallTimer(ros::WallDuration(lockstep_ ? std::min(tick_wall_s, 0.001) : tick_wall_s),
                                    &DynamicsShim::tick, this);
        ROS_INFO("dynamics: %zu robot(s) on %s (%zu faces), dt %.4g s, /clock every %.4g s, RK4 h %.4g s (free flight "
                 "%.4g s), %.4g x real time%s",
                 robots_.size(), body_.c_str(), n_faces_, dt_s_, steps_per_tick_ * dt_s_, h_s_, h_free_s_, rtf_,
                 lockstep_ ? " at most, lockstep" : "");
    }

    ~DynamicsShim() {
        robots_.clear();
        amigo_bvh_destroy(bvh_);
        amigo_polygrav_destroy(grav_);
        if (shape_loaded_) amigo_shape_free(&shape_);
    }

private:
    static bool param_bool(const ros::NodeHandle &pnh, const std::string &key) {
        bool b;
        if (!pnh.getParam(key, b)) fatal(pnh, "required parameter '" + pnh.resolveName(key) + "' (bool) is missing");
        return b;
    }

    // the loaded shape as one TRIANGLE_LIST marker in asteroid_fixed (visualisation; latched, sent once)
    visualization_msgs::Marker mesh_marker() const {
        visualization_msgs::Marker m;
        m.header.frame_id = "asteroid_fixed";
        m.header.stamp = ros::Time(0);
        m.ns = "asteroid";
        m.id = 0;
        m.type = visualization_msgs::Marker::TRIANGLE_LIST;
        m.action = visualization_msgs::Marker::ADD;
        m.pose.orientation.w = 1.0;
        m.scale.x = m.scale.y = m.scale.z = 1.0;
        m.color.r = m.color.g = m.color.b = 0.6f;
        m.color.a = 1.0f;
        m.frame_locked = true;
        m.points.reserve(3 * shape_.n_faces);
        for (size_t f = 0; f < shape_.n_faces; ++f)
            for (int k = 0; k < 3; ++k) {
                const double *v = shape_.v_PO_A_m + 3 * shape_.faces[3 * f + k];
                geometry_msgs::Point p;
                p.x = v[0]; p.y = v[1]; p.z = v[2];
                m.points.push_back(p);
            }
        return m;
    }

    void make_world(ros::NodeHandle &pnh) {
        body_ = param_string(pnh, "body");
        const amigo_body_info *b = amigo_body_find(body_.c_str());
        if (!b) fatal(pnh, "unknown body '" + body_ + "' (bodies.h)");
        amigo_errbuf eb{};
        require_ok(pnh, amigo_body_load_shape(b, nullptr, &shape_, &eb), std::string("amigo_body_load_shape: ") + eb.msg);
        shape_loaded_ = true;
        n_faces_ = shape_.n_faces;
        double rho = 0;
        require_ok(pnh, amigo_polygrav_density_for_gm(&shape_, b->gm_m3s2, &rho), "amigo_polygrav_density_for_gm");
        require_ok(pnh, amigo_polygrav_create(&shape_, rho, &grav_), "amigo_polygrav_create");
        require_ok(pnh, amigo_bvh_create(&shape_, &bvh_), "amigo_bvh_create");
        amigo_shape_massprops mp;
        require_ok(pnh, amigo_shape_massprops_compute(&shape_, rho, &mp), "amigo_shape_massprops_compute");
        world_.gravity = amigo_polygrav_field(grav_);
        world_.terrain = bvh_;
        require_ok(pnh, amigo_orbit_spin_from_period(b->period_s, world_.omega_AN_A_radps), "amigo_orbit_spin_from_period");
        for (int i = 0; i < 3; ++i) world_.r_CO_A_m[i] = mp.com_PO_A_m[i];
        // actuator limits: the same file as the actuator bridge (config/actuators.yaml in ~actuators)
        const ros::NodeHandle act(pnh, "actuators");
        thrust_max_n_ = param_positive(act, "thrust_n");
        isp_s_ = param_positive(act, "isp_s");
        wheel_torque_max_nm_ = param_positive(act, "wheel_max_torque_nm");
        wheel_speed_max_radps_ = param_positive(act, "wheel_max_speed_radps");
        tol_ = param_double(act, "cmd_tolerance_rel");
        if (!(tol_ >= 0 && tol_ < 0.1)) fatal(pnh, "actuators/cmd_tolerance_rel must be in [0, 0.1)");
        // regolith (config/contact.yaml in ~contact)
        const ros::NodeHandle c(pnh, "contact");
        contact_ = amigo_contact_params_default();
        contact_.K_cube_npm = param_double(c, "K_cube_npm");
        contact_.C_cube_nspm = param_double(c, "C_cube_nspm");
        contact_.K_sphere_npm = param_double(c, "K_sphere_npm");
        contact_.C_sphere_nspm = param_double(c, "C_sphere_nspm");
        contact_.mu = param_double(c, "mu");
        contact_.kt_over_k = param_double(c, "kt_over_k");
        contact_.ct_over_c = param_double(c, "ct_over_c");
        contact_.tau_release_s = param_double(c, "tau_release_s");
        require_ok(pnh, amigo_contact_params_validate(&contact_), "amigo_contact_params_validate");
    }

    std::unique_ptr<SimRobot> make_robot(ros::NodeHandle &nh, ros::NodeHandle &pnh, const std::string &name) {
        auto r = std::make_unique<SimRobot>();
        r->name = name;
        r->base = name + "/base_link";
        // mass properties and geometry: the robot's own (prefixed) URDF, loaded by launch/robot.launch
        std::string xml;
        const std::string key = "/" + name + "/robot_description";
        if (!nh.getParam(key, xml)) fatal(pnh, "required parameter '" + key + "' (the robot's URDF) is missing");
        amigo_urdf_model m{};
        amigo_errbuf eb{};
        const amigo_status s = amigo_urdf_model_load_string(xml.c_str(), (name + "/").c_str(), &m, &eb);
        if (s != AMIGO_OK) fatal(pnh, key + ": " + amigo_status_str(s) + ": " + eb.msg);
        amigo_robot_params &p = r->p;
        p = amigo_robot_params_default();
        require_ok(pnh, amigo_urdf_model_fill_robot_params(&m, &p), "amigo_urdf_model_fill_robot_params");
        p.thrust_max_n = thrust_max_n_;
        p.isp_s = isp_s_;
        p.wheel_torque_max_nm = wheel_torque_max_nm_;
        p.wheel_speed_max_radps = wheel_speed_max_radps_;
        p.contact = contact_;
        p.gravity_gradient = gravity_gradient_ ? 1 : 0;
        require_ok(pnh, amigo_robot_params_validate(&p), "amigo_robot_params_validate (" + name + ")");
        r->u = amigo_robot_input_zero();
        // the world, with this robot's gravity cache (core field_cache.h: Taylor expansion of the exact
        // field, re-anchored every gravity/recenter_m; anchored below at the initial state)
        amigo_field_cache_params gp = amigo_field_cache_params_default();
        gp.radius_m = recenter_m_;
        require_ok(pnh, amigo_field_cache_params_validate(&gp), "amigo_field_cache_params_validate (gravity/recenter_m)");
        require_ok(pnh, amigo_field_cache_init(&gp, &world_.gravity, &r->gravity), "amigo_field_cache_init");
        r->w_local = world_;
        r->w_local.gravity = amigo_field_cache_field(&r->gravity);
        double bound = 0;  // reach of the contact shape from the CoM
        for (int i = 0; i < 8; ++i) {
            const double *c = p.contact_shape.r_corner_B_m[i];
            bound = std::max(bound, std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
        }
        const double *sc = p.contact_shape.r_sphere_B_m;
        bound = std::max(bound, std::sqrt(sc[0] * sc[0] + sc[1] * sc[1] + sc[2] * sc[2]) + p.contact_shape.sphere_radius_m);
        amigo_terrain_patch_params tpp = amigo_terrain_patch_params_default();
        tpp.bound_m = bound;
        tpp.margin_m = patch_margin_m_;
        tpp.rebuild_m = patch_rebuild_m_;
        tpp.max_faces = static_cast<size_t>(patch_max_faces_);
        require_ok(pnh, amigo_terrain_patch_params_validate(&tpp), "amigo_terrain_patch_params_validate (terrain/*)");
        amigo_terrain_patch *tp = nullptr;
        require_ok(pnh, amigo_terrain_patch_create(&tpp, &shape_, bvh_, &tp), "amigo_terrain_patch_create");
        r->terrain.reset(tp);
        // a_max for the travel bound: all 8 nozzles at full thrust
        r_accel_thrust_ = std::max(r_accel_thrust_, AMIGO_ROBOT_N_NOZZLES * thrust_max_n_ / p.mass_kg);

        // initial state (physical: required)
        amigo_robot_state st{};
        const std::string ini = "initial/" + name + "/";
        double w_BA_B[3];
        if (pnh.hasParam(ini + "surface_site_m")) {
            // upright at rest on the surface nearest to the site: q_AB = q_AS, lowest cube corner at the
            // surface plus a clearance
            double site[3], q_AS[4];
            param_vec(pnh, ini + "surface_site_m", 3, site);
            const double clearance = param_double(pnh, ini + "clearance_m");
            amigo_surface_point sp;
            require_ok(pnh, amigo_surface_frame(bvh_, site, q_AS, &sp), "amigo_surface_frame (" + name + ")");
            double h = 0;  // CoM height above the lowest corner along body z
            for (int i = 0; i < 8; ++i) h = std::max(h, -p.contact_shape.r_corner_B_m[i][2]);
            for (int k = 0; k < 3; ++k) st.r_BO_A_m[k] = sp.p_PO_A_m[k] + sp.n_A[k] * (h + clearance);
            for (int k = 0; k < 4; ++k) st.q_AB[k] = q_AS[k];
            for (int k = 0; k < 3; ++k) w_BA_B[k] = 0;
        } else {
            param_vec(pnh, ini + "position_m", 3, st.r_BO_A_m);
            param_vec(pnh, ini + "velocity_mps", 3, st.v_BO_A_mps);
            param_vec(pnh, ini + "q_AB", 4, st.q_AB);
            param_vec(pnh, ini + "omega_BA_B_radps", 3, w_BA_B);
            const double qn = std::sqrt(st.q_AB[0] * st.q_AB[0] + st.q_AB[1] * st.q_AB[1] + st.q_AB[2] * st.q_AB[2] +
                                        st.q_AB[3] * st.q_AB[3]);
            if (!(qn > 0.5 && qn < 2.0)) fatal(pnh, ini + "q_AB is not a unit quaternion");
            for (int k = 0; k < 4; ++k) st.q_AB[k] /= qn;
        }
        st.wheel_speed_radps = param_double(pnh, ini + "wheel_speed_radps");
        // omega_BN = omega_BA + omega_AN (body axes)
        double wAN_B[3];
        q_rotate_inv(st.q_AB, world_.omega_AN_A_radps, wAN_B);
        for (int k = 0; k < 3; ++k) st.omega_BN_B_radps[k] = w_BA_B[k] + wAN_B[k];
        require_ok(pnh, amigo_robot_state_pack(&st, r->y), "amigo_robot_state_pack");
        require_ok(pnh, amigo_field_cache_update(&r->gravity, r->y + AMIGO_ROBOT_Y_R, nullptr), "amigo_field_cache_update");

        for (int k = 0; k < 2; ++k) {
            amigo_ode_params op = amigo_ode_params_default();
            op.method = AMIGO_ODE_RK4;
            op.n = AMIGO_ROBOT_NY;
            op.h_s = k == 0 ? h_s_ : h_free_s_;
            require_ok(pnh, amigo_ode_params_validate(&op), k == 0 ? "amigo_ode_params_validate (integrator/h_s)"
                                                                   : "amigo_ode_params_validate (integrator/h_free_s)");
            amigo_ode *o = nullptr;
            require_ok(pnh, amigo_ode_create(&op, robot_rhs, nullptr, robot_project, r.get(), &o), "amigo_ode_create");
            (k == 0 ? r->ode : r->ode_free).reset(o);
            require_ok(pnh, amigo_ode_reset(o, 0.0, r->y), "amigo_ode_reset");
        }
        return r;
    }

    void connect(ros::NodeHandle &nh, SimRobot &r) {
        const std::string ns = r.name + "/";
        r.pub_odom = nh.advertise<nav_msgs::Odometry>(ns + "odom", 10);
        r.pub_wheel = nh.advertise<amigo_msgs::WheelState>(ns + "wheel_state", 10);
        r.pub_nozzle = nh.advertise<amigo_msgs::NozzleState>(ns + "nozzle_state", 10);
        r.pub_contact = nh.advertise<amigo_msgs::ContactState>(ns + "contact", 10);
        r.pub_joint = nh.advertise<sensor_msgs::JointState>(ns + "joint_states", 10);
        SimRobot *rp = &r;
        // commands: small messages that must arrive before the next tick (no Nagle delay)
        r.sub_wheel = nh.subscribe<amigo_msgs::WheelState>(
            ns + "wheel_cmd", 10, [this, rp](const amigo_msgs::WheelState::ConstPtr &m) { on_wheel(*rp, *m); },
            ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
        r.sub_nozzle = nh.subscribe<amigo_msgs::NozzleState>(
            ns + "nozzle_cmd", 10, [this, rp](const amigo_msgs::NozzleState::ConstPtr &m) { on_nozzle(*rp, *m); },
            ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    }

    // ---- input validation: rejected inputs are counted and never integrated ----
    void reject(const SimRobot &r, const std::string &what) {
        diag_.inc("rejected_" + r.name + "_" + what);
        ROS_WARN_THROTTLE(5.0, "dynamics: %s: rejected %s", r.name.c_str(), what.c_str());
    }
    void on_wheel(SimRobot &r, const amigo_msgs::WheelState &m) {
        if (!m.header.frame_id.empty() && m.header.frame_id != r.base) return reject(r, "wheel_cmd_frame");
        if (!std::isfinite(m.torque_nm) || !std::isfinite(m.speed_cmd_radps)) return reject(r, "wheel_cmd_nonfinite");
        if (std::fabs(m.torque_nm) > wheel_torque_max_nm_ * (1 + tol_)) return reject(r, "wheel_cmd_torque_range");
        r.wheel_cmd.set(m, ros::Time(t_s_));
    }
    void on_nozzle(SimRobot &r, const amigo_msgs::NozzleState &m) {
        if (!m.header.frame_id.empty() && m.header.frame_id != r.base) return reject(r, "nozzle_cmd_frame");
        if (!std::isfinite(m.valve_period_s) || !(m.valve_period_s > 0)) return reject(r, "nozzle_cmd_period");
        for (size_t i = 0; i < 8; ++i) {
            if (!std::isfinite(m.on_time_s[i]) || !std::isfinite(m.thrust_n[i])) return reject(r, "nozzle_cmd_nonfinite");
            if (m.on_time_s[i] < 0 || m.on_time_s[i] > m.valve_period_s * (1 + tol_)) return reject(r, "nozzle_cmd_on_time_range");
            if (m.thrust_n[i] < 0 || m.thrust_n[i] > thrust_max_n_ * (1 + tol_)) return reject(r, "nozzle_cmd_thrust_range");
        }
        r.nozzle_cmd.set(m, ros::Time(t_s_));
    }

    // ---- the step ----
    // lockstep (opt-in, ~lockstep): before a tick integrates past the clock boundary t, every robot that
    // has commanded at all must have sent its nozzle command for t (the actuator bridge stamps it with the
    // torque command's stamp, the controller with its gate's, the sequencer with the odometry's: the
    // command computed from the state at t), as the batch runner applies the command of t over
    // [t, t + period). Then the graph no longer depends on message timing or machine load. A robot whose
    // command for t has not come after lockstep_timeout_s of wall time is stepped with its last command
    // (counted in /diagnostics lockstep_timeouts). Pacing: a tick at most every clock period / rtf.
    bool commands_ready() const {
        for (const auto &rp : robots_) {
            const SimRobot &r = *rp;
            if (!r.nozzle_cmd.valid) continue;  // its nodes have not commanded yet (start-up)
            if (r.nozzle_cmd.value.header.stamp.toSec() < t_s_ - 1e-6) return false;
        }
        return true;
    }

    void tick(const ros::WallTimerEvent &) {
        if (lockstep_) {
            const auto now = std::chrono::steady_clock::now();
            if (now < next_tick_wall_) return;
            if (!commands_ready()) {
                if (!lockstep_waiting_) { lockstep_waiting_ = true; lockstep_wait0_ = now; }
                if (std::chrono::duration<double>(now - lockstep_wait0_).count() < lockstep_timeout_s_) return;
                diag_.inc("lockstep_timeouts");
                ROS_WARN_THROTTLE(10.0, "dynamics: lockstep: a robot's command for t=%.2f s missing after %.1f s wall; "
                                  "stepping with its last command", t_s_, lockstep_timeout_s_);
            }
            lockstep_waiting_ = false;
            next_tick_wall_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(steps_per_tick_ * dt_s_ / rtf_));
        }
        const auto w0 = std::chrono::steady_clock::now();
        for (long i = 0; i < steps_per_tick_; ++i) step();
        rosgraph_msgs::Clock c;
        c.clock = ros::Time(t_s_);
        clock_pub_.publish(c);
        wall_tick_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }

    void step() {
        const double t_next = t_s_ + dt_s_;
        const ros::Time now(t_s_);
        const auto w0 = std::chrono::steady_clock::now();
        for (auto &rp : robots_) {
            SimRobot &r = *rp;
            // the latest valid command, held over the step; stale -> thrusters off, wheel torque 0
            const bool fresh_n = r.nozzle_cmd.fresh(now, cmd_timeout_s_), fresh_w = r.wheel_cmd.fresh(now, cmd_timeout_s_);
            r.u = amigo_robot_input_zero();
            bool actuated = false;
            if (fresh_n)
                for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) {
                    r.u.thrust_n[i] = std::min(r.nozzle_cmd.value.thrust_n[i], thrust_max_n_);  // within tol_
                    actuated = actuated || r.u.thrust_n[i] > 0;
                }
            if (fresh_w) {
                r.u.wheel_torque_nm = std::max(-wheel_torque_max_nm_, std::min(wheel_torque_max_nm_, r.wheel_cmd.value.torque_nm));
                actuated = actuated || r.u.wheel_torque_nm != 0;
            }
            const bool stale = !fresh_n && !fresh_w;
            if (stale && !r.stale && (r.nozzle_cmd.valid || r.wheel_cmd.valid)) diag_.inc("stale_" + r.name);
            r.stale = stale;
            if (r.asleep && !actuated) {
                // at rest in contact with nothing acting: the state is held (the batch runner's sleeping)
                advance_wheel_angle(r, r.y[AMIGO_ROBOT_Y_WHEEL]);
                note_contact(r, true);
                continue;
            }
            if (r.asleep) ++n_wakeups_;
            r.asleep = false;
            // terrain for this step: none when no contact is possible, the local patch, or the full tree
            const double *v = r.y + AMIGO_ROBOT_Y_V;
            const double *x = r.y + AMIGO_ROBOT_Y_R;
            const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            const double w2 = dot3(world_.omega_AN_A_radps, world_.omega_AN_A_radps);
            const double a_max = r_accel_thrust_ + 2.0 * r.g_max_mps2 +
                                 w2 * (std::sqrt(dot3(x, x)) + std::sqrt(dot3(world_.r_CO_A_m, world_.r_CO_A_m))) +
                                 2.0 * std::sqrt(w2) * speed;  // thrust, gravity (x2), centrifugal, Coriolis
            // a true bound of the CoM travel over the step (the terrain's exactness rests on it: no contact
            // is integrated when the CoM is farther than reach + travel from the surface), with 1 cm of
            // slack for the gravity of the previous step's stages and round-off
            const double travel = dt_s_ * (speed + a_max * dt_s_) + 0.01;
            amigo_terrain_patch_output to;
            const amigo_status sp = amigo_terrain_patch_update(r.terrain.get(), x, travel, &to);
            if (sp < 0) {
                diag_.core_error("terrain " + r.name, sp);
                ROS_ERROR_THROTTLE(5.0, "dynamics: %s: terrain patch: %s", r.name.c_str(), amigo_status_str(sp));
                r.step_ok = false;
                continue;
            }
            r.w_local.terrain = to.terrain;
            // gravity: re-anchor (one exact evaluation) when the robot left the cache's radius; the RK4
            // stages then evaluate the cache's const view
            const amigo_status sg = amigo_field_cache_update(&r.gravity, x, nullptr);
            if (sg < 0) {
                diag_.core_error("gravity " + r.name, sg);
                ROS_ERROR_THROTTLE(5.0, "dynamics: %s: gravity cache: %s", r.name.c_str(), amigo_status_str(sg));
                continue;
            }
            amigo_ode *ode = to.terrain ? r.ode.get() : r.ode_free.get();
            double t_reached = 0, y[AMIGO_ROBOT_NY];
            r.contact_seen = false;
            r.g_max_mps2 = 0;
            amigo_status s = amigo_ode_reset(ode, t_s_, r.y);
            if (s >= 0) s = amigo_ode_advance(ode, t_next, &t_reached, y, nullptr);
            if (s < 0) {
                diag_.core_error("ode_advance " + r.name, s);
                ROS_ERROR_THROTTLE(5.0, "dynamics: %s: integrator: %s (%s)", r.name.c_str(), amigo_status_str(s),
                                   amigo_ode_last_error(ode));
                r.step_ok = false;  // the state stays at its last good value; the clock goes on
                continue;
            }
            advance_wheel_angle(r, 0.5 * (r.y[AMIGO_ROBOT_Y_WHEEL] + y[AMIGO_ROBOT_Y_WHEEL]));
            std::copy(y, y + AMIGO_ROBOT_NY, r.y);
            r.step_ok = true;
            // touchdowns at the node step: contact force applied at any RK4 stage of the step (an impact
            // at a few cm/s lasts ~0.1 s, shorter than the step)
            note_contact(r, to.terrain && r.contact_seen);
            // fall asleep: nothing acting, slow, in contact at the end of the step
            if (!actuated && to.terrain && r.contact_seen && speed_rate_below_sleep(r)) {
                amigo_robot_output o;
                double yd[AMIGO_ROBOT_NY];
                if (amigo_robot_deriv(&r.p, &r.w_local, &r.u, r.y, yd, &o) >= 0 && o.contact.n_active > 0) {
                    r.asleep = true;
                    ++n_sleeps_;
                }
            }
        }
        wall_step_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        t_s_ = t_next;
        ++n_steps_;
        if (t_s_ + 1e-9 >= next_publish_s_) {
            next_publish_s_ += publish_period_s_;
            const auto w1 = std::chrono::steady_clock::now();
            publish();
            wall_publish_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w1).count();
        }
        if (t_s_ + 1e-9 >= next_joint_s_) {
            next_joint_s_ += joint_state_period_s_;
            const ros::Time stamp(t_s_);
            for (auto &rp : robots_)
                rp->pub_joint.publish(to_wheel_joint(rp->name + "/wheel_joint", rp->wheel_angle_rad, rp->y[AMIGO_ROBOT_Y_WHEEL], stamp));
        }
        if (t_s_ + 1e-9 >= next_diag_s_) {
            next_diag_s_ += 1.0;
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
            diag_.set("steps", n_steps_);
            long exact = 0, asleep = 0;
            for (auto &r : robots_) {
                exact += r->gravity.n_exact;
                asleep += r->asleep ? 1 : 0;
            }
            diag_.set("gravity_exact_evals", exact);
            diag_.set("robots_asleep", asleep);
            diag_.set("sleeps", n_sleeps_);
            diag_.set("wakeups", n_wakeups_);
            diag_.note("achieved_real_time_factor", std::to_string(wall > 0 ? t_s_ / wall : 0.0));
            // where the node's wall time goes (benchmarks: docs/performance.md)
            diag_.note("wall_s_ticks", std::to_string(wall_tick_s_));
            diag_.note("wall_s_stepping", std::to_string(wall_step_s_));
            diag_.note("wall_s_publishing", std::to_string(wall_publish_s_));
            diag_.publish(ros::Time(t_s_));
        }
    }

    static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

    // relative speed and body rate (omega_BA = omega_BN - R_BA omega_AN) below the sleep thresholds
    bool speed_rate_below_sleep(const SimRobot &r) const {
        const double *v = r.y + AMIGO_ROBOT_Y_V;
        if (!(std::sqrt(dot3(v, v)) < sleep_speed_mps_)) return false;
        double wAN_B[3], w[3];
        q_rotate_inv(r.y + AMIGO_ROBOT_Y_Q, world_.omega_AN_A_radps, wAN_B);
        for (int k = 0; k < 3; ++k) w[k] = r.y[AMIGO_ROBOT_Y_W + k] - wAN_B[k];
        return std::sqrt(dot3(w, w)) < sleep_rate_radps_;
    }

    void advance_wheel_angle(SimRobot &r, double wheel_speed_radps) {
        r.wheel_angle_rad = std::remainder(r.wheel_angle_rad + dt_s_ * wheel_speed_radps, 2.0 * M_PI);
    }

    void publish() {
        const ros::Time stamp(t_s_);
        std::vector<geometry_msgs::TransformStamped> tfs;
        // asteroid_inertial (origin at the asteroid CoM C) -> asteroid_fixed (shape-file frame, origin O):
        // p_N = R_NA (p_A - r_CO_A), so the translation of O in N is -R_NA r_CO_A
        double q_NA[4], t_N[3];
        amigo_robot_q_NA(&world_, t_s_, q_NA);
        q_rotate(q_NA, world_.r_CO_A_m, t_N);
        for (double &v : t_N) v = -v;
        tfs.push_back(to_transform(t_N, q_NA, stamp, "asteroid_inertial", "asteroid_fixed"));
        for (auto &rp : robots_) {
            SimRobot &r = *rp;
            if (!r.step_ok) continue;  // negative status: publish nothing
            amigo_robot_state st;
            amigo_robot_state_unpack(r.y, &st);
            amigo_robot_output out;
            double ydot[AMIGO_ROBOT_NY];
            const amigo_status s = amigo_robot_deriv(&r.p, &r.w_local, &r.u, r.y, ydot, &out);
            const bool have_out = s >= 0;
            if (!have_out) {
                diag_.core_error("robot_deriv " + r.name, s);
                ROS_ERROR_THROTTLE(5.0, "dynamics: %s: amigo_robot_deriv: %s", r.name.c_str(), amigo_status_str(s));
                continue;  // publish nothing for this robot
            }
            RobotKinematics k;
            std::copy(st.r_BO_A_m, st.r_BO_A_m + 3, k.r_BA_A_m);
            std::copy(st.v_BO_A_mps, st.v_BO_A_mps + 3, k.v_BA_A_mps);
            std::copy(st.q_AB, st.q_AB + 4, k.q_AB);
            double wAN_B[3];
            q_rotate_inv(st.q_AB, world_.omega_AN_A_radps, wAN_B);
            for (int i = 0; i < 3; ++i) k.omega_BA_B_radps[i] = st.omega_BN_B_radps[i] - wAN_B[i];
            r.pub_odom.publish(to_odometry(k, stamp, "asteroid_fixed", r.base));
            tfs.push_back(to_transform(k.r_BA_A_m, k.q_AB, stamp, "asteroid_fixed", r.base));
            // wheel: momentum about its axis J_w (a . omega_BN + Omega)
            double aw = 0;
            for (int i = 0; i < 3; ++i) aw += r.p.wheel_axis_B[i] * st.omega_BN_B_radps[i];
            const double h = r.p.J_wheel_kgm2 * (aw + st.wheel_speed_radps);
            const bool sat = std::fabs(out.wheel_torque_applied_nm - r.u.wheel_torque_nm) > 1e-15;
            r.pub_wheel.publish(to_wheel_state(st.wheel_speed_radps,
                                               r.wheel_cmd.valid ? r.wheel_cmd.value.speed_cmd_radps : 0.0,
                                               out.wheel_torque_applied_nm, h, sat, stamp, r.base));
            amigo_msgs::NozzleState ns;
            if (!r.stale && r.nozzle_cmd.fresh(stamp, cmd_timeout_s_)) ns = r.nozzle_cmd.value;  // what is applied
            for (int i = 0; i < AMIGO_ROBOT_N_NOZZLES; ++i) ns.thrust_n[i] = r.u.thrust_n[i];
            ns.header.stamp = stamp;
            ns.header.frame_id = r.base;
            ns.propellant_used_kg = st.m_prop_used_kg;
            r.pub_nozzle.publish(ns);
            r.pub_contact.publish(to_contact_state(out, st, r, stamp));
        }
        tf_->sendTransform(tfs);
    }

    // a touchdown: contact after at least 1 s of sim time without (not the micro-rocking of a robot at rest)
    void note_contact(SimRobot &r, bool in_contact) {
        if (in_contact && !r.was_in_contact && t_s_ + dt_s_ - r.t_last_contact_s > 1.0) ++r.touchdowns;
        if (in_contact) r.t_last_contact_s = t_s_ + dt_s_;
        r.was_in_contact = in_contact;
    }

    amigo_msgs::ContactState to_contact_state(const amigo_robot_output &out, const amigo_robot_state &st, SimRobot &r,
                                              const ros::Time &stamp) {
        amigo_msgs::ContactState cs;
        cs.header.stamp = stamp;
        cs.header.frame_id = "asteroid_fixed";
        const amigo_contact_output &c = out.contact;
        cs.in_contact = c.n_active > 0;
        cs.n_points = static_cast<uint32_t>(c.n_active);
        cs.force_A_n.x = c.F_A_n[0]; cs.force_A_n.y = c.F_A_n[1]; cs.force_A_n.z = c.F_A_n[2];
        cs.torque_B_nm.x = c.L_B_nm[0]; cs.torque_B_nm.y = c.L_B_nm[1]; cs.torque_B_nm.z = c.L_B_nm[2];
        double depth = -1e300;
        bool sticking = c.n_active > 0;
        for (int i = 0; i < AMIGO_CONTACT_MAX_POINTS; ++i) {
            depth = std::max(depth, c.depth_m[i]);
            if (c.active[i]) {
                geometry_msgs::Point p;
                p.x = c.p_A_m[i][0]; p.y = c.p_A_m[i][1]; p.z = c.p_A_m[i][2];
                cs.points_A_m.push_back(p);
                sticking = sticking && !c.sliding[i];
            }
        }
        cs.max_penetration_m = std::max(0.0, depth);
        cs.altitude_m = -depth;  // depth <= 0: distance to go of the nearest point
        cs.sticking = sticking;
        cs.touchdowns = r.touchdowns;  // counted at every node step (note_contact)
        (void)st;
        return cs;
    }

    long steps_per_tick_ = 1;
    double dt_s_ = 0, rtf_ = 0, publish_period_s_ = 0, joint_state_period_s_ = 0, cmd_timeout_s_ = 0, h_s_ = 0,
           h_free_s_ = 0, recenter_m_ = 0;
    bool lockstep_ = false, lockstep_waiting_ = false;
    double lockstep_timeout_s_ = 2.0;
    std::chrono::steady_clock::time_point next_tick_wall_{}, lockstep_wait0_{};
    double patch_margin_m_ = 0, patch_rebuild_m_ = 0;
    int patch_max_faces_ = 0;
    double sleep_speed_mps_ = 0, sleep_rate_radps_ = 0;
    double r_accel_thrust_ = 0;  // [m/s^2] largest thrust acceleration of any robot (travel bound)
    bool gravity_gradient_ = true;
    double thrust_max_n_ = 0, isp_s_ = 0, wheel_torque_max_nm_ = 0, wheel_speed_max_radps_ = 0, tol_ = 0;
    amigo_contact_params contact_{};
    std::string body_;
    amigo_shape shape_{};
    bool shape_loaded_ = false;
    size_t n_faces_ = 0;
    amigo_polygrav *grav_ = nullptr;
    amigo_bvh *bvh_ = nullptr;
    amigo_robot_world world_{};
    std::vector<std::unique_ptr<SimRobot>> robots_;
    Diagnostics diag_;
    ros::Publisher clock_pub_, mesh_pub_;
    std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;  // created after the parameters are valid
    ros::WallTimer timer_;
    std::chrono::steady_clock::time_point wall0_;
    double t_s_ = 0, next_publish_s_ = 0, next_joint_s_ = 0, next_diag_s_ = 0;
    long n_steps_ = 0, n_sleeps_ = 0, n_wakeups_ = 0;
    double wall_tick_s_ = 0, wall_step_s_ = 0, wall_publish_s_ = 0;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::DynamicsShim, "dynamics")
