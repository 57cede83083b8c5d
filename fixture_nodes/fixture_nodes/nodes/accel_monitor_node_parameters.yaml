# Parameters of accel_monitor_node, in the format of generate_parameter_library.
accel_monitor_node:
  window:
    type: double
    default_value: 0.5
    description: "[s] running RMS window (live)"
    validation:
      bounds<>: [1.0e-3, 3600.0]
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
