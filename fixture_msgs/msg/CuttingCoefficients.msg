# Cutting force coefficients of the linear edge-force end-milling model (Altintas) that the
# clamp planner uses for the loads of the coming passes (thesis Ch. 7 planning): a preset
# before any cut, then a least-squares fit to the forces measured on passes already cut.
std_msgs/Header header
string source              # preset name and reference, or which passes were fitted
uint32[] passes            # passes whose measured forces were fitted (empty: preset)
float64 ktc                # [N/m^2] tangential cutting coefficient
float64 krc                # [N/m^2] radial cutting coefficient
float64 kac                # [N/m^2] axial cutting coefficient
float64 kte                # [N/m] tangential edge coefficient
float64 kre                # [N/m] radial edge coefficient
float64 kae                # [N/m] axial edge coefficient
float64 relative_residual  # RMS fit residual / RMS measured force (NaN for a preset)
float64 condition_number   # of the column-scaled regression matrix (NaN for a preset)
uint32 samples             # measured force samples used (0 for a preset)
