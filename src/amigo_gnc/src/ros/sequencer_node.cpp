// Hop sequencer node (issue 7): one robot's on-board hop executive, amigo_gnc hopexec.h (the same core
// the batch runner ./amigo sim flies: plan -> lift-off and orient -> burn -> coast -> two-stage braked
// landing -> settle -> up-righting -> science -> next site, corrections and dropped sites). Shim
// (GUIDE.md 4): it only translates messages and parameters.
//   - construction: the parameters (~sequencer/* amigo_seq_params, ~upright/* amigo_upright_params,
//     ~hopexec/* the executive's own; the chip's torque levels and thrust from ~actuators/*; h_rest_m and
//     the burn acceleration from the robot's URDF, robot_description, through amigo_urdf), the robot's maps
//     of its world (the bodies.h mesh of `body` -> BVH, that of `gravity_body` -> exact polyhedral gravity,
//     as the batch runner's body.shape / gravity_shape; spin, centre of mass) and the route (~route/sites_m), then amigo_hopexec_create;
//   - callbacks store the latest odom (nav_msgs/Odometry: r_BO_A, q_AB, twist = v_BO in body axes and
//     omega_BA_B, src/amigo_dynamics/src/ros/dynamics_convert.cpp), contact (any contact since the last
//     step counts: bounces shorter than a step) and nozzle state (propellant used);
//   - the step runs when the dynamics node's odometry and contact state of an instant on the hopexec/dt_s
//     grid are both in (maybe_step): the executive sees the state at its sim-time stamp, and no step is lost when the process is not
//     scheduled for a /clock tick (a ros::Timer skips missed periods: on this 2-core machine under load,
//     43 % of a timer-driven sequencer's steps were skipped at 100x real time, and the skipped braking
//     decisions made the landings hard). A 1 Hz sim-time timer keeps robot_status alive when no input
//     comes. Each step builds amigo_hopexec_input, runs amigo_hopexec_step and
//     publishes actuator_mode (std_msgs/UInt8, the output mode), target_attitude (when it has one),
//     attitude_gate (amigo_msgs/AttitudeGate: ASMC on/off, restart counter, x/y quiet, the direct torque of
//     up-righting mode 1) to the attitude controller, robot_status (every transition and 1 Hz, with the
//     route's bookkeeping), events (std_msgs/String, the executive's event texts, also ROS_INFO) and
//     flown_path (nav_msgs/Path, rviz). Stale odometry or contact: no step and no commands (the bridge's
//     watchdog closes the valves, the controller's gate goes stale).
// Without a route (~route/sites_m absent or empty) the node only reports IDLE and commands nothing, so
// the other nodes can be driven directly (tests); it then loads neither the world nor the URDF. Topics
// and parameters: docs/ros_api.md.
#include <amigo_msgs/AttitudeGate.h>
#include <amigo_msgs/NozzleState.h>
#include <amigo_msgs/RobotStatus.h>
#include <amigo_msgs/ContactState.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt8.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "gnc_params.h"
#include "shim_util.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/orbit.h"
#include "amigo_dynamics/polygrav.h"
#include "amigo_dynamics/robot.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/urdf_model.h"
#include "amigo_gnc/hopexec.h"
}

namespace amigo_ros {

class SequencerShim {
public:
    SequencerShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        base_ = robot_.empty() ? "base_link" : robot_ + "/base_link";
        load_params(pnh);
        load_route(pnh);
        if (!sites_.empty()) {
            const auto t0 = std::chrono::steady_clock::now();
            load_robot(nh, pnh);
            load_world(pnh);
            amigo_hopexec *x = nullptr;
            require_ok(pnh, amigo_hopexec_create(&hp_, &world_, sites_.size(), reinterpret_cast<const double(*)[3]>(sites_.data()), &x), "amigo_hopexec_create");
            hx_ = x;
            require_ok(pnh, amigo_hopexec_set_event_callback(hx_, &SequencerShim::on_event, this),
                       "amigo_hopexec_set_event_callback");
            startup_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            worker_ = std::thread(&SequencerShim::worker, this);
        }

