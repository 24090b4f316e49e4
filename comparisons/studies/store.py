"""A content-addressed store of result files: a run is kept under a key made of the scene text, the
model, its full options and the code, so a repeated or interrupted study computes only what is
missing. An entry is used only if it reads back whole (checksums) and its own record of what it
was computed from matches its key; anything else is computed again.

The store's folder is beamval's (runs/folders.py): it carries the marker ``.beamval-store``, and a
folder without it holding anything but store entries is refused. The store writes only at its
keys' paths and deletes nothing: a damaged entry is replaced by its new run's file, renamed onto it."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from ..runs import folders
from ..runs.results import ResultError, code_sha256, read_result, scene_sha256
from .. import registry
from ..scenes.reader import Scene

DEFAULT = Path("results") / "store"
# what the store writes: <2 hex>/<key>.h5, the FE's mesh files beside it, a write's temporary files
ENTRY = r"[0-9a-f]{2}/([0-9a-f]{64}(\.h5|\.mesh\.xdmf|\.mesh\.h5)(\.[^/]+\.(part|check))?)?"
KIND = folders.Kind("store", "result store", "--store", adopt=ENTRY)


def full_options(scene: Scene, model: str, overrides: dict) -> dict:
    """Every option value the run will use, as JSON-ready data (the store key and the check).

    Parameters
    ----------
    scene : Scene
        The scene.
    model : str
        The model's name in the registry.
    overrides : dict
        Option values over the scene's own for the model.

    Returns
    -------
    dict
        The options by key, defaults filled in (the model's ``resolved_options``).

    Raises
    ------
    UnknownModel
        When no installed package declares ``model``.
    """
    return registry.get(model).resolved_options(scene, overrides)


def key(scene: Scene, model: str, overrides: dict) -> str:
    """The store key of a run: the SHA-256 of what it is computed from.

    Parameters
    ----------
    scene : Scene
        The scene, keyed by its text's SHA-256.
    model : str
        The model's name in the registry.
    overrides : dict
        Option values over the scene's own for the model; the key holds the full options.

    Returns
    -------
    str
        64 hex digits, the SHA-256 of the JSON record (keys sorted) of the scene's SHA-256, the
        model, its full options and the code's SHA-256.
    """
    record = {"scene_sha256": scene_sha256(scene.text), "model": model,
              "options": full_options(scene, model, overrides), "code_sha256": code_sha256()}
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()


class Store:
    """A content-addressed store of result files in a folder of beamval's.

    Parameters
    ----------
    root : path-like, optional
        The store's folder; ``DEFAULT`` (results/store) if not given.
    """

    def __init__(self, root=DEFAULT):
        self.root = Path(root)

    def check(self) -> Path:
        """Refuse a folder that holds files the store did not make.

        Returns
        -------
        Path
            The store's folder, unchanged on disk.

        Raises
        ------
        FolderError
            When the folder is a file, or holds files the store did not make (``folders.check``).
        """
        return folders.check(self.root, KIND)

    def claim(self) -> Path:
        """`check`, and mark the folder as the store's before the first entry goes in.

        Returns
        -------
        Path
            The store's folder, now holding its marker.

        Raises
        ------
        FolderError
            When the store may not write there (`check`), or cannot.
        """
        return folders.claim(self.root, KIND)

    def path(self, scene: Scene, model: str, overrides: dict) -> Path:
        """Where a run's entry is kept: <root>/<first two hex digits of its key>/<key>.h5.

        Parameters
        ----------
        scene : Scene
            The scene.
        model : str
            The model's name in the registry.
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        Path
            The entry's path, whether or not it exists.
        """
        k = key(scene, model, overrides)
        return self.root / k[:2] / f"{k}.h5"

    def usable(self, scene: Scene, model: str, overrides: dict) -> tuple[bool, str]:
        """Whether the entry exists and can be used as is; if not, why (for the study's log).

        An entry is usable when it reads back whole, its record of scene, model, code and
        options matches its key, and its run was not cut short (a run that failed on its own is
        a deterministic answer, and usable).

        Parameters
        ----------
        scene : Scene
            The scene.
        model : str
            The model's name in the registry.
        overrides : dict
            Option values over the scene's own for the model.

        Returns
        -------
        usable : bool
            Whether the entry can be used as is.
        why : str
            "stored", or why not: "missing", "damaged: ...", "its record does not match its key",
            "an earlier run was cut short: ...".
        """
        path = self.path(scene, model, overrides)
        if not path.exists():
            return False, "missing"
        try:
            result = read_result(path)
        except ResultError as e:
            return False, f"damaged: {e.message}"
        expected = full_options(scene, model, overrides)
        if (result.scene_sha256 != scene_sha256(scene.text) or result.model != model
                or result.attrs.get("code_sha256") != code_sha256()
                or json.loads(json.dumps(result.options)) != expected):
            return False, "its record does not match its key"
        if result.status.startswith("interrupted") or result.status.endswith("by the caller"):
            return False, f"an earlier run was cut short: {result.status}"
        return True, "stored"            # a run that failed on its own is a deterministic answer too
