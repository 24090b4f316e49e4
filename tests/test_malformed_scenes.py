"""A battery of malformed scenes, each run through ``beamval run`` under both models: every one
is refused with exit 2, the file and the key named, no traceback, nothing computed, no result.

Each case edits the paper's elasto-plastic single pendulum in one place, so the refusal can
only come from that edit (the unedited scene loads: ``test_the_base_scene_is_valid``).
"""
import copy
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from comparisons.runs import run as runs
from comparisons.cli import main
from comparisons.scenes.reader import BUNDLED

ROOT = Path(__file__).resolve().parent.parent
BASE = tomllib.loads((BUNDLED / "paper_single_epp.toml").read_text())


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" for c in v) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def toml_text(doc: dict) -> str:
    lines = []
    for section, body in doc.items():
        tables = body if isinstance(body, list) else [body]
        for table in tables:
            if not isinstance(table, dict):             # a section that is not a table: written as a key
                lines.append(f"{section} = {toml_value(body)}")
                break
            lines.append(f"[[{section}]]" if isinstance(body, list) else f"[{section}]")
            lines += [f'"{k}" = {toml_value(v)}' if "." in k else f"{k} = {toml_value(v)}" for k, v in table.items()]
            lines.append("")
    return "\n".join(lines)


def edit(section, key, value, index=0):
    """Set section.key (in the index-th table of an array of tables) to value; ... deletes it."""
    def apply(doc):
        table = doc.setdefault(section, {})
        if isinstance(table, list):
            table = table[index]
        if value is ...:
            del table[key]
        else:
            table[key] = value
    return apply


def add(section, table):
    def apply(doc):
        doc.setdefault(section, []).append(table)
    return apply


def replace(section, value):
    def apply(doc):
        doc[section] = value
    return apply


HINGED = {"type": "hinge", "parent": "link", "child": "link2"}
SECOND = {**BASE["beams"][0], "name": "link2"}

