# Cutter-location points of one operation: tool tip (bottom centre) positions.
std_msgs/Header header     # frame_id: fixture
string operation_id
fixture_msgs/Tool tool
float64 spindle_speed      # [rad/s]
float64 feed_rate          # [m/s] nominal
float64[] x                # [m] waypoint coordinates, in order of travel
float64[] y                # [m]
float64[] z                # [m]
float64[] time_from_start  # [s] planned arrival time at each waypoint
uint32[] pass_index        # tool pass that each waypoint belongs to
bool[] cutting             # false for rapid / air moves that remove nothing
