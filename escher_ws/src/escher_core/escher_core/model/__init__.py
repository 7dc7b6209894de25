"""The robot description: the Pinocchio model of ESCHER (free-flyer base), shared by controller,
estimator and motion manager; its vocabulary (names.py) and its named postures (postures.py)."""
from escher_core.model.robot_model import ContactGeometry, RobotModel

__all__ = ["ContactGeometry", "RobotModel"]
