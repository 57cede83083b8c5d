# Deng (2006) Section 6.3.2, Table 6.5: parameter effect analysis, full factorial of the
# Table 6.3 levels (two spindle speeds, two mu_s, two layouts, two clamp forces) = 16 cases.
# Run: fixture-cell study fixture_nodes/config/studies/deng2006_ch6_factorial.yaml
# Schema: docs/studies.md.
name: deng2006-ch6-factorial
description: >-
  Thesis Table 6.5: 2 spindle speeds x 2 mu_s x 2 fixture layouts x 2 clamp forces,
  slot milling with material removal (Section 6.3.1), worst lift-off and macro-slip
  over the operation.
design: factorial
layouts:                      # level of the layout factor -> config file (relative to this file)
  1: ../deng2006_ch6_layout1.yaml
  2: ../deng2006_ch6_layout2.yaml
factors:                      # table columns in this order (Table 6.5: SS, mu_s, layout, Fc)
  spindle_speed_rpm: [12000, 15000]   # Table 6.3
  friction: [0.25, 0.35]              # Table 6.3 mu_s
  layout: [1, 2]                      # Table 6.4
  clamp_force: [3000, 5000]           # Table 6.3 Fc [N], all clamps equal
# Case numbering of Table 6.5: spindle speed varies slowest, then layout, clamp force, mu_s.
case_order: [spindle_speed_rpm, layout, clamp_force, friction]
operation:
  path: slot
  # The slot (Fig. 6.2, lost): 26.58 % of the 300 x 300 x 100 mm part. Assumptions: centred
  # at x = 0 between the top clamps C3/C4, 40 mm deep (the deepest that clears L6 and C2,
  # whose bodies reach z = 0 at x = 0), so 199.35 mm wide (26.58 % of the volume); levels
  # of the 5 mm axial depth, passes of the 12.7 mm radial depth from the +X wall along -X.
  slot: {x: 0.0, width: 0.19935, depth: 0.040}
  passes: all                 # all 120 passes (8 levels x 15 passes)
  positions: [0.0, 0.5, 1.0]  # tool at entry, middle and exit of each pass
  revolutions: 4              # from rest per evaluation (transient + steady response)
  samples_per_tooth: 32
