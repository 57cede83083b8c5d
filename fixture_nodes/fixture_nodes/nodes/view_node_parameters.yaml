# Parameters of view_node, in the format of generate_parameter_library.
view_node:
  magnification:
    type: double
    default_value: 1000.0
    description: "[1] factor on the predicted motion in the pose fixture -> workpiece on /tf (viewing only: the motion is micrometres)"
    validation:
      bounds<>: [0.0, 1.0e+6]
  pose_period:
    type: double
    default_value: 0.01
    description: "[s] of data time between two poses on /tf (the last sample of the motion batch that passes each point of this grid)"
    read_only: true
    validation:
      bounds<>: [1.0e-4, 10.0]
  marker_period:
    type: double
    default_value: 0.05
    description: "[s] of data time between two marker arrays (drawn with the margins window that passes each point of this grid, holding the worst of the windows since the last array)"
    read_only: true
    validation:
      bounds<>: [1.0e-3, 60.0]
  amber_reserve:
    type: double
    default_value: 0.25
    description: "[1] a stable contact with less than this fraction of its static reserve left (lift-off or slip) is amber; 0: never"
    validation:
      bounds<>: [0.0, 1.0]
  contact_radius:
    type: double
    default_value: 0.006
    description: "[m] radius of the contact spheres (text and arrows scale with it)"
    validation:
      bounds<>: [1.0e-4, 0.1]
  force_scale:
    type: double
    default_value: 1.0e-5
    description: "[m/N] length of the contact force arrows per newton"
    validation:
      bounds<>: [0.0, 1.0]
  input_patience:
    type: double
    default_value: 0.25
    description: "[s] of wall time without input after which margins waiting for their motion are drawn with the motion there is"
    read_only: true
    validation:
      bounds<>: [0.01, 60.0]
