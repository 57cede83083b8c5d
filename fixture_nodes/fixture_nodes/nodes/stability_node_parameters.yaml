# Parameters of stability_node, in the format of generate_parameter_library.
stability_node:
  criterion:
    type: string
    default_value: ""
    description: "thesis (eq. 3.1 as written), force (linearised contact forces) or hertz (exact Hertz normal force); empty: the config's model.criterion (live: from the next sample on)"
    validation:
      one_of<>: [["", "thesis", "force", "hertz"]]
  window:
    type: double
    default_value: 0.01
    description: "[s] of data time per evaluated window, on a grid fixed in absolute time (the same windows whatever the batches)"
    read_only: true
    validation:
      bounds<>: [1.0e-4, 60.0]
  exact:
    type: bool
    default_value: false
    description: "replay: a motion batch waits for its fixture state however long; live: at most reorder_window"
    read_only: true
  reorder_window:
    type: double
    default_value: 0.05
    description: "[s] live: longest wait of data time for the fixture state of a motion batch"
    read_only: true
    validation:
      bounds<>: [0.0, 10.0]
  input_patience:
    type: double
    default_value: 0.25
    description: "[s] of wall time without input after which the last open window goes out"
    read_only: true
    validation:
      bounds<>: [0.01, 60.0]
  alarm_hold:
    type: double
    default_value: 0.5
    description: "[s] of data time of stable windows after the last unstable one before the alarm clears (an off-delay: a cut flickering at the limit stays one alarm)"
    validation:
      bounds<>: [0.0, 60.0]
