"""The hardware stand-in's sensor models (ROS-free, seeded): encoders, joint velocity, effort,
ankle F/T, IMU with its own orientation filter, and the model error of the simulated robot."""
from escher_core.sim.hardware.profile import IDEAL, SensorProfile, available_profiles, load_profile
from escher_core.sim.hardware.stand_in import HardwareReading, HardwareStandIn, hardware_world

__all__ = ["IDEAL", "HardwareReading", "HardwareStandIn", "SensorProfile", "available_profiles",
           "hardware_world", "load_profile"]
