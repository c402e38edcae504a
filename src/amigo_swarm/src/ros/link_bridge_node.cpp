// link_bridge_node: maps the swarm's DDS link to one host's ROS graph (issue 8 item 3).
//   ~role robot:      DDS commands -> /<robot>/link/command (geometry_msgs/PointStamped, deduplicated),
//                     DDS estimates -> /<robot>/tracking/estimate (amigo_msgs/TrackingEstimate; the link
//                     heartbeat), link watchdog -> /<robot>/link/status (amigo_msgs/RobotStatus: MODE_SAFE
//                     + FAULT_WATCHDOG when the mothership is silent: thrusters off),
//                     /<robot>/odom + link state -> DDS telemetry.
//   ~role mothership: /<robot>/link/command_in -> DDS commands (seq assigned here, reliable),
//                     /<robot>/tracking/estimate -> DDS estimates (re-sent at ~heartbeat_hz as the
//                     robot's heartbeat), DDS telemetry -> /<robot>/link/telemetry (amigo_msgs/RobotStatus).
// The link runs on the wall clock (a radio does not follow /clock): WallTimer, CLOCK_MONOTONIC.
// DDS configuration: ~dds_config or $CYCLONEDDS_URI; the link refuses anything but loopback or a
// test namespace's veth (link.h). Parameters: ~role, ~robot (required); ~domain_id (0),
// ~watchdog_s (1.0), ~rate_hz (100), ~telemetry_hz (5), ~heartbeat_hz (10), ~duration_s (0 = until
// shutdown), ~report (JSON file written at exit, for tests).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <amigo_msgs/RobotStatus.h>
#include <amigo_msgs/TrackingEstimate.h>
#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "link_convert.h"

extern "C" {
#include "amigo_swarm/link.h"
#include "amigo_swarm/link_watchdog.h"
}

namespace {

double mono_s()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class LinkBridge {
public:
    LinkBridge(ros::NodeHandle &nh, ros::NodeHandle &pnh) : nh_(nh)
    {
        if (!pnh.getParam("role", role_) || (role_ != "robot" && role_ != "mothership"))
            fail("~role must be 'robot' or 'mothership'");
        if (!pnh.getParam("robot", robot_) || robot_.empty() || robot_.size() >= AMIGO_LINK_NAME_LEN)
            fail("~robot (the robot's name, < 32 characters) is required");
        int domain = pnh.param("domain_id", 0);
        double watchdog = pnh.param("watchdog_s", 1.0), rate = pnh.param("rate_hz", 100.0);
        tel_period_ = 1.0 / pnh.param("telemetry_hz", 5.0);
        hb_period_ = 1.0 / pnh.param("heartbeat_hz", 10.0);
        duration_ = pnh.param("duration_s", 0.0);
        report_ = pnh.param<std::string>("report", "");
        config_ = pnh.param<std::string>("dds_config", "");
        if (domain < 0 || domain > 230 || !(watchdog > 0) || !(rate > 0) || !(tel_period_ > 0) || !(hb_period_ > 0) ||
            !std::isfinite(duration_) || duration_ < 0)
            fail("a parameter is out of range");
        amigo_link_params lp = amigo_link_params_default();
        lp.domain_id = static_cast<uint32_t>(domain);
        lp.config = config_.empty() ? nullptr : config_.c_str();
        amigo_errbuf eb = {{0}};
        amigo_status st = amigo_link_create(&lp, &link_, &eb);
        if (st != AMIGO_OK) fail(std::string("DDS link: ") + amigo_status_str(st) + ": " + eb.msg);
        wdp_.timeout_s = watchdog;
        amigo_link_watchdog_init(&wdp_, &wd_);
        seqs_.reset(new amigo_link_seqset);
        amigo_link_seqset_init(seqs_.get());
        const std::string ns = "/" + robot_ + "/";
        if (role_ == "robot") {
            pub_cmd_ = nh_.advertise<geometry_msgs::PointStamped>(ns + "link/command", 100);
            pub_est_ = nh_.advertise<amigo_msgs::TrackingEstimate>(ns + "tracking/estimate", 10);
            pub_status_ = nh_.advertise<amigo_msgs::RobotStatus>(ns + "link/status", 10, true);
            sub_odom_ = nh_.subscribe(ns + "odom", 10, &LinkBridge::on_odom, this);
        } else {
            pub_tel_ = nh_.advertise<amigo_msgs::RobotStatus>(ns + "link/telemetry", 10);
            sub_cmd_ = nh_.subscribe(ns + "link/command_in", 100, &LinkBridge::on_command_in, this);
            sub_est_ = nh_.subscribe(ns + "tracking/estimate", 10, &LinkBridge::on_estimate_in, this);
        }
        t0_ = mono_s();
        timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate), &LinkBridge::tick, this);
    }

    ~LinkBridge()
    {
        write_report();
        amigo_link_destroy(link_);
    }

