"""Faults the comms manager injects into what it publishes (issue 18): `fault.Fault` describes one
(kind, target, sim-time window, magnitude, fraction), `sensor_filter.SensorFaults` applies the
active ones to each published sensor message."""
from escher_core.faults.fault import BOX, BOX_KINDS, FAULTED_SENSORS, KINDS, SENSOR_KINDS, Fault, check_fault
from escher_core.faults.sensor_filter import SensorFaults

__all__ = ["BOX", "BOX_KINDS", "FAULTED_SENSORS", "KINDS", "SENSOR_KINDS", "Fault", "SensorFaults", "check_fault"]
