schema: fixture-cell/synth/1
scenario: stable-fe
description: the stable scenario with an elastic part (FE workpiece compliance in the truth; replayed
  with the predictor at MRE5), at 0.06 mm/tooth
bag: stable-fe
config: stable-fe.config.yaml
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
  feed_per_tooth_m: 6.0e-05
  feed_rate_m_s: 0.035999998239990616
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
  - 0.1644999999119995
  - 0.035
  lead_in_s: 0.05
  entry_s: 0.3527777950247841
  full_engagement_from_s: 0.4027777950247841
  path_time_at_bag_start_s: 0.1088888956790487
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
  force_sigma_N: 4.9307432038484125
  torque_sigma_N_m: 0.024419124576007954
  force_sigma_of_peak: 0.01
  accel_sigma_m_s2: 0.7863189132528838
  accel_sigma_of_peak: 0.01
  accel_bias_m_s2:
  - 0.25788392535642646
  - 0.35781511814239014
  - 0.3221941067585883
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
  - 916.9648074919829
  - 926.8644778714552
  - 937.9350414287289
  - 1181.2366319018136
  - 1196.412007297943
  - 1255.7278284551269
  runout_m: 1.5e-05
  workpiece_compliance: FE (thesis 5.4), refine 0.83 mm
ground_truth:
  stable: true
  first_liftoff: null
  first_slip: null
  events: []
  contacts:
  - name: L1
    role: locator
    static_normal_force_N: 3168.761421666272
    min_normal_force_N: 3157.682414782237
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.064176148087455e-06
  - name: L2
    role: locator
    static_normal_force_N: 3104.6260174253825
    min_normal_force_N: 2989.3541949382716
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 4.488467184832114e-06
  - name: L3
    role: locator
    static_normal_force_N: 5093.449449172384
    min_normal_force_N: 5093.436090256469
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.8695601599734997e-06
  - name: L4
    role: locator
    static_normal_force_N: 1671.1176799837838
    min_normal_force_N: 1644.7017737254923
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.2424898720118727e-06
  - name: L5
    role: locator
    static_normal_force_N: 1347.0744140862928
    min_normal_force_N: 1347.055115328509
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 5.810500433113135e-07
  - name: L6
    role: locator
    static_normal_force_N: 1680.7831667637963
    min_normal_force_N: 1680.7760920524054
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.037549605979798e-06
  - name: C1
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7775.490276282238
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.0536552087098713e-06
  - name: C2
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7803.339137783104
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.0136555284511394e-06
  - name: C3
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7840.30380567204
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 1.9822142249251673e-06
  - name: C4
    role: clamp
    static_normal_force_N: 8000.0
    min_normal_force_N: 7875.130715138385
    max_friction_utilisation: 1.0000000000000002
    slip_distance_m: 2.9580722621337055e-06
predictor:
  mre_level: 5
  fe_refine_size: 0.0008333333333333334
