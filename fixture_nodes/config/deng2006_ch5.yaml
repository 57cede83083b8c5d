# Deng (2006) PhD thesis, Chapter 5 pocketing experiment (Sections 5.2-5.5): a pocket
# milled in the centre of the top face of an Al 6061 block held by a 3-2-1 locator layout
# (L1-L6) and two hydraulic side clamps (C1-C2); the example of the MRE0..MRE5 study
# (Table 5.5) and of the FE workpiece compliance (Section 5.4).
# Sources: Table 5.1 (workpiece, pocket, cutting conditions, clamping), Table 5.2
# (materials, friction), Section 5.2 (fixture elements, tool, sampling), Section 5.5
# (clamp force ~900 N, workpiece weight ~40 N). All values converted to SI.
# The layout table (Table 5.3) and the setup figures are lost: the contact positions
# below are assumptions (a plain 3-2-1 layout with the side contacts on the pocket
# walls), stated per line.
name: deng2006-ch5
description: >-
  Deng 2006, Chapter 5 pocketing example: 127 x 152.4 x 76.2 mm Al 6061 block, 3-2-1
  locators + 2 side clamps at ~900 N (1,200 psi), pocket 88.9 x 114.3 x 63.5 mm in 25
  levels of 2.54 mm, ~43 % of the volume removed. Layout assumed (Table 5.3 is lost).

gravity: [0.0, 0.0, -9.81]            # [m/s^2] Z up; primary locators on the bottom face

materials:
  # Table 5.2: workpiece Al-6061: 2700 kg/m^3, 70 GPa, 0.33, yield 270 MPa
  al6061: {density: 2700.0, youngs_modulus: 70.0e9, poisson_ratio: 0.33, yield_strength: 270.0e6}
  # Table 5.2: fixture elements hardened steel: 200 GPa, 0.285
  hardened_steel: {youngs_modulus: 200.0e9, poisson_ratio: 0.285}

workpiece:
  material: al6061                    # Table 5.2
  # Table 5.1: 127 (length, X) x 152.4 (width, Y) x 76.2 (height, Z) mm, CG at the origin.
  # 3.95 kg, 38.8 N: the "about 40 N" of Section 5.5.
  shape: {box: {size: [0.127, 0.1524, 0.0762], center: [0.0, 0.0, 0.0]}}

friction: {static: 0.375}             # Table 5.2 (measured)

element_types:
  standard:
    material: hardened_steel          # Table 5.2
    # Section 5.2: spherical tip radius 19.81 mm (or 34.93 mm); hexagonal body with
    # inscribed radius 6.35 mm, height 10.31 mm, modelled as a cylinder of 12.7 mm
    # diameter (the inscribed circle: the stiffer hexagon is within 10 %).
    tip_radius: 0.01981
    body: {shape: cylinder, diameter: 0.0127, length: 0.01031}

elements:
  # Assumed layout (Table 5.3 lost). Primary datum: bottom face z = -38.1 mm, normal +Z.
  - {name: L1, role: locator, type: standard, position: [-0.045, -0.055, -0.0381], normal: [0.0, 0.0, 1.0]}
  - {name: L2, role: locator, type: standard, position: [0.045, -0.055, -0.0381], normal: [0.0, 0.0, 1.0]}
  - {name: L3, role: locator, type: standard, position: [0.0, 0.055, -0.0381], normal: [0.0, 0.0, 1.0]}
  # Secondary datum: face y = -76.2 mm, normal +Y, 10 mm below mid-height: on the wall
  # that the pocket (bottom at z = -25.4 mm) thins to 19.05 mm.
  - {name: L4, role: locator, type: standard, position: [-0.04, -0.0762, -0.01], normal: [0.0, 1.0, 0.0]}
  - {name: L5, role: locator, type: standard, position: [0.04, -0.0762, -0.01], normal: [0.0, 1.0, 0.0]}
  # Tertiary datum: face x = -63.5 mm, normal +X.
  - {name: L6, role: locator, type: standard, position: [-0.0635, 0.0, -0.01], normal: [1.0, 0.0, 0.0]}
  # Two side clamps opposite the secondary and tertiary datums. Table 5.1: 1,200 psi on
  # the hand pump; Section 5.5: "the clamping force is around 900 N".
  # force_range: assumption (pump calibration of Appendix A.2 not reproduced).
  - {name: C1, role: clamp, type: standard, position: [0.0, 0.0762, -0.01], normal: [0.0, -1.0, 0.0],
     force: 900.0, force_range: [100.0, 3000.0]}
  - {name: C2, role: clamp, type: standard, position: [0.0635, 0.0, -0.01], normal: [-1.0, 0.0, 0.0],
     force: 900.0, force_range: [100.0, 3000.0]}

sensors:
  dynamometer: {frame_id: dynamometer, rotation_rpy: [0.0, 0.0, 0.0]}   # under the base plate
  # Section 5.2: accelerometer "on a side face"; assumed on x = +63.5 mm beside C2,
  # axes aligned with the fixture frame.
  accelerometer: {frame_id: accelerometer, position: [0.0635, 0.04, 0.0], rotation_rpy: [0.0, 0.0, 0.0]}

operation:
  # Table 5.1 note: HSS end mill, 25.4 mm, 4-flute, 30 deg helix (square end and 50.8 mm
  # flute length assumed).
  tool: {id: hss-em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508, corner_radius: 0.0, flutes: 4, helix_angle: 0.5235988}
  spindle_speed: 523.5988             # [rad/s] Table 5.1: 5,000 rpm
  feed_per_tooth: 2.54e-5             # [m] Table 5.1: 0.508 m/min / (5,000 rpm x 4 flutes)
  radial_depth: 0.0127                # [m] Table 5.1: 12.7 mm (6.35 mm first/last pass)
  axial_depth: 0.00254                # [m] Table 5.1: 2.54 mm per level
  milling_mode: down
  feed_direction: [1.0, 0.0, 0.0]     # straight passes along X (assumed)
  # Machining point of the first straight pass of level 1 (tool axis at y = -44.45 mm,
  # engaged arc centre ~9 mm from the axis, mid axial depth).
  machining_point: [0.0, -0.0535, 0.03683]   # [m]
  # The thesis gives no coefficients, and HSS values for Al 6061 are not at hand: the
  # carbide preset is used (forces are an input measured by the dynamometer anyway).
  material_preset: al6061_t6_carbide
  # G54 program zero of the NC programs (config/programs/): the top face centre [m].
  work_offset: [0.0, 0.0, 0.0381]

model:
  # Eq. 3.18 with S_y = 270 MPa allows ~40 N per contact, far below the 900 N clamps
  # the experiment used: off, as in the other examples (docs/mechanics.md).
  yield_limit: false
  criterion: thesis
  damping_ratio: 0.04          # the Ch. 4/5 modal tests measured 3-9 %
