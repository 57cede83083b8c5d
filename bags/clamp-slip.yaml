schema: fixture-cell/synth/1
scenario: clamp-slip
description: Ch. 6 layout 1 slot, mu 0.25, 3000 N; C4 loses pressure to 300 N (0.3-0.6 s) and slips
bag: clamp-slip
config: fixture_nodes/config/deng2006_ch6_layout1.yaml
config_name: deng2006-ch6-layout1
seed: 0
start_stamp_ns: 1700000000000000000
duration_s: 1.0
clamp_forces_N:
  C1: 3000.0
  C2: 3000.0
  C3: 3000.0
  C4: 3000.0
clamp_force_ramp:
  clamp: C4
  start_s: 0.3
  end_s: 0.6
  force_N: 300.0
friction: 0.25
operation:
  path: slot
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
  - 0.0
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
  accel_sigma_m_s2: 1.0650421012994555
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - 0.465157063998447
  - 0.2745271717810249
  - 0.11158984511546752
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
  - 762.7278944876267
  - 792.1995837080273
  - 800.569526879328
  - 989.0547816012196
  - 1110.3948846324784
  - 1136.9922172952142
  runout_m: 1.5e-05
ground_truth:
  stable: false
  first_liftoff: null
  first_slip:
    contact: C4
    time_s: 0.47678
  events:
  - contact: C4
    kind: slip
    time_s: 0.47678
    stamp_ns: 1700000000476780000
    stamp:
      sec: 1700000000
      nanosec: 476780000
  - contact: L2
    kind: slip
    time_s: 0.4918
    stamp_ns: 1700000000491800000
    stamp:
      sec: 1700000000
      nanosec: 491800000
  - contact: C1
    kind: slip
    time_s: 0.58688
    stamp_ns: 1700000000586880000
    stamp:
      sec: 1700000000
      nanosec: 586880000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 1232.2015387227661
    min_normal_force_N: 1197.390913158554
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.2931614695239112e-05
  - name: L2
    role: locator
    static_normal_force_N: 1199.9030857868986
    min_normal_force_N: 160.62477000629715
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.0009697090258946038
  - name: L3
    role: locator
    static_normal_force_N: 1972.7554869438716
    min_normal_force_N: 1568.7523341622887
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.3848576016313559e-05
  - name: L4
    role: locator
    static_normal_force_N: 623.5832548428067
    min_normal_force_N: 623.5013860091966
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 7.350540550392337e-06
  - name: L5
    role: locator
    static_normal_force_N: 500.3370766883436
    min_normal_force_N: 500.337076692267
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.394745455339491e-06
  - name: L6
    role: locator
    static_normal_force_N: 621.5695037688807
    min_normal_force_N: 621.5695037762297
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.3138579017810578e-05
  - name: C1
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.1785356520914606e-05
  - name: C2
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.472918968706186e-06
  - name: C3
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.5089110570016665e-05
  - name: C4
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 300.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.001743015848985103
