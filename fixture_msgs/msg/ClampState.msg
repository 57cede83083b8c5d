# Actual clamp forces, from hydraulic pressure x calibration.
std_msgs/Header header
string[] name              # clamp names as in the fixture config
float64[] force            # [N] normal force each clamp applies
