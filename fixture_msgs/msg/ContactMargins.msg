# Stability of every contact over one evaluation window (thesis eq. 3.1, 3.2).
uint8 STICK=0
uint8 SLIP=1
uint8 LIFTOFF=2
std_msgs/Header header              # stamp: end of the evaluated window
builtin_interfaces/Time window_start
string[] contact_name               # every locator and clamp, config order
float64[] liftoff                   # [m] max over the window of Delta_z (eq. 3.1); > 0 is lift-off
float64[] slip                      # [N] max over the window of the macro-slip expression (eq. 3.1); > 0 is macro-slip
uint8[] status                      # worst state reached in the window (STICK, SLIP, LIFTOFF)
bool stable                         # no contact lifted off or slipped
# Added beyond the contract:
builtin_interfaces/Time[] liftoff_time   # stamp of the worst lift-off sample per contact
builtin_interfaces/Time[] slip_time      # stamp of the worst macro-slip sample per contact
