# Consecutive samples of a tri-axial accelerometer on the workpiece.
std_msgs/Header header     # stamp: first sample; frame_id: accelerometer frame
float64 sample_period      # [s] time between consecutive samples
float64[] accel_x          # [m/s^2]
float64[] accel_y          # [m/s^2]
float64[] accel_z          # [m/s^2]
