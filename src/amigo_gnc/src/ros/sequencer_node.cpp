// Hop sequencer node (issue 6 item 4, issue 7): drives one robot through its route with the amigo_gnc
// sequencer core (sequencer.h: idle -> plan -> orient -> burn -> coast -> touchdown/bounces -> settle ->
// upright -> science -> next site). Shim (GUIDE.md 4): callbacks store the latest odom, contact and
// nozzle state; a ros::Timer at step_period_s (sim time) builds the core's input (attitude error, tilt
// and launch attitude through the core's helpers, the surface normal and site frames through bvh.h /
// surface.h), runs amigo_seq_step and drives the other nodes:
//   - PLAN entry: the plan_hop service (hop_planner) from the current position to the next site;
//   - target_attitude: the launch attitude (body +z along the first leg's burn direction) in ORIENT and
//     BURN, the landing site's surface frame in COAST / TOUCHDOWN, the local surface frame in UPRIGHT;
//   - actuator_mode (std_msgs/UInt8, amigo_actuators_mode) to the actuator bridge every step: OFF,
//     ATTITUDE (ASMC torque), HOP_BURN (all nozzles: the launch burn for the planned duration, and the
//     core's lift-off burns), and hop_burn_cmd (std_msgs/Bool) alongside;
//   - robot_status (latched): every transition, otherwise 1 Hz; flown_path (nav_msgs/Path) for rviz.
// Without a route (~route/sites_m absent or empty) the node only reports IDLE and commands nothing, so
// the other nodes can be driven directly (tests). Topics and parameters: docs/ros_api.md.
#include <amigo_msgs/PlanHop.h>
#include <amigo_msgs/RobotStatus.h>
#include <amigo_msgs/ContactState.h>
#include <amigo_msgs/NozzleState.h>
#include <geometry_msgs/QuaternionStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <std_msgs/Bool.h>
#include <std_msgs/UInt8.h>

#include <vector>

#include "shim_util.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/shape.h"
#include "amigo_dynamics/surface.h"
#include "amigo_gnc/actuators.h"
#include "amigo_gnc/sequencer.h"
}

namespace amigo_ros {

class SequencerShim {
public:
    SequencerShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        base_ = robot_.empty() ? "base_link" : robot_ + "/base_link";
        // the state machine's thresholds and timers (config/sequencer.yaml): every field required
        const ros::NodeHandle sq(pnh, "sequencer");
        p_ = amigo_seq_params_default();
        p_.plan_timeout_s = param_positive(sq, "plan_timeout_s");
        p_.orient_tol_rad = param_positive(sq, "orient_tol_rad");
        p_.orient_rate_tol_radps = param_positive(sq, "orient_rate_tol_radps");
        p_.orient_hold_s = param_double(sq, "orient_hold_s");
        p_.orient_timeout_s = param_positive(sq, "orient_timeout_s");
        p_.burn_timeout_s = param_positive(sq, "burn_timeout_s");
        p_.coast_timeout_s = param_positive(sq, "coast_timeout_s");
        p_.rest_speed_mps = param_positive(sq, "rest_speed_mps");
        p_.rest_rate_radps = param_positive(sq, "rest_rate_radps");
        p_.settle_hold_s = param_double(sq, "settle_hold_s");
        p_.tilt_max_rad = param_positive(sq, "tilt_max_rad");
        p_.tilt_ok_rad = param_positive(sq, "tilt_ok_rad");
        p_.upright_timeout_s = param_positive(sq, "upright_timeout_s");
        p_.upright_max_attempts = param_int(sq, "upright_max_attempts", 1, 1000);
        p_.science_dwell_s = param_double(sq, "science_dwell_s");
        p_.propellant_reserve_kg = param_double(sq, "propellant_reserve_kg");
        p_.liftoff_burn_s = param_double(sq, "liftoff_burn_s");
        p_.quiet_after_touchdown = param_int(sq, "quiet_after_touchdown", 0, 1);
        p_.coast_hold_launch = param_int(sq, "coast_hold_launch", 0, 1);
        require_ok(pnh, amigo_seq_init(&p_, &s_), "amigo_seq_init");
        step_period_s_ = param_positive(pnh, "step_period_s");
        odom_timeout_s_ = param_positive(pnh, "odom_timeout_s");
        plan_tof_s_ = param_double(pnh, "plan_tof_s");
        if (plan_tof_s_ < 0) fatal(pnh, "plan_tof_s must be >= 0 (0 = least propellant)");
        propellant0_kg_ = param_positive(ros::NodeHandle(pnh, "actuators"), "propellant_kg");
        load_route(pnh);
        load_world(pnh);

