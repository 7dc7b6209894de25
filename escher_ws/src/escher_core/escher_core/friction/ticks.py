"""Group the sensor messages of one sim tick (same header stamp) into a SensorTick.

Live, the friction_estimator node feeds messages as they arrive; offline, the bag reader feeds
the recorded ones; both get the same ticks in stamp order (offline replay == live).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core import messages, topics
from escher_core.model import names
from escher_core.stamps import StampGroups

# the role of each sensor topic in a tick (an ankle F/T sensor's role is its foot contact)
SENSOR_ROLES: dict[str, str] = {topics.JOINT_STATES: "joints", topics.ODOMETRY: "odom",
                                **{topic: foot for foot, topic in topics.ANKLE_FT.items()}, topics.IMU: "imu"}


@dataclass
class SensorTick:
    """Everything the estimator reads at one tick; SI units, Pinocchio q/v convention."""

    t: float                    # s, sim time
    stamp_ns: int
    q: np.ndarray
    v: np.ndarray
    ft: dict[str, tuple[np.ndarray, np.ndarray]]   # foot contact -> (force N, torque N*m), sensor frame
    specific_force: np.ndarray  # m/s^2, IMU frame
    gyro: np.ndarray            # rad/s, IMU frame
    imu_orientation: np.ndarray  # xyzw, IMU frame in the world


class TickAssembler:
    """Collects messages by stamp; `add()` returns the ticks completed by that message, in order.

    A tick is complete when all five sensor topics have a message with its stamp; the grouping
    (out-of-order arrival, an incomplete tick given up once a tick more than `horizon_ns` newer
    has arrived, counted in `dropped`) is escher_core.stamps.StampGroups'.

    Topics are the resolved names in `namespace` ("" or "/r1"): what a bag stores and what a
    node's subscription reports (`topics` lists them).
    """

    def __init__(self, joint_names: list[str], horizon_ns: int = 500_000_000, namespace: str = ""):
        self.joint_order = messages.JointOrder(joint_names)
        self.roles = {topics.absolute(name, namespace): role for name, role in SENSOR_ROLES.items()}
        self.groups = StampGroups(self.roles.values(), horizon_ns)

    @property
    def dropped(self) -> int:
        """Ticks given up incomplete."""
        return self.groups.dropped

    def add(self, topic: str, msg) -> list[SensorTick]:
        role = self.roles.get(topic)
        if role is None:
            return []
        return [self.build(stamp, parts) for stamp, parts in
                self.groups.add(role, messages.stamp_nanoseconds(msg), msg)]

    @property
    def topics(self) -> tuple[str, ...]:
        """The resolved names of the sensor topics a tick is made of."""
        return tuple(self.roles)

    def skip_through(self, stamp_ns: int) -> None:
        """Ignore every message stamped at or before `stamp_ns` (some of those ticks' messages
        went elsewhere): the next tick is the first one entirely after it."""
        self.groups.skip_through(stamp_ns)

    def build(self, stamp: int, parts: dict[str, object]) -> SensorTick:
        q, v, _ = messages.robot_state(parts["odom"], parts["joints"], self.joint_order)
        sf, gyro, orientation = messages.imu(parts["imu"])
        return SensorTick(t=stamp * 1e-9, stamp_ns=stamp, q=q, v=v,
                          ft={foot: messages.wrench(parts[foot]) for foot in names.FEET},
                          specific_force=sf, gyro=gyro, imu_orientation=orientation)
