"""Floating-base state estimation (ROS-free): a kinematic-inertial EKF on the IMU, the joint
encoders and the ankle F/T contact detection (Bloesch et al. 2012, flat feet as Rotella et al. 2014)."""
from escher_core.state.config import EstimatorConfig
from escher_core.state.estimator import BaseEstimate, BaseStateEstimator

__all__ = ["BaseEstimate", "BaseStateEstimator", "EstimatorConfig"]
