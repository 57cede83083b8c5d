# Measured against predicted accelerometer signal over a running window (accel_monitor_node).
std_msgs/Header header              # stamp: last compared sample; frame_id: accelerometer frame
float64 window                      # [s] length of the running window
uint32 samples                      # matched sample pairs in the window
float64[3] rms_measured             # [m/s^2] x, y, z
float64[3] rms_predicted            # [m/s^2]
float64[3] rms_error                # [m/s^2] RMS of (measured - predicted)
float64[3] relative_error           # [1] rms_error / rms_measured
