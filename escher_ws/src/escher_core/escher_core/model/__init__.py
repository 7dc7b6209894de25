"""ESCHER's model: the vocabulary (`names`: contacts, sides, frames, joint groups) and the
Pinocchio model (free-flyer base) shared by controller, estimator and motion manager.

`RobotModel` is imported on first use, so that `from escher_core.model import names` does not
load Pinocchio.
"""
_LAZY = ("CONTACT_FRAMES", "ContactGeometry", "RobotModel")

__all__ = list(_LAZY)


def __getattr__(name: str):
    if name in _LAZY:
        from escher_core.model import robot_model
        return getattr(robot_model, name)
    raise AttributeError(f"module 'escher_core.model' has no attribute {name!r}")
