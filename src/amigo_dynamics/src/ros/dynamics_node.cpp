// The dynamics (world simulator) node: N robots on one asteroid (issue 4 item 6).
//
// A shim (GUIDE.md 4): the physics is the amigo_dynamics core's; this file reads parameters, validates
// every input, steps the core on a wall timer (faster than real time by ~real_time_factor), and
// publishes /clock, per robot odom / wheel_state / nozzle_state / contact / joint_states, TF
// asteroid_inertial -> asteroid_fixed -> <robot>/base_link and /diagnostics. Topics: docs/ros_api.md.
//
// Core status: mass properties come from each robot's URDF (robot_description, prefixed) through
// amigo_urdf; attitude is the gyrostat of rigidbody.h integrated by integrator.h. The translational /
// contact model (robot.h, contact.h) is wired in as it lands; until then the CoM is held at its initial
// position in asteroid_fixed (diagnostics note "translation": "held").
#include <memory>
#include <string>
#include <vector>

#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/transform_broadcaster.h>

#include "dynamics_convert.h"
#include "shim_util.h"

extern "C" {
#include "amigo_dynamics/integrator.h"
#include "amigo_dynamics/rigidbody.h"
#include "amigo_dynamics/urdf_model.h"
}

namespace amigo_ros {

namespace {
constexpr size_t kNy = 9;  // q_NB(4), omega_BN_B(3), wheel speed, wheel angle

struct RhsCtx {
    const amigo_gyrostat_params *gp;
    double L_B_nm[3];
    double tau_motor_nm;
};

int gyro_rhs(double, const double *y, double *ydot, void *user) {
    const RhsCtx *c = static_cast<const RhsCtx *>(user);
    double dw = 0;
    if (amigo_gyrostat_deriv(c->gp, y, y + 4, y[7], c->tau_motor_nm, c->L_B_nm, ydot, ydot + 4, &dw) != AMIGO_OK)
        return -1;
    ydot[7] = dw;
    ydot[8] = y[7];  // wheel angle (for the wheel joint only)
    return 0;
}

void renormalise(double, double *y, void *) {
    const double n = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]);
    if (n > 0)
        for (int i = 0; i < 4; ++i) y[i] /= n;
}
}  // namespace

/** One simulated robot: model, core state, latest validated inputs, publishers. */
struct SimRobot {
    std::string name, base;  // "amigo_1", "amigo_1/base_link"
    amigo_urdf_model model{};
    amigo_gyrostat_params gp{};
    RhsCtx ctx{};
    std::unique_ptr<amigo_ode, void (*)(amigo_ode *)> ode{nullptr, amigo_ode_destroy};
    double y[kNy] = {0};
    double r_BA_A_m[3] = {0}, v_BA_A_mps[3] = {0};
    // inputs (validated) with their sim receive time
    Latest<geometry_msgs::WrenchStamped> wrench;
    Latest<amigo_msgs::WheelState> wheel_cmd;
    Latest<amigo_msgs::NozzleState> nozzle_cmd;
    bool inputs_stale = true;
    ros::Subscriber sub_wrench, sub_wheel, sub_nozzle;
    ros::Publisher pub_odom, pub_wheel, pub_nozzle, pub_contact, pub_joint;
};

class DynamicsShim {
public:
    DynamicsShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) : nh_(nh) {
        // ---- parameters (all before anything is advertised) ----
        const int n = param_int(pnh, "n_robots", 1, 64);
        std::string prefix = "amigo_";
        pnh.getParam("robot_name_prefix", prefix);  // a naming convention, not a physical parameter
        dt_s_ = param_positive(pnh, "dt_s");
        rtf_ = param_positive(pnh, "real_time_factor");
        publish_period_s_ = param_positive(pnh, "publish_period_s");
        cmd_timeout_s_ = param_positive(pnh, "cmd_timeout_s");
        spin_period_s_ = param_positive(pnh, "spin_period_s");
        body_ = param_string(pnh, "body");
        max_force_n_ = param_positive(pnh, "limits/max_force_n");
        max_torque_nm_ = param_positive(pnh, "limits/max_torque_nm");
        max_wheel_torque_nm_ = param_positive(pnh, "limits/max_wheel_torque_nm");
        omega_AN_z_ = 2.0 * M_PI / spin_period_s_;
        for (int i = 0; i < n; ++i) robots_.emplace_back(make_robot(nh, pnh, prefix + std::to_string(i + 1)));

        // ---- advertise, subscribe, start ----
        diag_.init(nh, "amigo_dynamics", "world");
        diag_.note("translation", "held at the initial position (robot.h not wired yet)");
        diag_.note("body", body_);
        clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
        tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
        for (auto &r : robots_) connect(nh, *r);
        timer_ = nh.createWallTimer(ros::WallDuration(dt_s_ / rtf_), &DynamicsShim::step, this);
        ROS_INFO("dynamics: %zu robot(s) on %s, dt %.4g s, %.4g x real time", robots_.size(), body_.c_str(), dt_s_,
                 rtf_);
    }

