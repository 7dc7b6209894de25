"""The hand-force observer: eq. 5.3 applied tick by tick to the robot's own sensors.

Two settings of how it uses them (issue 15; each recorded in FrictionEstimate, a bag recorded
before them re-runs with the old way, their zero):
- orientation: the rotation that turns the IMU's specific force into the world. "imu" (0) is the
  IMU's own filter's orientation (what the thesis's robot reports: its yaw drifts and its tilt is
  off by tenths of a degree to degrees on a swaying robot, several newtons at the hand);
  "estimate" (1) is the base estimate's (pelvis/odom of the state estimator) with the IMU mounting
  from the model.
- force_tare: the hand force tared in the calibration second against its setpoint
  (escher_core.friction.tare: the F/T offsets and the model's mass error).
- crossover_hz: below it the CoG acceleration follows the IMU (escher_core.friction.
  cog_acceleration), so that a tilt error of the orientation cancels against the ankle forces'.
- quasi_static (issue 16, the fast method's): eq. 5.3 without its M xdd_cog term. On the realistic
  profile that term carries 0.6 N of per-tick noise at the hand (IMU and differentiated encoders)
  against 0.13 N of the ankle sensors' own (measured on a recorded ramp, 30 Hz F/T low-pass), while
  the robot standing still during a ramp has no CoG acceleration to speak of; the fast method reads
  its break from the ramp before the hand slides.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core.friction.cog_acceleration import CogAcceleration, check_imu_weight
from escher_core.friction.filters import LowPass
from escher_core.friction.hand_force import (ground_force_on_foot, hand_force_world, mass_below_frame,
                                             to_contact_frame)
from escher_core.friction.tare import ForceTare
from escher_core.friction.ticks import SensorTick
from escher_core.model import names
from escher_core.model.robot_model import RobotModel
from escher_core.rotations import quat_to_matrix


@dataclass(frozen=True)
class ObserverConfig:
    """Filter settings (thesis 5.4.1: low-pass filtered F/T data, Kalman-filtered IMU). dt and
    force_cutoff_hz are the estimator's parameters (EstimatorConfig.observer builds this)."""

    dt: float                        # s, sensor tick period
    force_cutoff_hz: float           # Hz, low-pass of the F/T forces
    imu_std: float = 0.05            # m/s^2, IMU noise assumed by the Kalman filter
    imu_jerk_std: float = 20.0       # m/s^3, the Kalman random-walk rate
    kinematic_cutoff_hz: float = 10.0
    # the IMU's weight in the CoG-acceleration fusion: None = measured in the calibration second
    # (minimum variance, escher_core.friction.cog_acceleration); 0.5 = the thesis's equal fusion
    imu_weight: float | None = None
    fusion_window: float = 0.25      # s, the mean whose noise that fusion minimises (EstimationRun:
                                     # the request's average_window)
    orientation: str = "imu"         # ORIENTATIONS: whose orientation turns the specific force (module doc)
    force_tare: bool = False         # tare the hand force in the calibration second (module doc)
    crossover_hz: float = 0.0        # Hz: below it the CoG acceleration follows the IMU (module doc)
    quasi_static: bool = False       # eq. 5.3 without the M xdd_cog term (module doc)

    def __post_init__(self):
        if not self.dt > 0:
            raise ValueError(f"observer dt must be > 0 s, got {self.dt}")
        check_imu_weight(self.imu_weight)
        if self.orientation not in ORIENTATIONS:
            raise ValueError(f"orientation {self.orientation!r} is not accepted: one of {', '.join(ORIENTATIONS)}")


# the orientation settings and their FrictionEstimate.orientation_source codes (ORIENTATION_IMU, _ESTIMATE)
ORIENTATIONS = {"imu": 0, "estimate": 1}


class HandForceObserver:
    """f_hand in the palm frame of `hand` (a hand contact: left_hand, right_hand) from ankle F/T +
    CoG acceleration (eq. 5.3), N.

    Never reads ground truth: only the sensor tick and the robot model.
    """

    def __init__(self, model: RobotModel, hand: str, config: ObserverConfig):
        self.model, self.config = model, config
        self.hand = names.check_hand(hand)
        self.palm_frame = names.CONTACT_FRAMES[hand]
        self.foot_mass = {foot: mass_below_frame(model.urdf_path, frame)
                          for foot, frame in names.ANKLE_FT_FRAMES.items()}
        self.force_filter = {foot: LowPass(config.force_cutoff_hz, config.dt) for foot in names.FEET}
        self.cog = CogAcceleration(config.dt, config.imu_std, config.imu_jerk_std, config.kinematic_cutoff_hz,
                                   config.imu_weight, config.fusion_window, config.crossover_hz)
        self.estimated_orientation = config.orientation == "estimate"
        self.tare = ForceTare(model.mass, config.force_tare)
        self.setpoint = np.zeros(3)      # N, palm frame: what the hand holds while calibrating

    def start_calibration(self, setpoint) -> None:
        """The calibration second begins: the hand holds `setpoint` (N, palm frame) meanwhile."""
        self.setpoint = np.array(setpoint, dtype=float)
        self.cog.start_calibration()
        self.tare.start()

    @property
    def calibrating(self) -> bool:
        return self.cog.calibrating

    def finish_calibration(self) -> None:
        """Fix the IMU bias, the fusion weight and the tare from the calibration second."""
        self.cog.finish_calibration()
        self.tare.finish()

    def __call__(self, tick: SensorTick) -> np.ndarray:
        m = self.model
        m.update_kinematics(tick.q, tick.v)   # eq. 5.3 needs no dynamics terms
        feet = []
        for foot, frame in names.ANKLE_FT_FRAMES.items():
            _, rotation = m.frame_placement(frame)
            force = self.force_filter[foot](tick.ft[foot][0])
            feet.append(ground_force_on_foot(force, rotation, self.foot_mass[foot]))
        if self.estimated_orientation:
            _, imu_rotation = m.frame_placement(names.IMU_FRAME)
        else:
            q = np.asarray(tick.imu_orientation, dtype=float)
            imu_rotation = quat_to_matrix(q / np.linalg.norm(q))
        a_cog = self.cog(tick.specific_force, imu_rotation, m.vcom, tick.t)
        f_world = hand_force_world(m.mass, np.zeros(3) if self.config.quasi_static else a_cog, feet)
        _, palm_rotation = m.frame_placement(self.palm_frame)
        if self.tare.calibrating:
            self.tare.add(tick.t, hand_force_world(m.mass, np.zeros(3), feet), palm_rotation @ self.setpoint, m.vcom)
        return to_contact_frame(f_world - self.tare.offset, palm_rotation)

