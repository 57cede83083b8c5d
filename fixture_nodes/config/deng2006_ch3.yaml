# Deng (2006) PhD thesis, Chapter 3 simulation example (Section 3.6): end milling
# of a step on the top face of a solid Al 7075-T6 block held by a 3-2-1 locator
# layout (L1-L6) and two side clamps (C1-C2).
# Sources: Table 3.1 (contacts), Table 3.2 (materials, friction), Table 3.4
# (machining conditions), Section 3.6.1 (fixture elements), Section 3.6.5
# (clamp forces). All values converted from the thesis' mm / GPa / MPa / rpm to SI.
# Frame: Table 3.1 gives the contacts "in the (xyz) frame" = workpiece CG frame;
# our `fixture` frame coincides with the initial CG frame, so the box is centred
# at the origin.
name: deng2006-ch3
description: >-
  Deng 2006, Chapter 3 step-milling example: 300 x 300 x 300 mm Al 7075-T6 block,
  3-2-1 locators + 2 side clamps, step 254 mm wide (20 passes x 12.7 mm) and
  150 mm deep (30 levels x 5 mm) cut along Y, 600 passes, ~43 % of the volume
  removed.

# Assumption: Z is vertical, up. The thesis mills the step on the "top surface",
# steps the tool "along the Z axis" between depth levels and puts the primary
# locators (L4-L6) on the face z = -150 mm, so -Z is down.
gravity: [0.0, 0.0, -9.81]            # [m/s^2] fixture frame

materials:
  # Table 3.2: workpiece Aluminum 7075-T6: 2700 kg/m^3, 70.3 GPa, 0.354, 500 MPa
  al7075_t6: {density: 2700.0, youngs_modulus: 70.3e9, poisson_ratio: 0.354, yield_strength: 500.0e6}
  # Table 3.2: fixture elements Hardened Steel: 201 GPa, 0.296 (density, yield not given)
  hardened_steel: {youngs_modulus: 201.0e9, poisson_ratio: 0.296}

workpiece:
  material: al7075_t6                 # Table 3.2
  # The dimension figure (Fig. 3.8) is lost. Assumption (per project reference
  # README): 300 x 300 x 300 mm block, CG at origin. Consistent with Table 3.1:
  # every contact coordinate has one component = +-150 mm, and with the 43 %
  # removal (254 x 150 x 300 / 300^3 = 42.3 %).
  shape: {box: {size: [0.3, 0.3, 0.3], center: [0.0, 0.0, 0.0]}}

friction: {static: 0.35}              # Table 3.2: static coefficient of friction 0.35

element_types:
  standard:
    material: hardened_steel          # Table 3.2
    tip_radius: 0.0198                # [m] Section 3.6.1: spherical tip radius 19.8 mm
    # Section 3.6.1: cylindrical body radius 20 mm (diameter 40 mm), length 30 mm
    body: {shape: cylinder, diameter: 0.04, length: 0.03}

elements:                             # contact index 1..8 = L1..L6, C1, C2 (Section 3.6.5)
  # Table 3.1 locators (mm -> m). Secondary datum x = -150 mm: inward normal +X.
  - {name: L1, role: locator, type: standard, position: [-0.15, -0.05, -0.05], normal: [1.0, 0.0, 0.0]}   # Table 3.1 (-150, -50, -50)
  - {name: L2, role: locator, type: standard, position: [-0.15, 0.05, -0.05], normal: [1.0, 0.0, 0.0]}    # Table 3.1 (-150, 50, -50)
  # Tertiary datum y = +150 mm: inward normal -Y.
  - {name: L3, role: locator, type: standard, position: [0.0, 0.15, -0.05], normal: [0.0, -1.0, 0.0]}     # Table 3.1 (0, 150, -50)
  # Primary datum z = -150 mm (bottom): inward normal +Z.
  - {name: L4, role: locator, type: standard, position: [-0.075, 0.075, -0.15], normal: [0.0, 0.0, 1.0]}  # Table 3.1 (-75, 75, -150)
  - {name: L5, role: locator, type: standard, position: [0.075, 0.075, -0.15], normal: [0.0, 0.0, 1.0]}   # Table 3.1 (75, 75, -150)
  - {name: L6, role: locator, type: standard, position: [0.0, -0.075, -0.15], normal: [0.0, 0.0, 1.0]}    # Table 3.1 (0, -75, -150)
  # Table 3.1 clamps. Nominal force = first-pass stable force (Section 3.6.5).
  # force_range: Section 3.6.5, clamp forces searched "in the range of 1,000 N
  # to 10,000 N" (used here as [min, rated max]).
  - {name: C1, role: clamp, type: standard, position: [0.15, 0.0, -0.05], normal: [-1.0, 0.0, 0.0],      # Table 3.1 (150, 0, -50)
     force: 7861.0, force_range: [1000.0, 10000.0]}                                                      # [N] Section 3.6.5
  - {name: C2, role: clamp, type: standard, position: [0.0, -0.15, -0.05], normal: [0.0, 1.0, 0.0],      # Table 3.1 (0, -150, -50); C2 pushes +Y (Sec. 3.6.5)
     force: 5527.0, force_range: [1000.0, 10000.0]}                                                      # [N] Section 3.6.5

