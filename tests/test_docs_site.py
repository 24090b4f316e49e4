"""The documentation site builds with warnings as errors and every page opens offline.

The site (docs/) is built without executing the gallery (``-D plot_gallery=0``), from a copy of
docs/ in a temporary folder so that nothing is written into the source tree, and every page is
loaded in headless Chromium with the network blocked (tests/browser.py), as the report's pages
are: each page must load without a JavaScript error and fetch nothing from outside the site's
folder (so the theme's fonts, icons and MathJax must be the site's own files), and every link
inside the site must lead to a file that exists and, where it names an anchor, to an element of
that page with that id. Slow: on this 2-core machine the build takes 25 s and loading its 139
pages 100 s (127 s for the module, measured with the machine shared).
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urljoin, urlsplit

import pytest

from browser import check_pages, chromium_path

DOCS = Path(__file__).resolve().parent.parent / "docs"
# what a build writes into the source folder; a copy leaves them out so that it builds afresh
GENERATED = ("_build", "gallery", "api/generated", "gen_modules", "sg_execution_times.rst")

needs_chromium = pytest.mark.skipif(chromium_path() is None, reason="no Chromium installed")


class _Anchors(HTMLParser):
    """The ids a page defines and the hrefs of its links."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.hrefs: list[str] = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("id", "name") and value:
                self.ids.add(value)
            if tag in ("a", "area") and name == "href" and value:
                self.hrefs.append(value)

    handle_startendtag = handle_starttag


def _parse(path: Path) -> _Anchors:
    parser = _Anchors()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    parser.close()
    return parser


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The built site's folder; the build's output if it fails."""
    work = tmp_path_factory.mktemp("docs")
    source = work / "src"
    shutil.copytree(DOCS, source, ignore=lambda folder, names: [
        n for n in names if (Path(folder) / n).relative_to(DOCS).as_posix() in GENERATED])
    out = work / "html"
    build = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                            "-D", "plot_gallery=0", "-d", str(work / "doctrees"), str(source), str(out)],
                           capture_output=True, text=True)
    assert build.returncode == 0, f"sphinx-build failed:\n{build.stdout}\n{build.stderr}"
    # -q still prints warnings on stderr; -W turns them into a failure, so none may be left
    assert "WARNING" not in build.stderr and "ERROR" not in build.stderr, build.stderr
    return out


def _pages(site: Path) -> list[Path]:
    return sorted(p for p in site.rglob("*.html") if "_static" not in p.relative_to(site).parts)


@pytest.mark.slow          # the build alone takes 25 to 40 s: in benchmarks/run_slow.sh (pytest -m slow)
def test_the_site_has_every_section_and_the_gallery_and_api_pages(site):
    pages = {p.relative_to(site).as_posix() for p in _pages(site)}
    # the sections of the index, the reference pages kept at their paths, the gallery's seven
    # examples and the verification figures, the API reference's pages of each package
    for page in ("index.html", "getting_started.html", "guide/index.html", "scenes.html", "commands.html",
                 "verification.html", "architecture.html", "performance.html", "theory/modal.html",
                 "theory/fem.html", "verify/figures.html", "gallery/index.html", "api/index.html",
                 "development/index.html", "development/tolerances.html"):
        assert page in pages, page
    examples = sorted(p for p in pages if p.startswith("gallery/plot_"))
    assert len(examples) >= 7, examples
    assert len([p for p in pages if p.startswith("gallery/verification/plot_")]) >= 5
    for package in ("modal_model", "fem_reference", "rigid_model", "comparisons"):
        assert any(p.startswith(f"api/generated/{package}.") for p in pages), package
    # MathJax is the site's own copy: the theory pages typeset their equations offline
    assert (site / "_static" / "mathjax" / "tex-chtml.js").is_file()
    assert "_static/mathjax/tex-chtml.js" in (site / "theory" / "modal.html").read_text()


@pytest.mark.slow
@needs_chromium
def test_every_page_opens_offline_with_no_broken_link(site):
    pages = _pages(site)
    checks = check_pages(pages, timeout=30, report_root=site)
    problems = {c.path.relative_to(site).as_posix(): c.problems() for c in checks if not c.ok}
    assert not problems, problems
    assert all(c.title for c in checks)

    # links inside the site that name an anchor: the element must exist on the target page
    ids = {p.resolve(): _parse(p).ids for p in pages}
    missing = []
    for page in pages:
        for href in _parse(page).hrefs:
            parts = urlsplit(urljoin(page.resolve().as_uri(), href))
            if parts.scheme != "file" or not parts.fragment:
                continue
            target = Path(unquote(parts.path)).resolve()
            if target in ids and unquote(parts.fragment) not in ids[target]:
                missing.append(f"{page.relative_to(site)}: {href}")
    assert not missing, missing
