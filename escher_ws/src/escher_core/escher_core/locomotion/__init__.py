"""Walking (thesis 3.2.1, 3.3): footstep planning, the time-varying DCM plan, swing feet, contacts.

footsteps.py (steps, limits, validation) -> planner.py (goal -> steps) -> gait.py (timing, swing
trajectories, DCM plan: dcm_plan.py, height.py, swing.py) -> walker.py (run a plan against the
clock and the sensed touchdowns). Plain Python: no ROS, no simulator.
"""
from escher_core.locomotion.footsteps import Footstep, Pose2D, Stance, StepLimits, validate_footsteps
from escher_core.locomotion.gait import GaitParams, WalkPlan
from escher_core.locomotion.planner import plan_footsteps
from escher_core.locomotion.walker import FootSensing, GaitCommand, TouchdownParams, Walker

__all__ = ["FootSensing", "Footstep", "GaitCommand", "GaitParams", "Pose2D", "Stance", "StepLimits",
           "TouchdownParams", "WalkPlan", "Walker", "plan_footsteps", "validate_footsteps"]
