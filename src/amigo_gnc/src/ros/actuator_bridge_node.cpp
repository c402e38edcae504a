// Actuator bridge node: torque commands -> the 8 valves and the wheel (amigo_gnc actuators.h).
// Shim (GUIDE.md 4): callbacks store the latest torque command and wheel state with their stamps; a
// ros::Timer at the valve period (sim time) hands the command to amigo_actuators_submit (which refuses
// and counts NaN / out-of-limit commands) and runs amigo_actuators_step, whose watchdog turns every
// valve off when commands stop. Publishes nozzle_cmd, wheel_cmd, wrench_cmd (to the dynamics node).
// actuator_mode (std_msgs/UInt8, amigo_actuators_mode; from the sequencer node) selects OFF, ATTITUDE or
// HOP_BURN; hop_burn_cmd (Bool) still fires the burn on its own. robot_status is the sequencer node's.
// Paced mode: once an actuator_mode has been received (a sequencer with a route drives the robot), each
// torque_cmd (one per executive step: the attitude controller answers every attitude_gate) is one valve
// period at its stamp, so that executive, controller and bridge run in lockstep and no period is lost
// when a /clock tick is missed; the timer then only closes the valves (the core's watchdog) when the
// torque commands stop for watchdog_timeout_s. Topics and parameters: docs/ros_api.md.
#include <std_msgs/Bool.h>
#include <std_msgs/UInt8.h>

#include "gnc_convert.h"
#include "gnc_params.h"
#include "shim_util.h"

namespace amigo_ros {

class ActuatorBridgeShim {
public:
    ActuatorBridgeShim(ros::NodeHandle &nh, ros::NodeHandle &pnh) {
        robot_ = robot_name_of(nh);
        base_ = robot_.empty() ? "base_link" : robot_ + "/base_link";
        p_ = load_actuators_params(pnh);
        require_ok(pnh, amigo_actuators_init(&p_, &s_), "amigo_actuators_init");

        diag_.init(nh, "amigo_actuator_bridge " + robot_, robot_);
        pub_nozzle_ = nh.advertise<amigo_msgs::NozzleState>("nozzle_cmd", 10);
        pub_wheel_ = nh.advertise<amigo_msgs::WheelState>("wheel_cmd", 10);
        pub_wrench_ = nh.advertise<geometry_msgs::WrenchStamped>("wrench_cmd", 10);
        sub_torque_ = nh.subscribe("torque_cmd", 10, &ActuatorBridgeShim::on_torque, this);
        sub_wheel_ = nh.subscribe("wheel_state", 10, &ActuatorBridgeShim::on_wheel, this);
        sub_burn_ = nh.subscribe("hop_burn_cmd", 10, &ActuatorBridgeShim::on_burn, this);
        sub_mode_ = nh.subscribe("actuator_mode", 10, &ActuatorBridgeShim::on_mode, this);
        timer_ = nh.createTimer(ros::Duration(p_.valve_period_s), &ActuatorBridgeShim::step, this);
        diag_timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent &) { publish_diag(); });
    }

