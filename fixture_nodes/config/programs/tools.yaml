# Tool table of the example programs (fixture-cell toolpath --tools): T number -> end mill.
# SI units: lengths in m, the helix angle in rad. Keys as the fixture config's
# operation.tool; diameter and flutes required (docs/gcode.md, "Tool table").
tools:
  # Ch. 3 (Section 3.6.3): 25.4 mm 4-flute end mill, 30 deg helix (as deng2006_ch3.yaml).
  1: {id: em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508, corner_radius: 0.0,
      flutes: 4, helix_angle: 0.5235988}
  # Ch. 5 (Table 5.1 note): 1 in HSS 4-flute end mill, 30 deg helix (as deng2006_ch5.yaml).
  2: {id: hss-em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508,
      corner_radius: 0.0, flutes: 4, helix_angle: 0.5235988}
  # Ch. 6 (Table 6.2): 25.4 mm carbide 3-flute end mill, 30 deg helix (as deng2006_ch6_*).
  3: {id: carbide-em-25.4mm-3fl-30deg, diameter: 0.0254, flute_length: 0.0508,
      corner_radius: 0.0, flutes: 3, helix_angle: 0.5235988}
