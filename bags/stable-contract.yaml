schema: fixture-cell/synth/1
scenario: stable-contract
description: 'the stable scenario with a contract-only config (no operation section): the machining point
  from the tool positions and the removal'
bag: stable-contract
config: stable-contract.config.yaml
config_source: fixture_nodes/config/deng2006_ch6_layout1.yaml
config_name: deng2006-ch6-layout1
seed: 0
start_stamp_ns: 1700000000000000000
duration_s: 1.0
clamp_forces_N:
  C1: 8000.0
  C2: 8000.0
  C3: 8000.0
  C4: 8000.0
clamp_force_ramp: null
friction: 0.25
operation:
  path: step
  pass_index: 1
  tool:
    id: carbide-em-25.4mm-3fl-30deg
    diameter: 0.0254
    flute_length: 0.0508
    corner_radius: 0.0
    flutes: 3
    helix_angle: 0.5235988
  spindle_speed_rad_s: 1256.637
  spindle_speed_rpm: 11999.999413330206
  feed_per_tooth_m: 0.00016666667
  feed_rate_m_s: 0.09999999711108494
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
  - 0.16769999985555423
  - 0.035
  lead_in_s: 0.05
  entry_s: 0.12700000366892222
  full_engagement_from_s: 0.1770000036689222
  path_time_at_bag_start_s: 0.020000001444457502
  torque_reference: machining point M = tool tip + machining_point_offset_m
mass_properties:
  mass_kg: 24.299999999999997
  center_of_mass_m:
  - 0.0
  - 0.0
  - -0.01
  inertia_kg_m2:
  - 0.2025
  - 0.0
  - 0.0
  - 0.0
  - 0.2025
  - 0.0
  - 0.0
  - 0.0
  - 0.3645
topics:
  /tf_static:
    count: 1
  /cell/tool/path:
    count: 1
  /cell/dynamometer/wrench_batch:
    count: 100
  /cell/accelerometer/accel_batch:
    count: 100
  /cell/tool/position:
    count: 250
  /cell/clamps/state:
    count: 10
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
  force_sigma_N: 8.996750206090363
  torque_sigma_N_m: 0.04140800054331836
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 0.6606680590997255
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - -0.515428000457784
  - -0.29233903055438615
  - -0.475581113690665
  tool_position: none
  clamp_state: none
truth_model:
  contacts: unilateral Hertz + element spring in series; Mindlin tangential spring with Coulomb cap (stick/slip)
  clamp_model: spring
  damping: modal
  damping_ratio: 0.04
  integrator: velocity Verlet with friction return mapping
  internal_step_s: 1.0e-05
  slip_threshold_m: 2.0e-05
  natural_frequencies_Hz:
  - 1004.8651015380398
  - 1015.0585680184172
  - 1050.0811437405798
  - 1296.5142181015558
  - 1332.2796632834845
  - 1404.4879329522544
  runout_m: 1.5e-05
  workpiece_compliance: rigid part
ground_truth:
  stable: true
  first_liftoff: null
  first_slip: null
  events: []
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 3168.761421666272
    min_normal_force_N: 3155.61512041696
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.832026787536321e-06
  - name: L2
    role: locator
    static_normal_force_N: 3104.6260174253825
    min_normal_force_N: 2953.002130402402
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 5.383084919379451e-06
  - name: L3
    role: locator
    static_normal_force_N: 5093.449449172384
    min_normal_force_N: 5093.385014301496
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.340176894127848e-06
  - name: L4
    role: locator
    static_normal_force_N: 1671.1176799837838
    min_normal_force_N: 1624.9735262543045
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.134060602209365e-06
  - name: L5
    role: locator
    static_normal_force_N: 1347.0744140862928
    min_normal_force_N: 1347.0744141445784
    max_friction_utilisation: 1.0
    slip_distance_m: 5.349828130685901e-07
  - name: L6
    role: locator
    static_normal_force_N: 1680.7831667637963
    min_normal_force_N: 1680.7831668616006
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.7075489064035484e-06
  - name: C1
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7620.80646077599
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.31132870774186e-06
  - name: C2
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7697.244074272973
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.9706136479052558e-06
  - name: C3
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7796.958752561205
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.8305858041616073e-06
  - name: C4
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7858.644608826757
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.788124307180842e-06
predictor:
  mre_level: 4
