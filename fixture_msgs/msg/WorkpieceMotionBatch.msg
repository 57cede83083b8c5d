# Predicted rigid-body motion of the workpiece, one sample per input wrench sample.
std_msgs/Header header     # stamp: time of the first sample (same as the input batch)
float64 sample_period      # [s]
float64[] dx               # [m] CG translation, fixture axes
float64[] dy               # [m]
float64[] dz               # [m]
float64[] rx               # [rad] small rotations about fixture axes
float64[] ry               # [rad]
float64[] rz               # [rad]
# Added beyond the contract:
builtin_interfaces/Time fixture_state_stamp   # stamp of the FixtureState in force at the last sample (the one this batch was computed with)
