// mothership_tracker_node: the mothership's tracking of every robot's inflatable (issue 8 item 1) on
// the ROS graph. Each ~period_s (sim time) it takes the robots' latest /<robot>/odom (truth from the
// dynamics node), runs the C core's tracker (amigo_swarm/tracker.h: bearing + range measurements with
// noise, visibility with the body mesh as occluder, one EKF per robot) and publishes
// /<robot>/tracking/estimate (amigo_msgs/TrackingEstimate) and /mothership/tracking/diagnostics
// (diagnostic_msgs/DiagnosticArray: rms_position_error_m, visible_fraction).
// Parameters (private, all required, see config/mothership_tracker.yaml): ~robots (list), ~body,
// ~period_s, ~station_m, ~station_frame, ~inflatable_offset_B_m, ~sigma_angle_rad, ~sigma_range_m,
// ~fov_half_angle_rad, ~min_range_m, ~max_range_m, ~los_margin_m, ~q_accel_m2s3, ~reacquire_gap_s;
// optional ~seed (1), ~data_dir.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <amigo_msgs/TrackingEstimate.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "tracker_convert.h"

extern "C" {
#include "amigo_dynamics/bodies.h"
#include "amigo_dynamics/bvh.h"
#include "amigo_dynamics/vec.h"
#include "amigo_swarm/tracker.h"
}

namespace {

struct Fatal : std::runtime_error {
    explicit Fatal(const std::string &m) : std::runtime_error(m) {}
};

[[noreturn]] void fatal(const std::string &m)
{
    ROS_FATAL("mothership_tracker: %s", m.c_str());
    throw Fatal(m);
}

double req_double(const ros::NodeHandle &p, const std::string &k)
{
    double v;
    if (!p.getParam(k, v) || !std::isfinite(v)) fatal("required parameter ~" + k + " is missing or not a finite number");
    return v;
}

void req_vec3(const ros::NodeHandle &p, const std::string &k, double out[3])
{
    std::vector<double> v;
    if (!p.getParam(k, v) || v.size() != 3) fatal("required parameter ~" + k + " must be a list of 3 numbers");
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(v[i])) fatal("parameter ~" + k + " is not finite");
        out[i] = v[i];
    }
}

class MothershipTracker {
public:
    MothershipTracker(ros::NodeHandle &nh, ros::NodeHandle &pnh)
    {
        if (!pnh.getParam("robots", robots_) || robots_.empty() || robots_.size() > AMIGO_TRACKER_MAX_ROBOTS)
            fatal("~robots must list 1.." + std::to_string(AMIGO_TRACKER_MAX_ROBOTS) + " robot names");
        std::string body, frame, data_dir = pnh.param<std::string>("data_dir", "");
        if (!pnh.getParam("body", body)) fatal("required parameter ~body is missing");
        const amigo_body_info *bi = amigo_body_find(body.c_str());
        if (!bi) fatal("unknown body '" + body + "'");
        amigo_errbuf eb = {{0}};
        if (amigo_body_load_shape(bi, data_dir.empty() ? nullptr : data_dir.c_str(), &shape_, &eb) < 0)
            fatal(std::string("shape: ") + eb.msg);
        have_shape_ = true;
        if (amigo_bvh_create(&shape_, &bvh_) != AMIGO_OK) fatal("cannot build the surface tree");
        const double period = req_double(pnh, "period_s");
        if (!(period > 0)) fatal("~period_s must be > 0");
        p_ = amigo_tracker_params_default();
        p_.mothership.mode = AMIGO_TRACKING_STATION;
        req_vec3(pnh, "station_m", p_.mothership.r_station_m);
        if (!pnh.getParam("station_frame", frame) || (frame != "inertial" && frame != "fixed"))
            fatal("~station_frame must be 'inertial' or 'fixed'");
        p_.mothership.frame = frame == "inertial" ? AMIGO_TRACKING_FRAME_INERTIAL : AMIGO_TRACKING_FRAME_FIXED;
        p_.mothership.spin_rate_rads = 2.0 * AMIGO_PI / bi->period_s;
        req_vec3(pnh, "inflatable_offset_B_m", offset_B_);
        p_.sensor.sigma_az_rad = p_.sensor.sigma_el_rad = req_double(pnh, "sigma_angle_rad");
        p_.sensor.sigma_range_m = req_double(pnh, "sigma_range_m");
        p_.sensor.fov_half_angle_rad = req_double(pnh, "fov_half_angle_rad");
        p_.sensor.min_range_m = req_double(pnh, "min_range_m");
        p_.sensor.max_range_m = req_double(pnh, "max_range_m");
        p_.sensor.los_margin_m = req_double(pnh, "los_margin_m");
        p_.ekf.q_accel_m2s3 = req_double(pnh, "q_accel_m2s3");
        p_.ekf.reacquire_gap_s = req_double(pnh, "reacquire_gap_s");
        amigo_status st = amigo_tracker_params_validate(&p_);
        if (st != AMIGO_OK) fatal(std::string("invalid tracking parameters: ") + amigo_status_str(st));
        int seed = pnh.param("seed", 1);
        if (seed < 0) fatal("~seed must be >= 0");
        amigo_tracker_init(&p_, robots_.size(), static_cast<uint64_t>(seed), &tracker_);
        odom_.resize(robots_.size());
        have_.assign(robots_.size(), false);
        for (size_t i = 0; i < robots_.size(); ++i) {
            subs_.push_back(nh.subscribe<nav_msgs::Odometry>("/" + robots_[i] + "/odom", 10,
                                                             [this, i](const nav_msgs::Odometry::ConstPtr &m) {
                                                                 odom_[i] = *m;
                                                                 have_[i] = true;
                                                             }));
            pubs_.push_back(nh.advertise<amigo_msgs::TrackingEstimate>("/" + robots_[i] + "/tracking/estimate", 10));
        }
        pub_diag_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/mothership/tracking/diagnostics", 1);
        timer_ = nh.createTimer(ros::Duration(period), &MothershipTracker::tick, this);
    }

