# Default AMIGO robot mass properties used by the attitude simulation (amigo_attsim_robot_inertia(),
# src/amigo_gnc/src/core/attsim.c), SI. Derivation (NOTES.md "The robot"):
#   cube: 1.0 kg (wheel, chip, tank included), 10 cm edge, uniform solid: I_c = m a^2 / 6 = 1.6667e-3
#   sphere: 1 m diameter Mylar thin shell, 1.27e-5 m x 1390 kg/m^3: m_s = 4 pi r^2 t rho = 0.055459 kg,
#           I_s = 2/3 m_s r^2 = 9.2431e-3 about its centre; centre 0.55 m above the cube centre
#           (tangent to the top face). Gas in the sphere (0.138 Pa) negligible. No cameras.
#   mass 1.055459 kg; CoM on the axis 0.028899 m above the cube centre;
#   Jxx = Jyy = I_c + m_c z_cm^2 + I_s + m_s (0.55 - z_cm)^2, Jzz = I_c + I_s.
# Body frame base_link: origin at the CoM, z along the cube axis toward the sphere (thrust direction).
mass_kg: 1.055459
com_above_cube_centre_m: 0.028899
inertia_kgm2: [0.026804, 0.026804, 0.010910]   # Jxx, Jyy, Jzz about the CoM; products 0
# Reaction wheel (paper): axial inertia, axis +z, speed limit 5000 rpm.
wheel_J_kgm2: 2.25e-5
wheel_axis_B: [0.0, 0.0, 1.0]
