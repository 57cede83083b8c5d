# Deng (2006) PhD thesis, Chapter 6 numerical example (Section 6.3): end milling
# of a slot on the top face of a prismatic Al 7075-T6 workpiece held by a 3-2-1
# locator layout (L1-L6) and four clamps (C1-C4); fixture layout #1.
# Sources: Table 6.1 (materials), Table 6.2 (machining conditions and tool),
# Table 6.3 (study variables: spindle speed, mu_s, clamp force), Table 6.4
# (contacts, layout #1), Section 6.3.1 (fixture elements, operation).
# All values converted from the thesis' mm / GPa / MPa / rpm to SI.
# This file holds the Table 6.3 "variation 1" values (SS 12,000 rpm,
# mu_s 0.25, Fc 3,000 N) = Table 6.5 case #1 (layout #1);
# the alternatives (variation 2) are given in comments.
name: deng2006-ch6-layout1
description: >-
  Deng 2006, Chapter 6 slot-milling example, fixture layout #1 (Table 6.4):
  300 x 300 x 100 mm Al 7075-T6 prismatic workpiece (dimensions assumed, see
  comments), 3-2-1 locators + 4 clamps, slot removing 26.58 % of the volume.
  Table 6.5 case #1 parameters (12,000 rpm, mu_s 0.25, Fc 3,000 N per clamp).

# Assumption: Z is vertical, up. The slot is milled on the "top face", the tool
# moves "along the -Z axis" to the next depth level, and the primary locators
# (L1-L3) are on the lowest face z = -60 mm, so -Z is down.
gravity: [0.0, 0.0, -9.81]            # [m/s^2] fixture frame

materials:
  # Table 6.1: workpiece Aluminum 7075-T6: 2700 kg/m^3, 70.3 GPa, 0.354, 500 MPa
  al7075_t6: {density: 2700.0, youngs_modulus: 70.3e9, poisson_ratio: 0.354, yield_strength: 500.0e6}
  # Table 6.1: fixture elements Hardened Steel: 201 GPa, 0.296 (density, yield not given)
  hardened_steel: {youngs_modulus: 201.0e9, poisson_ratio: 0.296}

workpiece:
  material: al7075_t6                 # Table 6.1
  # The dimension figure (Fig. 6.2) is lost. Assumption: a 300 x 300 x 100 mm
  # box spanning x in [-150, 150], y in [-150, 150], z in [-60, 40] mm in the
  # Table 6.4 coordinates: L4/L5 (x = -150) and C1 (x = +150) fix the X extent,
  # L6 (y = +150) and C2 (y = -150) the Y extent, L1-L3 (z = -60, primary
  # datum) and C3/C4 (z = +40, top clamps) the Z extent. Table 6.4 does not
  # name its origin; these faces are not symmetric about z = 0, so the origin of
  # Table 6.4 is NOT the CG of this box: the box centre is put at z = -10 mm so
  # that every contact lies on a face (the box CG is therefore at
  # [0, 0, -0.01] m in the fixture frame, not at its origin).
  shape: {box: {size: [0.3, 0.3, 0.1], center: [0.0, 0.0, -0.01]}}

# Table 6.3 variation 1: mu_s = 0.25 (variation 2: 0.35; Table 6.6 sensitivity
# levels 0.315, 0.3325, 0.35, 0.3675, 0.385).
friction: {static: 0.25}

element_types:
  standard:
    material: hardened_steel          # Table 6.1
    tip_radius: 0.020                 # [m] Section 6.3.1: spherical tip radius 20 mm
    # Section 6.3.1: cylindrical body radius 20 mm (diameter 40 mm), length 30 mm
    body: {shape: cylinder, diameter: 0.04, length: 0.03}

elements:                             # contact index 1..10 = L1..L6, C1..C4 (Sec. 6.3.2: 10th contact = C4)
  # Table 6.4 layout #1 locators (mm -> m).
  # Primary datum z = -60 mm (bottom): inward normal +Z.
  - {name: L1, role: locator, type: standard, position: [-0.135, 0.135, -0.06], normal: [0.0, 0.0, 1.0]}   # Table 6.4 L#1 (-135, 135, -60)
  - {name: L2, role: locator, type: standard, position: [0.135, 0.135, -0.06], normal: [0.0, 0.0, 1.0]}    # Table 6.4 L#1 (135, 135, -60)
  - {name: L3, role: locator, type: standard, position: [0.0, -0.135, -0.06], normal: [0.0, 0.0, 1.0]}     # Table 6.4 L#1 (0, -135, -60)
  # Secondary datum x = -150 mm: inward normal +X.
  - {name: L4, role: locator, type: standard, position: [-0.15, -0.135, 0.0], normal: [1.0, 0.0, 0.0]}     # Table 6.4 L#1 (-150, -135, 0)
  - {name: L5, role: locator, type: standard, position: [-0.15, 0.135, 0.0], normal: [1.0, 0.0, 0.0]}      # Table 6.4 L#1 (-150, 135, 0)
  # Tertiary datum y = +150 mm: inward normal -Y (L6 identical in both layouts).
  - {name: L6, role: locator, type: standard, position: [0.0, 0.15, -0.02], normal: [0.0, -1.0, 0.0]}      # Table 6.4 (0, 150, -20)
  # Table 6.4 clamps (identical in both layouts). Table 6.3 variation 1:
  # Fc = 3,000 N, all clamps equal (variation 2: 5,000 N).
  # force_range: assumption, the thesis gives no clamp rating for Ch. 6;
  # [1,000, 10,000] N = the Ch. 3 search range (Sec. 3.6.5), covers both levels.
  - {name: C1, role: clamp, type: standard, position: [0.15, 0.0, -0.02], normal: [-1.0, 0.0, 0.0],      # Table 6.4 (150, 0, -20), face x = +150
     force: 3000.0, force_range: [1000.0, 10000.0]}                                                      # [N] Table 6.3 var. 1 (alt. 5000)
  - {name: C2, role: clamp, type: standard, position: [0.0, -0.15, -0.02], normal: [0.0, 1.0, 0.0],      # Table 6.4 (0, -150, -20), face y = -150
     force: 3000.0, force_range: [1000.0, 10000.0]}                                                      # [N] Table 6.3 var. 1 (alt. 5000)
  - {name: C3, role: clamp, type: standard, position: [-0.13, 0.0, 0.04], normal: [0.0, 0.0, -1.0],      # Table 6.4 (-130, 0, 40), top face z = +40
     force: 3000.0, force_range: [1000.0, 10000.0]}                                                      # [N] Table 6.3 var. 1 (alt. 5000)
  - {name: C4, role: clamp, type: standard, position: [0.13, 0.0, 0.04], normal: [0.0, 0.0, -1.0],       # Table 6.4 (130, 0, 40), top face z = +40
     force: 3000.0, force_range: [1000.0, 10000.0]}                                                      # [N] Table 6.3 var. 1 (alt. 5000)

