# Parameters of toolpath_publisher, in the format of generate_parameter_library.
toolpath_publisher:
  program:
    type: string
    default_value: ""
    description: "NC program (G-code) file to publish the tool path of; empty: none (live: a new program is read before the set is accepted)"
  tools:
    type: string
    default_value: ""
    description: "tool table YAML of the program's T words (live)"
  work_offset:
    type: double_array
    default_value: []
    description: "[m] G54 program zero in the fixture frame, 3 numbers; unset: the config's operation.work_offset, else 0 (live)"
  chord_tolerance:
    type: double
    default_value: 1.0e-5
    description: "[m] largest sagitta of the chords of an arc (live)"
    validation:
      bounds<>: [1.0e-7, 1.0e-3]
