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
import importlib

# each name's module and its name there, imported at the name's first use: the options and the
# problem description (all a scene reader needs) then load without scikit-fem, meshio and numba
_SOURCES = {**{name: ("api", name) for name in ("Beam", "Pin", "Hinge", "Clamp", "EndLoad", "System", "FEResult",
                                                "SimulationError")},
            "FEOptions": ("options", "FEOptions"), "OptionError": ("options", "OptionError"),
            "OPTION_SPECS": ("options", "SPECS"), "simulate": ("dynamics", "simulate"),
            "static_solve": ("static", "static_solve"), "StaticResult": ("static", "StaticResult"),
            "write_xdmf": ("xdmf", "write_xdmf")}

__all__ = list(_SOURCES)


def __getattr__(name):
    if name not in _SOURCES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, attribute = _SOURCES[name]
    value = getattr(importlib.import_module(f".{module}", __name__), attribute)
    globals()[name] = value
    return value
