"""A study's files: its table (study.csv) and its page (study.html), in a folder of its own."""
from __future__ import annotations

from pathlib import Path

from ..runs import folders
from ..runs.results import read_result
from .design import Point
from .page import page
from .study import STUDY, Study, write_csv
from ..registry import compared_pair

JUDGED, REFERENCE = compared_pair()      # the model judged, and its reference


def write_outputs(study: Study, out_dir) -> tuple[Path, Path]:
    """Write a study's table and page, study.csv and study.html, into its folder.

    Parameters
    ----------
    study : Study
        The study, judged.
    out_dir : path-like
        The folder: new, empty, or a study folder of beamval's.

    Returns
    -------
    csv_path, html_path : pathlib.Path
        The two files written.

    Raises
    ------
    FolderError
        When the folder is another's (``folders.claim``).
    """
    out = folders.claim(out_dir, STUDY)
    csv_path = write_csv(study, out / "study.csv")
    figure6 = {}
    for p, path in study.paths.items():
        if isinstance(p, Point) and p.model == JUDGED and p.overrides in ((("transverse_modes", 1),),
                                                                          (("transverse_modes", 3),)):
            figure6[p.overrides[0][1]] = read_result(path)
    if figure6:
        figure6["reference"] = read_result(study.paths["reference"])
    html_path = out / "study.html"
    html_path.write_text(page(study, figure6))
    return csv_path, html_path