private:
    std::unique_ptr<SimRobot> make_robot(ros::NodeHandle &nh, ros::NodeHandle &pnh, const std::string &name) {
        auto r = std::make_unique<SimRobot>();
        r->name = name;
        r->base = name + "/base_link";
        // mass properties: the robot's own (prefixed) URDF, loaded by launch/robot.launch
        std::string xml;
        const std::string key = "/" + name + "/robot_description";
        if (!nh.getParam(key, xml)) fatal(pnh, "required parameter '" + key + "' (the robot's URDF) is missing");
        amigo_errbuf eb{};
        const amigo_status s = amigo_urdf_model_load_string(xml.c_str(), (name + "/").c_str(), &r->model, &eb);
        if (s != AMIGO_OK) fatal(pnh, key + ": " + amigo_status_str(s) + ": " + eb.msg);
        r->gp = amigo_gyrostat_params_default();
        for (int i = 0; i < 9; ++i) r->gp.J_B_kgm2[i] = r->model.J_C_B_kgm2[i];
        r->gp.J_wheel_kgm2 = r->model.J_wheel_kgm2;
        for (int i = 0; i < 3; ++i) r->gp.wheel_axis_B[i] = r->model.wheel_axis_B[i];
        require_ok(pnh, amigo_gyrostat_params_validate(&r->gp), "amigo_gyrostat_params_validate (" + name + ")");
        // initial state (physical: required)
        const std::string ini = "initial/" + name + "/";
        double q_AB[4], w_BA_B[3];
        param_vec(pnh, ini + "position_m", 3, r->r_BA_A_m);
        param_vec(pnh, ini + "velocity_mps", 3, r->v_BA_A_mps);
        param_vec(pnh, ini + "q_AB", 4, q_AB);
        param_vec(pnh, ini + "omega_BA_B_radps", 3, w_BA_B);
        const double wheel = param_double(pnh, ini + "wheel_speed_radps");
        const double qn = std::sqrt(q_AB[0] * q_AB[0] + q_AB[1] * q_AB[1] + q_AB[2] * q_AB[2] + q_AB[3] * q_AB[3]);
        if (!(qn > 0.5 && qn < 2.0)) fatal(pnh, ini + "q_AB is not a unit quaternion");
        // at t = 0, asteroid_inertial and asteroid_fixed coincide: q_NB = q_AB, omega_BN = omega_BA + omega_AN
        for (int i = 0; i < 4; ++i) r->y[i] = q_AB[i] / qn;
        double wAN_B[3];
        const double wAN_A[3] = {0, 0, omega_AN_z_};
        q_rotate_inv(r->y, wAN_A, wAN_B);
        for (int i = 0; i < 3; ++i) r->y[4 + i] = w_BA_B[i] + wAN_B[i];
        r->y[7] = wheel;
        r->y[8] = 0;
        // integrator: fixed-step RK4 at the node step (the paper's method)
        amigo_ode_params op = amigo_ode_params_default();
        op.method = AMIGO_ODE_RK4;
        op.n = kNy;
        op.h_s = dt_s_;
        require_ok(pnh, amigo_ode_params_validate(&op), "amigo_ode_params_validate");
        r->ctx.gp = &r->gp;
        amigo_ode *o = nullptr;
        require_ok(pnh, amigo_ode_create(&op, gyro_rhs, nullptr, renormalise, &r->ctx, &o), "amigo_ode_create");
        r->ode.reset(o);
        require_ok(pnh, amigo_ode_reset(o, 0.0, r->y), "amigo_ode_reset");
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
        r.sub_wrench = nh.subscribe<geometry_msgs::WrenchStamped>(
            ns + "wrench_cmd", 10, [this, rp](const geometry_msgs::WrenchStamped::ConstPtr &m) { on_wrench(*rp, *m); });
        r.sub_wheel = nh.subscribe<amigo_msgs::WheelState>(
            ns + "wheel_cmd", 10, [this, rp](const amigo_msgs::WheelState::ConstPtr &m) { on_wheel(*rp, *m); });
        r.sub_nozzle = nh.subscribe<amigo_msgs::NozzleState>(
            ns + "nozzle_cmd", 10, [this, rp](const amigo_msgs::NozzleState::ConstPtr &m) { on_nozzle(*rp, *m); });
    }

    // ---- input validation: rejected inputs are counted and never integrated ----
    void reject(const SimRobot &r, const std::string &what) {
        diag_.inc("rejected_" + r.name + "_" + what);
        ROS_WARN_THROTTLE(5.0, "dynamics: %s: rejected %s", r.name.c_str(), what.c_str());
    }
    void on_wrench(SimRobot &r, const geometry_msgs::WrenchStamped &m) {
        double F[3], T[3];
        if (!from_wrench(m, F, T)) return reject(r, "wrench_cmd_nonfinite");
        if (!m.header.frame_id.empty() && m.header.frame_id != r.base) return reject(r, "wrench_cmd_frame");
        if (std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) > max_force_n_) return reject(r, "wrench_cmd_force_range");
        if (std::sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]) > max_torque_nm_) return reject(r, "wrench_cmd_torque_range");
        r.wrench.set(m, ros::Time(t_s_));
    }
    void on_wheel(SimRobot &r, const amigo_msgs::WheelState &m) {
        if (!std::isfinite(m.torque_nm) || !std::isfinite(m.speed_cmd_radps)) return reject(r, "wheel_cmd_nonfinite");
        if (std::fabs(m.torque_nm) > max_wheel_torque_nm_) return reject(r, "wheel_cmd_torque_range");
        r.wheel_cmd.set(m, ros::Time(t_s_));
    }
    void on_nozzle(SimRobot &r, const amigo_msgs::NozzleState &m) {
        if (!std::isfinite(m.valve_period_s) || !(m.valve_period_s > 0)) return reject(r, "nozzle_cmd_period");
        for (size_t i = 0; i < 8; ++i) {
            if (!std::isfinite(m.on_time_s[i]) || !std::isfinite(m.thrust_n[i])) return reject(r, "nozzle_cmd_nonfinite");
            if (m.on_time_s[i] < 0 || m.on_time_s[i] > m.valve_period_s * (1 + 1e-9) || m.thrust_n[i] < 0)
                return reject(r, "nozzle_cmd_range");
        }
        r.nozzle_cmd.set(m, ros::Time(t_s_));
    }

    // ---- the step ----
    void step(const ros::WallTimerEvent &) {
        const double t_next = t_s_ + dt_s_;
        const ros::Time now(t_s_);
        for (auto &rp : robots_) {
            SimRobot &r = *rp;
            // stale commands -> safe input (thrusters off, wheel torque 0), as the actuator watchdog does
            const bool stale_w = !r.wrench.fresh(now, cmd_timeout_s_), stale_m = !r.wheel_cmd.fresh(now, cmd_timeout_s_);
            for (int i = 0; i < 3; ++i) r.ctx.L_B_nm[i] = 0;
            r.ctx.tau_motor_nm = 0;
            if (!stale_w) {
                const auto &t = r.wrench.value.wrench.torque;
                r.ctx.L_B_nm[0] = t.x; r.ctx.L_B_nm[1] = t.y; r.ctx.L_B_nm[2] = t.z;
            }
            if (!stale_m) r.ctx.tau_motor_nm = r.wheel_cmd.value.torque_nm;
            const bool stale = stale_w && stale_m;
            if (stale && !r.inputs_stale) diag_.inc("stale_" + r.name);
            r.inputs_stale = stale;
            double t_reached = 0, y[kNy];
            const amigo_status s = amigo_ode_advance(r.ode.get(), t_next, &t_reached, y, nullptr);
            if (s < 0) {
                diag_.core_error("ode_advance " + r.name, s);
                ROS_ERROR_THROTTLE(5.0, "dynamics: %s: integrator: %s (%s)", r.name.c_str(), amigo_status_str(s),
                                   amigo_ode_last_error(r.ode.get()));
                continue;  // publish nothing for this robot
            }
            std::copy(y, y + kNy, r.y);
        }
        t_s_ = t_next;
        ++n_steps_;
        rosgraph_msgs::Clock c;
        c.clock = ros::Time(t_s_);
        clock_pub_.publish(c);
        if (t_s_ + 1e-9 >= next_publish_s_) {
            next_publish_s_ += publish_period_s_;
            publish();
        }
        if (t_s_ + 1e-9 >= next_diag_s_) {
            next_diag_s_ += 1.0;
            diag_.set("steps", n_steps_);
            diag_.publish(ros::Time(t_s_));
        }
    }

    void publish() {
        const ros::Time stamp(t_s_);
        std::vector<geometry_msgs::TransformStamped> tfs;
        // asteroid_inertial -> asteroid_fixed: spin about +z through the CoM
        double q_NA[4];
        q_about_z(omega_AN_z_ * t_s_, q_NA);
        const double zero[3] = {0, 0, 0};
        tfs.push_back(to_transform(zero, q_NA, stamp, "asteroid_inertial", "asteroid_fixed"));
        const double q_AN[4] = {-q_NA[0], -q_NA[1], -q_NA[2], q_NA[3]};
        const double wAN_A[3] = {0, 0, omega_AN_z_};
        for (auto &rp : robots_) {
            SimRobot &r = *rp;
            RobotKinematics k;
            std::copy(r.r_BA_A_m, r.r_BA_A_m + 3, k.r_BA_A_m);
            std::copy(r.v_BA_A_mps, r.v_BA_A_mps + 3, k.v_BA_A_mps);
            q_mul(q_AN, r.y, k.q_AB);
            double wAN_B[3];
            q_rotate_inv(k.q_AB, wAN_A, wAN_B);
            for (int i = 0; i < 3; ++i) k.omega_BA_B_radps[i] = r.y[4 + i] - wAN_B[i];
            r.pub_odom.publish(to_odometry(k, stamp, "asteroid_fixed", r.base));
            tfs.push_back(to_transform(k.r_BA_A_m, k.q_AB, stamp, "asteroid_fixed", r.base));
            const double tau_m = r.ctx.tau_motor_nm;
            const double h = r.gp.J_wheel_kgm2 * (r.y[6] + r.y[7]);  // about +z (wheel axis)
            r.pub_wheel.publish(to_wheel_state(r.y[7], r.wheel_cmd.valid ? r.wheel_cmd.value.speed_cmd_radps : 0.0,
                                               tau_m, h, false, stamp, r.base));
            r.pub_joint.publish(to_wheel_joint(r.name + "/wheel_joint", r.y[8], r.y[7], stamp));
            amigo_msgs::NozzleState ns;
            if (r.nozzle_cmd.fresh(stamp, cmd_timeout_s_)) ns = r.nozzle_cmd.value;  // what is applied
            ns.header.stamp = stamp;
            ns.header.frame_id = r.base;
            r.pub_nozzle.publish(ns);
            amigo_msgs::ContactState cs;  // contact model not wired yet: resting, no contact forces
            cs.header.stamp = stamp;
            cs.header.frame_id = "asteroid_fixed";
            r.pub_contact.publish(cs);
        }
        tf_->sendTransform(tfs);
    }

    ros::NodeHandle nh_;
    double dt_s_, rtf_, publish_period_s_, cmd_timeout_s_, spin_period_s_, omega_AN_z_;
    double max_force_n_, max_torque_nm_, max_wheel_torque_nm_;
    std::string body_;
    std::vector<std::unique_ptr<SimRobot>> robots_;
    Diagnostics diag_;
    ros::Publisher clock_pub_;
    std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;  // created after the parameters are valid
    ros::WallTimer timer_;
    double t_s_ = 0, next_publish_s_ = 0, next_diag_s_ = 0;
    long n_steps_ = 0;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::DynamicsShim, "dynamics")
