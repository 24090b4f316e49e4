"""The scenes that ship with the package (``bundled/``), its hard cases (``bundled/hard/``), and
how a name on the command line becomes a scene file."""
from __future__ import annotations

from pathlib import Path

BUNDLED = Path(__file__).resolve().parent / "bundled"
PAPER_SCENES = ("paper_single_elastic", "paper_single_epp", "paper_double_elastic", "paper_double_epp")


def bundled_scenes() -> dict[str, Path]:
    """The scenes that ship with the package, by name (the file name without .toml).

    Returns
    -------
    dict of str to Path
        Each bundled scene's name and file, in the order of their names.
    """
    return {p.stem: p for p in sorted(BUNDLED.glob("*.toml"))}


def hard_scenes() -> dict[str, Path]:
    """The hard cases that ship with the package, by name ("hard/<file name without .toml>").

    Returns
    -------
    dict of str to Path
        Each hard case's name and file, in the order of their names.
    """
    return {f"hard/{p.stem}": p for p in sorted((BUNDLED / "hard").glob("*.toml"))}


def scene_file(name_or_path) -> Path:
    """A scene file's path: the path itself if it names a file, else the bundled scene of that name.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A file's path, or a bundled scene's or hard case's name.

    Returns
    -------
    Path
        The file; it need not exist (a name that is neither gives itself back as a path).
    """
    path = Path(name_or_path)
    if path.is_file() or path.suffix == ".toml":
        return path
    # a folder of that name (say, a study's output) does not hide the bundled scene
    return {**bundled_scenes(), **hard_scenes()}.get(str(name_or_path), path)
