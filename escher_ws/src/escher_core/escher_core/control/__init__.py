"""Whole-body momentum control (thesis Ch. 3.3, 4.2-4.3): QP, tasks, controller."""
from escher_core.control.config import CONTACTS, ControllerConfig
from escher_core.control.controller import ControllerResult, MomentumController
from escher_core.control.qp import QpSolution, WholeBodyQP

__all__ = ["CONTACTS", "ControllerConfig", "ControllerResult", "MomentumController", "QpSolution",
           "WholeBodyQP"]
