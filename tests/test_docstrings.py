"""Every public function and class has a numpydoc docstring the documentation site can render.

numpydoc's own validator judges each docstring (``numpydoc.validate.validate``); this file only
decides what is public and which of its checks are required.

What is public, per entry of ``PUBLIC``:

- a package or module with an ``__all__``: the names in it (the package's declared surface; the
  lazily imported names of ``fem_reference`` and ``rigid_model`` included); such a package's
  modules, which the harness and the documentation's module pages also reach into, are judged
  whole where ``PUBLIC`` lists them one by one;
- otherwise every module-level function and class defined in the module, or in the package's
  modules, whose name and module names do not start with an underscore;
- and, for every public class, the public methods, class and static methods and properties
  defined in the class itself (inherited ones are judged where they are defined). An override
  without a docstring of its own (a model adapter's ``run``) shows its base's, as autodoc does
  (``autodoc_inherit_docstrings``), and is judged there: the protocol is documented once.

Numba-compiled kernels (``@njit`` dispatchers) are internal: they are the compiled inner loops of
the public functions, called with arrays laid out for them, and are not found by the module walk
(a dispatcher is not a function). A dispatcher named in an ``__all__`` is public like any other
name, and its Python function's docstring is judged.

Constants and other data named in an ``__all__`` are not judged: autodoc documents them from
``#:`` comments, not docstrings.
"""
import importlib
import inspect
import pkgutil

import pytest
from numpydoc.docscrape import get_doc_object
from numpydoc.validate import validate

# The packages (or modules) whose public surface passes; a new module joins the list when it does.
PUBLIC = ["fem_reference", "rigid_model",
          # banded and problem hold compiled kernels only: nothing public to judge
          *(f"fem_reference.{m}" for m in ("api", "assembly", "benchmark", "corotational", "dynamics", "energy",
                                           "inertia", "integrator", "joints", "material", "mesh", "options",
                                           "outputs", "pacing", "section", "static", "validity", "xdmf")),
          *(f"rigid_model.{m}" for m in ("api", "chain", "dynamics", "integration", "options", "outputs",
                                         "rotation", "statics", "system")),
          "comparisons.chart_style", "comparisons.html_pages", "comparisons.registry",
          "comparisons.metrics.energy", "comparisons.metrics.errors", "comparisons.metrics.events",
          "comparisons.metrics.grids", "comparisons.metrics.oscillation", "comparisons.metrics.tables",
          "comparisons.models.fem", "comparisons.models.protocol", "comparisons.models.rigid",
          "comparisons.models.systems", "comparisons.report.beam_pictures", "comparisons.report.pictures",
          "comparisons.runs.baselines", "comparisons.runs.feasibility", "comparisons.runs.files",
          "comparisons.runs.folders", "comparisons.runs.imported", "comparisons.runs.parallel",
          "comparisons.runs.results", "comparisons.runs.run", "comparisons.runs.snapshots",
          "comparisons.scenes.catalogue", "comparisons.scenes.histories",
          # elasticity, equations, floating_frame, full_kinematics, joints, linalg, loads, plasticity and
          # stiffening hold compiled kernels only: nothing public to judge
          *(f"modal_model.{m}" for m in ("bases", "cost", "entry", "integrators", "invariants", "modes",
                                         "options", "outputs", "pacing", "records", "statics", "step_control",
                                         "system", "tableaux", "validity")),
          "comparisons.cli", "comparisons.quantities",
          "comparisons.metrics.compare", "comparisons.metrics.registry", "comparisons.metrics.spans",
          "comparisons.models.modal", "comparisons.models.modal_bench",
          "comparisons.report.claims", "comparisons.report.compared", "comparisons.report.outcomes",
          "comparisons.runs.provenance",
          "comparisons.scenes.checks", "comparisons.scenes.parse", "comparisons.scenes.reader",
          "comparisons.scenes.schema", "comparisons.scenes.sections",
          *(f"comparisons.studies.{m}" for m in ("answer", "design", "distributed", "outputs", "page", "store",
                                                 "study")),
          "modal_model", "modal_model.model", "comparisons.metrics.thresholds",
          *(f"comparisons.{m}" for m in ("metrics", "models", "report", "runs", "scenes", "studies")),
          "comparisons.report.figures", "comparisons.report.pages", "comparisons.report.pipeline"]

