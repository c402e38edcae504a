#!/usr/bin/env python3
"""Generate the AMIGO robot model (plain URDF) from the design numbers below.

    python3 urdf/gen_urdf.py                      > urdf/amigo.urdf      (the committed file, no prefix)
    python3 urdf/gen_urdf.py --prefix amigo_1/    (per-robot model for a swarm: every link and joint
                                                   name gets the prefix, so TF frames are amigo_1/base_link ...)

Why a generator: the base_link origin must sit at the robot's centre of mass (GUIDE.md 3), which depends
on every mass below; the script computes it so the URDF stays consistent when a number changes. And
Debian's robot_state_publisher 1.15.2 only knows the melodic-style `tf_prefix` (searchParam'd, not
`frame_prefix`, which is ROS 2 only); generating prefixed link names per robot is explicit and does not
depend on that behaviour. Python 3 standard library only.

All numbers are SI. Every assumption is stated where the number is defined and repeated as a comment in
the generated URDF. Sources: ../shared/reference/NOTES.md ("The robot") and the paper.
"""
import argparse
import math
import sys

# ---------------------------------------------------------------------------------------------------
# Design numbers. M = model frame used only inside this script: origin at the cube's geometric centre,
# z out of the top face (towards the sphere), x and y along the cube's edges. base_link is M shifted to
# the centre of mass (same axes).
# ---------------------------------------------------------------------------------------------------
CUBE_EDGE_M = 0.10            # 1U CubeSat, 10 cm edge (paper)
STOWED_MASS_KG = 1.00         # the stowed 1U cube ~1.0 kg (paper); split below into structure/wheel/chip
WHEEL_ROTOR_MASS_KG = 0.05    # ASSUMED (paper silent). See the note on the wheel inertia below.
CHIP_MASS_KG = 0.02           # ASSUMED MEMS thruster chip + mount (paper silent)
CUBE_STRUCT_MASS_KG = STOWED_MASS_KG - WHEEL_ROTOR_MASS_KG - CHIP_MASS_KG  # 0.93 kg: frame, electronics,
#                               tank and propellant; ASSUMED uniform solid cube (I = m a^2 / 6)

SPHERE_DIAMETER_M = 1.0       # inflatable ~1 m diameter (paper)
MEMBRANE_THICKNESS_M = 12.7e-6  # Mylar 1.27e-5 m (paper)
MYLAR_DENSITY_KGM3 = 1390.0   # ASSUMED typical Mylar (BoPET) density
SPHERE_R = 0.5 * SPHERE_DIAMETER_M
# thin spherical shell: m = 4 pi r^2 t rho (thin-wall: t << r), I = 2/3 m r^2 about any diameter
SPHERE_MASS_KG = 4.0 * math.pi * SPHERE_R ** 2 * MEMBRANE_THICKNESS_M * MYLAR_DENSITY_KGM3  # ~0.0555 kg
SPHERE_CENTRE_Z_M = 0.5 * CUBE_EDGE_M + SPHERE_R   # ASSUMED: sphere tangent to the cube's top face centre

CHIP_SIZE_M = (0.08, 0.08, 0.001)   # ASSUMED chip plate 80 x 80 x 1 mm (fits the 35 mm outer arms)
CHIP_CENTRE_Z_M = -0.5 * CUBE_EDGE_M - 0.5 * CHIP_SIZE_M[2]  # ASSUMED: mounted under the bottom face
NOZZLE_Z_M = -0.5 * CUBE_EDGE_M - CHIP_SIZE_M[2]             # nozzle exits on the chip's outer face
ARM_INNER_M = 0.015           # ASSUMED inner nozzle moment arm (NOTES.md: paper gives no positions)
ARM_OUTER_M = 0.035           # ASSUMED outer nozzle moment arm

