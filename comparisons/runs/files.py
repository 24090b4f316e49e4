"""Files written whole or not at all.

An HDF5 file written by HDF5 itself to a file system that fills up fails inside HDF5's close,
after h5py has printed tracebacks, and can crash the process. So the suite's HDF5 files are
built in memory (h5py's core driver), and their bytes are written by ``write_atomic``: a full
disk or a failing one is then one OSError, and no partial file is left.
"""
from __future__ import annotations

import errno
import os
import secrets
from pathlib import Path

import h5py


def memory_hdf5(name: str) -> h5py.File:
    """A new, empty HDF5 file that lives in memory only; ``hdf5_image`` gives its bytes.

    Parameters
    ----------
    name : str
        What the file is for (the target's file name); a unique suffix is added, as HDF5
        refuses to create a second file of a name that is open.

    Returns
    -------
    h5py.File
        The file, open for writing; nothing reaches the disk.
    """
    return h5py.File(f"{name}.{secrets.token_hex(6)}", "w", driver="core", backing_store=False)


def hdf5_image(f: h5py.File) -> bytes:
    """The bytes of the whole file ``f`` as it stands, as HDF5 would write it on closing.

    Parameters
    ----------
    f : h5py.File
        An open file, usually one of ``memory_hdf5``; it is flushed first.

    Returns
    -------
    bytes
        The file's image, ready for ``write_atomic``.
    """
    f.flush()
    return f.id.get_file_image()


def write_atomic(path, data: bytes) -> Path:
    """Write ``data`` at ``path``: whole, or not at all.

    The bytes go to a temporary file of a unique name in the target's folder, are synced to
    disk and renamed into place, so readers and concurrent writers of ``path`` only ever see
    a whole file (the last one renamed), and a crash leaves the old file or the new one.

    Parameters
    ----------
    path : path-like
        The file to write; its folder must exist.
    data : bytes
        The file's whole content.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OSError
        The folder cannot take the file (full, read-only, failing disk); no temporary file is
        left, and a file already at ``path`` is as it was.
    """
    path = Path(path)
    # a name of its own: two writers of one path must not share one temporary file
    tmp = path.parent / f"{path.name}.{os.getpid()}.{secrets.token_hex(6)}.part"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)    # the umask applies, as for open()
    try:
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        finally:
            os.close(fd)                   # may report a failed write itself (NFS)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _sync_folder(path.parent)
    return path


def why_not_written(e: OSError, folder) -> str:
    """The reason a write failed and its fix, for a message: "(No space left on device); free space in F".

    Parameters
    ----------
    e : OSError
        The failed write's error.
    folder : path-like
        The folder written to, named in the fix.

    Returns
    -------
    str
        The system's reason in parentheses, then what to do: free space (a full disk or
        quota), make the folder writable (no permission, read-only), or check the disk.
    """
    reason = e.strerror or str(e)
    if e.errno in (errno.ENOSPC, errno.EDQUOT):
        return f"({reason}); free space in {folder}"
    if e.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return f"({reason}); make {folder} writable"
    return f"({reason}); check the disk of {folder}"


def _sync_folder(folder: Path) -> None:
    """The rename on disk too; some file systems cannot sync a folder, and the file is in place."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