sensors:
  # Assumption: the simulation example has no sensors in the thesis; the
  # dynamometer frame is aligned with the fixture frame.
  dynamometer: {frame_id: dynamometer, rotation_rpy: [0.0, 0.0, 0.0]}
  # Assumption: accelerometer on the side face x = +150 mm at (y, z) = (100, 0) mm,
  # i.e. on a side face (as in the Ch. 5 experiments), below the top face where
  # the slot is cut (the slot lies between the top clamps C3/C4 at x = -/+130 mm)
  # and ~102 mm from C1. Axes aligned with the fixture frame.
  accelerometer: {frame_id: accelerometer, position: [0.15, 0.1, 0.0], rotation_rpy: [0.0, 0.0, 0.0]}

operation:
  # Table 6.2 note: carbide end mill, 25.4 mm, 3-flute, 30 deg helix.
  # Square end (corner_radius 0) and 50.8 mm (2 in) flute length are
  # assumptions; flute length only has to exceed the 5 mm axial depth.
  tool: {id: carbide-em-25.4mm-3fl-30deg, diameter: 0.0254, flute_length: 0.0508, corner_radius: 0.0, flutes: 3, helix_angle: 0.5235988}   # Table 6.2
  # Table 6.3 variation 1: 12,000 rpm = 1256.637 rad/s
  # (variation 2: 15,000 rpm = 1570.796 rad/s). Tooth passing frequency
  # (Eq. 6.1): 600 Hz at 12,000 rpm, 750 Hz at 15,000 rpm.
  spindle_speed: 1256.637             # [rad/s] Table 6.3 var. 1 (12,000 rpm)
  feed_per_tooth: 1.6666667e-4        # [m] Table 6.2: feed 0.5 mm/rev / 3 flutes
  radial_depth: 0.0127                # [m] Table 6.2: 12.7 mm
  axial_depth: 0.005                  # [m] Table 6.2: 5 mm
  # Assumption: down (climb) milling with feed +Y, as in Ch. 3. Section 6.3.1
  # says only that each pass is "a straight pass along the Y axis", starting at
  # the +X end of the slot and stepping along -X; with a clockwise spindle and
  # the uncut material on the -X side of the tool, feed +Y is climb milling
  # (the first pass of a slot is full immersion).
  # Machining point M, assumption: tool axis on the workpiece centre line
  # (x = 0, y = 0), tip 5 mm below the top face z = 40 mm; M = centre of the
  # engaged arc at mid axial depth.
  machining_point: [0.009, 0.009, 0.0375]    # [m]
  material_preset: al7075_t6_carbide         # thesis gives no coefficients; see milling.PRESETS
  # G54 program zero of the NC programs (config/programs/): the top face centre [m].
  work_offset: [0.0, 0.0, 0.04]
  milling_mode: down
  feed_direction: [0.0, 1.0, 0.0]     # Section 6.3.1: passes along Y (sign assumed)
  # passes: not given in the thesis (omitted). Clamp forces are constant over
  # the operation (Table 6.3), so clamp_forces_by_pass is omitted.
  # Cutting force model: the Ch. 3 model derived from [75]; spindle speed does
  # not enter it (Sec. 6.3.1); no cutting coefficients are given.

model:
  # Eq. 3.18 (P <= S_y pi a^2) with S_y = 500 MPa and a 20 mm steel tip on aluminium
  # allows only about 250 N per contact (mean Hertz pressure = S_y at P = 246 N), while the
  # thesis' own clamp forces are 1-8 kN (7,861 N gives 1.6 GPa mean pressure). The thesis
  # therefore cannot have enforced (3.18) as printed; it is off here and `fixture-cell
  # analyze` prints each contact's P / (S_y pi a^2) instead. Set true to enforce it.
  yield_limit: false
  criterion: thesis            # eq. 3.1 as written ('force': actual contact forces)
  damping_ratio: 0.0           # the thesis neglects damping (measured 3-9 %, Ch. 4-5)