# Reaction wheel about body z (paper: radius 8.1 mm, inertia 2.25e-5 kg m^2, max 5000 rpm).
WHEEL_RADIUS_M = 0.0081
WHEEL_WIDTH_M = 0.005         # ASSUMED rotor width
WHEEL_J_AXIAL_KGM2 = 2.25e-5  # paper. NOTE: a solid disc of radius 8.1 mm would need ~0.69 kg for this
#                               inertia (a thin ring 0.34 kg); we keep the paper's axial inertia (the value
#                               the dynamics uses) and an ASSUMED rotor mass, and the transverse inertia of a
#                               solid disc of that mass: m (3 r^2 + w^2) / 12.
WHEEL_J_TRANSVERSE_KGM2 = WHEEL_ROTOR_MASS_KG * (3 * WHEEL_RADIUS_M ** 2 + WHEEL_WIDTH_M ** 2) / 12.0
WHEEL_CENTRE_Z_M = 0.0        # ASSUMED at the cube centre
WHEEL_MAX_RPM = 5000.0        # paper (joint velocity limit below, in rad/s)
WHEEL_TORQUE_LIMIT_NM = 1.0e-3  # ASSUMED (paper silent); URDF joint effort limit, the actuator
#                                 parameters (config/actuators.yaml) are authoritative for control

# Stereo cameras on top of the sphere (paper: "stereo cameras on top", ~1 m vantage).
CAMERA_MASS_KG = 0.005        # ASSUMED each
CAMERA_BOX_M = (0.02, 0.02, 0.02)  # ASSUMED each
CAMERA_BASELINE_M = 0.10      # ASSUMED stereo baseline along body y
CAMERA_CENTRE_Z_M = 0.5 * CUBE_EDGE_M + SPHERE_DIAMETER_M + 0.5 * CAMERA_BOX_M[2]  # sitting on the top
#                               of the sphere; looking along body +x (ASSUMED), optical frames per REP-103

THRUST_PER_NOZZLE_N = 30e-6   # paper text (30 uN); informative only (not a URDF quantity)

# Nozzle order: src/amigo_msgs/msg/NozzleState.msg. Thrust F along base_link +z at r gives the torque
# r x F = (y F, -x F, 0): +x torque needs y > 0, +y torque needs x < 0.
NOZZLES = [
    ("px_inner", 0.0, +ARM_INNER_M),
    ("px_outer", 0.0, +ARM_OUTER_M),
    ("mx_inner", 0.0, -ARM_INNER_M),
    ("mx_outer", 0.0, -ARM_OUTER_M),
    ("py_inner", -ARM_INNER_M, 0.0),
    ("py_outer", -ARM_OUTER_M, 0.0),
    ("my_inner", +ARM_INNER_M, 0.0),
    ("my_outer", +ARM_OUTER_M, 0.0),
]


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0, m * (sx * sx + sy * sy) / 12.0)


# Mass-carrying parts: (name, mass, centre z in M (x = y = 0 for all: the robot is axisymmetric in mass))
PARTS = [
    ("cube", CUBE_STRUCT_MASS_KG, 0.0),
    ("wheel", WHEEL_ROTOR_MASS_KG, WHEEL_CENTRE_Z_M),
    ("chip", CHIP_MASS_KG, CHIP_CENTRE_Z_M),
    ("sphere", SPHERE_MASS_KG, SPHERE_CENTRE_Z_M),
    ("camera_left", CAMERA_MASS_KG, CAMERA_CENTRE_Z_M),
    ("camera_right", CAMERA_MASS_KG, CAMERA_CENTRE_Z_M),
]
TOTAL_MASS_KG = sum(p[1] for p in PARTS)
COM_Z_M = sum(p[1] * p[2] for p in PARTS) / TOTAL_MASS_KG  # CoM height above the cube centre (x=y=0)


def f(x):
    return "%.12g" % (0.0 if abs(x) < 1e-15 else x)


def xyz(x, y, z):
    return "%s %s %s" % (f(x), f(y), f(z - COM_Z_M))  # M -> base_link: shift by the CoM


