# Fixture config of the synthetic scenario 'stable', written by fixture-cell synth from
# fixture_nodes/config/deng2006_ch6_layout1.yaml: the physical values of the simulated cell
# (friction, clamp forces at the start, the modal damping of the truth).
name: deng2006-ch6-layout1-stable
description: 'Deng 2006, Chapter 6 slot-milling example, fixture layout #1 (Table 6.4): 300 x 300 x 100
  mm Al 7075-T6 prismatic workpiece (dimensions assumed, see comments), 3-2-1 locators + 4 clamps, slot
  removing 26.58 % of the volume. Table 6.5 case #1 parameters (12,000 rpm, mu_s 0.25, Fc 3,000 N per
  clamp).'
gravity:
- 0.0
- 0.0
- -9.81
materials:
  al7075_t6:
    density: 2700.0
    youngs_modulus: 70300000000.0
    poisson_ratio: 0.354
    yield_strength: 500000000.0
  hardened_steel:
    youngs_modulus: 201000000000.0
    poisson_ratio: 0.296
workpiece:
  material: al7075_t6
  shape:
    box:
      size:
      - 0.3
      - 0.3
      - 0.1
      center:
      - 0.0
      - 0.0
      - -0.01
friction:
  static: 0.25
element_types:
  standard:
    material: hardened_steel
    tip_radius: 0.02
    body:
      shape: cylinder
      diameter: 0.04
      length: 0.03
elements:
- name: L1
  role: locator
  type: standard
  position:
  - -0.135
  - 0.135
  - -0.06
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: L2
  role: locator
  type: standard
  position:
  - 0.135
  - 0.135
  - -0.06
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: L3
  role: locator
  type: standard
  position:
  - 0.0
  - -0.135
  - -0.06
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: L4
  role: locator
  type: standard
  position:
  - -0.15
  - -0.135
  - 0.0
  normal:
  - 1.0
  - 0.0
  - 0.0
- name: L5
  role: locator
  type: standard
  position:
  - -0.15
  - 0.135
  - 0.0
  normal:
  - 1.0
  - 0.0
  - 0.0
- name: L6
  role: locator
  type: standard
  position:
  - 0.0
  - 0.15
  - -0.02
  normal:
  - 0.0
  - -1.0
  - 0.0
- name: C1
  role: clamp
  type: standard
  position:
  - 0.15
  - 0.0
  - -0.02
  normal:
  - -1.0
  - 0.0
  - 0.0
  force: 8000.0
  force_range:
  - 1000.0
  - 10000.0
- name: C2
  role: clamp
  type: standard
  position:
  - 0.0
  - -0.15
  - -0.02
  normal:
  - 0.0
  - 1.0
  - 0.0
  force: 8000.0
  force_range:
  - 1000.0
  - 10000.0
- name: C3
  role: clamp
  type: standard
  position:
  - -0.13
  - 0.0
  - 0.04
  normal:
  - 0.0
  - 0.0
  - -1.0
  force: 8000.0
  force_range:
  - 1000.0
  - 10000.0
- name: C4
  role: clamp
  type: standard
  position:
  - 0.13
  - 0.0
  - 0.04
  normal:
  - 0.0
  - 0.0
  - -1.0
  force: 8000.0
  force_range:
  - 1000.0
  - 10000.0
sensors:
  dynamometer:
    frame_id: dynamometer
    rotation_rpy:
    - 0.0
    - 0.0
    - 0.0
  accelerometer:
    frame_id: accelerometer
    position:
    - 0.15
    - 0.1
    - 0.0
    rotation_rpy:
    - 0.0
    - 0.0
    - 0.0
operation:
  tool:
    id: carbide-em-25.4mm-3fl-30deg
    diameter: 0.0254
    flute_length: 0.0508
    corner_radius: 0.0
    flutes: 3
    helix_angle: 0.5235988
  spindle_speed: 1256.637
  feed_per_tooth: 0.00016666667
  radial_depth: 0.0127
  axial_depth: 0.005
  machining_point:
  - 0.009
  - 0.009
  - 0.0375
  material_preset: al7075_t6_carbide
  work_offset:
  - 0.0
  - 0.0
  - 0.04
  milling_mode: down
  feed_direction:
  - 0.0
  - 1.0
  - 0.0
model:
  yield_limit: false
  criterion: thesis
  damping_ratio: 0.04
