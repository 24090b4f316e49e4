"""Corotational fibre beam finite-element reference for planar elasto-plastic beam systems.

The truth the reduced modal model is judged by; it shares no code with it.

    Beam, Pin, Hinge, Clamp, EndLoad, System   -- the problem (api.py)
    FEOptions                                   -- resolution and solver settings (options.py)
    simulate(system, duration, output_interval, options, progress=None) -> FEResult
    static_solve(system, options, load_steps=20, control=None, ...) -> StaticResult
    write_xdmf(result, folder, stem)            -- ParaView time series

Modules, one idea each: mesh (scikit-fem mesh, Lobatto sections, Hermite curvature
operators), section (fibre layout), material (return map), corotational (element
force and tangent), inertia (corotational consistent inertia and gravity), joints
(DOF numbering, rigid initial state), assembly (the discrete model, band structure),
banded (band LU), integrator (generalised-alpha + Newton), problem (the compiled
hooks the integrator calls), outputs (MODEL.md section 4 quantities), energy,
dynamics (simulate), static (static_solve), xdmf, benchmark.
"""
from .api import Beam, Clamp, EndLoad, FEResult, Hinge, Pin, SimulationError, System
from .options import SPECS as OPTION_SPECS
from .options import FEOptions, OptionError
from .dynamics import simulate
from .static import StaticResult, static_solve
from .xdmf import write_xdmf

__all__ = ["Beam", "Pin", "Hinge", "Clamp", "EndLoad", "System", "FEOptions", "OptionError", "OPTION_SPECS", "FEResult",
           "SimulationError", "simulate", "static_solve", "StaticResult", "write_xdmf"]
