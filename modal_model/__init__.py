"""Assumed-mode floating-frame model of planar elasto-plastic beam systems.

Shi & Liu's method (MODEL.md section 2): each beam a floating frame with axial and
transverse modes, first-order geometric stiffening, fibre plasticity on an n1 x n2
grid, beams joined by revolute hinges.  A run is a pure function of its inputs:

    from modal_model import Beam, Pin, System, ModalOptions, simulate
    result = simulate(System(beams=(Beam(...),), joints=(Pin(0),)), 2.0, 1e-3, ModalOptions())

``estimate`` (same arguments) says beforehand how many steps and how much wall time that run
will take, and what limits its step.
"""
import importlib

# each name's module, imported at the name's first use: the options and the system description
# (all a scene reader needs) then load without the compiled model and numba
_MODULES = {"Beam": "system", "Clamp": "system", "EndLoad": "system", "Hinge": "system", "Pin": "system",
            "RotationHistory": "system", "System": "system", "ModalOptions": "options", "OptionError": "options",
            "documentation": "options", "ModalResult": "model", "SimulationFailed": "model", "simulate": "model",
            "CostEstimate": "cost", "estimate": "cost"}

__all__ = list(_MODULES)


def __getattr__(name):
    if name not in _MODULES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_MODULES[name]}", __name__), name)
    globals()[name] = value
    return value