private:
    [[noreturn]] void fail(const std::string &m)
    {
        ROS_FATAL("link_bridge: %s", m.c_str());
        throw std::runtime_error(m);
    }

    double now() const { return mono_s() - t0_; }

    void on_odom(const nav_msgs::Odometry::ConstPtr &m) { odom_ = *m; have_odom_ = true; }

    void on_command_in(const geometry_msgs::PointStamped::ConstPtr &m)
    {
        amigo_link_command c = amigo_swarm_ros::msg_to_command(*m, robot_, ++cmd_seq_, mono_s());
        amigo_status st = amigo_link_send_command(link_, &c, now());
        if (st < 0) { ROS_ERROR_THROTTLE(1.0, "link_bridge: command: %s", amigo_status_str(st)); ++errors_; }
        else ++sent_;
    }

    void on_estimate_in(const amigo_msgs::TrackingEstimate::ConstPtr &m)
    {
        last_est_ = amigo_swarm_ros::msg_to_estimate(*m);
        std::snprintf(last_est_.robot, sizeof last_est_.robot, "%s", robot_.c_str());
        have_est_ = true;
        send_estimate();
    }

    void send_estimate()
    {
        if (!have_est_) {
            std::memset(&last_est_, 0, sizeof last_est_);
            std::snprintf(last_est_.robot, sizeof last_est_.robot, "%s", robot_.c_str());
        }
        amigo_status st = amigo_link_send_estimate(link_, &last_est_, now());
        if (st < 0) { ROS_ERROR_THROTTLE(1.0, "link_bridge: estimate: %s", amigo_status_str(st)); ++errors_; }
        next_hb_ = now() + hb_period_;
    }

    void tick(const ros::WallTimerEvent &)
    {
        const double t = now();
        if (duration_ > 0 && t >= duration_) { ros::shutdown(); return; }
        amigo_link_pump(link_, t, nullptr);
        size_t n = 0;
        if (role_ == "robot") {
            if (amigo_link_take_commands(link_, cmds_, 64, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k) {
                    if (robot_ != cmds_[k].robot) continue;
                    int is_new = 0;
                    if (amigo_link_seqset_add(seqs_.get(), cmds_[k].seq, &is_new) != AMIGO_OK) { ++foreign_; continue; }
                    if (!is_new) continue;
                    double delay = mono_s() - cmds_[k].stamp_s;
                    if (delay > max_delay_) max_delay_ = delay;
                    if (delay > 1.0) ++late_;
                    pub_cmd_.publish(amigo_swarm_ros::command_to_msg(cmds_[k], ros::Time::now()));
                }
            if (amigo_link_take_estimates(link_, ests_, 16, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k) {
                    if (robot_ != ests_[k].robot) continue;
                    amigo_link_watchdog_heartbeat(&wdp_, &wd_, t);
                    pub_est_.publish(amigo_swarm_ros::estimate_to_msg(ests_[k], ros::Time::now()));
                }
            amigo_link_mode mode;
            amigo_status st = amigo_link_watchdog_step(&wdp_, &wd_, t, &mode);
            if (st == AMIGO_INFO_EVENT || t >= next_status_) {
                if (st == AMIGO_INFO_EVENT && wd_.heard) {
                    if (mode == AMIGO_LINK_SAFE)
                        ROS_WARN("link_bridge %s: no mothership for %.2f s -> SAFE (thrusters off)", robot_.c_str(),
                                 t - wd_.last_heartbeat_s);
                    else if (wd_.safe_events > 0) {
                        ROS_INFO("link_bridge %s: link back -> NOMINAL", robot_.c_str());
                        intervals_.push_back({wd_.safe_since_s, t});
                    }
                }
                publish_status(mode);
                next_status_ = t + 1.0;
            }
            if (t >= next_tel_) {
                amigo_link_telemetry tm = amigo_swarm_ros::make_telemetry(
                    robot_, ++tel_seq_, t, have_odom_ ? &odom_ : nullptr,
                    mode == AMIGO_LINK_SAFE ? AMIGO_LINK_MODE_SAFE : AMIGO_LINK_MODE_NOMINAL,
                    seqs_->last_contiguous, seqs_->received, wd_.safe_events);
                amigo_link_send_telemetry(link_, &tm, t);
                next_tel_ = t + tel_period_;
            }
        } else {
            if (t >= next_hb_) send_estimate();
            if (amigo_link_take_telemetry(link_, tels_, 64, &n) == AMIGO_OK)
                for (size_t k = 0; k < n; ++k)
                    if (robot_ == tels_[k].robot) pub_tel_.publish(amigo_swarm_ros::telemetry_to_status(tels_[k], ros::Time::now()));
        }
    }

    void publish_status(amigo_link_mode mode)
    {
        amigo_link_telemetry tm = amigo_swarm_ros::make_telemetry(
            robot_, 0, now(), nullptr, mode == AMIGO_LINK_SAFE ? AMIGO_LINK_MODE_SAFE : AMIGO_LINK_MODE_NOMINAL,
            seqs_->last_contiguous, seqs_->received, wd_.safe_events);
        pub_status_.publish(amigo_swarm_ros::telemetry_to_status(tm, ros::Time::now()));
    }

    void write_report()
    {
        if (report_.empty()) return;
        FILE *f = std::fopen(report_.c_str(), "w");
        if (!f) return;
        amigo_link_robot_stats rs[AMIGO_LINK_MAX_ROBOTS];
        size_t nrs = 0;
        amigo_link_stats(link_, rs, AMIGO_LINK_MAX_ROBOTS, &nrs);
        double mx = 0;
        for (size_t k = 0; k < nrs; ++k) mx = std::max(mx, rs[k].max_bytes_per_s);
        const double t = now();
        double safe_time = wd_.safe_time_s + ((wd_.mode == AMIGO_LINK_SAFE && wd_.safe_events > 0) ? t - wd_.safe_since_s : 0.0);
        std::string iv;
        for (auto &p : intervals_) {
            char b[64];
            std::snprintf(b, sizeof b, "%s[%.3f,%.3f]", iv.empty() ? "" : ",", p.first, p.second);
            iv += b;
        }
        std::fprintf(f,
                     "{\"role\":\"bridge_%s\",\"duration_s\":%.3f,\"max_bytes_per_s\":%.1f,\"commands_sent\":%lu,"
                     "\"commands_received\":%u,\"last_command_seq\":%u,\"max_command_seq\":%u,\"duplicates\":%u,"
                     "\"foreign_commands\":%lu,\"safe_events\":%u,\"safe_time_s\":%.3f,\"safe_intervals\":[%s],"
                     "\"max_heartbeat_gap_s\":%.3f,\"mode_at_end\":%d,\"max_command_delay_s\":%.3f,"
                     "\"late_commands\":%lu,\"errors\":%lu}\n",
                     role_.c_str(), t, mx, sent_, seqs_->received, seqs_->last_contiguous, seqs_->max_seq,
                     seqs_->duplicates, foreign_, wd_.safe_events, safe_time, iv.c_str(), wd_.max_gap_s,
                     wd_.mode == AMIGO_LINK_SAFE ? 1 : 0, max_delay_, late_, errors_);
        std::fclose(f);
    }

    ros::NodeHandle &nh_;
    std::string role_, robot_, report_, config_;
    double tel_period_ = 0.2, hb_period_ = 0.1, duration_ = 0, t0_ = 0;
    double next_tel_ = 0, next_hb_ = 0, next_status_ = 0, max_delay_ = 0;
    amigo_link *link_ = nullptr;
    amigo_link_watchdog_params wdp_{};
    amigo_link_watchdog wd_{};
    std::unique_ptr<amigo_link_seqset> seqs_;
    ros::Publisher pub_cmd_, pub_est_, pub_status_, pub_tel_;
    ros::Subscriber sub_odom_, sub_cmd_, sub_est_;
    ros::WallTimer timer_;
    nav_msgs::Odometry odom_;
    bool have_odom_ = false, have_est_ = false;
    amigo_link_estimate last_est_{};
    amigo_link_command cmds_[64];
    amigo_link_estimate ests_[16];
    amigo_link_telemetry tels_[64];
    uint32_t cmd_seq_ = 0, tel_seq_ = 0;
    unsigned long sent_ = 0, foreign_ = 0, late_ = 0, errors_ = 0;
    std::vector<std::pair<double, double>> intervals_;
};

}  // namespace

int main(int argc, char **argv)
{
    ros::init(argc, argv, "link_bridge");
    ros::NodeHandle nh, pnh("~");
    try {
        LinkBridge bridge(nh, pnh);
        ros::spin();
    } catch (const std::exception &) {
        return 1;
    }
    return 0;
}
