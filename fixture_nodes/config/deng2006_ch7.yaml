# Deng (2006) PhD thesis, Chapter 7 application example (Section 7.4): clamping
# force optimisation (bilevel, PSO) for end milling a step on the top face of an
# Al 7075-T6 block with a blind hole and four top grooves, held by a 3-2-1
# locator layout (L1-L6) and three clamps (C1-C3).
# Sources: Table 7.1 (contacts), Table 7.2 (materials, friction), Table 7.3
# (cutting conditions and tool), Table 7.4 (PSO bounds = clamp force range),
# Section 7.4.1 (workpiece, fixture elements, operation), Section 7.4.3 /
# Fig. 7.6 (optimal clamp forces). Converted from mm / GPa / MPa / rpm to SI.
name: deng2006-ch7
description: >-
  Deng 2006, Chapter 7 clamp-force optimisation example: 300 x 300 x 300 mm
  Al 7075-T6 block (blind hole 70 mm x 150 mm and four 30 mm semicircular top
  grooves not modelled), 3-2-1 locators + 3 clamps, step milling along Y,
  ~30 % of the volume removed; PSO-optimal clamp forces for the first and
  last pass from Section 7.4.3.

# Assumption: Z is vertical, up. The step is milled on the "top surface", the
# tool "travels down along the Z axis" to the next level, and the primary
# locators (L4-L6) are on the face z = -150 mm, so -Z is down.
gravity: [0.0, 0.0, -9.81]            # [m/s^2] fixture frame

materials:
  # Table 7.2: workpiece Aluminum 7075-T6: 2700 kg/m^3, 70.3 GPa, 0.354, 500 MPa
  al7075_t6: {density: 2700.0, youngs_modulus: 70.3e9, poisson_ratio: 0.354, yield_strength: 500.0e6}
  # Table 7.2: fixture elements Hardened Steel: 201 GPa, 0.296 (density, yield not given)
  hardened_steel: {youngs_modulus: 201.0e9, poisson_ratio: 0.296}

workpiece:
  material: al7075_t6                 # Table 7.2
  # The dimension figure (Fig. 7.3) is lost. Assumption: 300 x 300 x 300 mm
  # block centred at the Table 7.1 origin: L1/L2 (x = -150) and C1 (x = +150),
  # L3 (y = +150) and C2 (y = -150), L4-L6 (z = -150) and C3 (z = +150) fix
  # all six faces. Table 7.1 does not name its origin; the hole and grooves
  # (Sec. 7.4.1) make the true CG differ from the block centre, so the origin is
  # taken as the block's geometric centre.
  # NOT MODELLED (a box shape cannot hold them): blind hole, diameter 70 mm,
  # length 150 mm, from the left face (x = -150) to the centre on the y = z = 0
  # line; four semicircular grooves, diameter 30 mm, on the top face, symmetric
  # about the x axis (assumed to run parallel to X, none at y = 0, so C3 at
  # y = 0 sits on flat material). Together they remove ~1.0e6 mm^3 (~3.7 % of
  # the box: 72.9 kg box vs ~70.2 kg part); estimated true CG offset from the
  # box centre about (+1.7, 0, -2.3) mm (grooves taken 300 mm long along X).
  shape: {box: {size: [0.3, 0.3, 0.3], center: [0.0, 0.0, 0.0]}}

friction: {static: 0.35}              # Table 7.2: static coefficient of friction 0.35

element_types:
  standard:
    material: hardened_steel          # Table 7.2
    tip_radius: 0.0198                # [m] Section 7.4.1: spherical tip radius 19.8 mm
    # Section 7.4.1: cylindrical body radius 19.8 mm (diameter 39.6 mm), length 30 mm
    body: {shape: cylinder, diameter: 0.0396, length: 0.03}

elements:                             # contact index 1..9 = L1..L6, C1..C3
  # Table 7.1 locators (mm -> m). Secondary datum x = -150 mm: inward normal +X
  # (L1/L2 at y = +-120 mm clear the 35 mm-radius hole opening at y = z = 0).
  - {name: L1, role: locator, type: standard, position: [-0.15, -0.12, -0.015], normal: [1.0, 0.0, 0.0]}  # Table 7.1 (-150, -120, -15)
  - {name: L2, role: locator, type: standard, position: [-0.15, 0.12, -0.015], normal: [1.0, 0.0, 0.0]}   # Table 7.1 (-150, 120, -15)
  # Tertiary datum y = +150 mm: inward normal -Y.
  - {name: L3, role: locator, type: standard, position: [0.0, 0.15, -0.015], normal: [0.0, -1.0, 0.0]}    # Table 7.1 (0, 150, -15)
  # Primary datum z = -150 mm (bottom): inward normal +Z.
  - {name: L4, role: locator, type: standard, position: [-0.12, 0.12, -0.15], normal: [0.0, 0.0, 1.0]}    # Table 7.1 (-120, 120, -150)
  - {name: L5, role: locator, type: standard, position: [0.12, 0.12, -0.15], normal: [0.0, 0.0, 1.0]}     # Table 7.1 (120, 120, -150)
  - {name: L6, role: locator, type: standard, position: [0.0, -0.12, -0.15], normal: [0.0, 0.0, 1.0]}     # Table 7.1 (0, -120, -150)
  # Table 7.1 clamps. Nominal force = PSO-optimal first-pass force (Sec. 7.4.3,
  # Fig. 7.6a). force_range = PSO solution-space bounds, Table 7.4: 1,000-6,000 N.
  - {name: C1, role: clamp, type: standard, position: [0.15, 0.0, -0.015], normal: [-1.0, 0.0, 0.0],     # Table 7.1 (150, 0, -15), face x = +150
     force: 4144.0, force_range: [1000.0, 6000.0]}                                                       # [N] Sec. 7.4.3; Table 7.4
  - {name: C2, role: clamp, type: standard, position: [0.0, -0.15, -0.015], normal: [0.0, 1.0, 0.0],     # Table 7.1 (0, -150, -15), face y = -150
     force: 3860.1, force_range: [1000.0, 6000.0]}                                                       # [N] Sec. 7.4.3; Table 7.4
  - {name: C3, role: clamp, type: standard, position: [-0.1, 0.0, 0.15], normal: [0.0, 0.0, -1.0],       # Table 7.1 (-100, 0, 150), top face z = +150
     force: 3143.5, force_range: [1000.0, 6000.0]}                                                       # [N] Sec. 7.4.3; Table 7.4

