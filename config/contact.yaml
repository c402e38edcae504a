# Regolith contact parameters of the dynamics node (~contact/, contact.h amigo_contact_params), SI.
# The paper gives no K, C, mu (NOTES.md): these are the core's stated defaults (amigo_contact_params_default,
# src/amigo_dynamics/src/core/contact.c, where the reasoning and the restitution they imply are documented).
K_cube_npm: 200.0       # [N/m] normal stiffness per cube corner
C_cube_nspm: 8.5        # [N s/m] normal damping per cube corner (inward motion only)
K_sphere_npm: 50.0      # [N/m] normal stiffness of the sphere (60 mm at 0.4 m/s, NOTES.md)
C_sphere_nspm: 8.5      # [N s/m] normal damping of the sphere (inward motion only)
mu: 0.6                 # [-] Coulomb friction (friction angle 31 deg)
kt_over_k: 1.0          # [-] stick spring stiffness / normal stiffness
ct_over_c: 1.0          # [-] stick damping / normal damping
tau_release_s: 0.05     # [s] decay time of the stick spring out of contact
