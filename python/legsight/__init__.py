"""legsight: forward geometry of the hidden robot of Gough-Stewart platforms steered by
observing their leg directions, from numpy.

One function per command of the ``legsight`` command line, with its flags as keyword
arguments, returning the command's ``--json`` document as a dict (the same keys and nesting;
arrays of floats as numpy float64 arrays; series and grids as numpy arrays under one extra
key)::

    >>> import legsight
    >>> r = legsight.fk("1,2,4", pose=(-0.1, 0.1, 0.3))
    >>> r["n_real"]
    2

``fk_batch`` solves many observations at once from an (n, 3, 3) array, in parallel with the
GIL released. Robots are ``"deltalab"`` (the paper's robot), a robot file path, or a dict of
the robot file's keys. A refused input raises ``ValueError`` with the command line's one-line
message. The reference is docs/python.md.
"""

from ._legsight import (
    __version__,
    accuracy,
    accuracy_map,
    fk,
    fk_batch,
    gsfk,
    inverse,
    load_robot,
    observe,
    plan,
    select,
    simulate,
    track,
)

__all__ = [
    "__version__",
    "accuracy",
    "accuracy_map",
    "fk",
    "fk_batch",
    "gsfk",
    "inverse",
    "load_robot",
    "observe",
    "plan",
    "select",
    "simulate",
    "track",
]
