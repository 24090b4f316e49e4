"""Assumed-mode floating-frame model of planar elasto-plastic beam systems.

Shi & Liu's method (MODEL.md section 2): each beam a floating frame with axial and
transverse modes, first-order geometric stiffening, fibre plasticity on an n1 x n2
grid, beams joined by revolute hinges.  A run is a pure function of its inputs:

    from modal_model import Beam, Pin, System, ModalOptions, simulate
    result = simulate(System(beams=(Beam(...),), joints=(Pin(0),)), 2.0, 1e-3, ModalOptions())
"""
from .model import ModalResult, SimulationFailed, simulate
from .options import ModalOptions, OptionError, documentation
from .system import Beam, Clamp, EndLoad, Hinge, Pin, RotationHistory, System

__all__ = ["Beam", "Clamp", "EndLoad", "Hinge", "Pin", "RotationHistory", "System", "ModalOptions",
           "OptionError", "ModalResult", "SimulationFailed", "simulate", "documentation"]
