"""Pinocchio model of ESCHER (free-flyer base), shared by controller, estimator, motion manager."""
from escher_core.model.robot_model import CONTACT_FRAMES, ContactGeometry, RobotModel

__all__ = ["CONTACT_FRAMES", "ContactGeometry", "RobotModel"]
