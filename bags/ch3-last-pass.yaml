schema: fixture-cell/synth/1
scenario: ch3-last-pass
description: Ch. 3 step milling, pass 600 on the cut part, thesis clamp forces 5546/5055 N
bag: ch3-last-pass
config: ch3-last-pass.config.yaml
config_source: fixture_nodes/config/deng2006_ch3.yaml
config_name: deng2006-ch3
seed: 0
start_stamp_ns: 1700000000000000000
duration_s: 1.5
clamp_forces_N:
  C1: 5546.0
  C2: 5055.0
clamp_force_ramp: null
friction: 0.35
operation:
  path: step
  pass_index: 600
  tool:
    id: em-25.4mm-4fl-30deg
    diameter: 0.0254
    flute_length: 0.0508
    corner_radius: 0.0
    flutes: 4
    helix_angle: 0.5235988
  spindle_speed_rad_s: 261.7994
  spindle_speed_rpm: 2500.000116509541
  feed_per_tooth_m: 0.0006
  feed_rate_m_s: 0.10000000466038163
  feed_step: null
  radial_depth_m: 0.0127
  axial_depth_m: 0.005
  milling_mode: down
  feed_direction:
  - 0.0
  - -1.0
  - 0.0
  coefficients: Budak, Altintas & Armarego 1996 (Al7075-T6, carbide)
  runout_m: 1.5e-05
  runout_angle_rad: 0.3
  machining_point_offset_m:
  - -0.008980256121069152
  - -0.008980256121069154
  - 0.0025
  tool_tip_at_start_m:
  - -0.09129999999999999
  - 0.1677
  - 0.0
  lead_in_s: 0.04999999766980923
  entry_s: 0.1269999940813156
  full_engagement_from_s: 0.17699999175112482
  path_time_at_bag_start_s: 2613.3304344744465
  torque_reference: machining point M = tool tip + machining_point_offset_m
mass_properties:
  mass_kg: 42.0904350000006
  center_of_mass_m:
  - -0.016983089572488116
  - 0.0
  - -0.05498746716445112
  inertia_kg_m2:
  - 0.5037056450137738
  - 1.1315830779725425e-20
  - 0.0925542323035862
  - 1.1315830779725425e-20
  - 0.5408840937780366
  - 0.0
  - 0.0925542323035862
  - 0.0
  - 0.6685349737642597
topics:
  /tf_static:
    count: 1
  /cell/tool/path:
    count: 1
  /cell/dynamometer/wrench_batch:
    count: 150
  /cell/accelerometer/accel_batch:
    count: 150
  /cell/tool/position:
    count: 375
  /cell/clamps/state:
    count: 15
sample_rates_Hz:
  wrench_batch: 10000.0
  accel_batch: 10000.0
  batch_samples: 100
  tool_position: 250.0
  clamp_state: 10.0
frames:
  wrench_batch: dynamometer
  accel_batch: accelerometer
  tool_position: fixture
noise:
  force_sigma_N: 25.446072069020484
  torque_sigma_N_m: 0.11852157850087583
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 1.1083884781515096
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - -0.02443270167591179
  - 0.24461142397735045
  - -0.001866165570399203
  tool_position: none
  clamp_state: none
truth_model:
  contacts: unilateral Hertz + element spring in series; Mindlin tangential spring with Coulomb cap (stick/slip)
  clamp_model: hydraulic
  damping: modal
  damping_ratio: 0.04
  integrator: velocity Verlet with friction return mapping
  internal_step_s: 1.0e-05
  slip_threshold_m: 2.0e-05
  natural_frequencies_Hz:
  - 472.49914529875014
  - 488.89788183829126
  - 563.5209479205051
  - 571.0456003735337
  - 601.8894566107095
  - 654.0312613678317
  runout_m: 1.5e-05
  workpiece_compliance: rigid part
ground_truth:
  stable: false
  first_liftoff:
    contact: L5
    time_s: 0.13334
  first_slip:
    contact: L5
    time_s: 0.10302
  events:
  - contact: L5
    kind: slip
    time_s: 0.10302
    stamp_ns: 1700000000103020000
    stamp:
      sec: 1700000000
      nanosec: 103020000
  - contact: C1
    kind: slip
    time_s: 0.10917
    stamp_ns: 1700000000109170000
    stamp:
      sec: 1700000000
      nanosec: 109170000
  - contact: L3
    kind: slip
    time_s: 0.10924
    stamp_ns: 1700000000109240000
    stamp:
      sec: 1700000000
      nanosec: 109240000
  - contact: L4
    kind: slip
    time_s: 0.11243
    stamp_ns: 1700000000112430000
    stamp:
      sec: 1700000000
      nanosec: 112430000
  - contact: L5
    kind: liftoff
    time_s: 0.13334
    stamp_ns: 1700000000133340000
    stamp:
      sec: 1700000000
      nanosec: 133340000
  - contact: L6
    kind: slip
    time_s: 0.15236
    stamp_ns: 1700000000152360000
    stamp:
      sec: 1700000000
      nanosec: 152360000
  - contact: L4
    kind: liftoff
    time_s: 0.19985
    stamp_ns: 1700000000199850000
    stamp:
      sec: 1700000000
      nanosec: 199850000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 1358.6320050240702
    min_normal_force_N: 1358.632005031237
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 5.3531322222085575e-08
  - name: L2
    role: locator
    static_normal_force_N: 1672.5893783142903
    min_normal_force_N: 1672.5893783497672
    max_friction_utilisation: 0.9999999999477979
    slip_distance_m: 4.854134062477582e-18
  - name: L3
    role: locator
    static_normal_force_N: 1857.1427292597998
    min_normal_force_N: 1857.142729332457
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 4.863852359785567e-05
  - name: L4
    role: locator
    static_normal_force_N: 281.7039958599666
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.007819735569357321
  - name: L5
    role: locator
    static_normal_force_N: 284.5117227688015
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.0012097477489921371
  - name: L6
    role: locator
    static_normal_force_N: 274.6044919704544
    min_normal_force_N: 93.52058385896586
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.0031653340743650867
  - name: C1
    role: clamp
    static_normal_force_N: 5546.0
    min_normal_force_N: 5546.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 5.022162038862139e-05
  - name: C2
    role: clamp
    static_normal_force_N: 5055.0
    min_normal_force_N: 5055.0
    max_friction_utilisation: 0.9772292906211761
    slip_distance_m: 7.4150603086998e-18
predictor:
  mre_level: 4