# (case id, edit of the parsed base scene, the key the refusal must name)
CASES = [
    # [fem]: each value the FE option table refuses, and the modal model must refuse too
    ("fem-fibre-layers-0", edit("fem", "fibre_layers", 0), "fem.fibre_layers"),
    ("fem-fibre-layers-1", edit("fem", "fibre_layers", 1), "fem.fibre_layers"),
    ("fem-rho-inf-2", edit("fem", "rho_inf", 2.0), "fem.rho_inf"),
    ("fem-rho-inf-negative", edit("fem", "rho_inf", -0.1), "fem.rho_inf"),
    ("fem-mass-foo", edit("fem", "mass", "foo"), "fem.mass"),
    ("fem-mass-lumped-alone", edit("fem", "mass", "lumped"), "fem.mass"),
    ("fem-dt-nan", edit("fem", "dt", math.nan), "fem.dt"),
    ("fem-dt-negative", edit("fem", "dt", -1e-4), "fem.dt"),
    ("fem-dt-zero", edit("fem", "dt", 0.0), "fem.dt"),
    ("fem-dt-not-dividing", edit("fem", "dt", 3e-4), "fem.dt"),
    ("fem-dt-string", edit("fem", "dt", "1e-4"), "fem.dt"),
    ("fem-elements-string", edit("fem", "elements_per_beam", "forty"), "fem.elements_per_beam"),
    ("fem-elements-0", edit("fem", "elements_per_beam", 0), "fem.elements_per_beam"),
    ("fem-elements-float", edit("fem", "elements_per_beam", 40.5), "fem.elements_per_beam"),
    ("fem-elements-huge", edit("fem", "elements_per_beam", 10**9), "fem.elements_per_beam"),
    ("fem-section-points-1", edit("fem", "section_points", 1), "fem.section_points"),
    ("fem-newton-rtol-inf", edit("fem", "newton_rtol", math.inf), "fem.newton_rtol"),
    ("fem-newton-rtol-negative", edit("fem", "newton_rtol", -1e-10), "fem.newton_rtol"),
    ("fem-newton-rtol-loose", edit("fem", "newton_rtol", 0.5), "fem.newton_rtol"),
    ("fem-newton-atol-nan", edit("fem", "newton_atol", math.nan), "fem.newton_atol"),
    ("fem-max-newton-0", edit("fem", "max_newton", 0), "fem.max_newton"),
    ("fem-step-cuts-negative", edit("fem", "max_step_cuts", -1), "fem.max_step_cuts"),
    ("fem-plasticity-string", edit("fem", "plasticity", "yes"), "fem.plasticity"),
    ("fem-snapshots-int", edit("fem", "keep_snapshots", 1), "fem.keep_snapshots"),
    ("fem-resolution-fine", edit("fem", "resolution", "fine"), "fem.resolution"),
    ("fem-unknown-key", edit("fem", "elements", 40), "fem.elements"),
    # [modal]
    ("modal-rtol-nan", edit("modal", "rtol", math.nan), "modal.rtol"),
    ("modal-atol-inf", edit("modal", "atol", math.inf), "modal.atol"),
    ("modal-rtol-zero", edit("modal", "rtol", 0.0), "modal.rtol"),
    ("modal-modes-0", edit("modal", "transverse_modes", 0), "modal.transverse_modes"),
    ("modal-modes-string", edit("modal", "transverse_modes", "3"), "modal.transverse_modes"),
    ("modal-modes-huge", edit("modal", "axial_modes", 10**6), "modal.axial_modes"),
    ("modal-grid-short", edit("modal", "grid", [20]), "modal.grid"),
    ("modal-grid-string", edit("modal", "grid", [20, "a"]), "modal.grid"),
    ("modal-grid-huge", edit("modal", "grid", [20, 10**6]), "modal.grid"),
    ("modal-axial-wobbly", edit("modal", "axial", "wobbly"), "modal.axial"),
    ("modal-integrator-euler", edit("modal", "integrator", "euler"), "modal.integrator"),
    ("modal-max-step-negative", edit("modal", "max_step", -1.0), "modal.max_step"),
    ("modal-quadrature-2", edit("modal", "quadrature_points", 2), "modal.quadrature_points"),
    ("modal-unknown-key", edit("modal", "modes", 3), "modal.modes"),
    # values out of any physical range, or of no number at all
    ("length-1e300", edit("beams", "length", 1e300), "beams[0].length"),
    ("density-1e300", edit("beams", "density", 1e300), "beams[0].density"),
    ("modulus-1e300", edit("beams", "youngs_modulus", 1e300), "beams[0].youngs_modulus"),
    ("gravity-1e300", edit("scene", "gravity", [0.0, -1e300]), "scene.gravity[1]"),
    ("width-1e300", edit("beams", "width", 1e300), "beams[0].width"),
    ("length-negative", edit("beams", "length", -1.0), "beams[0].length"),
    ("length-bool", edit("beams", "length", True), "beams[0].length"),
    ("length-inf", edit("beams", "length", math.inf), "beams[0].length"),
    ("density-zero", edit("beams", "density", 0.0), "beams[0].density"),
    ("height-above-length", edit("beams", "height", 2.0), "beams[0].height"),
    ("yield-strain-huge", edit("beams", "yield_stress", 1e11), "beams[0].yield_stress"),
    ("yield-stress-negative", edit("beams", "yield_stress", -5e6), "beams[0].yield_stress"),
    ("yield-stress-missing", edit("beams", "yield_stress", ...), "beams[0].yield_stress"),
    ("hardening-negative", edit("beams", "hardening_modulus", -1.0), "beams[0].hardening_modulus"),
    ("material-unknown", edit("beams", "material", "rubber"), "beams[0].material"),
    ("initial-angle-nan", edit("beams", "initial_angle", math.nan), "beams[0].initial_angle"),
    ("initial-omega-huge", edit("beams", "initial_angular_velocity", 1e9), "beams[0].initial_angular_velocity"),
    ("beam-unknown-key", edit("beams", "lenght", 1.0), "beams[0].lenght"),
    ("beam-length-missing", edit("beams", "length", ...), "beams[0].length"),
    # the time grid
    ("duration-1e9", edit("scene", "duration", 1e9), "scene.duration"),
    ("duration-zero", edit("scene", "duration", 0.0), "scene.duration"),
    ("duration-negative", edit("scene", "duration", -2.0), "scene.duration"),
    ("duration-missing", edit("scene", "duration", ...), "scene.duration"),
    ("interval-1e-12", edit("scene", "output_interval", 1e-12), "scene.output_interval"),
    ("interval-tiny-no-fem-grid", edit("scene", "output_interval", 2e-9), "scene.output_interval"),
    ("interval-not-dividing", edit("scene", "output_interval", 0.0007), "scene.output_interval"),
    ("interval-above-duration", edit("scene", "output_interval", 3.0), "scene.output_interval"),
    ("interval-string", edit("scene", "output_interval", "1 ms"), "scene.output_interval"),
    # probes, titles, names
    ("probes-duplicate", edit("output", "probes", [0.5, 0.25, 0.5]), "output.probes[2]"),
    ("probes-outside", edit("output", "probes", [0.5, 1.5]), "output.probes[1]"),
    ("probes-negative", edit("output", "probes", [-0.1]), "output.probes[0]"),
    ("probes-empty", edit("output", "probes", []), "output.probes"),
    ("probes-string", edit("output", "probes", "mid"), "output.probes"),
    ("probes-too-many", edit("output", "probes", [i / 40 for i in range(41)]), "output.probes"),
    ("title-nul", edit("scene", "title", "pendulum\x00"), "scene.title"),
    ("title-newline", edit("scene", "title", "two\nlines"), "scene.title"),
    ("title-number", edit("scene", "title", 3), "scene.title"),
    ("title-too-long", edit("scene", "title", "x" * 500), "scene.title"),
    ("beam-name-nul", edit("beams", "name", "li\x00nk"), "beams[0].name"),
    ("beam-name-empty", edit("beams", "name", " "), "beams[0].name"),
    ("beam-name-duplicate", add("beams", dict(BASE["beams"][0])), "beams[1].name"),
    # file structure
    ("unknown-section", replace("solver", {"x": 1}), "solver"),
    ("scene-not-table", replace("scene", [1, 2]), "scene"),
    ("beams-missing", lambda doc: doc.pop("beams"), "beams"),
    # joints
    ("joint-type-unknown", edit("joints", "type", "weld"), "joints[0].type"),
    ("joint-beam-unknown", edit("joints", "beam", "missing"), "joints[0].beam"),
    ("joint-at-short", edit("joints", "at", [1.0]), "joints[0].at"),
    ("joint-at-huge", edit("joints", "at", [1e300, 0.0]), "joints[0].at[0]"),
    ("joint-missing", lambda doc: doc.pop("joints"), "joints"),
    ("joint-twice", add("joints", {"type": "pin", "beam": "link", "at": [0.0, 0.0]}), "joints[1]"),
    ("hinge-to-itself", lambda doc: (add("beams", SECOND)(doc),
                                     add("joints", {"type": "hinge", "parent": "link", "child": "link"})(doc)),
     "joints[1].child"),
    ("clamp-rotation-kind", lambda doc: doc["joints"][0].update(type="clamp", rotation={"kind": "wobble"}),
     "joints[0].rotation.kind"),
    ("clamp-frequency-zero", lambda doc: doc["joints"][0].update(
        type="clamp", rotation={"kind": "harmonic", "theta0": 0.0, "amplitude": 0.1, "frequency": 0.0}),
     "joints[0].rotation.frequency"),
    # loads
    ("load-beam-unknown", add("loads", {"beam": "missing"}), "loads[0].beam"),
    ("load-end-middle", add("loads", {"beam": "link", "end": "middle"}), "loads[0].end"),
    ("load-force-short", add("loads", {"beam": "link", "force": [1.0]}), "loads[0].force"),
    ("load-moment-string", add("loads", {"beam": "link", "moment": "big"}), "loads[0].moment"),
    ("load-moment-1e300", add("loads", {"beam": "link", "moment": 1e300}), "loads[0].moment"),
    ("load-ramp-negative", add("loads", {"beam": "link", "ramp_time": -1.0}), "loads[0].ramp_time"),
    # report and acceptance
    ("pictures-after-end", edit("report", "pictures_at", [1.0, 3.0]), "report.pictures_at[1]"),
    ("pictures-empty", edit("report", "pictures_at", []), "report.pictures_at"),
    ("pictures-duplicate", edit("report", "pictures_at", [1.0, 1.0]), "report.pictures_at[1]"),
    ("report-unknown-key", edit("report", "figures", True), "report.figures"),
    ("acceptance-unknown-quantity", edit("acceptance", "w_tip_1.max_rel", 0.1), "acceptance.w_tip_1.max_rel"),
    ("acceptance-unknown-metric", edit("acceptance", "w_mid_1.worst", 0.1), "acceptance.w_mid_1.worst"),
    ("acceptance-no-dot", edit("acceptance", "w_mid_1", 0.1), "acceptance.w_mid_1"),
    ("acceptance-unprobed-point", edit("acceptance", "w_at_0.25_1.max_rel", 0.1), "acceptance.w_at_0.25_1.max_rel"),
    ("acceptance-negative", edit("acceptance", "w_mid_1.max_rel", -0.1), "acceptance.w_mid_1.max_rel"),
    ("acceptance-nan", edit("acceptance", "w_mid_1.max_rel", math.nan), "acceptance.w_mid_1.max_rel"),
    ("acceptance-energy-metric", edit("acceptance", "energy.drift", 0.1), "acceptance.energy.drift"),
    ("acceptance-beam-2", edit("acceptance", "theta_2.max_rel", 0.1), "acceptance.theta_2.max_rel"),
    # an energy metric under its old name and its new one at once
    ("acceptance-alias-twice", lambda doc: doc.setdefault("acceptance", {}).update({"energy.modal_rel_residual": 1e-4,
                                                                                   "energy.judged_rel_residual": 1e-4}),
     "acceptance.energy.judged_rel_residual"),
    ("scene-expect-unknown", edit("scene", "expect", "fine"), "scene.expect"),
    ("scene-expect-number", edit("scene", "expect", 1), "scene.expect"),
]


