# Parameters of dynamics_node, in the format of generate_parameter_library.
dynamics_node:
  damping_ratio:
    type: double
    default_value: -1.0
    description: "modal damping ratio; < 0: the fixture config's model.damping_ratio"
    read_only: true
    validation:
      bounds<>: [-1.0, 1.0]
  exact:
    type: bool
    default_value: false
    description: "replay: each wrench batch waits until every stream of expected_inputs has passed it (outputs do not depend on the replay speed); live: at most reorder_window"
    read_only: true
  expected_inputs:
    type: string_array
    default_value: []
    description: "exact mode: the state streams to wait for (tool/position, clamps/state, workpiece/mass_properties)"
    read_only: true
  reorder_window:
    type: double
    default_value: 0.05
    description: "[s] live: longest wait of data time for the state streams (tool position, clamp state, mass properties) to pass a batch"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  input_patience:
    type: double
    default_value: 0.25
    description: "[s] exact: wall time without any input after which the waiting batches go out (the end of a bag played by another player; a replay says when it has ended)"
    read_only: true
    validation:
      bounds<>: [0.01, 60.0]
  single_sample_period:
    type: double
    default_value: 0.0
    description: "[s] sample period of /cell/dynamometer/wrench; 0: from the stamps"
    read_only: true
    validation:
      bounds<>: [0.0, 1.0]
  max_gap:
    type: double
    default_value: 0.05
    description: "[s] longest gap in the wrench stream bridged by interpolation; longer: restart from rest"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  resync_jump:
    type: double
    default_value: 1.0
    description: "[s] a stamp jump by more than this (either way) starts a new stream segment from rest; a stream going on less than this in the past does so at its second batch"
    read_only: true
    validation:
      bounds<>: [1.0e-3, 1.0e+6]
  clamp_resolution:
    type: double
    default_value: 0.5
    description: "[N] clamp force changes up to this do not re-solve the static model"
    read_only: true
    validation:
      bounds<>: [0.0, 1.0e+4]
  min_sample_period:
    type: double
    default_value: 1.0e-6
    description: "[s] shortest plausible sample period of a wrench batch"
    read_only: true
    validation:
      bounds<>: [1.0e-9, 1.0]
  max_sample_period:
    type: double
    default_value: 0.1
    description: "[s] longest plausible sample period of a wrench batch"
    read_only: true
    validation:
      bounds<>: [1.0e-9, 10.0]
  mre_level:
    type: int
    default_value: 4
    description: "material-removal effects in the predictor, thesis Table 5.5: 0 none .. 4 all but the workpiece compliance, 5 with the FE compliance"
    read_only: true
    validation:
      bounds<>: [0, 5]
  fe_every_passes:
    type: int
    default_value: 0
    description: "MRE5: recompute the FE compliance every N passes (0: by removed fraction)"
    read_only: true
    validation:
      bounds<>: [0, 100000]
  fe_removed_fraction_step:
    type: double
    default_value: 0.1
    description: "MRE5: recompute the FE compliance every this fraction of removed volume (0: off)"
    read_only: true
    validation:
      bounds<>: [0.0, 0.99]
  fe_patch_radius:
    type: double
    default_value: 0.005
    description: "[m] MRE5: radius of the FE load/support patch of a contact"
    read_only: true
    validation:
      bounds<>: [1.0e-4, 0.1]
  fe_mesh_size:
    type: double
    default_value: 0.0
    description: "[m] MRE5: largest FE element; 0: an eighth of the smallest part edge"
    read_only: true
    validation:
      bounds<>: [0.0, 1.0]
  fe_refine_size:
    type: double
    default_value: 0.0
    description: "[m] MRE5: FE element size on the contact patches; 0: a quarter of the patch radius"
    read_only: true
    validation:
      bounds<>: [0.0, 0.1]
  wrench_qos:
    type: string
    default_value: "reliable"
    description: "QoS of /cell/dynamometer/wrench_batch and /cell/dynamometer/wrench: reliable (keep all: replays, lossless) or best_effort (sensor data: live drivers)"
    read_only: true
    validation:
      one_of<>: [["reliable", "best_effort"]]
  position_qos:
    type: string
    default_value: "reliable"
    description: "QoS of /cell/tool/position: reliable (keep all: replays, lossless) or best_effort (sensor data: live drivers)"
    read_only: true
    validation:
      one_of<>: [["reliable", "best_effort"]]