        diag_.init(nh, "amigo_sequencer " + robot_, robot_);
        pub_status_ = nh.advertise<amigo_msgs::RobotStatus>("robot_status", 20, true);
        pub_path_ = nh.advertise<nav_msgs::Path>("flown_path", 1, true);
        if (!sites_.empty()) {
            pub_target_ = nh.advertise<geometry_msgs::QuaternionStamped>("target_attitude", 10);
            pub_burn_ = nh.advertise<std_msgs::Bool>("hop_burn_cmd", 10);
            pub_mode_ = nh.advertise<std_msgs::UInt8>("actuator_mode", 10);
            plan_ = nh.serviceClient<amigo_msgs::PlanHop>("plan_hop");
        }
        sub_odom_ = nh.subscribe("odom", 10, &SequencerShim::on_odom, this);
        sub_contact_ = nh.subscribe("contact", 10, &SequencerShim::on_contact, this);
        sub_nozzle_ = nh.subscribe("nozzle_state", 10, &SequencerShim::on_nozzle, this);
        path_.header.frame_id = "asteroid_fixed";
        timer_ = nh.createTimer(ros::Duration(step_period_s_), &SequencerShim::step, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) {
            diag_.set("transitions", s_.n_transitions);
            diag_.set("hops_done", s_.hops_done);
            diag_.set("site_index", static_cast<long>(site_idx_));
            diag_.set("liftoffs", s_.liftoffs);
            diag_.note("state", amigo_seq_state_name(s_.id));
            diag_.publish(ros::Time::now());
        });
        ROS_INFO("sequencer %s: %zu site(s)", robot_.c_str(), sites_.size());
    }

    ~SequencerShim() {
        amigo_bvh_destroy(bvh_);
        if (shape_loaded_) amigo_shape_free(&shape_);
    }

