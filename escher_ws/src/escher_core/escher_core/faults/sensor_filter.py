"""The sensor side of the faults: what the comms manager publishes of each sensor message.

`SensorFaults.apply(topic, t, values)` is called once per message about to be published, with the
message's numbers (an F/T: force then torque; the IMU: specific force, rate, orientation; joint
states: positions, velocities, efforts) and its sim time t (s). It returns the numbers to publish,
or None to drop the message:
  silent  -> None
  frozen  -> the numbers of the topic's last message before the fault started (new stamp)
  spike   -> the numbers with `magnitude` added to index 2 (F/T force z, IMU specific force z)
  loss    -> None with probability `fraction` (one seeded generator per fault, drawn per message)
Faults on one topic compose in the order they were added; an ended fault is forgotten.
"""
from __future__ import annotations

import numpy as np

from escher_core.faults.fault import Fault

SPIKE_INDEX = 2   # F/T force z (N), IMU specific force z (m/s^2)


class SensorFaults:
    def __init__(self) -> None:
        self.faults: list[Fault] = []
        self._rng: dict[int, np.random.Generator] = {}
        self._frozen: dict[tuple[int, str], np.ndarray] = {}
        self._last: dict[str, np.ndarray] = {}
        self.dropped: dict[str, int] = {}

    def add(self, fault: Fault) -> None:
        """Start `fault` (a sensor fault, from check_fault) at its start time."""
        if not fault.topics:
            raise ValueError(f"{fault.kind} is not a sensor fault")
        self.faults.append(fault)
        self._rng[id(fault)] = np.random.default_rng(fault.seed)

    def active(self, t: float) -> list[Fault]:
        return [f for f in self.faults if f.active(t)]

    def apply(self, topic: str, t: float, values: np.ndarray) -> np.ndarray | None:
        """The numbers to publish on `topic` at sim time `t` (s), or None: the message is dropped."""
        self.faults = [f for f in self.faults if f.duration == 0 or t < f.start + f.duration - 1e-12]
        out = np.asarray(values, dtype=float)
        for fault in self.faults:
            if topic not in fault.topics or not fault.active(t):
                continue
            if fault.kind == "silent" or (fault.kind == "loss" and self._rng[id(fault)].random() < fault.fraction):
                self.dropped[topic] = self.dropped.get(topic, 0) + 1
                return None
            if fault.kind == "frozen":
                key = (id(fault), topic)
                out = self._frozen.setdefault(key, self._last.get(topic, out).copy())
            elif fault.kind == "spike":
                out = out.copy()
                out[SPIKE_INDEX] += fault.magnitude
        if not any(f.kind == "frozen" and topic in f.topics and f.active(t) for f in self.faults):
            self._last[topic] = np.array(values, dtype=float)
        return out
