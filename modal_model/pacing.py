"""How long a compiled call may run before it comes back to Python, and when to report progress.

A compiled driver does not look at anything outside itself until its call returns: a progress
report, a signal (the command line only takes note of one, for the next report) or a stop asked
for by the caller all wait for the call. So a driver's calls are sized by elapsed work, the
measured wall time of one step times the steps asked for, not by a fixed count of steps: each
takes about ``TARGET`` seconds, whatever one step costs. Where a call ends changes nothing in
the answer: the drivers resume from their saved state (``integrators.advance`` takes the same
steps in one call or in many).

A call of a compiled function costs the typing of its arguments (about 0.14 ms for the model's
records, measured here, against 25 ms for 2000 steps of the paper's elasto-plastic pendulum):
calls of a few cheap steps would cost more than their steps, so a call grows to as many steps
as take ``TARGET`` seconds, up to the driver's own limit. (The FE reference paces its calls in
the same way, with its own copy of this module: the two models share no code.)
"""
from __future__ import annotations

import time

TARGET = 0.25            # s of wall time per compiled call
GROWTH = 8               # a call at most this many times the steps of the one before
REPORT_INTERVAL = 0.2    # s of wall time between the progress reports made between calls (a call of
                         # TARGET s is then followed by one)


class Pacer:
    """The step count of a driver's next compiled call, from the wall time of the last one.

    Parameters
    ----------
    most : int
        The driver's own limit on the steps of one call.
    target : float, optional
        The wall time a call should take, in seconds (``TARGET`` if not given).

    Notes
    -----
    The first call takes one step: its cost is not known yet, and in a new process it also loads
    the compiled code. Each call after it takes ``target`` over the last call's cost per step, at
    least one step, at most ``most`` and at most ``GROWTH`` times the call before, so that a cost
    measured on a short call (mostly the call's own overhead) does not send a long one.
    """

    def __init__(self, most: int, target: float | None = None):
        self.most = max(1, int(most))
        self.target = TARGET if target is None else target
        self.size = 1

    def steps(self, left: int) -> int:
        """The steps of the next call, when ``left`` steps remain before the driver stops anyway.

        Parameters
        ----------
        left : int
            The steps the driver may still take before it stops anyway.

        Returns
        -------
        int
            The paced size, at most ``left`` and never negative.
        """
        return max(0, min(self.size, left))

    def took(self, steps: int, seconds: float) -> None:
        """Note that the last call took ``steps`` steps in ``seconds`` of wall time.

        A call of no step changes nothing.

        Parameters
        ----------
        steps : int
            The steps the call took.
        seconds : float
            Its wall time (s).
        """
        if steps <= 0:
            return
        per_step = seconds / steps
        wanted = self.target / per_step if per_step > 0.0 else float(self.most)
        self.size = int(max(1, min(self.most, GROWTH * self.size, wanted)))


def timed(call, *args):
    """``call(*args)`` and the wall time it took, in seconds.

    Parameters
    ----------
    call : callable
        The function to call.
    *args
        Its arguments.

    Returns
    -------
    out : object
        What ``call`` returned.
    seconds : float
        The call's wall time (s), by ``time.perf_counter``.
    """
    start = time.perf_counter()
    out = call(*args)
    return out, time.perf_counter() - start


class Reports:
    """Whether a progress report is due between a driver's calls: one ``interval`` s after the last.

    A driver reports where it always did (its pauses) and, between them, after any call that ends
    ``interval`` or more after the last report: after every call of about ``TARGET`` s, and every
    ``interval`` s where calls are shorter. A stop asked for in a report is then honoured within
    about ``TARGET`` seconds, at the cost of a few reports a second.

    Parameters
    ----------
    interval : float, optional
        The wall time between reports (s); ``REPORT_INTERVAL`` if not given. The clock starts
        when the object is made.
    """

    def __init__(self, interval: float | None = None):
        self.interval = REPORT_INTERVAL if interval is None else interval
        self.last = time.perf_counter()

    def due(self) -> bool:
        """Whether ``interval`` seconds or more have passed since the last report.

        Returns
        -------
        bool
            True when a report is due.
        """
        return time.perf_counter() - self.last >= self.interval

    def made(self) -> None:
        """Note that a report was just made."""
        self.last = time.perf_counter()
