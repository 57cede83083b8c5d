# Parameters of geometry_node, in the format of generate_parameter_library.
geometry_node:
  increment:
    type: double
    default_value: 0.0
    description: "[m] longest cut removed at once; 0: the tool diameter"
    read_only: true
    validation:
      bounds<>: [0.0, 1.0]
  facet_tolerance:
    type: double
    default_value: 5.0e-5
    description: "[m] chord error of the tool polygons"
    read_only: true
    validation:
      bounds<>: [1.0e-7, 1.0e-3]
  max_distance:
    type: double
    default_value: 0.005
    description: "[m] tool positions farther from the path are not used (live)"
    validation:
      bounds<>: [1.0e-5, 1.0]
  mesh_period:
    type: double
    default_value: 2.0
    description: "[s] between workpiece mesh markers; 0: no mesh (live)"
    validation:
      bounds<>: [0.0, 3600.0]
  heartbeat:
    type: double
    default_value: 0.05
    description: "[s] of data time after which the mass properties are published again without a new row, so that consumers know how far they are known; 0: on change only"
    read_only: true
    validation:
      bounds<>: [0.0, 3600.0]
  cache_dir:
    type: string
    default_value: ""
    description: "schedule cache directory; empty: $FIXTURE_CELL_CACHE or ~/.cache/fixture-cell"
    read_only: true
  position_qos:
    type: string
    default_value: "reliable"
    description: "QoS of /cell/tool/position: reliable (keep all: replays, lossless) or best_effort (sensor data: live drivers)"
    read_only: true
    validation:
      one_of<>: [["reliable", "best_effort"]]
