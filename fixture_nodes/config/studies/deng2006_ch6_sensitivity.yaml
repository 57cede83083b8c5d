# Deng (2006) Section 6.3.3, Table 6.6: sensitivity of case #14 of Table 6.5 (15,000 rpm,
# mu_s 0.35, layout #2, Fc 3,000 N) to imprecision in mu_s: -10 %, -5 %, 0, +5 %, +10 %
# (mu_s 0.315, 0.3325, 0.35, 0.3675, 0.385).
# Run: fixture-cell study fixture_nodes/config/studies/deng2006_ch6_sensitivity.yaml
name: deng2006-ch6-sensitivity
description: >-
  Thesis Table 6.6: mu_s of case #14 varied by -10, -5, 0, +5, +10 %.
design: sensitivity
layouts:
  1: ../deng2006_ch6_layout1.yaml
  2: ../deng2006_ch6_layout2.yaml
base: {spindle_speed_rpm: 15000, friction: 0.35, layout: 2, clamp_force: 3000}
sweep:
  friction: {relative: [-0.10, -0.05, 0.0, 0.05, 0.10]}
operation:
  path: slot
  slot: {x: 0.0, width: 0.19935, depth: 0.040}   # as in deng2006_ch6_factorial.yaml
  passes: all
  positions: [0.0, 0.5, 1.0]
  revolutions: 4
  samples_per_tooth: 32
