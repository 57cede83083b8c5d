# Default parameters of the fixture cell nodes (ROS 2 params file; `fixture-cell run` and
# launch/cell.launch.py load it). fixture_config is given on the command line / launch arg.
/**:
  ros__parameters:
    use_sim_time: false

geometry_node:
  ros__parameters:
    increment: 0.0            # [m] longest cut removed at once; 0: the tool diameter
    facet_tolerance: 5.0e-5   # [m] chord error of the tool polygons
    max_distance: 0.005       # [m] tool positions farther from the path are not used
    mesh_period: 2.0          # [s] between mesh markers; 0: none
    cache_dir: ''             # '' : $FIXTURE_CELL_CACHE or ~/.cache/fixture-cell

dynamics_node:
  ros__parameters:
    damping_ratio: -1.0       # < 0: the fixture config's model.damping_ratio (the one source)
    single_sample_period: 0.0 # [s] of /cell/dynamometer/wrench; 0: from the stamps
    max_gap: 0.05             # [s] longest stream gap bridged by interpolation
    exact: false              # true (replays): batches wait for every expected state stream
    reorder_window: 0.05      # [s] live: longest wait of a batch for the state streams
    # Material-removal effects (thesis Section 5.5, Table 5.5): 0 none, 1 mass and moments
    # of inertia, 2 + C.G. and frame, 3 + dM/dt, 4 + contact compliance (re-solved static
    # model), 5 + workpiece FE compliance (gmsh + scikit-fem; seconds per level, cached).
    mre_level: 4
    fe_every_passes: 0            # MRE5: FE level every N passes (0: by removed fraction)
    fe_removed_fraction_step: 0.1 # MRE5: FE level every 10 % of removed volume
    fe_patch_radius: 0.005        # [m] MRE5: load/support patch of a contact
    fe_mesh_size: 0.0             # [m] MRE5: largest element; 0: smallest part edge / 8

stability_node:
  ros__parameters:
    criterion: ''             # thesis | force | hertz; '': the config's model.criterion
    window: 0.01              # [s] of data time per ContactMargins window

accel_monitor_node:
  ros__parameters:
    window: 0.5               # [s] running RMS window
    warn_relative_error: 0.5  # WARN above this relative RMS error

clamp_planner_node:
  ros__parameters:
    method: ray               # ray (fast) or pso (the thesis' particle swarm)
    liftoff_margin: 6.0e-6    # [m] safety margin on lift-off (criterion study, docs/studies.md)
    slip_margin: 12.0         # [N] safety margin on macro-slip (criterion study)
    mu_factor: 1.0            # factor on mu_s (0.9 plans for a 10 % lower friction)
    damping_ratio: -1.0       # modal damping of the evaluations; < 0: the config value
