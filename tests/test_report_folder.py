"""`beamval report` replaces the old report only when every page is made: a failed scene shows as
failed, never as stale results, and a stopped build leaves the old report as it was. A static
scene's page has the load paths of both models."""
from pathlib import Path

import pytest

from comparisons.report import pipeline
from comparisons.runs import run
from comparisons.scenes.reader import BUNDLED

STATIC = str(BUNDLED / "cantilever_end_moment_epp.toml")


def old_report(tmp_path) -> Path:
    out = tmp_path / "reports"
    (out / "data").mkdir(parents=True)
    (out / "index.html").write_text("<p>the old index</p>")
    (out / "stale.html").write_text("<p>a page of a scene no longer reported</p>")
    (out / "data" / "stale.modal.h5").write_bytes(b"old")
    return out


def test_a_static_scene_is_reported_and_the_old_report_replaced_whole(tmp_path):
    out = old_report(tmp_path)
    made = pipeline.build([STATIC], out_dir=out, jobs=1, progress=False)
    index = made.index
    assert index == out / "index.html" and made.failed == []
    assert not (out / "stale.html").exists() and not (out / "data" / "stale.modal.h5").exists()
    page = (out / "cantilever_end_moment_epp.html").read_text()
    assert "Load paths" in page and "load-deflection, cantilever" in page and "Energy balance" not in page
    assert "reached step fraction 1" in page
    assert "Cantilever under an end moment" in index.read_text()
    assert not list(tmp_path.glob(".reports.*"))            # no fresh or old folder left beside it


def test_a_failed_run_shows_as_a_failed_scene(tmp_path, monkeypatch):
    out = old_report(tmp_path)

    def broken(scene, **kwargs):
        raise RuntimeError("the reference could not be built")
    monkeypatch.setitem(run.RUNNERS, "fem", broken)
    made = pipeline.build([STATIC], out_dir=out, jobs=1, progress=False)
    assert made.failed == ["Cantilever under an end moment, partly plastic (static)"]
    index = (out / "index.html").read_text()
    assert "failed" in index and "the reference could not be built" in index
    page = (out / "cantilever_end_moment_epp.html").read_text()
    assert "No comparison" in page and "the reference could not be built" in page
    assert "the old index" not in index and not (out / "stale.html").exists()


def test_a_page_that_cannot_be_made_shows_as_a_failed_scene(tmp_path, monkeypatch):
    out = tmp_path / "reports"
    real = pipeline.scene_html

    def fragile(page, data):
        if page.comparison is not None:
            raise ValueError("a figure could not be drawn")
        return real(page, data)
    monkeypatch.setattr(pipeline, "scene_html", fragile)
    pipeline.build([STATIC], out_dir=out, jobs=1, progress=False)
    assert "a figure could not be drawn" in (out / "index.html").read_text()
    assert "a figure could not be drawn" in (out / "cantilever_end_moment_epp.html").read_text()


def test_a_stopped_build_leaves_the_old_report_as_it_was(tmp_path, monkeypatch, capsys):
    out = old_report(tmp_path)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(pipeline, "run_tasks", interrupted)
    with pytest.raises(KeyboardInterrupt):
        pipeline.build([STATIC], out_dir=out, jobs=1, progress=False)
    assert (out / "index.html").read_text() == "<p>the old index</p>" and (out / "stale.html").exists()
    kept, = tmp_path.glob(".reports.*.partial")
    assert str(kept) in capsys.readouterr().err


def test_a_report_folder_that_is_a_file_is_refused_before_any_run(tmp_path, monkeypatch):
    target = tmp_path / "reports"
    target.write_text("not a folder")
    monkeypatch.setattr(pipeline, "run_tasks", lambda *a, **k: pytest.fail("a run started"))
    with pytest.raises(pipeline.ReportError, match="is a file"):
        pipeline.build([STATIC], out_dir=target, jobs=1, progress=False)
