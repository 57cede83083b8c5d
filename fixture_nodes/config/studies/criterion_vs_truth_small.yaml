# How good is the stability criterion (eq. 3.1)? Random cases on the thesis fixtures of
# Chapters 3, 6 and 7, each simulated by the nonlinear truth model (model/truth.py:
# unilateral Hertz contacts, stick-slip friction, hydraulic clamps) and by the linear
# predictor with every criterion form, under every static variant; the summary is a
# confusion matrix per (static variant, criterion), the detection time lags and the
# margins at which a criterion never misses an instability (docs/studies.md).
# Run: fixture-cell study fixture_nodes/config/studies/criterion_vs_truth_small.yaml
# The first 16 cases of criterion_vs_truth.yaml (the same seed): a few seconds; the
# tests and docs/examples/criterion_study.py run it.
name: criterion-vs-truth-small
description: >-
  The criterion forms (thesis, force, hertz) and static variants (optimum, clamp-loads,
  frictionless) against the nonlinear truth model, 16 random cases on the Ch. 3, 6, 7
  fixtures: clamp forces, mu_s, feed per tooth and spindle speed drawn at random.
design: random
samples: 16
seed: 2006
evaluate: truth
layouts:                          # level -> config (relative to this file)
  ch3: ../deng2006_ch3.yaml
  ch6-1: ../deng2006_ch6_layout1.yaml
  ch6-2: ../deng2006_ch6_layout2.yaml
  ch7: ../deng2006_ch7.yaml
factors:
  layout: [ch3, ch6-1, ch6-2, ch7]
  clamp_forces: {uniform: [1000, 6000]}        # [N] each clamp; inside every force_range
  friction: {uniform: [0.2, 0.45]}             # mu_s
  feed_per_tooth: {log_uniform: [3.0e-5, 6.0e-4]}   # [m] 0.03-0.6 mm/tooth
  spindle_speed_rpm: {uniform: [1500, 15000]}
truth:
  damping_ratio: 0.04             # both models (the thesis measured 3-9 %, Ch. 4-5)
  clamp_model: hydraulic          # the clamps hold their force (no normal stiffness)
  slip_threshold: 20.0e-6         # [m] anchor travel that is a macro-slip (model/truth.py)
  substeps: 10                    # truth steps per sample (100 kHz)
  sample_rate: 10000.0            # [Hz] both models
  static: [optimum, clamp-loads, frictionless]
  criteria: [thesis, force, hertz]
operation:
  path: point                     # the config machining point on the uncut part
  revolutions: 2                  # from rest, as the thesis (Fig. 3.14)