sensors:
  # Assumption: the simulation example has no sensors in the thesis; the
  # dynamometer frame is aligned with the fixture frame.
  dynamometer: {frame_id: dynamometer, rotation_rpy: [0.0, 0.0, 0.0]}
  # Assumption: accelerometer on the left side face x = -150 mm at
  # (y, z) = (0, 100) mm: 65 mm above the hole axis (outside the 35 mm-radius
  # opening), away from L1/L2, and on the side opposite the step (which starts at
  # the right end and cannot reach the top clamp C3 at x = -100 mm).
  # Axes aligned with the fixture frame.
  accelerometer: {frame_id: accelerometer, position: [-0.15, 0.0, 0.1], rotation_rpy: [0.0, 0.0, 0.0]}

operation:
  # Table 7.3 note: HSS end mill, 25.4 mm, 4-flute, 30 deg helix.
  # Square end (corner_radius 0) and 50.8 mm (2 in) flute length are
  # assumptions; flute length only has to exceed the 5 mm axial depth.
  tool: {id: hss-em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508, corner_radius: 0.0, flutes: 4, helix_angle: 0.5235988}   # Table 7.3
  spindle_speed: 680.6784             # [rad/s] Table 7.3: 6,500 rpm (tooth passing 433.33 Hz, Sec. 7.4.3)
  # Table 7.3 feed rate 100 mm/s -> 100 / (6500/60) = 0.9231 mm/rev -> / 4 flutes
  # = 0.23077 mm/tooth.
  feed_per_tooth: 2.3076923e-4        # [m] derived from Table 7.3 feed rate 100 mm/s
  radial_depth: 0.0127                # [m] Table 7.3: 12.7 mm
  axial_depth: 0.005                  # [m] Table 7.3: 5 mm
  # Assumption: down (climb) milling with feed -Y, as in Ch. 3 (same layout
  # type, first pass at the right (+X) end, passes along Y, material on the -X side
  # of the tool); the thesis states neither the mode nor the sign.
  milling_mode: down
  feed_direction: [0.0, -1.0, 0.0]     # Section 7.4.1: tool travels along the Y axis (sign assumed)
  # passes: not given (step dimensions were in the lost Fig. 7.3b), omitted.
  # Machining point M of the first pass (Fig. 3.5), assumption: tool axis on the
  # edge x = 150 mm (12.7 mm radial depth = tool radius), mid-length y = 0, tip at
  # z = 150 - 5 mm; M = centre of the engaged arc (immersion 90-180 deg, its middle
  # 45 deg between +feed (-Y) and -X, at r = 12.7 mm) at mid axial depth:
  # (150 - 9.0, 0 - 9.0, 147.5) mm.
  machining_point: [0.141, -0.009, 0.1475]   # [m]
  material_preset: al7075_t6_carbide         # thesis gives no coefficients; see milling.PRESETS
  # PSO-optimal clamp forces [C1, C2, C3] in N (Sec. 7.4.3, Fig. 7.6):
  #   first pass: [4144.0, 3860.1, 3143.5]  (lowest natural frequency 454.90 Hz)
  #   last pass (after ~30 % removal): [1523.7, 1837.5, 1191.4]  (502.39 Hz)
  # Only pass 1 can be keyed: the number of the last pass is unknown.
  clamp_forces_by_pass: {1: [4144.0, 3860.1, 3143.5]}
  # PSO parameters (Table 7.4): dimension 3; bounds 1000-6000 N; population 30;
  # inertia weight w 0.4~0.9; c1 = c2 = 1.0; stop at maxIt = 50 or m = 8
  # consecutive iterations without considerable improvement. Converged in 21
  # (first pass) and 16 (last pass) iterations.
  # Cutting force model: the Ch. 3 model derived from [75]; no cutting
  # coefficients are given.

model:
  # Eq. 3.18 (P <= S_y pi a^2) with S_y = 500 MPa and a 20 mm steel tip on aluminium
  # allows only about 250 N per contact (mean Hertz pressure = S_y at P = 246 N), while the
  # thesis' own clamp forces are 1-8 kN (7,861 N gives 1.6 GPa mean pressure). The thesis
  # therefore cannot have enforced (3.18) as printed; it is off here and `fixture-cell
  # analyze` prints each contact's P / (S_y pi a^2) instead. Set true to enforce it.
  yield_limit: false
  criterion: thesis            # eq. 3.1 as written ('force': actual contact forces)
  damping_ratio: 0.0           # the thesis neglects damping (measured 3-9 %, Ch. 4-5)
