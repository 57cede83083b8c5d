# Recommended clamp forces for one tool pass (thesis Chapter 7).
std_msgs/Header header
uint32 pass_index
string[] clamp_name
float64[] force            # [N] recommended clamp forces
float64 liftoff_margin     # [m] worst lift-off value over the pass with these forces (<= 0 is stable)
float64 slip_margin        # [N] worst macro-slip value over the pass with these forces (<= 0 is stable)
bool feasible              # the forces hold the workpiece within the configured bounds
bool provisional           # true: the boundary search's plan, published first (stable, a local optimum); the plan of the same pass and stamp with provisional false follows and supersedes it
