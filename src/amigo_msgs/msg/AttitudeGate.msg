# Gate of the attitude controller node, from the sequencer node (amigo_gnc hopexec.h amigo_hopexec_output),
# published every sequencer step on /<robot>/attitude_gate. Without any gate ever received the attitude
# controller runs the ASMC whenever it has fresh odometry and a target (the standalone behaviour).
std_msgs/Header header           # stamp: sim time of the sequencer step; frame_id: <robot>/base_link
bool active                      # run the ASMC toward target_attitude (false: zero torque command)
bool xy_quiet                    # zero the x/y (chip) torque, the wheel (z) still works (after a touchdown)
uint32 reset_count               # [-] counts the executive's ASMC restarts: a new value -> amigo_asmc_reset
bool direct                      # torque_B_nm is the command (up-righting mode 1, paper eq 47 in contact):
                                 # the controller publishes it as torque_cmd instead of the ASMC's
geometry_msgs/Vector3 torque_B_nm # [N m] direct torque command, <robot>/base_link axes (valid when direct)
