schema: fixture-cell/synth/1
scenario: ch3-first-pass
description: Ch. 3 step milling, pass 1, thesis clamp forces 7861/5527 N (Table 3.4 cut; the truth tips
  the part about Y)
bag: ch3-first-pass
config: ch3-first-pass.config.yaml
config_source: fixture_nodes/config/deng2006_ch3.yaml
config_name: deng2006-ch3
seed: 0
start_stamp_ns: 1700000000000000000
duration_s: 2.0
clamp_forces_N:
  C1: 7861.0
  C2: 5527.0
clamp_force_ramp: null
friction: 0.35
operation:
  path: step
  pass_index: 1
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
  - 0.15
  - 0.1677
  - 0.145
  lead_in_s: 0.04999999766980923
  entry_s: 0.1269999940813156
  full_engagement_from_s: 0.17699999175112482
  path_time_at_bag_start_s: 0.020000000000000018
  torque_reference: machining point M = tool tip + machining_point_offset_m
mass_properties:
  mass_kg: 72.9
  center_of_mass_m:
  - 0.0
  - 0.0
  - 0.0
  inertia_kg_m2:
  - 1.0935
  - 0.0
  - 0.0
  - 0.0
  - 1.0935
  - 0.0
  - 0.0
  - 0.0
  - 1.0935
topics:
  /tf_static:
    count: 1
  /cell/tool/path:
    count: 1
  /cell/dynamometer/wrench_batch:
    count: 200
  /cell/accelerometer/accel_batch:
    count: 200
  /cell/tool/position:
    count: 500
  /cell/clamps/state:
    count: 20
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
  force_sigma_N: 25.446075670460832
  torque_sigma_N_m: 0.11852157850087583
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 0.7850949579640605
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - -0.011810311274311407
  - 0.2696171610750901
  - -0.07117602254821527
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
  - 281.8389318770584
  - 305.6939336172449
  - 455.30849310630657
  - 508.21878208900574
  - 549.7902059566701
  - 567.3308084904758
  runout_m: 1.5e-05
  workpiece_compliance: rigid part
ground_truth:
  stable: false
  first_liftoff:
    contact: L5
    time_s: 0.10987
  first_slip:
    contact: L5
    time_s: 0.10898
  events:
  - contact: L5
    kind: slip
    time_s: 0.10898
    stamp_ns: 1700000000108980000
    stamp:
      sec: 1700000000
      nanosec: 108980000
  - contact: L5
    kind: liftoff
    time_s: 0.10987
    stamp_ns: 1700000000109870000
    stamp:
      sec: 1700000000
      nanosec: 109870000
  - contact: L3
    kind: slip
    time_s: 0.1101
    stamp_ns: 1700000000110100000
    stamp:
      sec: 1700000000
      nanosec: 110100000
  - contact: C1
    kind: slip
    time_s: 0.11609
    stamp_ns: 1700000000116090000
    stamp:
      sec: 1700000000
      nanosec: 116090000
  - contact: L6
    kind: slip
    time_s: 0.13173
    stamp_ns: 1700000000131730000
    stamp:
      sec: 1700000000
      nanosec: 131730000
  - contact: L4
    kind: slip
    time_s: 0.15582
    stamp_ns: 1700000000155820000
    stamp:
      sec: 1700000000
      nanosec: 155820000
  - contact: L6
    kind: liftoff
    time_s: 0.17085
    stamp_ns: 1700000000170850000
    stamp:
      sec: 1700000000
      nanosec: 170850000
  - contact: L1
    kind: slip
    time_s: 0.19355
    stamp_ns: 1700000000193550000
    stamp:
      sec: 1700000000
      nanosec: 193550000
  - contact: L4
    kind: liftoff
    time_s: 0.21642
    stamp_ns: 1700000000216420000
    stamp:
      sec: 1700000000
      nanosec: 216420000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 2267.1505426696235
    min_normal_force_N: 2267.114205005629
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.1439340150480064e-05
  - name: L2
    role: locator
    static_normal_force_N: 2708.7256385391165
    min_normal_force_N: 2708.7256386662298
    max_friction_utilisation: 0.9920908658761928
    slip_distance_m: 7.579339470403507e-17
  - name: L3
    role: locator
    static_normal_force_N: 1614.7926536832397
    min_normal_force_N: 1609.191172210063
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 7.306356716807705e-05
  - name: L4
    role: locator
    static_normal_force_N: 415.99348017036834
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.005076885806196735
  - name: L5
    role: locator
    static_normal_force_N: 398.39151900317995
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 6.507145422980728e-05
  - name: L6
    role: locator
    static_normal_force_N: 399.08400076014436
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.00035222539000973676
  - name: C1
    role: clamp
    static_normal_force_N: 7861.0
    min_normal_force_N: 7861.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.00011518238721713147
  - name: C2
    role: clamp
    static_normal_force_N: 5527.0
    min_normal_force_N: 5527.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 4.08966695480167e-06
predictor:
  mre_level: 4
