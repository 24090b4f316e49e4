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
    """On a worker: the run of ``task`` and its result file's bytes."""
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
    """Outcomes in the order of ``tasks``; ``address`` a scheduler's address or a distributed.Client."""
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
