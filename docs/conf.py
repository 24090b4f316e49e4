"""Sphinx configuration of beamval's documentation site.

Build: ``sphinx-build -W -b html docs docs/_build/html`` (``-D plot_gallery=0`` leaves the gallery's
scripts unexecuted, for a quick build). The pages are Markdown (MyST); the gallery's scripts live in
``docs/examples/`` and sphinx-gallery writes their pages into ``docs/gallery/``. Every page opens
offline: the theme's fonts and icons are its own static files and MathJax is served from
``_static/mathjax`` (sphinx-mathjax-offline), so nothing is fetched from the network.
"""
from __future__ import annotations

import os
import re
import sys
from pathlib import Path

# the packages of this tree, also where they are not installed (an installed beamval is found anyway)
ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
# the gallery's runs compile their kernels at LLVM -O1, as the command line does (comparisons/cli.py),
# so that they load what its runs cached; matplotlib draws without a display
os.environ.setdefault("NUMBA_OPT", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

project = "beamval"
author = "the beamval developers"
copyright = "beamval developers, MIT licence"
release = version = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "examples", "gallery/*.py", "gallery/*.ipynb", "gallery/*.zip",
                    "gallery/*.md5", "gallery/*.codeobj.json", "gallery/*.pickle"]

# --- MyST: `$...$` and `$$...$$` math, `:::` fences, anchors for `page.md#a-heading` links
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# --- API reference: autosummary writes one page per name listed in docs/api/*.md
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_typehints = "none"          # numpydoc's Parameters sections carry the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False  # autodoc lists the members; numpydoc's tables would repeat them
numpydoc_class_members_toctree = False
numpydoc_validation_checks = set()   # the docstrings are checked by their authors, not by the build
numpydoc_xref_param_type = False

# --- the gallery: docs/examples/*.py, executed at build time, pages in docs/gallery/
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "image_scrapers": ("matplotlib",),
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "abort_on_example_error": True,
    "min_reported_time": 0,
    # the verification page shows the figures' thumbnails through a minigallery of file globs
    "backreferences_dir": "gen_modules/backreferences",
    "doc_module": (),
    "show_signature": False,
    # its timing pages load a table script from a CDN: the site must open offline
    "write_computation_times": False,
}

# --- HTML
html_theme = "pydata_sphinx_theme"
html_title = "beamval"
templates_path = ["_templates"]   # autosummary: a class page lists its members once, without __init__
html_static_path = ["_static"]
html_css_files = ["beamval.css"]
html_show_sourcelink = False
html_copy_source = False
html_last_updated_fmt = None
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "navbar_align": "left",
    "header_links_before_dropdown": 8,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
    "use_edit_page_button": False,
    "show_version_warning_banner": False,
    "icon_links": [],
}
html_sidebars = {"**": ["sidebar-nav-bs"], "index": []}
html_context = {"default_mode": "light"}

nitpicky = False


# A bar in a docstring is mathematics (|x|, |E_total - E_total(0)|), never a reStructuredText
# substitution: escaped outside inline literals, so that a docstring written for a terminal renders
# as it reads there.
_LITERAL = re.compile(r"(``.*?``|`[^`]*`)")


def _escape_bars(app, what, name, obj, options, lines):
    for i, line in enumerate(lines):
        if "|" in line and not line.lstrip().startswith(("|", "+")):
            parts = _LITERAL.split(line)
            lines[i] = "".join(p if k % 2 else p.replace("|", r"\|") for k, p in enumerate(parts))


def setup(app):
    app.connect("autodoc-process-docstring", _escape_bars, priority=400)
