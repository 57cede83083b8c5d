# Static solution of the fixture-workpiece system (thesis eq. 3.19, 3.26, 3.27).
# Per-contact arrays are in config order; contact frame: z_i is the inward normal.
std_msgs/Header header              # frame_id: fixture
string[] contact_name               # every locator and clamp, config order
string[] contact_role               # locator or clamp
float64[] normal_force              # [N] P_i, compressive positive
float64[] tangential_force_x        # [N] Q_xi along the contact frame x_i
float64[] tangential_force_y        # [N] Q_yi along the contact frame y_i
float64[] deformation_x             # [m] static deformation delta_xi, contact frame
float64[] deformation_y             # [m] static deformation delta_yi
float64[] deformation_z             # [m] static deformation delta_zi (normal approach)
float64[] stiffness_x               # [N/m] composite local stiffness k_xi (eq. 3.27)
float64[] stiffness_y               # [N/m] composite local stiffness k_yi
float64[] stiffness_z               # [N/m] composite local stiffness k_zi
float64[36] stiffness_matrix        # [K] 6x6 about the CG, fixture axes, row-major [N/m, N/rad, N m/rad]
float64[36] mass_matrix             # [M] 6x6, row-major [kg, kg m^2]
float64[] natural_frequencies       # [Hz] ascending
float64 equilibrium_residual        # [N] norm of the static force-moment residual
# Added beyond the contract:
float64[] clamp_force               # [N] clamp forces the solution is for (clamps in config order)
geometry_msgs/Point center_of_mass  # [m] CG about which [K], [M] and the motion are taken
float64 mass                        # [kg] workpiece mass of the solution
float64 friction                    # mu_s used
float64[36] mass_rate_matrix        # [dM/dt] 6x6 row-major [kg/s, kg m^2/s]
float64[] mean_pressure_ratio       # [1] mean Hertz contact pressure P / (pi a^2) over the yield strength S_y (eq. 3.18 is <= 1); NaN: no S_y
float64[] peak_pressure_ratio       # [1] peak Hertz pressure 1.5 P / (pi a^2) over S_y (first yield near 1.1, plastic indentation near 3)
float64 damping_ratio               # modal damping ratio zeta in use
