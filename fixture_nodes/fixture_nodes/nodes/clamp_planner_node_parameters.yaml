# Parameters of clamp_planner_node, in the format of generate_parameter_library.
clamp_planner_node:
  method:
    type: string
    default_value: "ray"
    description: "ray (the boundary search, checked by its global safeguard) or pso (the thesis's particle swarm); read when a pass is planned"
    validation:
      one_of<>: [["ray", "pso"]]
  safeguard_points:
    type: int
    default_value: 64
    description: "level-0 grid points of the ray method's global safeguard (docs/clamping.md); 0: the boundary search alone (about 10x fewer evaluations, a local optimum that can be 2-3x the least forces); read when a pass is planned"
    validation:
      bounds<>: [0, 4096]
  queue_depth:
    type: int
    default_value: 64
    description: "service requests that wait for the planner; when that many wait, a request is answered at once with success false, 'busy: N requests queued'"
    read_only: true
    validation:
      bounds<>: [1, 100000]
  liftoff_margin:
    type: double
    default_value: 6.0e-6
    description: "[m] safety margin on lift-off (default: the smallest that missed no truth lift-off in the criterion study, 5.82 um rounded up, docs/studies.md); read when a pass is planned"
    validation:
      bounds<>: [0.0, 1.0e-3]
  slip_margin:
    type: double
    default_value: 12.0
    description: "[N] safety margin on macro-slip (default: likewise, 11.1 N rounded up); read when a pass is planned"
    validation:
      bounds<>: [0.0, 1.0e+5]
  mu_factor:
    type: double
    default_value: 1.0
    description: "factor on mu_s (0.9 plans for a 10 % lower friction); read when a pass is planned"
    validation:
      bounds<>: [0.1, 2.0]
  damping_ratio:
    type: double
    default_value: -1.0
    description: "modal damping ratio of the evaluations; < 0: the fixture config's model.damping_ratio"
    validation:
      bounds<>: [-1.0, 1.0]
  fit_coefficients:
    type: bool
    default_value: true
    description: "fit the cutting coefficients to the forces measured on the passes cut"
  fit_passes:
    type: int
    default_value: 3
    description: "last passes cut that the fit uses"
    validation:
      bounds<>: [1, 1000]
  fit_segments_per_pass:
    type: int
    default_value: 12
    description: "steady-cut segments per pass that the fit uses"
    validation:
      bounds<>: [1, 1000]
  max_fit_residual:
    type: double
    default_value: 0.3
    description: "fits with a larger relative RMS residual are not used"
    validation:
      bounds<>: [0.0, 10.0]
  recorded_bag:
    type: string
    default_value: ""
    description: "bag whose wrench batches are the load of recorded_pass (empty: the force model)"
    read_only: true
  recorded_pass:
    type: int
    default_value: 1
    description: "the pass that recorded_bag recorded"
    read_only: true
    validation:
      bounds<>: [1, 1000000]
