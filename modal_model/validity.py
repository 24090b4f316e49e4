"""Where the modal model stops being valid, watched while it runs.

The model is a small-deformation floating-frame model with small strains: its modal deformation
must stay small against the beam's length, its deformation's section rotation small, its axial and
plastic strains within small strains, and (where the energy is conserved) its energy balance closed.
Each check has a stated limit; the first one exceeded is recorded with its time, quantity and value.
Energy is conserved (``conserves_energy``) when no clamp is turned by a prescribed motion and every
end load is constant: E_total = E_kin + E_grav + E_elastic + E_plastic + E_load (the loads'
potential) must then stay, and its drift is the integrator's and the model's error. A turning clamp
or a ramping load works on the system by a prescribed history, and the balance is not judged.
Every output sample is checked: its row holds, besides the results, each beam's largest deformation,
deformation rotation and axial strain over ``STATIONS`` (``outputs.CHECK_COLUMNS``, written by the
sampling kernel). The monitor reads the rows sampled since its last look at each pause of the
run, which come every ``STEPS_PER_CHECK`` steps (a fraction of a second of work, so that the
pauses cost under 1 % of it) and, in a run that stops when invalid, also ``CHECKS`` times in
simulated time, so that it stops within a fiftieth of its duration of the violation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .outputs import CHECK_COLUMNS, ENERGY_COLUMNS

STEPS_PER_CHECK = 2000
CHECKS = 50

# the stated limits
DEFLECTION = 0.1          # |transverse deformation| / l, anywhere along the beam (small deformation)
ROTATION = 0.3            # rad, the deformation's section rotation against the frame
AXIAL_STRAIN = 0.01       # centre-line strain of the axial modes (small strain)
PLASTIC_STRAIN = 0.05     # fibre plastic strain (small strain)
ENERGY = 0.01             # |E_total - E_total(0)| / energy exchanged, where energy is conserved
STATIONS = np.linspace(0.0, 1.0, 21)[1:]      # fractions of l where the deformation is checked


def conserves_energy(system) -> bool:
    """Whether a system's energy is conserved: no clamp turned by a prescribed motion, no end load ramping.

    Parameters
    ----------
    system : System
        The system described.

    Returns
    -------
    bool
        True when the energy balance is to be judged (``ENERGY``).
    """
    from .system import Clamp
    turned = any(isinstance(j, Clamp) and j.rotation.code() != 0 for j in system.joints)
    return not turned and all(ld.ramp_time == 0.0 for ld in system.loads)


@dataclass
class Violation:
    """The first stated limit a run exceeded.

    Parameters
    ----------
    t : float
        The time of the first sample that exceeded it (s).
    quantity : str
        What exceeded it ("|w_mid_1| / l", "largest axial strain", ...).
    value : float
        Its value then (NaN when the quantity stopped being finite).
    limit : float
        The stated limit.
    """
    t: float
    quantity: str
    value: float
    limit: float

    def as_dict(self) -> dict:
        """The violation as plain data, for the result's metadata.

        Returns
        -------
        dict
            The keys t, quantity, value and limit.
        """
        return {"t": self.t, "quantity": self.quantity, "value": self.value, "limit": float(self.limit)}

    def text(self) -> str:
        """The violation in words, for the result's validity.

        Returns
        -------
        str
            "invalid from t = ... s: <quantity> = <value> exceeds its limit <limit>".
        """
        return (f"invalid from t = {self.t:.6g} s: {self.quantity} = {self.value:.4g} exceeds its limit "
                f"{self.limit:.3g}")


class Monitor:
    """The first violation of a run, from its sampled rows.

    Parameters
    ----------
    names : list of str
        The results' columns of a row (``model.column_names``); each beam's three deformation
        checks (``outputs.CHECK_COLUMNS``) follow them in the row.
    lengths : array_like
        The beams' lengths (m), shape (n_beams,): the divisors of their deflections.
    energy_conserved : bool
        Whether the energy balance is judged (``conserves_energy``).
    """

    def __init__(self, names: list[str], lengths, energy_conserved: bool):
        self.lengths = np.asarray(lengths, float)
        self.energy_conserved = energy_conserved
        self.first: Violation | None = None
        self.checked = 0
        beams = len(lengths)
        # the columns with a limit, in the order their violations are reported: each its divisor
        # (the beam's length for a deflection), its limit and its quantity
        deflections = [(k, self.lengths[int(n.rpartition("_")[2]) - 1], DEFLECTION, f"|{n}| / l")
                       for k, n in enumerate(names)
                       if n.startswith("w_") and n.rpartition("_")[2].isdigit() and int(n.rpartition("_")[2]) <= beams]
        plastic = [(k, 1.0, PLASTIC_STRAIN, f"|{n}|") for k, n in enumerate(names) if n.startswith("eps_p_")]
        stations = []
        for b in range(beams):
            k = len(names) + len(CHECK_COLUMNS) * b
            stations += [(k, self.lengths[b], DEFLECTION, f"{CHECK_COLUMNS[0]} / l"),
                         (k + 1, 1.0, ROTATION, CHECK_COLUMNS[1]), (k + 2, 1.0, AXIAL_STRAIN, CHECK_COLUMNS[2])]
        limited = deflections + plastic + stations
        self.limited_columns = np.array([k for k, _, _, _ in limited], int)
        self.divisors = np.array([v for _, v, _, _ in limited], float)
        self.limits = np.array([v for _, _, v, _ in limited], float)
        self.limited_quantities = [q for _, _, _, q in limited]
        self.energy_columns = [k for k, n in enumerate(names) if n in ENERGY_COLUMNS]
        self.grav = names.index("E_grav") if "E_grav" in names else None
        # the energy balance so far: the first sample's total and gravity energy, the largest exchange
        self.total0 = self.grav0 = None
        self.exchanged = 0.0

    def _note(self, t, quantity, value, limit):
        if self.first is None or t < self.first.t:
            self.first = Violation(float(t), quantity, float(value), limit)

    def rows(self, t, rows):
        """Check the samples not yet checked against every stated limit, noting the first violation.

        Parameters
        ----------
        t : numpy.ndarray
            The times sampled so far (s), shape (n_sampled,).
        rows : numpy.ndarray
            The run's output rows; rows[:len(t)] are filled, and those from the last call on are checked.
        """
        new = slice(self.checked, len(t))
        if new.start >= new.stop:
            return
        tt, block = t[new], rows[new]
        if self.limited_columns.size:
            values = np.abs(block[:, self.limited_columns]) / self.divisors
            bad = ~(values <= self.limits)                    # NaN counts as exceeded
            if bad.any():
                i, c = np.argwhere(bad)[0]                    # the earliest sample, then the first column
                self._note(tt[i], self.limited_quantities[c], values[i, c], self.limits[c])
        if self.energy_conserved and self.energy_columns:
            total = block[:, self.energy_columns].sum(axis=1)
            if self.total0 is None:
                self.total0 = total[0]
                self.grav0 = block[0, self.grav] if self.grav is not None else 0.0
            drift = np.abs(total - self.total0)
            exchanged = (np.maximum.accumulate(np.maximum(np.abs(block[:, self.grav] - self.grav0), self.exchanged))
                         if self.grav is not None else np.zeros(len(tt)))
            self.exchanged = exchanged[-1]        # the largest exchange so far
            scale = np.maximum(exchanged, 1e-3 * self.exchanged + 1e-300)
            # judged once a tenth of the run's exchange has happened: before that the ratio is noise
            ratio = np.where(exchanged >= 0.1 * self.exchanged, drift / scale, 0.0)
            bad = np.flatnonzero(~(ratio <= ENERGY))
            if bad.size:
                self._note(tt[bad[0]], "energy balance residual / energy exchanged", ratio[bad[0]], ENERGY)
        self.checked = len(t)

    @property
    def text(self) -> str:
        """The run's validity so far: "valid", or the first violation in words (``Violation.text``)."""
        return "valid" if self.first is None else self.first.text()