sensors:
  # Assumption: the simulation example has no sensors in the thesis; the
  # dynamometer frame is aligned with the fixture frame (as in Ch. 4/5 where it
  # sits under the base plate).
  dynamometer: {frame_id: dynamometer, rotation_rpy: [0.0, 0.0, 0.0]}
  # Assumption: accelerometer on a side face (as in Ch. 5 experiments), here the
  # left face x = -150 mm at (y, z) = (0, 100) mm: outside the step (which spans
  # x in [-104, 150] mm, z in [0, 150] mm), so it stays on material for all 600
  # passes, and >= 150 mm from L1/L2. Axes aligned with the fixture frame.
  accelerometer: {frame_id: accelerometer, position: [-0.15, 0.0, 0.1], rotation_rpy: [0.0, 0.0, 0.0]}

operation:
  # Tool: Ch. 3 only states a 30 deg helix (Section 3.6.3). Assumption: the same
  # 25.4 mm, 4-flute end mill as the Ch. 4/5 experiments and Ch. 7 (Table 7.3
  # note), consistent with radial depth 12.7 mm = tool radius. Square end
  # (corner_radius 0) and 50.8 mm (2 in) flute length are assumptions; flute
  # length only has to exceed the 5 mm axial depth.
  tool: {id: em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508, corner_radius: 0.0, flutes: 4, helix_angle: 0.5235988}   # helix 30 deg (Sec. 3.6.3)
  spindle_speed: 261.7994             # [rad/s] Table 3.4: 2,500 rpm (2 revolutions = 0.048 s, Sec. 3.6.5)
  # Table 3.4 feed rate 100 mm/s -> 100 / (2500/60) = 2.4 mm/rev -> / 4 flutes
  # (assumed) = 0.6 mm/tooth.
  feed_per_tooth: 6.0e-4              # [m] derived from Table 3.4 feed rate 100 mm/s
  radial_depth: 0.0127                # [m] Table 3.4: 12.7 mm
  axial_depth: 0.005                  # [m] Table 3.4: 5 mm
  # Assumption: down (climb) milling with feed -Y. The thesis does not state the
  # mode or sign. With a 12.7 mm step-over and a 25.4 mm tool, pass i has its tool
  # axis at x = 150 - 12.7 (i - 1) mm, half outside the remaining material, which lies
  # on its -X side; with a clockwise spindle that is down milling when the feed is -Y.
  # The mechanistic force on the part is then largest along -X (into L1, L2) with a +Y
  # feed component pushing it against L3, as Section 3.6.5 describes.
  milling_mode: down
  feed_direction: [0.0, -1.0, 0.0]     # Section 3.6.1: passes along the Y axis (sign assumed)
  # Section 3.6.1: 30 depth levels x 20 passes per level = 600 passes in total;
  # "first pass" = pass 1, "last pass" = pass 600.
  passes: 600
  # Machining point M of the first pass (Fig. 3.5), assumption: tool axis on the
  # edge x = 150 mm (12.7 mm radial depth = tool radius), mid-length y = 0, tip at
  # z = 150 - 5 mm; M = centre of the engaged arc (immersion 90-180 deg, its middle
  # 45 deg between +feed (-Y) and -X, at r = 12.7 mm) at mid axial depth:
  # (150 - 9.0, 0 - 9.0, 147.5) mm.
  machining_point: [0.141, -0.009, 0.1475]   # [m]
  material_preset: al7075_t6_carbide         # thesis gives no coefficients; see milling.PRESETS
  # G54 program zero of the NC programs (config/programs/): the top face centre [m].
  work_offset: [0.0, 0.0, 0.15]
  # Section 3.6.5: stable clamp forces [C1, C2] in N.
  # (Unstable example, Fig. 3.14: first pass with [1646, 6082] N -> lift-off at L6,
  # macro-slip at L1, L2, C1.)
  clamp_forces_by_pass: {1: [7861.0, 5527.0], 600: [5546.0, 5055.0]}
  # Cutting force model: "ideal milling force model derived from [75]", helix
  # effect neglected (zero Z force); no cutting coefficients are given.

model:
  # Eq. 3.18 (P <= S_y pi a^2) with S_y = 500 MPa and a 20 mm steel tip on aluminium
  # allows only about 250 N per contact (mean Hertz pressure = S_y at P = 246 N), while the
  # thesis' own clamp forces are 1-8 kN (7,861 N gives 1.6 GPa mean pressure). The thesis
  # therefore cannot have enforced (3.18) as printed; it is off here and `fixture-cell
  # analyze` prints each contact's P / (S_y pi a^2) instead. Set true to enforce it.
  yield_limit: false
  criterion: thesis            # eq. 3.1 as written ('force': actual contact forces)
  damping_ratio: 0.0           # the thesis neglects damping (measured 3-9 %, Ch. 4-5)