# The checks a docstring must pass, and why. The others numpydoc offers are style or editorial
# choices left to the writer: an extended summary, See Also and its entries' punctuation, Examples
# (ES01, SA01..SA04, EX01), the whitespace around the quotes and tabs (GL01, GL02, GL03, GL05), where
# a deprecation note goes (GL09), a summary in the imperative (SS05: the project also writes summaries
# as noun phrases, "The drift of a run's total energy."), a named single return (RT02: a name carries
# the quantity and its unit), the spelling of types (PR05, PR06), and the capital letter and full
# stop of parameter and return descriptions (PR08, PR09, RT04, RT05).
REQUIRED = {
    "GL08": "a docstring exists",
    "GL06": "only numpydoc's sections: an unknown one renders as plain text, or not at all",
    "GL07": "sections in numpydoc's order, the order the rendered page shows them in",
    "GL10": "reST directives end in '::', else Sphinx renders them as text",
    "SS01": "a one-line summary: the autosummary tables of the site show it",
    "SS02": "the summary starts with a capital letter",
    "SS03": "the summary ends with a full stop",
    "SS04": "the summary has no leading whitespace",
    "SS06": "the summary fits on one line: autosummary cuts it at the line's end",
    "PR01": "every parameter of the signature is documented",
    "PR02": "no documented parameter the signature lacks (a renamed or removed one)",
    "PR03": "parameters documented in the signature's order",
    "PR04": "every parameter has a type (with its shape and unit where physical)",
    "PR07": "every parameter has a description",
    "PR10": "'name : type', with the space: without it numpydoc reads 'name: type' as the name",
    "RT01": "a function that returns something has a Returns section",
    "RT03": "every return value has a description",
    "YD01": "a generator has a Yields section",
}


def _is_kernel(obj):
    """Whether `obj` is a numba dispatcher (an ``@njit`` function)."""
    return hasattr(obj, "py_func") and not inspect.isfunction(obj)


def _modules(entry):
    """The modules of `entry`: the module itself and, for a package, its public submodules."""
    root = importlib.import_module(entry)
    yield root
    if hasattr(root, "__path__"):
        for info in pkgutil.walk_packages(root.__path__, prefix=f"{entry}."):
            if not any(part.startswith("_") for part in info.name.split(".")):
                yield importlib.import_module(info.name)


def _documented(obj):
    """The object whose docstring documents `obj`, or None when `obj` is neither function nor class.

    A decorated function (``functools.lru_cache``, ``functools.wraps``) is judged by the function
    it wraps, so that numpydoc sees a function (and checks its Returns); a numba dispatcher by
    its Python function.
    """
    if _is_kernel(obj):
        return obj.py_func
    if inspect.isclass(obj):
        return obj
    unwrapped = inspect.unwrap(obj) if callable(obj) else obj
    return unwrapped if inspect.isfunction(unwrapped) else None


def _declared(entry):
    """(qualified name, object) for the public functions and classes of `entry`, methods not included."""
    root = importlib.import_module(entry)
    if hasattr(root, "__all__"):
        for name in root.__all__:
            if (documented := _documented(getattr(root, name))) is not None:
                yield f"{entry}.{name}", documented
        return
    for module in _modules(entry):
        exported = getattr(module, "__all__", None)
        names = exported or [n for n in vars(module) if not n.startswith("_")]
        for name in names:
            obj = getattr(module, name)
            if exported is None and (_is_kernel(obj) or getattr(obj, "__module__", None) != module.__name__):
                continue              # a kernel, or a name imported from elsewhere
            if (documented := _documented(obj)) is not None:
                yield f"{module.__name__}.{name}", documented


def _inherits_docstring(cls, name, member):
    """Whether `member`, an attribute of `cls` named `name`, overrides a base's without a docstring."""
    own = member.__doc__ if isinstance(member, property) else getattr(inspect.unwrap(
        getattr(member, "__func__", member)), "__doc__", None)
    return not own and any(name in vars(base) for base in cls.__mro__[1:] if base is not object)


def _methods(cls):
    """(name, object) for the public methods and properties defined in `cls` itself."""
    for name, member in vars(cls).items():
        if name.startswith("_") or _inherits_docstring(cls, name, member):
            continue
        if isinstance(member, (classmethod, staticmethod)):
            yield name, inspect.unwrap(member.__func__)
        elif isinstance(member, property):
            yield name, member
        elif not inspect.isclass(member) and (documented := _documented(member)) is not None:
            yield name, documented    # a class here is a field's default value (``kind: type = float``)


def public_objects(entry):
    """(qualified name, object) for everything public in `entry`, methods of public classes included."""
    seen = set()
    for qualified, obj in _declared(entry):
        if id(obj) in seen:           # one object exported under several names is judged once
            continue
        seen.add(id(obj))
        yield qualified, obj
        if inspect.isclass(obj):
            for name, member in _methods(obj):
                yield f"{qualified}.{name}", member


def offences(obj):
    """The required checks `obj`'s docstring fails, as 'CODE message' lines."""
    report = validate(get_doc_object(obj))
    return [f"{code} {message}" for code, message in report["errors"] if code in REQUIRED]


@pytest.mark.parametrize("entry", PUBLIC)
def test_every_public_function_and_class_has_a_numpydoc_docstring(entry):
    judged = list(public_objects(entry))
    assert judged, f"{entry}: nothing public found, so nothing was checked"
    failures = {name: found for name, obj in judged if (found := offences(obj))}
    listing = "\n".join(f"{name}: {'; '.join(found)}" for name, found in sorted(failures.items()))
    assert not failures, f"{len(failures)} of {len(judged)} public objects of {entry}:\n{listing}"
