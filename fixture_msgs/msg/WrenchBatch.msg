# Consecutive samples of the wrench that the tool applies to the workpiece.
std_msgs/Header header     # stamp: acquisition time of the first sample; frame_id: sensor frame
float64 sample_period      # [s] time between consecutive samples
float64[] force_x          # [N]
float64[] force_y          # [N]
float64[] force_z          # [N]
float64[] torque_x         # [N m] empty when the sensor gives no torque
float64[] torque_y         # [N m]
float64[] torque_z         # [N m]