private:
    void on_torque(const geometry_msgs::WrenchStamped::ConstPtr &m) {
        if (!m->header.frame_id.empty() && m->header.frame_id != base_) {
            diag_.inc("rejected_torque_cmd_frame");
            return;
        }
        const ros::Time stamp = paced_ && !m->header.stamp.isZero() ? m->header.stamp : ros::Time::now();
        torque_.set(*m, stamp);
        new_cmd_ = true;
        if (paced_) run(stamp);
    }
    // hop burn: true = fire all 8 nozzles while asserted (re-send within watchdog_timeout_s, or the
    // watchdog ends the burn); false = back to the torque commands
    void on_burn(const std_msgs::Bool::ConstPtr &m) {
        burn_.set(m->data, ros::Time::now());
        new_cmd_ = true;
    }
    // actuator mode from the sequencer: OFF (valves closed, wheel torque 0), ATTITUDE, HOP_BURN; others refused
    void on_mode(const std_msgs::UInt8::ConstPtr &m) {
        if (m->data != AMIGO_ACTUATORS_MODE_OFF && m->data != AMIGO_ACTUATORS_MODE_ATTITUDE &&
            m->data != AMIGO_ACTUATORS_MODE_HOP_BURN) {
            diag_.inc("rejected_actuator_mode");
            return;
        }
        mode_.set(m->data, ros::Time::now());
        new_cmd_ = true;
        if (!paced_) diag_.note("paced", "yes (actuator_mode received)");
        paced_ = true;
    }
    void on_wheel(const amigo_msgs::WheelState::ConstPtr &m) {
        if (!std::isfinite(m->speed_radps)) {
            diag_.inc("rejected_wheel_state_nonfinite");
            return;
        }
        wheel_.set(*m, ros::Time::now());
    }

    void step(const ros::TimerEvent &) {
        const ros::Time now = ros::Time::now();
        if (paced_ && torque_.fresh(now, p_.watchdog_timeout_s)) return;  // the torque commands pace it
        run(now);
    }

    void run(const ros::Time &now) {
        if (new_cmd_) {
            new_cmd_ = false;
            // the command's time is its receive time in this node's clock (the watchdog's reference)
            amigo_actuators_command c = to_actuators_command(torque_.value, torque_.stamp.toSec());
            const bool mode_burn = mode_.valid && mode_.value == AMIGO_ACTUATORS_MODE_HOP_BURN;
            if (mode_.valid && mode_.value == AMIGO_ACTUATORS_MODE_OFF) {
                c.mode = AMIGO_ACTUATORS_MODE_OFF;
                c.t_s = mode_.stamp.toSec();
                c.u_B_nm[0] = c.u_B_nm[1] = c.u_B_nm[2] = 0.0;
            } else if (mode_burn || (burn_.valid && burn_.value)) {  // all nozzles; z torque (wheel) from the latest torque command
                c.mode = AMIGO_ACTUATORS_MODE_HOP_BURN;
                c.t_s = mode_burn ? mode_.stamp.toSec() : burn_.stamp.toSec();
                c.u_B_nm[0] = c.u_B_nm[1] = 0.0;
                if (!torque_.valid) c.u_B_nm[2] = 0.0;
            }
            const amigo_status st = amigo_actuators_submit(&p_, &s_, &c);
            if (st < 0)
                ROS_ERROR_THROTTLE(5.0, "actuator_bridge %s: command refused: %s", robot_.c_str(), amigo_status_str(st));
        }
        amigo_actuators_input in;
        in.t_s = now.toSec();
        in.wheel_speed_radps = wheel_.valid ? wheel_.value.speed_radps : 0.0;
        amigo_actuators_output out;
        const amigo_status st = amigo_actuators_step(&p_, &s_, &in, &out);
        if (st < 0) {
            diag_.core_error("actuators_step", st);
            ROS_ERROR_THROTTLE(5.0, "actuator_bridge %s: amigo_actuators_step: %s", robot_.c_str(), amigo_status_str(st));
            return;  // publish nothing: the dynamics node's command timeout applies zero thrust
        }
        pub_nozzle_.publish(to_nozzle_cmd(p_, s_, out, now, base_));
        pub_wheel_.publish(to_wheel_cmd(p_, out, in.wheel_speed_radps, now, base_));
        pub_wrench_.publish(to_wrench_cmd(out, now, base_));
    }

    void publish_diag() {
        diag_.set("accepted", s_.n_accepted);
        diag_.set("quantised", s_.n_quantised);
        diag_.set("rejected_nonfinite", s_.n_refused_nonfinite);
        diag_.set("rejected_range", s_.n_refused_range);
        diag_.set("watchdog_trips", s_.n_watchdog_trips);
        diag_.set("steps", s_.n_steps);
        diag_.publish(ros::Time::now());
    }

    std::string robot_, base_;
    amigo_actuators_params p_{};
    amigo_actuators_state s_{};
    bool new_cmd_ = false, paced_ = false;
    Latest<geometry_msgs::WrenchStamped> torque_;
    Latest<amigo_msgs::WheelState> wheel_;
    Latest<bool> burn_;
    Latest<uint8_t> mode_;
    Diagnostics diag_;
    ros::Publisher pub_nozzle_, pub_wheel_, pub_wrench_;
    ros::Subscriber sub_torque_, sub_wheel_, sub_burn_, sub_mode_;
    ros::Timer timer_, diag_timer_;
};

}  // namespace amigo_ros

AMIGO_ROS_MAIN(amigo_ros::ActuatorBridgeShim, "actuator_bridge")
