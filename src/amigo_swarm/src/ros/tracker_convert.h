// Converters of the mothership tracker node (pure functions, gtest).
#ifndef AMIGO_SWARM_ROS_TRACKER_CONVERT_H
#define AMIGO_SWARM_ROS_TRACKER_CONVERT_H

#include <string>

#include <amigo_msgs/TrackingEstimate.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>

extern "C" {
#include "amigo_swarm/tracker.h"
}

namespace amigo_swarm_ros {

/** Inflatable centre [m, asteroid_fixed] = odom position + q_AB offset_B (odom pose: base_link in asteroid_fixed). */
void inflatable_centre(const nav_msgs::Odometry &o, const double offset_B_m[3], double r_A_m[3]);
/** Robot i's track -> amigo_msgs/TrackingEstimate. */
amigo_msgs::TrackingEstimate tracker_to_msg(const amigo_tracker &t, size_t i, const std::string &robot, const ros::Time &stamp);
/** Tracking figures as a diagnostic status "mothership/tracking". */
diagnostic_msgs::DiagnosticArray tracker_diagnostics(double rms_m, double visible_fraction, double rms_all_m,
                                                     unsigned long errors, const ros::Time &stamp);

}  // namespace amigo_swarm_ros
#endif
