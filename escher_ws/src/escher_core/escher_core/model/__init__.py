"""The robot description: the vocabulary (`names`: contacts, sides, frames, joint groups), the
named postures (`postures`) and the Pinocchio model of ESCHER (free-flyer base) shared by the
controller, the estimators and the motion manager.

`RobotModel` is imported on first use, so that `from escher_core.model import names` does not
load Pinocchio.
"""
_LAZY = ("ContactGeometry", "RobotModel")

__all__ = list(_LAZY)


def __getattr__(name: str):
    if name in _LAZY:
        from escher_core.model import robot_model
        return getattr(robot_model, name)
    raise AttributeError(f"module 'escher_core.model' has no attribute {name!r}")
