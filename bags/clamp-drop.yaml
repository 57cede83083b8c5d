schema: fixture-cell/synth/1
scenario: clamp-drop
description: 'the stable scenario with hydraulic clamps: C4 loses its pressure (8000 -> 300 N) at 0.5
  s, a hose failure; clamp state at 100 Hz: stable before, unstable after'
bag: clamp-drop
config: clamp-drop.config.yaml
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
clamp_force_ramp:
- clamp: C4
  start_s: 0.499999
  end_s: 0.5
  force_N: 300.0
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
    count: 100
sample_rates_Hz:
  wrench_batch: 10000.0
  accel_batch: 10000.0
  batch_samples: 100
  tool_position: 250.0
  clamp_state: 100.0
frames:
  wrench_batch: dynamometer
  accel_batch: accelerometer
  tool_position: fixture
noise:
  force_sigma_N: 8.996750206090363
  torque_sigma_N_m: 0.04140800054331836
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 10.413839606849479
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - 4.18598057755486
  - -7.269471661972188
  - 0.4168132259547172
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
  - 892.8362471799488
  - 926.9457375597223
  - 937.0592027387872
  - 1157.810121574578
  - 1299.5393370146883
  - 1331.0762063693633
  runout_m: 1.5e-05
  workpiece_compliance: rigid part
ground_truth:
  stable: false
  first_liftoff:
    contact: L2
    time_s: 0.50039
  first_slip:
    contact: C4
    time_s: 0.5
  events:
  - contact: C4
    kind: slip
    time_s: 0.5
    stamp_ns: 1700000000500000000
    stamp:
      sec: 1700000000
      nanosec: 500000000
  - contact: C1
    kind: slip
    time_s: 0.50034
    stamp_ns: 1700000000500340000
    stamp:
      sec: 1700000000
      nanosec: 500340000
  - contact: L2
    kind: slip
    time_s: 0.50037
    stamp_ns: 1700000000500370000
    stamp:
      sec: 1700000000
      nanosec: 500370000
  - contact: L2
    kind: liftoff
    time_s: 0.50039
    stamp_ns: 1700000000500390000
    stamp:
      sec: 1700000000
      nanosec: 500390000
  - contact: C3
    kind: slip
    time_s: 0.50044
    stamp_ns: 1700000000500440000
    stamp:
      sec: 1700000000
      nanosec: 500440000
  - contact: L4
    kind: slip
    time_s: 0.50046
    stamp_ns: 1700000000500460000
    stamp:
      sec: 1700000000
      nanosec: 500460000
  - contact: L3
    kind: slip
    time_s: 0.50058
    stamp_ns: 1700000000500580000
    stamp:
      sec: 1700000000
      nanosec: 500580000
  - contact: L6
    kind: slip
    time_s: 0.5006
    stamp_ns: 1700000000500600000
    stamp:
      sec: 1700000000
      nanosec: 500600000
  - contact: L1
    kind: slip
    time_s: 0.50086
    stamp_ns: 1700000000500860000
    stamp:
      sec: 1700000000
      nanosec: 500860000
  - contact: L5
    kind: slip
    time_s: 0.50117
    stamp_ns: 1700000000501170000
    stamp:
      sec: 1700000000
      nanosec: 501170000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 3168.761421666272
    min_normal_force_N: 3147.552027060613
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.1954735482505875e-05
  - name: L2
    role: locator
    static_normal_force_N: 3104.6260174253825
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.0793195355353366e-05
  - name: L3
    role: locator
    static_normal_force_N: 5093.449449172384
    min_normal_force_N: 3010.616896372631
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.646565003304042e-05
  - name: L4
    role: locator
    static_normal_force_N: 1671.1176799837838
    min_normal_force_N: 1671.0719866757984
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 4.181881792753432e-05
  - name: L5
    role: locator
    static_normal_force_N: 1347.0744140862928
    min_normal_force_N: 1347.0744141257571
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.2443501123458913e-05
  - name: L6
    role: locator
    static_normal_force_N: 1680.7831667637963
    min_normal_force_N: 1680.7831668397569
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.007312720901363e-05
  - name: C1
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 8000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 6.744556949149356e-05
  - name: C2
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 8000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.9252462437471056e-06
  - name: C3
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 8000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.580696863810862e-05
  - name: C4
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 300.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.002331230672579788
predictor:
  mre_level: 4
