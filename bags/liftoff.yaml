schema: fixture-cell/synth/1
scenario: liftoff
description: 'Ch. 3 pass 1 at 0.15 mm/tooth, feed override to 0.5 mm/tooth at 0.6 s: L5 lifts off'
bag: liftoff
config: liftoff.config.yaml
config_source: fixture_nodes/config/deng2006_ch3.yaml
config_name: deng2006-ch3
seed: 0
start_stamp_ns: 1700000000000000000
duration_s: 1.5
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
  feed_per_tooth_m: 0.00015
  feed_rate_m_s: 0.025000001165095407
  feed_step:
    time_s: 0.6
    feed_per_tooth_m: 0.0005
    feed_rate_m_s: 0.0833333372169847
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
  - 0.16395000005825477
  - 0.145
  lead_in_s: 0.05
  entry_s: 0.5079999763252624
  full_engagement_from_s: 0.5579999763252624
  path_time_at_bag_start_s: 0.16999999067923696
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
  force_sigma_N: 21.586585354214627
  torque_sigma_N_m: 0.10165539113075267
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 0.6160254439019377
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - 0.621939847662362
  - -0.4070274202534574
  - 0.08478549081578966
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
    time_s: 0.6013
  first_slip:
    contact: L3
    time_s: 0.6014
  events:
  - contact: L5
    kind: liftoff
    time_s: 0.6013
    stamp_ns: 1700000000601300000
    stamp:
      sec: 1700000000
      nanosec: 601300000
  - contact: L3
    kind: slip
    time_s: 0.6014
    stamp_ns: 1700000000601400000
    stamp:
      sec: 1700000000
      nanosec: 601400000
  - contact: C1
    kind: slip
    time_s: 0.60154
    stamp_ns: 1700000000601540000
    stamp:
      sec: 1700000000
      nanosec: 601540000
  - contact: L6
    kind: slip
    time_s: 0.60231
    stamp_ns: 1700000000602310000
    stamp:
      sec: 1700000000
      nanosec: 602310000
  - contact: L4
    kind: slip
    time_s: 0.60286
    stamp_ns: 1700000000602860000
    stamp:
      sec: 1700000000
      nanosec: 602860000
  - contact: L6
    kind: liftoff
    time_s: 0.6035
    stamp_ns: 1700000000603500000
    stamp:
      sec: 1700000000
      nanosec: 603500000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 2267.1505426696235
    min_normal_force_N: 2267.1496007120068
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.3831528743269542e-05
  - name: L2
    role: locator
    static_normal_force_N: 2708.7256385391165
    min_normal_force_N: 2708.7256386662298
    max_friction_utilisation: 0.7150884924768917
    slip_distance_m: 1.1641091021080726e-17
  - name: L3
    role: locator
    static_normal_force_N: 1614.7926536832397
    min_normal_force_N: 1590.2506163457788
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 4.948262406232512e-05
  - name: L4
    role: locator
    static_normal_force_N: 415.99348017036834
    min_normal_force_N: 80.23163133207066
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.0009237221317667086
  - name: L5
    role: locator
    static_normal_force_N: 398.39151900317995
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.8419834689840697e-05
  - name: L6
    role: locator
    static_normal_force_N: 399.08400076014436
    min_normal_force_N: 0.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.0025731458721191328
  - name: C1
    role: clamp
    static_normal_force_N: 7861.0
    min_normal_force_N: 7861.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 7.370227945208054e-05
  - name: C2
    role: clamp
    static_normal_force_N: 5527.0
    min_normal_force_N: 5527.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 3.631724696796669e-06
predictor:
  mre_level: 4
