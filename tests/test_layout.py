"""The dependency direction: the two models import nothing of each other or of the harness; the
harness's modules, and its packages, import each other without a cycle (every import statement, at
module level or inside a function, read from the source); the metrics are leaves; and a run imports
only what its model uses."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def module_imports(package: str, root: Path = ROOT) -> dict[str, set[str]]:
    """For every module of a package, the modules it imports anywhere in its source, inside functions
    too (absolute names): an import deferred to a call still ties the two modules together."""
    graph = {}
    for path in (root / package).rglob("*.py"):
        parts = path.relative_to(root).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        here = name if path.name == "__init__.py" else name.rpartition(".")[0]
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here.split(".")[:len(here.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module
                deps.add(target)
                deps |= {f"{target}.{a.name}" for a in node.names}
        graph[name] = deps
    return graph


def test_the_models_know_nothing_of_each_other_or_of_the_harness():
    for package, foreign in (("modal_model", ("fem_reference", "rigid_model", "comparisons")),
                             ("fem_reference", ("modal_model", "rigid_model", "comparisons")),
                             ("rigid_model", ("modal_model", "fem_reference", "comparisons"))):
        for module, deps in module_imports(package).items():
            bad = sorted(d for d in deps if d.split(".")[0] in foreign)
            assert not bad, f"{module} imports {bad}"


def harness_modules(root: Path = ROOT) -> dict[str, set[str]]:
    """Each module of the harness -> the other modules of the harness it imports."""
    graph = module_imports("comparisons", root)
    return {m: {d for d in deps if d in graph and d != m} for m, deps in graph.items()}


def package_of(module: str) -> str:
    """comparisons.report for comparisons.report.pages; a module directly in comparisons is a node
    of its own (comparisons.quantities)."""
    return ".".join(module.split(".")[:2])


def harness_packages(root: Path = ROOT) -> dict[str, set[str]]:
    """Each package of the harness -> the other packages whose modules its modules import."""
    packages: dict[str, set[str]] = {}
    for m, deps in harness_modules(root).items():
        packages.setdefault(package_of(m), set()).update(package_of(d) for d in deps)
    return {p: deps - {p} for p, deps in packages.items()}


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A path of the graph that comes back to where it started, or None."""
    done, path = set(), []

    def visit(m):
        if m in path:
            return path[path.index(m):] + [m]
        if m in done:
            return None
        path.append(m)
        for d in sorted(graph[m]):
            found = visit(d)
            if found:
                return found
        path.pop()
        done.add(m)
        return None

    for m in sorted(graph):
        found = visit(m)
        if found:
            return found
    return None


def test_the_harness_imports_without_a_cycle():
    graph = harness_modules()
    found = cycle(graph)
    assert found is None, "import cycle: " + " -> ".join(found)
    assert len(graph) >= 20


def test_the_harness_packages_import_each_other_one_way():
    """A cycle through two packages is one even when no module imports itself back: the report's
    pipeline runs a study, so the studies may not import the report (the page helpers and chart
    styles both use are in comparisons.html_pages and comparisons.chart_style)."""
    graph = harness_packages()
    found = cycle(graph)
    assert found is None, "packages importing each other: " + " -> ".join(found)
    assert {"comparisons.metrics", "comparisons.report", "comparisons.studies"} <= set(graph)


# what a metric may use: it computes on arrays in memory, and neither runs a model nor reads a file
METRICS_MAY_IMPORT = ("__future__", "math", "dataclasses", "typing", "numpy", "scipy", "comparisons.quantities",
                      "comparisons.metrics")


def test_the_metrics_are_leaves():
    for module, deps in module_imports("comparisons").items():
        if module.startswith("comparisons.metrics"):
            bad = sorted(d for d in deps if not any(d == a or d.startswith(a + ".") for a in METRICS_MAY_IMPORT))
            assert not bad, f"{module} imports {bad}"


RUN_AND_LIST = r"""
import sys
from comparisons.cli import main
code = main(["run", sys.argv[1], "--model", sys.argv[2], "--quiet", "--out", sys.argv[3]])
print(" ".join(sorted(sys.modules)))
sys.exit(code)
"""
# what neither model's run uses: the report's and the studies' libraries, and scipy.optimize (0.3 to 1 s of
# import that numba's own start-up, which imports scipy.linalg, does not need)
NOT_FOR_A_RUN = ("matplotlib", "pyvista", "dask", "distributed", "scipy.optimize", "scipy.ndimage", "scipy.integrate",
                 "tqdm")                # a quiet run draws no progress bar
# numba's BLAS check wants these two, which a run loads without the rest of scipy.linalg
# (comparisons.runs.blas_preload); a modal run on the paper's basis needs no more of it
PRELOADED = ("scipy.linalg.cython_blas", "scipy.linalg.cython_lapack")


@pytest.mark.parametrize("model, other", [("modal", ("fem_reference.dynamics", "fem_reference.xdmf", "skfem",
                                                     "meshio", "scipy.sparse", "scipy.linalg")),
                                          ("fem", ("modal_model.model", "modal_model.records"))])
def test_a_run_imports_what_its_model_uses_and_no_more(tmp_path, model, other):
    """A process pays for every import: ``beamval run`` loads its own model, not the other one (the
    scene reader checks both models' options, which load without either model)."""
    text = (ROOT / "comparisons" / "scenes" / "bundled" / "paper_single_elastic.toml").read_text()
    scene = tmp_path / "short.toml"
    scene.write_text(text.replace("duration = 2.0", "duration = 0.005"))
    proc = subprocess.run([sys.executable, "-c", RUN_AND_LIST, str(scene), model, str(tmp_path / "r.h5")],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    loaded = proc.stdout.split()
    unwanted = [m for m in loaded if any(m == u or m.startswith(u + ".") for u in NOT_FOR_A_RUN + other)
                and m not in PRELOADED]
    assert not unwanted, f"a {model} run imports {unwanted}"
