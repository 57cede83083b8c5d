rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data:
    fixture_cell.scenario: clamp-slip
    fixture_cell.sidecar: clamp-slip.yaml
  duration:
    nanoseconds: 996000000
  files:
  - duration:
      nanoseconds: 996000000
    message_count: 552
    path: clamp-slip.mcap
    starting_time:
      nanoseconds_since_epoch: 1700000000000000000
  message_count: 552
  relative_file_paths:
  - clamp-slip.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1700000000000000000
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 1
    topic_metadata:
      name: /tf_static
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 1
        durability: transient_local
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: tf2_msgs/msg/TFMessage
      type_description_hash: 
        RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087
  - message_count: 1
    topic_metadata:
      name: /cell/tool/path
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 1
        durability: transient_local
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: fixture_msgs/msg/ToolPath
      type_description_hash: 
        RIHS01_34ae967155f54222c2cd59363fe2ab08947e893402ef087f4edb99dd048e19a1
  - message_count: 100
    topic_metadata:
      name: /cell/dynamometer/wrench_batch
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 100
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: fixture_msgs/msg/WrenchBatch
      type_description_hash: 
        RIHS01_15427234ab199978e96bc64f6392ffb45bf515d0bdca392e49651ac85aea9c6f
  - message_count: 100
    topic_metadata:
      name: /cell/accelerometer/accel_batch
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 100
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: fixture_msgs/msg/AccelBatch
      type_description_hash: 
        RIHS01_be0b09674cc95409a29dd025e3e175954336e661229746ff004975ae7aecee66
  - message_count: 250
    topic_metadata:
      name: /cell/tool/position
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 100
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: geometry_msgs/msg/PointStamped
      type_description_hash: 
        RIHS01_4c0296af86e01e562e9e0405d138a01537247580076c58ea38d7923ac1045897
  - message_count: 100
    topic_metadata:
      name: /cell/clamps/state
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 0
          sec: 0
        depth: 100
        durability: volatile
        history: keep_last
        lifespan:
          nsec: 0
          sec: 0
        liveliness: system_default
        liveliness_lease_duration:
          nsec: 0
          sec: 0
        reliability: reliable
      serialization_format: cdr
      type: fixture_msgs/msg/ClampState
      type_description_hash: 
        RIHS01_3edbb547abe1a394807cb996fdfe011891b724093c8303fc2f7c80d3694c0791
  version: 9
