# Parameters of the fixture cell nodes (ROS 2 params file; `fixture-cell run` and
# launch/cell.launch.py load it), every one at its default. GENERATED from the schemas
# fixture_nodes/nodes/*_parameters.yaml by `make params`; edit the schemas, not this
# file (tests/ros/test_params.py checks that the two agree).
# fixture_config is given on the command line or as the launch argument. `/**/` matches
# the node in any namespace (`fixture-cell run --namespace`, `__ns:=`).
/**:
  ros__parameters:
    use_sim_time: false

/**/geometry_node:
  ros__parameters:
    # [m] longest cut removed at once; 0: the tool diameter
    increment: 0.0
    # [m] chord error of the tool polygons
    facet_tolerance: 5.0e-05
    # [m] tool positions farther from the path are not used (live)
    max_distance: 0.005
    # [s] between workpiece mesh markers; 0: no mesh (live)
    mesh_period: 2.0
    # [s] of data time after which the mass properties are published again without a new
    # row, so that consumers know how far they are known; 0: on change only
    heartbeat: 0.05
    # schedule cache directory; empty: $FIXTURE_CELL_CACHE or ~/.cache/fixture-cell
    cache_dir: ""
    # QoS of /cell/tool/position: reliable (keep all: replays, lossless) or best_effort
    # (sensor data: live drivers)
    position_qos: "reliable"

/**/dynamics_node:
  ros__parameters:
    # modal damping ratio; < 0: the fixture config's model.damping_ratio
    damping_ratio: -1.0
    # replay: each wrench batch waits until every stream of expected_inputs has passed it
    # (outputs do not depend on the replay speed); live: at most reorder_window
    exact: false
    # exact mode: the state streams to wait for (tool/position, clamps/state,
    # workpiece/mass_properties)
    # expected_inputs: []
    # [s] live: longest wait of data time for the state streams (tool position, clamp
    # state, mass properties) to pass a batch
    reorder_window: 0.05
    # [s] exact: wall time without any input after which the waiting batches go out (the
    # end of a bag played by another player; a replay says when it has ended)
    input_patience: 0.25
    # [s] sample period of /cell/dynamometer/wrench; 0: from the stamps
    single_sample_period: 0.0
    # [s] longest gap in the wrench stream bridged by interpolation; longer: restart from
    # rest
    max_gap: 0.05
    # [s] a stamp jump by more than this (either way) starts a new stream segment from
    # rest; a stream going on less than this in the past does so at its second batch
    resync_jump: 1.0
    # [N] clamp force changes up to this do not re-solve the static model
    clamp_resolution: 0.5
    # [s] shortest plausible sample period of a wrench batch
    min_sample_period: 1.0e-06
    # [s] longest plausible sample period of a wrench batch
    max_sample_period: 0.1
    # material-removal effects in the predictor, thesis Table 5.5: 0 none .. 4 all but the
    # workpiece compliance, 5 with the FE compliance
    mre_level: 4
    # MRE5: recompute the FE compliance every N passes (0: by removed fraction)
    fe_every_passes: 0
    # MRE5: recompute the FE compliance every this fraction of removed volume (0: off)
    fe_removed_fraction_step: 0.1
    # [m] MRE5: radius of the FE load/support patch of a contact
    fe_patch_radius: 0.005
    # [m] MRE5: largest FE element; 0: an eighth of the smallest part edge
    fe_mesh_size: 0.0
    # [m] MRE5: FE element size on the contact patches; 0: a quarter of the patch radius
    fe_refine_size: 0.0
    # QoS of /cell/dynamometer/wrench_batch and /cell/dynamometer/wrench: reliable (keep
    # all: replays, lossless) or best_effort (sensor data: live drivers)
    wrench_qos: "reliable"
    # QoS of /cell/tool/position: reliable (keep all: replays, lossless) or best_effort
    # (sensor data: live drivers)
    position_qos: "reliable"

