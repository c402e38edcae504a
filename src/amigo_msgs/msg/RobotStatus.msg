# Hop-sequencer state of one robot; every transition is published (and so recorded in bags).
std_msgs/Header header           # frame_id: <robot>/base_link
string robot                     # robot name
uint8 MODE_IDLE=0
uint8 MODE_PLAN=1
uint8 MODE_ORIENT=2
uint8 MODE_BURN=3
uint8 MODE_COAST=4
uint8 MODE_TOUCHDOWN=5
uint8 MODE_SETTLE=6
uint8 MODE_UPRIGHT=7
uint8 MODE_SCIENCE=8
uint8 MODE_DONE=9
uint8 MODE_SAFE=10
uint8 mode                       # current mode (MODE_*)
string mode_name                 # its name
uint8 previous_mode              # mode before the last transition
uint32 site_index                # [-] index of the current target site in the route
uint32 hops_done                 # [-] hops completed
float64 propellant_kg            # [kg] propellant left
uint32 faults                    # bit mask of FAULT_*
uint32 FAULT_WATCHDOG=1
uint32 FAULT_NOZZLE_STUCK=2
uint32 FAULT_PLAN_FAILED=4
uint32 FAULT_BAD_INPUT=8
uint32 FAULT_PROPELLANT_LOW=16
uint32 uprighting_events         # [-] up-righting manoeuvres so far
# route bookkeeping of the on-board hop executive (amigo_gnc hopexec.h amigo_hopexec_stats)
uint32 sites_planned             # [-] sites in the route
uint32 sites_reached             # [-] sites where the robot came to rest within site_tolerance_m
uint32 hops                      # [-] hops launched (corrections included; hops_done counts the sequencer's)
float64[] landing_errors_m       # [m] per landing: rest point to the hop's aim point
uint32 bounces                   # [-] bounces over all landings
bool route_done                  # the route is finished (DONE)
float64 altitude_m               # [m] CoM signed distance to the surface (the executive's map)
float64 tilt_rad                 # [rad] body +z to the local surface normal
