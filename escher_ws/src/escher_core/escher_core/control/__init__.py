"""Whole-body momentum control (thesis Ch. 3.3, 4.2-4.3): QP, tasks, contacts, controller, handover."""
from escher_core.control.config import ControllerConfig
from escher_core.control.controller import MomentumController
from escher_core.control.qp import QpSolution, WholeBodyQP
from escher_core.control.result import ControllerResult

__all__ = ["ControllerConfig", "ControllerResult", "MomentumController", "QpSolution", "WholeBodyQP"]
