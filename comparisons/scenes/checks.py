"""The generic checks of a scene's values (a table's keys, a number in its range, a vector, a
string, a name, a required key, a list of numbers), each raising a SceneError that names the
file, the key and what is allowed.

They know nothing of what a section means; ``sections`` and ``parse`` say which check each key
gets.
"""
from __future__ import annotations

import math
import unicodedata

from .schema import MAX_NAME_LENGTH, RANGES, SceneError


class Checker:
    """The checks of one scene file's values.

    Parameters
    ----------
    path : str or os.PathLike
        The file every SceneError names.

    Notes
    -----
    Each check takes the value and its key (a path such as ``beams[2].length``, which the error
    names) and returns the value checked (a number as a float, a vector as a tuple), or raises
    SceneError.
    """

    def __init__(self, path):
        self.path = path

    def fail(self, key, message):
        """Raise the SceneError of ``key`` in this file.

        Parameters
        ----------
        key : str
            The key, a path such as ``beams[2].length``.
        message : str
            What is wrong and what is allowed.

        Raises
        ------
        SceneError
            Always, naming the file, the key and the message.
        """
        raise SceneError(self.path, key, message)

    def table(self, value, key, allowed):
        """A table whose keys are all in ``allowed`` (the first unknown one fails).

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names. Empty for the top level.
        allowed : collection of str
            The keys allowed in it.

        Returns
        -------
        dict
            ``value``.

        Raises
        ------
        SceneError
            When it is not a table, or holds a key not allowed (the error lists the allowed ones).
        """
        if not isinstance(value, dict):
            self.fail(key, f"must be a table, got {type(value).__name__}")
        for k in value:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k,
                          f"unknown key; allowed here: {', '.join(sorted(allowed))}")
        return value

    def number(self, value, key, kind):
        """A finite number within RANGES[kind], as a float.

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names.
        kind : str
            Its range's name in ``schema.RANGES``.

        Returns
        -------
        float
            ``value``.

        Raises
        ------
        SceneError
            When it is not a finite number (a boolean is not one) or is out of its range.
        """
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"{value!r} must be a finite number")
        value = float(value)
        allowed = RANGES[kind]
        if not allowed.holds(value):
            self.fail(key, f"{value!r} is out of range; allowed: {allowed.text()}"
                           + (f" ({allowed.why})" if allowed.why else ""))
        return value

    def vector(self, value, key, kind):
        """Two numbers [x, y], each within RANGES[kind], as a tuple.

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names.
        kind : str
            The range's name in ``schema.RANGES``, for both numbers.

        Returns
        -------
        (float, float)
            ``value``.

        Raises
        ------
        SceneError
            When it is not a list of two numbers, or one of them fails ``number``.
        """
        if not isinstance(value, list) or len(value) != 2:
            self.fail(key, f"{value!r} must be two numbers [x, y]")
        return tuple(self.number(v, f"{key}[{i}]", kind) for i, v in enumerate(value))

    def string(self, value, key, choices=None):
        """A string, one of ``choices`` where they are given.

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names.
        choices : sequence of str or None, optional
            The strings allowed; any string when None or empty.

        Returns
        -------
        str
            ``value``.

        Raises
        ------
        SceneError
            When it is not a string, or not one of ``choices``.
        """
        if not isinstance(value, str):
            self.fail(key, f"{value!r} must be a string")
        if choices and value not in choices:
            self.fail(key, f"{value!r} is not allowed; choose one of {', '.join(choices)}")
        return value

    def name(self, value, key):
        """Text that ends up in file names, HDF5 attributes and pages: printable, one line, not too long.

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names.

        Returns
        -------
        str
            ``value``.

        Raises
        ------
        SceneError
            When it is not a string, holds a control character, or is longer than ``MAX_NAME_LENGTH``.
        """
        self.string(value, key)
        bad = [c for c in value if unicodedata.category(c) in ("Cc", "Cs")]
        if bad:
            self.fail(key, f"holds the control character {bad[0]!r}; use printable text on one line")
        if len(value) > MAX_NAME_LENGTH:
            self.fail(key, f"is {len(value)} characters long; at most {MAX_NAME_LENGTH} are allowed")
        return value

    def required(self, table, key, prefix):
        """``table[key]``, which must be there.

        Parameters
        ----------
        table : dict
            The table read.
        key : str
            The key required in it.
        prefix : str
            The table's own key, for the error's path; empty for the top level.

        Returns
        -------
        object
            The value, unchecked.

        Raises
        ------
        SceneError
            When the key is missing.
        """
        if key not in table:
            self.fail(f"{prefix}.{key}" if prefix else key, "is required")
        return table[key]

    def number_list(self, value, key, kind, limit, what):
        """A non-empty list of at most ``limit`` different numbers within RANGES[kind], as floats.

        Parameters
        ----------
        value : object
            The value read.
        key : str
            The value's key, a path such as ``beams[2].length``, which an error names.
        kind : str
            The range's name in ``schema.RANGES``, for every entry.
        limit : int
            The most entries allowed.
        what : str
            What the numbers are, for the error of a missing or empty list.

        Returns
        -------
        list of float
            The entries, in their order.

        Raises
        ------
        SceneError
            When it is not a non-empty list, holds more than ``limit`` entries, an entry fails
            ``number``, or an entry repeats an earlier one.
        """
        if not isinstance(value, list) or not value:
            self.fail(key, f"must be a non-empty list of {what}")
        if len(value) > limit:
            self.fail(key, f"holds {len(value)} entries; at most {limit} are allowed")
        numbers = [self.number(x, f"{key}[{i}]", kind) for i, x in enumerate(value)]
        for i, x in enumerate(numbers):
            if x in numbers[:i]:
                self.fail(f"{key}[{i}]", f"{x:g} repeats {key}[{numbers.index(x)}]; give each entry once")
        return numbers