def write(tmp_path, name, doc) -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(toml_text(doc))
    return path


def test_the_battery_is_large_and_its_base_scene_is_valid(tmp_path):
    from comparisons.scenes.reader import load_scene
    assert len(CASES) >= 80 and len({c[0] for c in CASES}) == len(CASES)
    scene = load_scene(write(tmp_path, "base", copy.deepcopy(BASE)))
    assert scene.options_of("fem") == {"elements_per_beam": 40, "dt": 2.5e-5}


@pytest.fixture
def no_computation(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a malformed scene reached a model")
    monkeypatch.setattr(runs, "run_model", refuse)


@pytest.mark.parametrize("model", ["modal", "fem"])
@pytest.mark.parametrize("case, change, key", CASES, ids=[c[0] for c in CASES])
def test_malformed_scene_is_refused(tmp_path, capsys, no_computation, model, case, change, key):
    doc = copy.deepcopy(BASE)
    change(doc)
    path = write(tmp_path, case, doc)
    out = tmp_path / "result.h5"
    assert main(["run", str(path), "--model", model, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"{path}: {key}: " in err, err
    assert "Traceback" not in err
    assert not out.exists()


def test_a_file_that_is_not_utf8_is_refused(tmp_path, capsys, no_computation):
    path = tmp_path / "latin1.toml"
    path.write_bytes(toml_text(BASE).replace("Paper", "Pap\xe9r").encode("latin-1"))
    assert main(["run", str(path), "--quiet"]) == 2
    assert f"{path}: (file): is not UTF-8" in capsys.readouterr().err


def test_a_probe_column_is_an_acceptance_key(tmp_path):
    """Probe names hold a dot; the key splits at the last one, in the scene reader as in the check."""
    from comparisons.metrics.thresholds import check_thresholds
    from comparisons.scenes.reader import load_scene
    doc = copy.deepcopy(BASE)
    doc["output"]["probes"] = [0.5, 0.25]
    doc["acceptance"] = {"w_at_0.25_1.max_rel": 0.1, "eps_p_top_at_0.25_1.rms_rel": 0.2}
    scene = load_scene(write(tmp_path, "probed", doc))
    rows = [{"quantity": "w_at_0.25_1", "max_rel": 0.05}, {"quantity": "eps_p_top_at_0.25_1", "rms_rel": 0.3}]
    failures = check_thresholds(rows, scene.acceptance)
    assert [(f["quantity"], f["metric"]) for f in failures] == [("eps_p_top_at_0.25_1", "rms_rel")]


@pytest.mark.parametrize("model", ["modal", "fem"])
def test_the_command_exits_2_in_its_own_process(tmp_path, model):
    """The same refusal from the installed command line, with nothing but the message on stderr."""
    doc = copy.deepcopy(BASE)
    doc["fem"]["rho_inf"] = 2.0
    path = write(tmp_path, "bad", doc)
    out = tmp_path / "r.h5"
    proc = subprocess.run([sys.executable, "-m", "comparisons.cli", "run", str(path), "--model", model,
                           "--out", str(out), "--quiet"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [f"beamval: {path}: fem.rho_inf: 2.0 is out of range; "
                                                f"allowed: number >= 0, <= 1"]
    assert not out.exists()


@pytest.mark.parametrize("argv, words", [
    (["bench", "--duration", "0"], "argument --duration: 0 must be > 0"),
    (["bench", "--duration", "-1"], "argument --duration: -1 must be > 0"),
    (["bench", "--duration", "nan"], "argument --duration: nan must be > 0"),
    (["bench", "--duration", "soon"], "argument --duration: 'soon' is not a number"),
    (["bench", "--repeat", "0"], "argument --repeat: 0 must be >= 1"),
    (["compare", "scene.toml", "--jobs", "0"], "argument --jobs: 0 must be >= 1"),
    (["report", "--jobs", "-2"], "argument --jobs: -2 must be >= 1"),
    (["run", "scene.toml", "--model", "beam"], "argument --model: unknown model 'beam'; installed: modal, fem, rigid"),
])
def test_command_line_arguments_are_checked(capsys, no_computation, argv, words):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    assert words in capsys.readouterr().err