/**/stability_node:
  ros__parameters:
    # thesis (eq. 3.1 as written), force (linearised contact forces) or hertz (exact Hertz
    # normal force); empty: the config's model.criterion (live: from the next sample on)
    criterion: ""
    # [s] of data time per evaluated window, on a grid fixed in absolute time (the same
    # windows whatever the batches)
    window: 0.01
    # replay: a motion batch waits for its fixture state however long; live: at most
    # reorder_window
    exact: false
    # [s] live: longest wait of data time for the fixture state of a motion batch
    reorder_window: 0.05
    # [s] of wall time without input after which the last open window goes out
    input_patience: 0.25
    # [s] of data time of stable windows after the last unstable one before the alarm
    # clears (an off-delay: a cut flickering at the limit stays one alarm)
    alarm_hold: 0.5

/**/accel_monitor_node:
  ros__parameters:
    # [s] running RMS window (live)
    window: 0.5
    # [s] of data time between published comparisons, on a grid fixed in absolute time (the
    # first comparison in each period; 0: one per paired batch); each is the RMS over the
    # last window
    publish_period: 0.1
    # WARN above this relative RMS error of an axis (live)
    warn_relative_error: 0.5
    # QoS of /cell/accelerometer/accel_batch: reliable (keep all: replays, lossless) or
    # best_effort (sensor data: live drivers)
    accel_qos: "reliable"
    # [s] shortest plausible sample period of an accelerometer batch
    min_sample_period: 1.0e-06
    # [s] longest plausible sample period of an accelerometer batch
    max_sample_period: 0.1

/**/view_node:
  ros__parameters:
    # [1] factor on the predicted motion in the pose fixture -> workpiece on /tf (viewing
    # only: the motion is micrometres)
    magnification: 1000.0
    # [s] of data time between two poses on /tf (the last sample of the motion batch that
    # passes each point of this grid)
    pose_period: 0.01
    # [s] of data time between two marker arrays (drawn with the margins window that passes
    # each point of this grid, holding the worst of the windows since the last array)
    marker_period: 0.05
    # [1] a stable contact with less than this fraction of its static reserve left (lift-
    # off or slip) is amber; 0: never
    amber_reserve: 0.25
    # [m] radius of the contact spheres (text and arrows scale with it)
    contact_radius: 0.006
    # [m/N] length of the contact force arrows per newton
    force_scale: 1.0e-05
    # [s] of wall time without input after which margins waiting for their motion are drawn
    # with the motion there is
    input_patience: 0.25

/**/clamp_planner_node:
  ros__parameters:
    # ray (the boundary search, checked by its global safeguard) or pso (the thesis's
    # particle swarm); read when a pass is planned
    method: "ray"
    # level-0 grid points of the ray method's global safeguard (docs/clamping.md); 0: the
    # boundary search alone (about 10x fewer evaluations, a local optimum that can be 2-3x
    # the least forces); read when a pass is planned
    safeguard_points: 64
    # service requests that wait for the planner; when that many wait, a request is
    # answered at once with success false, 'busy: N requests queued'
    queue_depth: 64
    # [m] safety margin on lift-off (default: the smallest that missed no truth lift-off in
    # the criterion study, 5.82 um rounded up, docs/studies.md); read when a pass is
    # planned
    liftoff_margin: 6.0e-06
    # [N] safety margin on macro-slip (default: likewise, 11.1 N rounded up); read when a
    # pass is planned
    slip_margin: 12.0
    # factor on mu_s (0.9 plans for a 10 % lower friction); read when a pass is planned
    mu_factor: 1.0
    # modal damping ratio of the evaluations; < 0: the fixture config's model.damping_ratio
    damping_ratio: -1.0
    # fit the cutting coefficients to the forces measured on the passes cut
    fit_coefficients: true
    # last passes cut that the fit uses
    fit_passes: 3
    # steady-cut segments per pass that the fit uses
    fit_segments_per_pass: 12
    # fits with a larger relative RMS residual are not used
    max_fit_residual: 0.3
    # bag whose wrench batches are the load of recorded_pass (empty: the force model)
    recorded_bag: ""
    # the pass that recorded_bag recorded
    recorded_pass: 1

/**/toolpath_publisher:
  ros__parameters:
    # NC program (G-code) file to publish the tool path of; empty: none (live: a new
    # program is read before the set is accepted)
    program: ""
    # tool table YAML of the program's T words (live)
    tools: ""
    # [m] G54 program zero in the fixture frame, 3 numbers; unset: the config's
    # operation.work_offset, else 0 (live)
    # work_offset: []
    # [m] largest sagitta of the chords of an arc (live)
    chord_tolerance: 1.0e-05
