# Parameters of accel_monitor_node, in the format of generate_parameter_library.
accel_monitor_node:
  window:
    type: double
    default_value: 0.5
    description: "[s] running RMS window (live)"
    validation:
      bounds<>: [1.0e-3, 3600.0]
  publish_period:
    type: double
    default_value: 0.1
    description: "[s] of data time between published comparisons, on a grid fixed in absolute time (the first comparison in each period; 0: one per paired batch); each is the RMS over the last window"
    validation:
      bounds<>: [0.0, 3600.0]
  warn_relative_error:
    type: double
    default_value: 0.5
    description: "WARN above this relative RMS error of an axis (live)"
    validation:
      bounds<>: [0.0, 100.0]
  accel_qos:
    type: string
    default_value: "reliable"
    description: "QoS of /cell/accelerometer/accel_batch: reliable (keep all: replays, lossless) or best_effort (sensor data: live drivers)"
    read_only: true
    validation:
      one_of<>: [["reliable", "best_effort"]]
  min_sample_period:
    type: double
    default_value: 1.0e-6
    description: "[s] shortest plausible sample period of an accelerometer batch"
    read_only: true
    validation:
      bounds<>: [1.0e-9, 1.0]
  max_sample_period:
    type: double
    default_value: 0.1
    description: "[s] longest plausible sample period of an accelerometer batch"
    read_only: true
    validation:
      bounds<>: [1.0e-9, 10.0]