def generate(prefix):
    P = prefix
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w('<!-- GENERATED by urdf/gen_urdf.py%s: edit the script, not this file. -->' %
      ((" --prefix " + prefix) if prefix else ""))
    w('<!-- AMIGO: 1U CubeSat cube + 1 m Mylar sphere on top (paper; ../shared/reference/NOTES.md).')
    w('     Units SI. <robot>/base_link: origin at the centre of mass of the whole robot, z out of the top')
    w('     (towards the sphere; thrust direction), x/y along the cube edges (GUIDE.md 3).')
    w('     Centre of mass = %s m above the cube centre; total mass %s kg.' % (f(COM_Z_M), f(TOTAL_MASS_KG)))
    w('     ASSUMED (paper silent; see gen_urdf.py): cube structure %s kg uniform solid; wheel rotor %s kg;'
      % (f(CUBE_STRUCT_MASS_KG), f(WHEEL_ROTOR_MASS_KG)))
    w('     chip %s kg 80x80x1 mm under the bottom face; Mylar density %s kg/m^3; sphere tangent to the top'
      % (f(CHIP_MASS_KG), f(MYLAR_DENSITY_KGM3)))
    w('     face; nozzle arms %s m inner / %s m outer; cameras %s kg each, baseline %s m, looking along +x.'
      % (f(ARM_INNER_M), f(ARM_OUTER_M), f(CAMERA_MASS_KG), f(CAMERA_BASELINE_M)))
    w('     Thrust of every nozzle acts along base_link +z (exhaust along -z); %s N each (paper text).'
      % f(THRUST_PER_NOZZLE_N))
    w('     Nozzle order = src/amigo_msgs/msg/NozzleState.msg, named by the sign of the body torque. -->')
    w('<robot name="amigo">')
    w('  <!-- base_link: the centre-of-mass frame; carries no mass itself. -->')
    w('  <link name="%sbase_link"/>' % P)

    def link_inertial(name, m, ixx, iyy, izz, geom, comment):
        w('  <!-- %s -->' % comment)
        w('  <link name="%s%s">' % (P, name))
        w('    <inertial>')
        w('      <origin xyz="0 0 0" rpy="0 0 0"/>')
        w('      <mass value="%s"/>' % f(m))
        w('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>' % (f(ixx), f(iyy), f(izz)))
        w('    </inertial>')
        for tag in ("visual", "collision"):
            w('    <%s>' % tag)
            w('      <origin xyz="0 0 0" rpy="0 0 0"/>')
            w('      <geometry>%s</geometry>' % geom)
            w('    </%s>' % tag)
        w('  </link>')

    def fixed_joint(child, x, y, z, rpy="0 0 0", parent="base_link"):
        w('  <joint name="%s%s_joint" type="fixed">' % (P, child))
        w('    <parent link="%s%s"/>' % (P, parent))
        w('    <child link="%s%s"/>' % (P, child))
        w('    <origin xyz="%s" rpy="%s"/>' % (xyz(x, y, z) if parent == "base_link" else
                                             "%s %s %s" % (f(x), f(y), f(z)), rpy))
        w('  </joint>')

    a = CUBE_EDGE_M
    ic = CUBE_STRUCT_MASS_KG * a * a / 6.0
    link_inertial("cube_link", CUBE_STRUCT_MASS_KG, ic, ic, ic, '<box size="%s %s %s"/>' % (f(a), f(a), f(a)),
                  "cube: 1U structure, electronics, tank and propellant (ASSUMED uniform solid cube, "
                  "I = m a^2/6); its box is the contact geometry (corners)")
    fixed_joint("cube_link", 0, 0, 0)

    r = SPHERE_R
    isph = 2.0 / 3.0 * SPHERE_MASS_KG * r * r
    link_inertial("sphere_link", SPHERE_MASS_KG, isph, isph, isph, '<sphere radius="%s"/>' % f(r),
                  "inflatable: thin Mylar shell, m = 4 pi r^2 t rho = %s kg (t = %s m, rho = %s kg/m^3), "
                  "I = 2/3 m r^2" % (f(SPHERE_MASS_KG), f(MEMBRANE_THICKNESS_M), f(MYLAR_DENSITY_KGM3)))
    fixed_joint("sphere_link", 0, 0, SPHERE_CENTRE_Z_M)

    cx, cy, cz = CHIP_SIZE_M
    ix, iy, iz = box_inertia(CHIP_MASS_KG, cx, cy, cz)
    link_inertial("chip_link", CHIP_MASS_KG, ix, iy, iz, '<box size="%s %s %s"/>' % (f(cx), f(cy), f(cz)),
                  "MEMS cold-gas thruster chip under the cube's bottom face (ASSUMED 80x80x1 mm plate)")
    fixed_joint("chip_link", 0, 0, CHIP_CENTRE_Z_M)

    for i, (nm, x, y) in enumerate(NOZZLES):
        w('  <!-- nozzle_%d (%s): moment arm %s m; frame z = thrust direction on the robot (base_link +z) -->'
          % (i, nm, f(max(abs(x), abs(y)))))
        w('  <link name="%snozzle_%d"/>' % (P, i))
        fixed_joint("nozzle_%d" % i, x, y, NOZZLE_Z_M)

    wt = WHEEL_J_TRANSVERSE_KGM2
    link_inertial("wheel_link", WHEEL_ROTOR_MASS_KG, wt, wt, WHEEL_J_AXIAL_KGM2,
                  '<cylinder radius="%s" length="%s"/>' % (f(WHEEL_RADIUS_M), f(WHEEL_WIDTH_M)),
                  "reaction wheel rotor about base_link +z: axial inertia %s kg m^2 (paper), mass ASSUMED %s kg"
                  % (f(WHEEL_J_AXIAL_KGM2), f(WHEEL_ROTOR_MASS_KG)))
    wmax = WHEEL_MAX_RPM * 2.0 * math.pi / 60.0
    w('  <!-- wheel joint: velocity limit = %s rpm (paper); effort limit ASSUMED %s N m -->'
      % (f(WHEEL_MAX_RPM), f(WHEEL_TORQUE_LIMIT_NM)))
    w('  <joint name="%swheel_joint" type="continuous">' % P)
    w('    <parent link="%sbase_link"/>' % P)
    w('    <child link="%swheel_link"/>' % P)
    w('    <origin xyz="%s" rpy="0 0 0"/>' % xyz(0, 0, WHEEL_CENTRE_Z_M))
    w('    <axis xyz="0 0 1"/>')
    w('    <limit effort="%s" velocity="%s"/>' % (f(WHEEL_TORQUE_LIMIT_NM), f(wmax)))
    w('  </joint>')

    bx, by, bz = CAMERA_BOX_M
    ix, iy, iz = box_inertia(CAMERA_MASS_KG, bx, by, bz)
    for side, sy in (("left", +0.5 * CAMERA_BASELINE_M), ("right", -0.5 * CAMERA_BASELINE_M)):
        link_inertial("camera_%s_link" % side, CAMERA_MASS_KG, ix, iy, iz,
                      '<box size="%s %s %s"/>' % (f(bx), f(by), f(bz)),
                      "stereo camera %s on top of the sphere (ASSUMED mass/box); x = viewing direction" % side)
        fixed_joint("camera_%s_link" % side, 0, sy, CAMERA_CENTRE_Z_M)
        w('  <!-- optical frame (REP-103): z forward (= camera x), x right, y down -->')
        w('  <link name="%scamera_%s_optical_frame"/>' % (P, side))
        fixed_joint("camera_%s_optical_frame" % side, 0, 0, 0,
                    rpy="%s 0 %s" % (f(-math.pi / 2), f(-math.pi / 2)), parent="camera_%s_link" % side)
    w('</robot>')
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--prefix", default="", help="frame prefix, e.g. amigo_1/ (default: none)")
    ap.add_argument("-o", "--output", default="-", help="output file (default: stdout)")
    ap.add_argument("--summary", action="store_true", help="print mass, CoM height and parts, not URDF")
    args = ap.parse_args()
    if args.prefix and not all(c.isalnum() or c in "_/" for c in args.prefix):
        ap.error("--prefix may contain letters, digits, '_' and '/' only")
    if args.summary:
        print("total_mass_kg %.12g" % TOTAL_MASS_KG)
        print("com_above_cube_centre_m %.12g" % COM_Z_M)
        for n, m, z in PARTS:
            print("%-13s m=%.9g z_M=%.9g" % (n, m, z))
        return 0
    text = generate(args.prefix)
    if args.output == "-":
        sys.stdout.write(text)
    else:
        with open(args.output, "w") as fh:
            fh.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