        diag_.init(nh, "amigo_sequencer " + robot_, robot_);
        pub_status_ = nh.advertise<amigo_msgs::RobotStatus>("robot_status", 20, true);
        pub_path_ = nh.advertise<nav_msgs::Path>("flown_path", 1, true);
        if (hx_) {
            pub_target_ = nh.advertise<geometry_msgs::QuaternionStamped>("target_attitude", 10);
            pub_mode_ = nh.advertise<std_msgs::UInt8>("actuator_mode", 10);
            pub_gate_ = nh.advertise<amigo_msgs::AttitudeGate>("attitude_gate", 10);
            pub_events_ = nh.advertise<std_msgs::String>("events", 50, true);
        }
        sub_odom_ = nh.subscribe("odom", 10, &SequencerShim::on_odom, this);
        sub_contact_ = nh.subscribe("contact", 10, &SequencerShim::on_contact, this);
        sub_nozzle_ = nh.subscribe("nozzle_state", 10, &SequencerShim::on_nozzle, this);
        path_.header.frame_id = "asteroid_fixed";
        timer_ = nh.createTimer(ros::Duration(1.0), &SequencerShim::tick, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.set("steps", n_steps_);
            diag_.set("odom_msgs", n_odom_msgs_);
            diag_.set("executive_lag_ms_sim", static_cast<long>(1e3 * lag_s_));
            diag_.set("step_callback_wall_max_us", static_cast<long>(1e6 * cb_wall_max_s_));
            {
                std::lock_guard<std::mutex> lk(mu_);
                diag_.set("step_wall_max_us", static_cast<long>(1e6 * step_wall_max_s_));
            }
            diag_.set("startup_wall_ms", static_cast<long>(1e3 * startup_wall_s_));
            diag_.note("state", amigo_seq_state_name(status_.state));
            diag_.publish(ros::Time::now());
        });
        ROS_INFO("sequencer %s: %zu site(s)%s", robot_.c_str(), sites_.size(),
                 hx_ ? (", executive ready in " + std::to_string(startup_wall_s_) + " s wall").c_str() : " (passive)");
    }

    ~SequencerShim() {
        if (worker_.joinable()) {
            {
                std::lock_guard<std::mutex> lk(mu_);
                quit_ = true;
            }
            cv_.notify_all();
            worker_.join();
        }
        amigo_hopexec_destroy(hx_);
        amigo_bvh_destroy(bvh_);
        amigo_polygrav_destroy(grav_);
    }

    SequencerShim(const SequencerShim &) = delete;
    SequencerShim &operator=(const SequencerShim &) = delete;

