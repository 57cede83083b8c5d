# End mill geometry.
string id
float64 diameter           # [m]
float64 flute_length       # [m]
float64 corner_radius      # [m] 0 for a flat end mill, diameter/2 for a ball end mill
uint32 flutes
float64 helix_angle        # [rad]
