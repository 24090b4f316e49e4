"""The folders beamval writes (a report, a study's outputs, the result store) hold nothing of the user's.

The rule, one for every kind of folder: beamval writes into a folder only if it does not exist, is
empty, or carries that kind's marker, ``.beamval-<kind>``, a small JSON record of what made it,
when, and its format, written before anything else goes in. A report replaces its whole folder, so
its marker also lists every file the report made, and a report folder holding anything its marker
does not list (a file put there since) is refused as well. A study and the store write only names
of their own and delete nothing, so their marker is enough. A refusal, before anything is
computed, names the folder, the files that would be lost or mixed in, and the fix.

A folder without a marker is not taken for beamval's by its look. An earlier beamval's report is
pages and result files, as a folder of the user's may be (``index.html``), so the refusal only says
that such a report can be removed by hand. The store is the exception (`Kind.adopt`): its entries
are named by their 64-digit sha256 keys, which no file of the user's matches by chance, so an
unmarked store holding nothing else is an earlier beamval's, and is marked and used.
"""
from __future__ import annotations

import json
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path

from .results import suite_version

FORMAT_VERSION = 1
SHOWN = 5               # files named in a refusal; the others are counted


class FolderError(ValueError):
    """A folder beamval will not write into; the message names it, what is in it and the fix."""


@dataclass(frozen=True)
class Kind:
    """A kind of folder beamval makes.

    Parameters
    ----------
    name : str
        ``report``, ``study`` or ``store``: the marker is ``.beamval-<name>``.
    title : str
        What the folder holds, in messages.
    option : str
        The command-line option that names the folder, for the fix in a refusal.
    replaces : bool, optional
        Writing it replaces the whole folder: its marker lists what it made, and nothing else may be there.
    adopt : str, optional
        A regular expression: an unmarked folder whose every entry (see `contents`) matches it is
        taken as an earlier beamval's. Empty: no unmarked folder is.
    """

    name: str
    title: str
    option: str
    replaces: bool = False
    adopt: str = ""

    @property
    def marker(self) -> str:
        """The marker's file name, ``.beamval-<name>``."""
        return f".beamval-{self.name}"


def contents(folder: Path) -> list[str]:
    """Every file, link and empty folder below ``folder``, as relative paths.

    Parameters
    ----------
    folder : Path
        An existing folder.

    Returns
    -------
    list of str
        Sorted ``/``-separated paths relative to ``folder``; an empty folder's ends in ``/``,
        a link to a folder is listed and not followed.

    Raises
    ------
    FolderError
        When a folder below cannot be read (it might hold files of the user's).
    """
    def unreadable(e: OSError):
        raise FolderError(f"{e.filename}: cannot be read ({e.strerror}), so beamval cannot tell whether it "
                          f"holds files of yours; make it readable, or choose another folder")
    found = []
    for root, dirs, files in os.walk(folder, onerror=unreadable):
        rel = Path(root).relative_to(folder)
        found += [(rel / name).as_posix() for name in files + [d for d in dirs if os.path.islink(Path(root, d))]]
        if not dirs and not files and rel != Path("."):
            found.append(f"{rel.as_posix()}/")
    return sorted(found)


def read_marker(folder: Path, kind: Kind) -> dict | None:
    """The folder's marker of ``kind``; None if it has none or it is not one.

    Parameters
    ----------
    folder : Path
        The folder.
    kind : Kind
        The kind of folder whose marker is looked for.

    Returns
    -------
    dict or None
        The marker's JSON record (format, format_version, made_by, made_at, and a replacing
        kind's files); None when the file is missing, unreadable, or not that kind's marker.
    """
    try:
        record = json.loads((folder / kind.marker).read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) and record.get("format") == f"beamval-{kind.name}" else None


def check(folder, kind: Kind) -> Path:
    """The folder, if beamval may write ``kind`` there (the module's rule); refuses with FolderError.

    Parameters
    ----------
    folder : path-like
        The folder the output goes to.
    kind : Kind
        What beamval will write there.

    Returns
    -------
    Path
        ``folder``, unchanged on disk.

    Raises
    ------
    FolderError
        When ``folder`` is a file, or holds files beamval did not make for ``kind``: the message
        names the folder, up to ``SHOWN`` of the files, and the fix.
    """
    folder = Path(folder)
    if not folder.is_dir():
        if folder.exists() or folder.is_symlink():
            raise FolderError(f"{folder}: is a file; give a folder for the {kind.title} ({kind.option})")
        return folder
    found = contents(folder)
    record = read_marker(folder, kind)
    if record is None:
        foreign = [f for f in found if not (kind.adopt and re.fullmatch(kind.adopt, f))]
        if not foreign:
            return folder
        why = "cannot be read" if kind.marker in found else "is missing"
    else:
        if not kind.replaces:
            return folder
        made = {kind.marker, *record.get("files", ())}
        foreign = [f for f in found if f not in made]
        if not foreign:
            return folder
    listed = ", ".join(foreign[:SHOWN]) + (f" and {len(foreign) - SHOWN} more" if len(foreign) > SHOWN else "")
    files = f"{len(foreign)} file{'s' if len(foreign) != 1 else ''} ({listed})"
    if record is None:
        what = f"is not a folder beamval made for a {kind.title} (its marker {kind.marker} {why}) and holds {files}"
    else:
        what = f"holds {files} not part of the {kind.title} beamval made there"
    them = "it" if len(foreign) == 1 else "them"
    lost = (f"replacing the {kind.title} would delete {them}" if kind.replaces
            else f"the {kind.title} would be written beside {them}")
    fix = f"give another {kind.option}, or move {them} out of {folder}"
    if record is None and not kind.adopt:
        fix += f" (if it is a {kind.title} of an earlier beamval, delete it by hand)"
    raise FolderError(f"{folder}: {what}; {lost}: {fix}")


def mark(folder, kind: Kind) -> Path:
    """Make the folder if need be and write its marker; a replacing kind's lists what the folder holds.

    Parameters
    ----------
    folder : path-like
        The folder.
    kind : Kind
        What beamval writes there.

    Returns
    -------
    Path
        ``folder``.

    Raises
    ------
    FolderError
        When the folder or its marker cannot be written.
    """
    folder = Path(folder)
    record = {"format": f"beamval-{kind.name}", "format_version": FORMAT_VERSION,
              "made_by": f"beamval {suite_version()}", "made_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if kind.replaces:
            record["files"] = [f for f in contents(folder) if f != kind.marker]
        (folder / kind.marker).write_text(json.dumps(record, indent=1) + "\n")
    except OSError as e:
        raise FolderError(f"{folder}: cannot be written ({e.strerror}); choose another folder ({kind.option})") from None
    return folder


def claim(folder, kind: Kind) -> Path:
    """`check`, then mark the folder if it has no marker: from then on it is beamval's.

    Parameters
    ----------
    folder : path-like
        The folder the output goes to.
    kind : Kind
        What beamval will write there.

    Returns
    -------
    Path
        ``folder``, now holding its marker.

    Raises
    ------
    FolderError
        When beamval may not write there (`check`), or cannot.
    """
    folder = check(folder, kind)
    if read_marker(folder, kind) is None:
        mark(folder, kind)
    return folder
