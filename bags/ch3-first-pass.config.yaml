# Fixture config of the synthetic scenario 'ch3-first-pass', written by fixture-cell synth from
# fixture_nodes/config/deng2006_ch3.yaml: the physical values of the simulated cell
# (friction, clamp forces at the start, the modal damping of the truth).
name: deng2006-ch3-ch3-first-pass
description: 'Deng 2006, Chapter 3 step-milling example: 300 x 300 x 300 mm Al 7075-T6 block, 3-2-1 locators
  + 2 side clamps, step 254 mm wide (20 passes x 12.7 mm) and 150 mm deep (30 levels x 5 mm) cut along
  Y, 600 passes, ~43 % of the volume removed.'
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
      - 0.3
      center:
      - 0.0
      - 0.0
      - 0.0
friction:
  static: 0.35
element_types:
  standard:
    material: hardened_steel
    tip_radius: 0.0198
    body:
      shape: cylinder
      diameter: 0.04
      length: 0.03
elements:
- name: L1
  role: locator
  type: standard
  position:
  - -0.15
  - -0.05
  - -0.05
  normal:
  - 1.0
  - 0.0
  - 0.0
- name: L2
  role: locator
  type: standard
  position:
  - -0.15
  - 0.05
  - -0.05
  normal:
  - 1.0
  - 0.0
  - 0.0
- name: L3
  role: locator
  type: standard
  position:
  - 0.0
  - 0.15
  - -0.05
  normal:
  - 0.0
  - -1.0
  - 0.0
- name: L4
  role: locator
  type: standard
  position:
  - -0.075
  - 0.075
  - -0.15
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: L5
  role: locator
  type: standard
  position:
  - 0.075
  - 0.075
  - -0.15
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: L6
  role: locator
  type: standard
  position:
  - 0.0
  - -0.075
  - -0.15
  normal:
  - 0.0
  - 0.0
  - 1.0
- name: C1
  role: clamp
  type: standard
  position:
  - 0.15
  - 0.0
  - -0.05
  normal:
  - -1.0
  - 0.0
  - 0.0
  force: 7861.0
  force_range:
  - 1000.0
  - 10000.0
- name: C2
  role: clamp
  type: standard
  position:
  - 0.0
  - -0.15
  - -0.05
  normal:
  - 0.0
  - 1.0
  - 0.0
  force: 5527.0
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
    - -0.15
    - 0.0
    - 0.1
    rotation_rpy:
    - 0.0
    - 0.0
    - 0.0
operation:
  tool:
    id: em-25.4mm-4fl-30deg
    diameter: 0.0254
    flute_length: 0.0508
    corner_radius: 0.0
    flutes: 4
    helix_angle: 0.5235988
  spindle_speed: 261.7994
  feed_per_tooth: 0.0006
  radial_depth: 0.0127
  axial_depth: 0.005
  milling_mode: down
  feed_direction:
  - 0.0
  - -1.0
  - 0.0
  passes: 600
  machining_point:
  - 0.141
  - -0.009
  - 0.1475
  material_preset: al7075_t6_carbide
  work_offset:
  - 0.0
  - 0.0
  - 0.15
  clamp_forces_by_pass:
    1:
    - 7861.0
    - 5527.0
    600:
    - 5546.0
    - 5055.0
model:
  yield_limit: false
  criterion: thesis
  damping_ratio: 0.04