private:
    struct Site {
        double r_A_m[3];
    };

    void load_route(const ros::NodeHandle &pnh) {
        XmlRpc::XmlRpcValue v;
        if (!pnh.getParam("route/sites_m", v)) return;  // no route: passive (IDLE, commands nothing)
        if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) fatal(pnh, "route/sites_m must be a list of [x, y, z]");
        for (int i = 0; i < v.size(); ++i) {
            const std::string key = "route/sites_m/" + std::to_string(i);
            if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() != 3)
                fatal(pnh, "route/sites_m[" + std::to_string(i) + "] must be [x, y, z]");
            Site s;
            for (int k = 0; k < 3; ++k) {
                XmlRpc::XmlRpcValue &e = v[i][k];
                if (e.getType() == XmlRpc::XmlRpcValue::TypeDouble) s.r_A_m[k] = static_cast<double>(e);
                else if (e.getType() == XmlRpc::XmlRpcValue::TypeInt) s.r_A_m[k] = static_cast<int>(e);
                else fatal(pnh, "route/sites_m[" + std::to_string(i) + "] must contain numbers");
                if (!std::isfinite(s.r_A_m[k])) fatal(pnh, "route/sites_m[" + std::to_string(i) + "] is not finite");
            }
            sites_.push_back(s);
        }
    }

    void load_world(const ros::NodeHandle &pnh) {
        const std::string body = param_string(pnh, "body");
        const amigo_body_info *b = amigo_body_find(body.c_str());
        if (!b) fatal(pnh, "unknown body '" + body + "' (bodies.h)");
        amigo_errbuf eb{};
        require_ok(pnh, amigo_body_load_shape(b, nullptr, &shape_, &eb), std::string("amigo_body_load_shape: ") + eb.msg);
        shape_loaded_ = true;
        require_ok(pnh, amigo_bvh_create(&shape_, &bvh_), "amigo_bvh_create");
    }

    void on_odom(const nav_msgs::Odometry::ConstPtr &m) { odom_.set(*m, ros::Time::now()); }
    void on_contact(const amigo_msgs::ContactState::ConstPtr &m) { contact_.set(*m, ros::Time::now()); }
    void on_nozzle(const amigo_msgs::NozzleState::ConstPtr &m) {
        if (!std::isfinite(m->propellant_used_kg) || m->propellant_used_kg < 0) {
            diag_.inc("rejected_nozzle_state");
            return;
        }
        propellant_used_kg_ = m->propellant_used_kg;
    }

    // v_A = R(q_AB) v_B
    static void rotate(const double q[4], const double vb[3], double va[3]) {
        const double x = q[0], y = q[1], z = q[2], w = q[3];
        va[0] = (1 - 2 * (y * y + z * z)) * vb[0] + 2 * (x * y - z * w) * vb[1] + 2 * (x * z + y * w) * vb[2];
        va[1] = 2 * (x * y + z * w) * vb[0] + (1 - 2 * (x * x + z * z)) * vb[1] + 2 * (y * z - x * w) * vb[2];
        va[2] = 2 * (x * z - y * w) * vb[0] + 2 * (y * z + x * w) * vb[1] + (1 - 2 * (x * x + y * y)) * vb[2];
    }

    static bool finite_all(const double *a, int n) {
        for (int i = 0; i < n; ++i)
            if (!std::isfinite(a[i])) return false;
        return true;
    }

    // PLAN entry: plan the next site from the current position (the planner projects both to the surface)
    void plan(const double r_A[3], const double q_AB[4]) {
        amigo_msgs::PlanHop srv;
        srv.request.robot = robot_;
        srv.request.from_m.x = r_A[0]; srv.request.from_m.y = r_A[1]; srv.request.from_m.z = r_A[2];
        const Site &s = sites_[site_idx_];
        srv.request.to_m.x = s.r_A_m[0]; srv.request.to_m.y = s.r_A_m[1]; srv.request.to_m.z = s.r_A_m[2];
        srv.request.tof_s = plan_tof_s_;
        diag_.inc("plan_requests");
        if (!plan_.call(srv) || !srv.response.ok || srv.response.plan.legs.empty()) {
            ROS_WARN("sequencer %s: plan to site %zu failed: %s", robot_.c_str(), site_idx_,
                     srv.response.error.empty() ? "service unavailable" : srv.response.error.c_str());
            diag_.inc("plan_failures");
            faults_ |= amigo_msgs::RobotStatus::FAULT_PLAN_FAILED;
            plan_failed_ = true;
            return;
        }
        const amigo_msgs::HopLeg &l = srv.response.plan.legs[0];
        const double dir[3] = {l.burn_dir.x, l.burn_dir.y, l.burn_dir.z};
        const double land[3] = {l.landing_m.x, l.landing_m.y, l.landing_m.z};
        amigo_surface_point sp;
        const amigo_status a = amigo_seq_launch_attitude(q_AB, dir, q_launch_);
        const amigo_status b = amigo_surface_frame(bvh_, land, q_site_, &sp);
        if (a < 0 || b < 0 || !(l.burn_s > 0) || !std::isfinite(l.burn_s)) {
            diag_.core_error("plan_attitudes", a < 0 ? a : b < 0 ? b : AMIGO_ERR_RANGE);
            faults_ |= amigo_msgs::RobotStatus::FAULT_PLAN_FAILED;
            plan_failed_ = true;
            return;
        }
        burn_s_ = l.burn_s;
        const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        for (int k = 0; k < 3; ++k) burn_dir_[k] = dir[k] / n;
        v_end_along_ = (l.burn_end_velocity_mps.x * burn_dir_[0] + l.burn_end_velocity_mps.y * burn_dir_[1] +
                        l.burn_end_velocity_mps.z * burn_dir_[2]);
        intermediate_ = srv.response.plan.legs.size() > 1;  // only the first leg is flown; re-plan after it
        for (int k = 0; k < 3; ++k) aim_A_m_[k] = land[k];
        plan_ready_ = true;
        ROS_INFO("sequencer %s: site %zu planned: burn %.1f s, tof %.0f s, %zu leg(s)", robot_.c_str(), site_idx_,
                 l.burn_s, l.tof_s, srv.response.plan.legs.size());
    }

    void step(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
        if (!odom_.fresh(now, odom_timeout_s_) || !contact_.fresh(now, odom_timeout_s_)) {
            if (odom_.valid) diag_.inc("stale_inputs");
            publish_status(now, false);
            return;  // no step on stale inputs; the bridge's watchdog stops the actuators
        }
        const nav_msgs::Odometry &o = odom_.value;
        const double r[3] = {o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z};
        const double q[4] = {o.pose.pose.orientation.x, o.pose.pose.orientation.y, o.pose.pose.orientation.z,
                             o.pose.pose.orientation.w};
        const double v[3] = {o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z};
        const double w[3] = {o.twist.twist.angular.x, o.twist.twist.angular.y, o.twist.twist.angular.z};
        if (!finite_all(r, 3) || !finite_all(q, 4) || !finite_all(v, 3) || !finite_all(w, 3)) {
            diag_.inc("rejected_odom_nonfinite");
            return;
        }
        amigo_surface_point here;
        double q_AS_here[4];
        const amigo_status sf = amigo_surface_frame(bvh_, r, q_AS_here, &here);
        if (sf < 0) {
            diag_.core_error("surface_frame", sf);
            return;
        }
        amigo_seq_input in{};
        in.t_s = now.toSec();
        in.have_target = site_idx_ < sites_.size();
        in.plan_ready = plan_ready_;
        in.plan_failed = plan_failed_;
        in.rate_radps = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        in.speed_mps = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        // a contact shorter than the step (an impact at a few cm/s lasts ~0.1 s) still counts: the dynamics
        // node's touchdown counter moved since the last step
        in.in_contact = contact_.value.in_contact || contact_.value.touchdowns != touchdowns_seen_;
        touchdowns_seen_ = contact_.value.touchdowns;
        in.propellant_kg = std::max(0.0, propellant0_kg_ - propellant_used_kg_);
        // burn end: the velocity along the burn direction reaches the plan's burn-end value (the burn starts
        // from the moving state after the lift-off, not from rest as planned), at the latest after 2x burn_s
        double v_A[3];
        rotate(q, v, v_A);
        const double v_along = v_A[0] * burn_dir_[0] + v_A[1] * burn_dir_[1] + v_A[2] * burn_dir_[2];
        in.burn_done = s_.id == AMIGO_SEQ_BURN &&
                       (v_along >= v_end_along_ || in.t_s - t_burn_start_s_ >= 2.0 * burn_s_);
        amigo_status st = amigo_seq_tilt(q, here.n_A, &in.tilt_rad);
        const double *q_T = target_for(target_, q_AS_here);
        if (st >= 0 && q_T) st = amigo_seq_attitude_error(q, q_T, &in.att_error_rad);
        if (st < 0) {
            diag_.core_error("attitude_inputs", st);
            return;
        }
        amigo_seq_output out;
        const amigo_seq_state_id before = s_.id;
        st = amigo_seq_step(&p_, &s_, &in, &out);
        if (st < 0) {
            diag_.core_error("seq_step", st);
            ROS_ERROR_THROTTLE(5.0, "sequencer %s: amigo_seq_step: %s", robot_.c_str(), amigo_status_str(st));
            return;
        }
        plan_ready_ = plan_failed_ = false;
        target_ = out.target;
        if (out.transitioned) on_transition(out.event, r, q, here);
        if (in.propellant_kg < p_.propellant_reserve_kg) faults_ |= amigo_msgs::RobotStatus::FAULT_PROPELLANT_LOW;
        drive(out, now, q_AS_here);
        record_path(now, r, q);
        publish_status(now, out.transitioned, before);
    }

    // the core's attitude target (nullptr: none): the launch attitude, or the landing-site frame (the
    // local surface frame in UPRIGHT: the robot uprights where it lies)
    const double *target_for(amigo_seq_target t, const double *q_AS_here) const {
        switch (t) {
        case AMIGO_SEQ_TGT_LAUNCH: return q_launch_;
        case AMIGO_SEQ_TGT_SITE: return s_.id == AMIGO_SEQ_UPRIGHT ? q_AS_here : q_site_;
        default: return nullptr;
        }
    }

    void on_transition(const amigo_seq_event &e, const double r[3], const double q[4], const amigo_surface_point &here) {
        ROS_INFO("sequencer %s: t=%.1f %s -> %s (%s)", robot_.c_str(), e.t_s, amigo_seq_state_name(e.from),
                 amigo_seq_state_name(e.to), amigo_seq_reason_name(e.reason));
        if (e.to == AMIGO_SEQ_PLAN) plan(here.p_PO_A_m, q);
        if (e.to == AMIGO_SEQ_BURN) t_burn_start_s_ = e.t_s;
        if (e.to == AMIGO_SEQ_UPRIGHT && e.from == AMIGO_SEQ_SETTLE) ++uprighting_events_;
        if (e.to == AMIGO_SEQ_SCIENCE) {
            const Site &s = sites_[site_idx_];
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += (r[k] - s.r_A_m[k]) * (r[k] - s.r_A_m[k]);
            ROS_INFO("sequencer %s: at rest %.2f m from site %zu%s", robot_.c_str(), std::sqrt(d2), site_idx_,
                     intermediate_ ? " (intermediate hop)" : "");
        }
        // a finished hop moves on to the next site unless it was the first leg of a longer route; a plan
        // or orient failure drops the target (sequencer.h)
        if (e.to == AMIGO_SEQ_IDLE && e.reason == AMIGO_SEQ_R_DWELL_DONE && !intermediate_) ++site_idx_;
        if (e.to == AMIGO_SEQ_IDLE && (e.reason == AMIGO_SEQ_R_PLAN_FAILED || e.reason == AMIGO_SEQ_R_PLAN_TIMEOUT ||
                                       e.reason == AMIGO_SEQ_R_ORIENT_TIMEOUT))
            ++site_idx_;
        if (e.to == AMIGO_SEQ_IDLE) intermediate_ = false;
    }

    void drive(const amigo_seq_output &out, const ros::Time &now, const double *q_AS_here) {
        if (sites_.empty()) return;  // passive
        std_msgs::UInt8 mode;
        std_msgs::Bool burn;
        switch (out.actuation) {
        case AMIGO_SEQ_ACT_HOP_BURN: mode.data = AMIGO_ACTUATORS_MODE_HOP_BURN; burn.data = true; break;
        case AMIGO_SEQ_ACT_ATTITUDE:
        case AMIGO_SEQ_ACT_UPRIGHT:  // up-righting after the core's lift-off: the ASMC to the local surface frame
            mode.data = AMIGO_ACTUATORS_MODE_ATTITUDE; burn.data = false; break;
        default: mode.data = AMIGO_ACTUATORS_MODE_OFF; burn.data = false; break;
        }
        const double *q_T = target_for(out.target, q_AS_here);
        if (q_T) {
            geometry_msgs::QuaternionStamped t;
            t.header.stamp = now;
            t.header.frame_id = "asteroid_fixed";
            t.quaternion.x = q_T[0]; t.quaternion.y = q_T[1]; t.quaternion.z = q_T[2]; t.quaternion.w = q_T[3];
            pub_target_.publish(t);
        }
        pub_mode_.publish(mode);
        pub_burn_.publish(burn);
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

    void publish_status(const ros::Time &now, bool transitioned, amigo_seq_state_id before = AMIGO_SEQ_IDLE) {
        if (!transitioned && published_ && (now - last_status_).toSec() < 1.0) return;
        amigo_msgs::RobotStatus rs;
        rs.header.stamp = now;
        rs.header.frame_id = base_;
        rs.robot = robot_;
        rs.mode = static_cast<uint8_t>(s_.id);  // sequencer.h ids = RobotStatus MODE_* (FAULT = MODE_SAFE)
        rs.mode_name = amigo_seq_state_name(s_.id);
        rs.previous_mode = static_cast<uint8_t>(transitioned ? before : prev_mode_);
        rs.site_index = static_cast<uint32_t>(site_idx_);
        rs.hops_done = static_cast<uint32_t>(s_.hops_done);
        rs.propellant_kg = std::max(0.0, propellant0_kg_ - propellant_used_kg_);
        rs.faults = faults_;
        rs.uprighting_events = uprighting_events_;
        pub_status_.publish(rs);
        if (transitioned) prev_mode_ = before;
        published_ = true;
        last_status_ = now;
    }

    std::string robot_, base_;
    amigo_seq_params p_{};
    amigo_seq_state s_{};
    double step_period_s_ = 0, odom_timeout_s_ = 0, plan_tof_s_ = 0, propellant0_kg_ = 0, propellant_used_kg_ = 0;
    std::vector<Site> sites_;
    size_t site_idx_ = 0;
    bool plan_ready_ = false, plan_failed_ = false, intermediate_ = false, published_ = false;
    double q_launch_[4] = {0, 0, 0, 1}, q_site_[4] = {0, 0, 0, 1}, aim_A_m_[3] = {0, 0, 0};
    double burn_s_ = 0, t_burn_start_s_ = 0, burn_dir_[3] = {0, 0, 1}, v_end_along_ = 0;
    uint32_t faults_ = 0, uprighting_events_ = 0, touchdowns_seen_ = 0;
    amigo_seq_state_id prev_mode_ = AMIGO_SEQ_IDLE;
    amigo_seq_target target_ = AMIGO_SEQ_TGT_NONE;  // the core's target of the last step (the current state)
    amigo_shape shape_{};
    bool shape_loaded_ = false;
    amigo_bvh *bvh_ = nullptr;
    Latest<nav_msgs::Odometry> odom_;
    Latest<amigo_msgs::ContactState> contact_;
    nav_msgs::Path path_;
    ros::Time last_status_, last_path_pub_;
    Diagnostics diag_;
    ros::Publisher pub_status_, pub_path_, pub_target_, pub_burn_, pub_mode_;
    ros::Subscriber sub_odom_, sub_contact_, sub_nozzle_;
    ros::ServiceClient plan_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::SequencerShim, "sequencer")
