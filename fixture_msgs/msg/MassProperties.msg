# Mass properties of the workpiece as material is removed (thesis Sections 3.5, 5.3).
std_msgs/Header header                   # frame_id: fixture
float64 mass                             # [kg]
geometry_msgs/Point center_of_mass       # [m]
float64[9] inertia                       # [kg m^2] about the CG, fixture axes, row-major
geometry_msgs/Quaternion principal_axes  # rotation from fixture axes to principal axes
float64 mass_rate                        # [kg/s] dm/dt, forward difference along the path
float64[9] inertia_rate                  # [kg m^2/s] dI/dt, row-major
float64 volume                           # [m^3]
float64 removed_fraction                 # [1] removed volume / initial volume
uint32 pass_index                        # tool pass the values belong to
# Added beyond the contract:
geometry_msgs/Point machining_point      # [m] centre of the material the last increment removed (NaN: air move)
float64 time_from_start                  # [s] planned path time of these values
uint32 increment                         # row of the geometry schedule
geometry_msgs/Vector3 engagement_offset  # [m] machining point M minus the tool tip for the increment being cut (thesis Fig. 3.5), tool feed frame: x along the feed, y = tool axis x feed, z along the tool axis; NaN: no material ahead
