"""Corotational fibre beam finite-element reference for planar elasto-plastic beam systems."""
from .api import (Beam, Clamp, EndLoad, FEOptions, FEResult, Hinge, Pin, SimulationError,
                  System)
from .dynamics import simulate
from .static import StaticResult, static_solve
from .xdmf import write_xdmf

__all__ = ["Beam", "Pin", "Hinge", "Clamp", "EndLoad", "System", "FEOptions", "FEResult",
           "SimulationError", "simulate", "static_solve", "StaticResult", "write_xdmf"]