    ~MothershipTracker()
    {
        amigo_bvh_destroy(bvh_);
        if (have_shape_) amigo_shape_free(&shape_);
    }

private:
    void tick(const ros::TimerEvent &)
    {
        for (bool h : have_)
            if (!h) return; /* wait until every robot has reported once */
        const double t = ros::Time::now().toSec();
        if (!(t > tracker_.t_last_s)) return;
        std::vector<double> r(3 * robots_.size());
        for (size_t i = 0; i < robots_.size(); ++i)
            amigo_swarm_ros::inflatable_centre(odom_[i], offset_B_, &r[3 * i]);
        std::vector<int> vis(robots_.size(), 0);
        amigo_status st = amigo_tracker_step(&p_, &tracker_, t, r.data(), amigo_tracking_mesh_los, bvh_, vis.data());
        if (st < 0) {
            ROS_ERROR_THROTTLE(5.0, "mothership_tracker: %s", amigo_status_str(st));
            ++errors_;
            return;
        }
        const ros::Time stamp = ros::Time::now();
        for (size_t i = 0; i < robots_.size(); ++i)
            if (tracker_.ekf[i].initialised)
                pubs_[i].publish(amigo_swarm_ros::tracker_to_msg(tracker_, i, robots_[i], stamp));
        double rms = NAN, vf = NAN;
        amigo_tracker_figures(&tracker_, &rms, &vf);
        pub_diag_.publish(amigo_swarm_ros::tracker_diagnostics(rms, vf, amigo_tracker_rms_all_epochs_m(&tracker_), errors_, stamp));
    }

    std::vector<std::string> robots_;
    amigo_shape shape_{};
    bool have_shape_ = false;
    amigo_bvh *bvh_ = nullptr;
    amigo_tracker_params p_{};
    amigo_tracker tracker_{};
    double offset_B_[3] = {0, 0, 0};
    std::vector<nav_msgs::Odometry> odom_;
    std::vector<bool> have_;
    std::vector<ros::Subscriber> subs_;
    std::vector<ros::Publisher> pubs_;
    ros::Publisher pub_diag_;
    ros::Timer timer_;
    unsigned long errors_ = 0;
};

}  // namespace

int main(int argc, char **argv)
{
    ros::init(argc, argv, "mothership_tracker");
    ros::NodeHandle nh, pnh("~");
    try {
        MothershipTracker node(nh, pnh);
        ros::spin();
    } catch (const Fatal &) {
        return 1;
    }
    return 0;
}
