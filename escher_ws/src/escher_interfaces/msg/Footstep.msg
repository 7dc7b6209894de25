# One footstep: where a sole frame (l_sole / r_sole, z up) lands on the ground. Lengths m, angles rad.
# In motion_manager/footsteps requests: in the stance frame (the soles' midpoint, their mean heading)
# at the start of the walk; in a FootstepPlan: in the world.
string side              # "left" or "right"
float64 x
float64 y
float64 yaw
float64 single_support   # s, this step's swing time; 0 = the default
float64 double_support   # s, the double support after its touchdown; 0 = the default