private:
    // ------------------------------------------------------------------ parameters
    void load_params(const ros::NodeHandle &pnh) {
        hp_ = amigo_hopexec_params_default();
        // the state machine's thresholds and timers (config/sequencer.yaml ~sequencer/): every field required
        const ros::NodeHandle sq(pnh, "sequencer");
        amigo_seq_params &s = hp_.seq;
        s.plan_timeout_s = param_positive(sq, "plan_timeout_s");
        s.orient_tol_rad = param_positive(sq, "orient_tol_rad");
        s.orient_rate_tol_radps = param_positive(sq, "orient_rate_tol_radps");
        s.orient_hold_s = param_double(sq, "orient_hold_s");
        s.orient_timeout_s = param_positive(sq, "orient_timeout_s");
        s.burn_timeout_s = param_positive(sq, "burn_timeout_s");
        s.coast_timeout_s = param_positive(sq, "coast_timeout_s");
        s.rest_speed_mps = param_positive(sq, "rest_speed_mps");
        s.rest_rate_radps = param_positive(sq, "rest_rate_radps");
        s.settle_hold_s = param_double(sq, "settle_hold_s");
        s.tilt_max_rad = param_positive(sq, "tilt_max_rad");
        s.tilt_ok_rad = param_positive(sq, "tilt_ok_rad");
        s.upright_timeout_s = param_positive(sq, "upright_timeout_s");
        s.upright_airborne_max_s = param_positive(sq, "upright_airborne_max_s");
        s.upright_max_attempts = param_int(sq, "upright_max_attempts", 1, 1000);
        s.science_dwell_s = param_double(sq, "science_dwell_s");
        s.propellant_reserve_kg = param_double(sq, "propellant_reserve_kg");
        s.liftoff_burn_s = param_double(sq, "liftoff_burn_s");
        s.quiet_after_touchdown = param_int(sq, "quiet_after_touchdown", 0, 1);
        s.coast_hold_launch = param_int(sq, "coast_hold_launch", 0, 1);
        require_ok(pnh, amigo_seq_params_validate(&s), "amigo_seq_params_validate");
        // the executive's own (~hopexec/, the batch runner's scenario params)
        const ros::NodeHandle hx(pnh, "hopexec");
        hp_.dt_s = param_positive(hx, "dt_s");
        hp_.max_hop_m = param_positive(hx, "max_hop_m");
        hp_.cone_rad = param_positive(hx, "cone_rad");
        hp_.escape_fraction = param_positive(hx, "escape_fraction");
        hp_.tof_factor = param_positive(hx, "tof_factor");
        hp_.popup_apex_s = param_positive(hx, "popup_apex_s");
        hp_.site_tolerance_m = param_positive(hx, "site_tolerance_m");
        hp_.max_correction_hops = param_int(hx, "max_correction_hops", 0, 1000);
        hp_.upright_mode = param_int(hx, "upright_mode", 0, 1);
        hp_.gravity_refresh_m = param_double(hx, "gravity_refresh_m");
        hp_.hover_height_m = param_double(hx, "hover_height_m");
        hp_.replan_near_s = param_positive(hx, "replan_near_s");
        hp_.aim_at_hover = param_int(hx, "aim_at_hover", 0, 1);
        hp_.upright_flight_s = param_positive(hx, "upright_flight_s");
        hp_.upright_liftoff_max_s = param_positive(hx, "upright_liftoff_max_s");
        hp_.upright_cancel_rad = param_positive(hx, "upright_cancel_rad");
        hp_.upright_align_rad = param_positive(hx, "upright_align_rad");
        hp_.upright_cancel_mps = param_positive(hx, "upright_cancel_mps");
        hp_.upright_cancel_reaims = param_int(hx, "upright_cancel_reaims", 0, 1000);
        hp_.touchdown_attitude_off = param_int(hx, "touchdown_attitude_off", 0, 1);
        // eq 47 up-righting controller (~upright/, upright.h); the torque levels and the nozzle force are
        // the chip's (~actuators/), the period the executive's
        const ros::NodeHandle up(pnh, "upright");
        amigo_upright_params &u = hp_.upright;
        u.k1 = param_positive(up, "k1");
        u.tau = param_positive(up, "tau");
        u.sigma = param_positive(up, "sigma");
        u.beta = param_double(up, "beta");
        u.p = param_positive(up, "p");
        u.k2_0 = param_positive(up, "k2_0");
        u.k3_0 = param_positive(up, "k3_0");
        u.k2_max = param_positive(up, "k2_max");
        u.k3_max = param_positive(up, "k3_max");
        u.x_ref_m = param_double(up, "x_ref_m");
        u.y_c1_ref_m = param_double(up, "y_c1_ref_m");
        u.tol_theta_rad = param_positive(up, "tol_theta_rad");
        u.tol_rate_radps = param_positive(up, "tol_rate_radps");
        u.lift_tilt_rad = param_positive(up, "lift_tilt_rad");
        u.v_lift_mps = param_positive(up, "v_lift_mps");
        u.v_descent_max_mps = param_positive(up, "v_descent_max_mps");
        u.air_height_m = param_positive(up, "air_height_m");
        u.lean_gain_radpmps = param_double(up, "lean_gain_radpmps");
        u.lean_max_rad = param_double(up, "lean_max_rad");
        const amigo_actuators_params act = load_actuators_params(ros::NodeHandle(pnh, "actuators"));
        require_ok(pnh, amigo_actuators_torque_levels(&act, u.u_levels), "amigo_actuators_torque_levels");
        u.thrust_per_nozzle_n = act.thrust_n;
        u.dt_s = hp_.dt_s;
        require_ok(pnh, amigo_upright_params_validate(&u), "amigo_upright_params_validate");
        thrust_n_ = act.thrust_n;
        propellant0_kg_ = act.propellant_kg;
        odom_timeout_s_ = param_positive(pnh, "odom_timeout_s");
        step_wait_wall_s_ = param_positive(pnh, "step_wait_wall_s");
        // the executive's ranges checked now (also without a route), the URDF's h_rest_m and a_T_mps2 stood
        // in by valid placeholders; load_robot validates again with the robot's own
        amigo_hopexec_params check = hp_;
        check.h_rest_m = 1.0;
        check.a_T_mps2 = 1.0;
        require_ok(pnh, amigo_hopexec_params_validate(&check), "amigo_hopexec_params_validate");
    }

    void load_route(const ros::NodeHandle &pnh) {
        XmlRpc::XmlRpcValue v;
        if (!pnh.getParam("route/sites_m", v)) return;  // no route: passive (IDLE, commands nothing)
        if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) fatal(pnh, "route/sites_m must be a list of [x, y, z]");
        if (v.size() > AMIGO_HOPEXEC_MAX_SITES)
            fatal(pnh, "route/sites_m has more than " + std::to_string(AMIGO_HOPEXEC_MAX_SITES) + " sites");
        for (int i = 0; i < v.size(); ++i) {
            if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() != 3)
                fatal(pnh, "route/sites_m[" + std::to_string(i) + "] must be [x, y, z]");
            Site s;
            for (int k = 0; k < 3; ++k) {
                XmlRpc::XmlRpcValue &e = v[i][k];
                if (e.getType() == XmlRpc::XmlRpcValue::TypeDouble) s.r[k] = static_cast<double>(e);
                else if (e.getType() == XmlRpc::XmlRpcValue::TypeInt) s.r[k] = static_cast<int>(e);
                else fatal(pnh, "route/sites_m[" + std::to_string(i) + "] must contain numbers");
                if (!std::isfinite(s.r[k])) fatal(pnh, "route/sites_m[" + std::to_string(i) + "] is not finite");
            }
            sites_.push_back(s);
        }
    }

    // h_rest_m = -(lowest contact-shape corner z) and a_T = 8 thrust_n / mass from the robot's own URDF
    // (the batch runner's choice, amigo_swarm mission.c)
    void load_robot(const ros::NodeHandle &nh, const ros::NodeHandle &pnh) {
        std::string xml;
        if (!nh.getParam("robot_description", xml))
            fatal(pnh, "required parameter '" + nh.resolveName("robot_description") + "' (the robot's URDF) is missing");
        amigo_urdf_model m{};
        amigo_errbuf eb{};
        const std::string prefix = robot_.empty() ? "" : robot_ + "/";
        const amigo_status s = amigo_urdf_model_load_string(xml.c_str(), prefix.c_str(), &m, &eb);
        if (s != AMIGO_OK) fatal(pnh, "robot_description: " + std::string(amigo_status_str(s)) + ": " + eb.msg);
        amigo_robot_params rp = amigo_robot_params_default();
        require_ok(pnh, amigo_urdf_model_fill_robot_params(&m, &rp), "amigo_urdf_model_fill_robot_params");
        double zmin = 0;
        for (size_t k = 0; k < rp.contact_shape.n_corners; ++k) zmin = std::min(zmin, rp.contact_shape.r_corner_B_m[k][2]);
        hp_.h_rest_m = -zmin;
        hp_.a_T_mps2 = AMIGO_ROBOT_N_NOZZLES * thrust_n_ / rp.mass_kg;
        require_ok(pnh, amigo_hopexec_params_validate(&hp_), "amigo_hopexec_params_validate");
    }

    // the robot's maps: the shape model of `body` (the dynamics node's bodies.h mesh) as the BVH, the exact
    // polyhedral gravity of `gravity_body` at its GM (the batch runner's body.gravity_shape, e.g.
    // itokawa_16220 for the default scenarios: launch/scenario_launch.py maps it; the planning cost
    // scales with its faces: a hop plan takes ~75 ms on the 49152-face mesh, ~30 ms on 16220 faces, which
    // at 100x real time is 7.5 s / 3 s of sim time), spin about +z, centre of mass of the gravity model
    void load_world(const ros::NodeHandle &pnh) {
        const std::string body = param_string(pnh, "body");
        const std::string gbody = param_string(pnh, "gravity_body");
        const amigo_body_info *b = amigo_body_find(body.c_str());
        if (!b) fatal(pnh, "unknown body '" + body + "' (bodies.h)");
        const amigo_body_info *gb = amigo_body_find(gbody.c_str());
        if (!gb) fatal(pnh, "unknown gravity_body '" + gbody + "' (bodies.h)");
        amigo_errbuf eb{};
        amigo_shape shape{};
        require_ok(pnh, amigo_body_load_shape(b, nullptr, &shape, &eb), std::string("amigo_body_load_shape: ") + eb.msg);
        amigo_status st = amigo_bvh_create(&shape, &bvh_);
        if (gb != b && st >= 0) {
            amigo_shape_free(&shape);
            shape = amigo_shape{};
            require_ok(pnh, amigo_body_load_shape(gb, nullptr, &shape, &eb), std::string("amigo_body_load_shape: ") + eb.msg);
        }
        double rho = 0;
        if (st >= 0) st = amigo_polygrav_density_for_gm(&shape, gb->gm_m3s2, &rho);
        if (st >= 0) st = amigo_polygrav_create(&shape, rho, &grav_);
        amigo_shape_free(&shape);
        require_ok(pnh, st, "body '" + body + "' / gravity_body '" + gbody + "': BVH / polygrav");
        world_ = amigo_hopexec_world{};
        world_.grav = grav_;
        world_.bvh = bvh_;
        world_.field_cache = nullptr;  // the executive's own, re-anchored every hopexec/gravity_refresh_m
        require_ok(pnh, amigo_orbit_spin_from_period(b->period_s, world_.omega_AN_A_radps), "amigo_orbit_spin_from_period");
        require_ok(pnh, amigo_polygrav_com(grav_, world_.r_CO_A_m), "amigo_polygrav_com");
    }

    // ------------------------------------------------------------------ inputs
    void on_odom(const nav_msgs::Odometry::ConstPtr &m) {
        odom_.set(*m, ros::Time::now());
        ++n_odom_msgs_;
        maybe_step();
    }
    void on_contact(const amigo_msgs::ContactState::ConstPtr &m) {
        // a contact shorter than the step (an impact at a few cm/s lasts ~0.1 s) still counts: in contact
        // in any message, or the dynamics node's touchdown counter moved
        if (m->in_contact || (contact_.valid && m->touchdowns != contact_.value.touchdowns)) contact_seen_ = true;
        contact_.set(*m, ros::Time::now());
        maybe_step();
    }
    // The step on the sim-time grid of hopexec/dt_s, at the odometry's stamp (the state's instant), once
    // the odometry and the contact state of that instant are both in (the dynamics publishes both each
    // tick, on two connections); a contact state lagging by more than odom_timeout_s is not waited for.
    void maybe_step() {
        if (!odom_.valid) return;
        const double to = odom_.value.header.stamp.toSec();
        double t = to;
        if (contact_.valid) {
            const double tc = contact_.value.header.stamp.toSec();
            if (to - tc <= odom_timeout_s_) t = std::min(to, tc);
        }
        if (!std::isfinite(t)) return;
        if (t + 1e-6 < next_step_t_ && next_step_t_ - t <= 2.0 * hp_.dt_s) return;
        next_step_t_ = (std::floor(t / hp_.dt_s + 1e-6) + 1.0) * hp_.dt_s;
        const auto w0 = std::chrono::steady_clock::now();
        step(odom_.value.header.stamp);
        cb_wall_max_s_ = std::max(cb_wall_max_s_, std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
    void on_nozzle(const amigo_msgs::NozzleState::ConstPtr &m) {
        if (!std::isfinite(m->propellant_used_kg) || m->propellant_used_kg < 0) {
            diag_.inc("rejected_nozzle_state");
            return;
        }
        propellant_used_kg_ = m->propellant_used_kg;
    }

    static void on_event(void *user, double t_s, const char *text) {
        auto *self = static_cast<SequencerShim *>(user);
        ROS_INFO("sequencer %s: t=%.1f %s", self->robot_.c_str(), t_s, text);
        std_msgs::String s;
        char head[96];
        std::snprintf(head, sizeof head, "%s t=%.1f ", self->robot_.c_str(), t_s);
        s.data = std::string(head) + text;
        self->pub_events_.publish(s);
    }

    // v_A = R(q_AB) v_B
    static void rotate(const double q[4], const double vb[3], double va[3]) {
        const double x = q[0], y = q[1], z = q[2], w = q[3];
        va[0] = (1 - 2 * (y * y + z * z)) * vb[0] + 2 * (x * y - z * w) * vb[1] + 2 * (x * z + y * w) * vb[2];
        va[1] = 2 * (x * y + z * w) * vb[0] + (1 - 2 * (x * x + z * z)) * vb[1] + 2 * (y * z - x * w) * vb[2];
        va[2] = 2 * (x * z - y * w) * vb[0] + 2 * (y * z + x * w) * vb[1] + (1 - 2 * (x * x + y * y)) * vb[2];
    }

    // odometry -> the executive's input (false: non-finite or not a unit quaternion)
    bool to_input(const nav_msgs::Odometry &o, double t_s, amigo_hopexec_input *in) const {
        const auto &p = o.pose.pose.position;
        const auto &q = o.pose.pose.orientation;
        const auto &l = o.twist.twist.linear;
        const auto &a = o.twist.twist.angular;
        const double all[13] = {p.x, p.y, p.z, q.x, q.y, q.z, q.w, l.x, l.y, l.z, a.x, a.y, a.z};
        for (double d : all)
            if (!std::isfinite(d)) return false;
        const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
        if (!(n >= 0.5 && n <= 2.0)) return false;
        amigo_hopexec_input x{};
        x.t_s = t_s;
        x.r_BO_A_m[0] = p.x; x.r_BO_A_m[1] = p.y; x.r_BO_A_m[2] = p.z;
        for (int k = 0; k < 3; ++k) x.r_nav_A_m[k] = x.r_BO_A_m[k];  // navigation = the odometry (truth)
        x.q_AB[0] = q.x / n; x.q_AB[1] = q.y / n; x.q_AB[2] = q.z / n; x.q_AB[3] = q.w / n;
        const double v_B[3] = {l.x, l.y, l.z};  // the odometry's twist is in the child frame (body)
        rotate(x.q_AB, v_B, x.v_BO_A_mps);
        x.omega_BA_B_radps[0] = a.x; x.omega_BA_B_radps[1] = a.y; x.omega_BA_B_radps[2] = a.z;  // omega_BA_B
        *in = x;
        return true;
    }

    // ------------------------------------------------------------------ the step
    // 1 Hz sim time: robot_status also without inputs (passive, stale); the step itself runs on odometry
    void tick(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
        if (hx_ && odom_.fresh(now, odom_timeout_s_)) return;
        if (hx_ && odom_.valid) diag_.inc("stale_inputs");
        publish_status(now, false);
    }

    // One executive step at sim time `now`. amigo_hopexec_step runs on a worker thread: a step that plans
    // (PLAN, ORIENT's re-plans, the burn re-targeting: tens of ms, several hundred under load) would
    // otherwise block this node's callbacks while the simulation runs on (at 100x real time 100 ms are
    // 10 s of sim time without commands, and the bridge's watchdog closes the valves). The node waits
    // step_wait_wall_s for it (most steps take microseconds) and, when it takes longer, holds the last
    // command (gate, target, mode re-sent at each grid step: the attitude controller keeps flying the last
    // target, as an on-board computer keeps its control loop while it plans) until the step is done; the
    // result is published at the next grid step, and the executive's clock (its input t_s) falls behind
    // the sim time by the hold (lag_s_): for the executive the step took no time, as in the batch runner,
    // so that a burn it starts in that step lasts its full duration from when the command goes out.
    void step(const ros::Time &now) {
        if (!hx_) return;
        {
            std::unique_lock<std::mutex> lk(mu_);
            if (busy_) {
                lk.unlock();
                hold(now);
                return;
            }
            if (result_ready_) {  // a long step finished since the last grid step: publish it now
                result_ready_ = false;
                // the executive's clock skips the wall time it computed: its step took no time for it (as
                // in the batch runner), so what it timed from the step (a burn's duration from its start,
                // which is when this command goes out) is flown in full
                lag_s_ += now.toSec() - (job_in_.t_s + lag_s_);
                lk.unlock();
                finish(now);
                return;
            }
        }
        if (!contact_.valid) return;  // no contact state yet
        // the contact state of the same instant comes from the same dynamics tick but on another connection:
        // when this process was not scheduled for a while, one topic's backlog may be delivered before the
        // other's (measured at 100x on the loaded 2-core machine: up to ~4 s of sim time). A late contact
        // state is used as it is (the touchdown counter carries a missed contact into contact_seen) and
        // counted; one older than odom_timeout_s as well, with a throttled warning.
        const double age = (now - contact_.value.header.stamp).toSec();
        if (age > 1e-6) diag_.inc("late_contact");
        if (!(std::fabs(age) <= odom_timeout_s_)) {
            diag_.inc("stale_contact");
            ROS_WARN_THROTTLE(10.0, "sequencer %s: contact state %.2f s older than the odometry at t=%.2f",
                              robot_.c_str(), age, now.toSec());
        }
        amigo_hopexec_input in;
        if (!to_input(odom_.value, now.toSec() - lag_s_, &in)) {
            diag_.inc("rejected_odom_nonfinite");
            return;
        }
        in.in_contact = contact_.value.in_contact ? 1 : 0;
        in.contact_seen = (contact_seen_ || contact_.value.in_contact) ? 1 : 0;
        in.propellant_kg = std::max(0.0, propellant0_kg_ - propellant_used_kg_);
        contact_seen_ = false;
        std::unique_lock<std::mutex> lk(mu_);
        job_in_ = in;
        job_ = true;
        busy_ = true;
        cv_.notify_all();
        if (cv_.wait_for(lk, std::chrono::duration<double>(step_wait_wall_s_), [this] { return !busy_; })) {
            result_ready_ = false;
            lk.unlock();
            finish(now);
            return;
        }
        lk.unlock();
        diag_.inc("long_steps");
        hold(now);
    }

    void worker() {
        std::unique_lock<std::mutex> lk(mu_);
        for (;;) {
            cv_.wait(lk, [this] { return job_ || quit_; });
            if (quit_) return;
            job_ = false;
            const amigo_hopexec_input in = job_in_;
            lk.unlock();
            amigo_hopexec_output out;
            const auto w0 = std::chrono::steady_clock::now();
            const amigo_status st = amigo_hopexec_step(hx_, &in, &out);
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
            lk.lock();
            job_out_ = out;
            job_st_ = st;
            step_wall_max_s_ = std::max(step_wall_max_s_, wall);
            busy_ = false;
            result_ready_ = true;
            cv_.notify_all();
        }
    }

    // re-send the last command at `now` (the executive is still computing)
    void hold(const ros::Time &now) {
        diag_.inc("held_steps");
        if (!have_cmd_) return;
        drive(last_out_, now, false);
    }

    // publish the finished step (worker idle: the executive may be read here)
    void finish(const ros::Time &now) {
        const amigo_status st = job_st_;
        const amigo_hopexec_output out = job_out_;
        const amigo_hopexec_input &in = job_in_;
        if (st < 0) {
            diag_.core_error("hopexec_step", st);
            faults_ |= amigo_msgs::RobotStatus::FAULT_BAD_INPUT;
            ROS_ERROR_THROTTLE(5.0, "sequencer %s: amigo_hopexec_step: %s", robot_.c_str(), amigo_status_str(st));
            have_cmd_ = false;
            return;  // publish nothing: the bridge's watchdog closes the valves, the controller's gate goes stale
        }
        ++n_steps_;
        amigo_hopexec_status_get(hx_, &status_);
        amigo_hopexec_stats_get(hx_, &stats_);
        if (in.propellant_kg < hp_.seq.propellant_reserve_kg) faults_ |= amigo_msgs::RobotStatus::FAULT_PROPELLANT_LOW;
        if (stats_.failed) faults_ |= amigo_msgs::RobotStatus::FAULT_PLAN_FAILED;
        drive(out, now, true);
        last_out_ = out;
        have_cmd_ = true;
        record_path(now, in.r_BO_A_m, in.q_AB);
        const bool transitioned = st == AMIGO_INFO_EVENT && out.event;
        publish_status(now, transitioned, transitioned ? out.seq_event.from : prev_mode_, transitioned);
    }

    // the command of a step; `fresh` = a new executive step (an ASMC restart counts once, not per hold)
    void drive(const amigo_hopexec_output &out, const ros::Time &now, bool fresh) {
        if (out.have_target) {
            geometry_msgs::QuaternionStamped t;
            t.header.stamp = now;
            t.header.frame_id = "asteroid_fixed";
            t.quaternion.x = out.q_AT[0]; t.quaternion.y = out.q_AT[1]; t.quaternion.z = out.q_AT[2]; t.quaternion.w = out.q_AT[3];
            pub_target_.publish(t);
        }
        if (fresh && out.asmc_reset) ++reset_count_;
        amigo_msgs::AttitudeGate g;
        g.header.stamp = now;
        g.header.frame_id = base_;
        g.active = out.attitude_active != 0 && out.have_target != 0;
        g.xy_quiet = out.xy_quiet != 0;
        g.reset_count = reset_count_;
        g.direct = out.torque_direct != 0;
        g.torque_B_nm.x = out.u_B_nm[0]; g.torque_B_nm.y = out.u_B_nm[1]; g.torque_B_nm.z = out.u_B_nm[2];
        pub_gate_.publish(g);
        std_msgs::UInt8 mode;
        mode.data = static_cast<uint8_t>(out.mode);
        pub_mode_.publish(mode);
    }

    void record_path(const ros::Time &now, const double r[3], const double q[4]) {
        if (!path_.poses.empty()) {
            const auto &p = path_.poses.back().pose.position;
            const double d = std::sqrt((p.x - r[0]) * (p.x - r[0]) + (p.y - r[1]) * (p.y - r[1]) + (p.z - r[2]) * (p.z - r[2]));
            if (d < 0.25) return;  // [m] path resolution (visualisation)
        }
        geometry_msgs::PoseStamped ps;
        ps.header.stamp = now;
        ps.header.frame_id = "asteroid_fixed";
        ps.pose.position.x = r[0]; ps.pose.position.y = r[1]; ps.pose.position.z = r[2];
        ps.pose.orientation.x = q[0]; ps.pose.orientation.y = q[1]; ps.pose.orientation.z = q[2]; ps.pose.orientation.w = q[3];
        if (path_.poses.size() >= 20000) path_.poses.erase(path_.poses.begin());
        path_.poses.push_back(ps);
        path_.header.stamp = now;
        if ((now - last_path_pub_).toSec() >= 5.0) {
            pub_path_.publish(path_);
            last_path_pub_ = now;
        }
    }

    void publish_status(const ros::Time &now, bool transitioned, amigo_seq_state_id before = AMIGO_SEQ_IDLE,
                        bool remember = false) {
        if (!transitioned && published_ && (now - last_status_).toSec() < 1.0) return;
        amigo_msgs::RobotStatus rs;
        rs.header.stamp = now;
        rs.header.frame_id = base_;
        rs.robot = robot_;
        const amigo_seq_state_id id = hx_ ? status_.state : AMIGO_SEQ_IDLE;
        rs.mode = static_cast<uint8_t>(id);  // sequencer.h ids = RobotStatus MODE_* (FAULT = MODE_SAFE)
        rs.mode_name = amigo_seq_state_name(id);
        rs.previous_mode = static_cast<uint8_t>(transitioned ? before : prev_mode_);
        rs.site_index = static_cast<uint32_t>(status_.site_index);
        rs.hops_done = static_cast<uint32_t>(stats_.hops);
        rs.propellant_kg = std::max(0.0, propellant0_kg_ - propellant_used_kg_);
        rs.faults = faults_;
        rs.uprighting_events = static_cast<uint32_t>(stats_.uprighting_events);
        rs.sites_planned = static_cast<uint32_t>(hx_ ? stats_.sites_planned : sites_.size());
        rs.sites_reached = static_cast<uint32_t>(stats_.sites_reached);
        rs.hops = static_cast<uint32_t>(stats_.hops);
        const size_t nl = std::min(stats_.n_landing, static_cast<size_t>(AMIGO_HOPEXEC_MAX_HOPS));
        rs.landing_errors_m.assign(stats_.landing_errors_m, stats_.landing_errors_m + nl);
        rs.bounces = static_cast<uint32_t>(stats_.bounces);
        rs.route_done = stats_.done != 0;
        rs.altitude_m = status_.altitude_m;
        rs.tilt_rad = status_.tilt_rad;
        pub_status_.publish(rs);
        if (remember) prev_mode_ = before;
        published_ = true;
        last_status_ = now;
    }

    struct Site {
        double r[3];
    };
    static_assert(sizeof(Site) == 3 * sizeof(double), "Site is a double[3] (amigo_hopexec_create's route)");

    std::string robot_, base_;
    amigo_hopexec_params hp_{};
    amigo_hopexec_world world_{};
    amigo_hopexec *hx_ = nullptr;
    amigo_polygrav *grav_ = nullptr;
    amigo_bvh *bvh_ = nullptr;
    amigo_hopexec_status status_{};
    amigo_hopexec_stats stats_{};
    std::vector<Site> sites_;
    double odom_timeout_s_ = 0, propellant0_kg_ = 0, propellant_used_kg_ = 0, thrust_n_ = 0;
    double startup_wall_s_ = 0, step_wall_max_s_ = 0, next_step_t_ = -1e300, step_wait_wall_s_ = 0;
    double lag_s_ = 0;  // [s] sim time the executive's clock is behind (sum of its long steps' hold times)
    // the worker thread of amigo_hopexec_step (step()): job in, result out, under mu_
    std::thread worker_;
    std::mutex mu_;
    std::condition_variable cv_;
    bool job_ = false, busy_ = false, quit_ = false, result_ready_ = false, have_cmd_ = false;
    amigo_hopexec_input job_in_{};
    amigo_hopexec_output job_out_{}, last_out_{};
    amigo_status job_st_ = AMIGO_OK;
    long n_steps_ = 0, n_odom_msgs_ = 0;
    double cb_wall_max_s_ = 0;
    bool contact_seen_ = false, published_ = false;
    uint32_t faults_ = 0, reset_count_ = 0;
    amigo_seq_state_id prev_mode_ = AMIGO_SEQ_IDLE;
    Latest<nav_msgs::Odometry> odom_;
    Latest<amigo_msgs::ContactState> contact_;
    nav_msgs::Path path_;
    ros::Time last_status_, last_path_pub_;
    Diagnostics diag_;
    ros::Publisher pub_status_, pub_path_, pub_target_, pub_mode_, pub_gate_, pub_events_;
    ros::Subscriber sub_odom_, sub_contact_, sub_nozzle_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::SequencerShim, "sequencer")
