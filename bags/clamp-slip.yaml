schema: fixture-cell/synth/1
scenario: clamp-slip
description: Ch. 6 layout 1 slot, mu 0.25, 3000 N; C4 loses pressure to 300 N in 50 ms (0.30-0.35 s;
  clamp state at 100 Hz) and slips
bag: clamp-slip
config: clamp-slip.config.yaml
config_source: fixture_nodes/config/deng2006_ch6_layout1.yaml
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
- clamp: C4
  start_s: 0.3
  end_s: 0.35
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
  radial_depth_m: 0.0254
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
  - 7.776507174585693e-19
  - -0.0127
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
  torque_sigma_N_m: 0.06389819825478776
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 0.5131095433859965
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - 0.2241005575458521
  - 0.1322600407887582
  - 0.053761080809717726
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
  - 762.7278948581464
  - 792.1995844098363
  - 800.5695277851969
  - 989.0547828322754
  - 1110.394885902066
  - 1136.9922183923343
  runout_m: 1.5e-05
  workpiece_compliance: rigid part
ground_truth:
  stable: false
  first_liftoff: null
  first_slip:
    contact: C4
    time_s: 0.34146
  events:
  - contact: C4
    kind: slip
    time_s: 0.34146
    stamp_ns: 1700000000341460000
    stamp:
      sec: 1700000000
      nanosec: 341460000
  - contact: L2
    kind: slip
    time_s: 0.34896
    stamp_ns: 1700000000348960000
    stamp:
      sec: 1700000000
      nanosec: 348960000
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 1232.201533083485
    min_normal_force_N: 1165.7059772377786
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.0119243797601332e-05
  - name: L2
    role: locator
    static_normal_force_N: 1199.9030680526587
    min_normal_force_N: 122.10450769197298
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.001761767676694815
  - name: L3
    role: locator
    static_normal_force_N: 1972.7554814349012
    min_normal_force_N: 1571.5136648378993
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.2234367104164738e-05
  - name: L4
    role: locator
    static_normal_force_N: 623.5832637848175
    min_normal_force_N: 623.5792448877118
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 7.5099216000781586e-06
  - name: L5
    role: locator
    static_normal_force_N: 500.33710743686277
    min_normal_force_N: 500.33710744086216
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.920329324911269e-06
  - name: L6
    role: locator
    static_normal_force_N: 621.5695165826568
    min_normal_force_N: 620.8480302522352
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.0498406932130994e-05
  - name: C1
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.662434840897884e-05
  - name: C2
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.9467853812069637e-06
  - name: C3
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 3000.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.3181387532376179e-05
  - name: C4
    role: clamp
    static_normal_force_N: 3000.0
    min_normal_force_N: 300.0
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 0.001560479356854082
predictor:
  mre_level: 4
