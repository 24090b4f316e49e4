"""A study's runs on a Dask distributed cluster: the same tasks as the local processes run, one
Dask task each; a worker runs its point into a file of its own and sends the file's bytes back,
which are written where the local run would have written them (workers need not share a disk)."""
from __future__ import annotations

import os
import tempfile
from dataclasses import replace
from pathlib import Path

from tqdm import tqdm

from ..runs.parallel import Outcome, Task
from ..runs.results import write_whole


def run_to_bytes(task: Task) -> tuple[Outcome, bytes]:
    """On a worker: the run of ``task`` and its result file's bytes.

    The run writes into a temporary folder of the worker's, removed before this returns.

    Parameters
    ----------
    task : Task
        The run; its ``out`` names the file only (the worker writes under the same name in its
        own temporary folder).

    Returns
    -------
    outcome : Outcome
        How the run went, with ``task`` as given.
    data : bytes
        The result file's bytes; empty when the run wrote none.
    """
    from ..runs.parallel import _run
    folder = tempfile.mkdtemp(prefix="beamval-point-")
    local = replace(task, out=os.path.join(folder, Path(task.out).name))
    try:
        outcome = _run(local, None)
        data = Path(local.out).read_bytes() if os.path.exists(local.out) else b""
    finally:
        for name in os.listdir(folder):
            os.remove(os.path.join(folder, name))
        os.rmdir(folder)
    return replace(outcome, task=task), data


def _write(path: Path, data: bytes):
    write_whole(path, data, "the run computed on the cluster is lost", "choose another folder")


def run_on_dask(tasks: list[Task], address, progress: bool = True) -> list[Outcome]:
    """Run tasks on a Dask cluster, each result file written where the task names it.

    Parameters
    ----------
    tasks : list of Task
        The runs.
    address : str or distributed.Client
        A scheduler's address (a client is made for the call and closed after it), or a client
        to use as it is (left open).
    progress : bool, optional
        Show a progress bar of the runs done.

    Returns
    -------
    list of Outcome
        One per task, in the order of ``tasks``.

    Raises
    ------
    ResultWriteError
        When a result file sent back cannot be written where its task names it.
    """
    from distributed import Client, as_completed
    client = address if isinstance(address, Client) else Client(address)
    try:
        futures = {client.submit(run_to_bytes, t, pure=False): i for i, t in enumerate(tasks)}
        outcomes: list[Outcome | None] = [None] * len(tasks)
        with tqdm(total=len(tasks), desc=f"{len(tasks)} runs on {address if isinstance(address, str) else 'Dask'}",
                  disable=not progress) as bar:
            for future in as_completed(futures):
                i = futures[future]
                outcome, data = future.result()
                if data:
                    _write(Path(tasks[i].out), data)
                outcomes[i] = outcome
                bar.update(1)
        return outcomes
    finally:
        if not isinstance(address, Client):
            client.close()
