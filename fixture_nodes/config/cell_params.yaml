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
    damping_ratio: -1.0       # modal damping ratio; < 0: the config's model.damping_ratio
    single_sample_period: 0.0 # [s] of /cell/dynamometer/wrench; 0: from the stamps
    max_gap: 0.05             # [s] longest stream gap bridged by interpolation

stability_node:
  ros__parameters:
    criterion: ''             # thesis | force; '': the config's model.criterion
    window_batches: 1         # motion batches per ContactMargins window

accel_monitor_node:
  ros__parameters:
    window: 0.5               # [s] running RMS window
    warn_relative_error: 0.5  # WARN above this relative RMS error
