"""Why and when a simulation ended: the one stop record of both closed loops.

A run never ends in an exception or in silent garbage: it ends with a :class:`Stop`
naming what happened (``kind``), when (``t``), in which state (``state``) and why, in a
sentence (``message``).  The kinds of the two loops:

``horizon``
    ``t_end`` reached (both loops); a normal end.
``v_stop``
    The braking run's own end, V_x below its stop speed (the model is singular at
    V_x = 0); a normal end.
``non_finite``
    NaN/inf in the state, the control or the right-hand side (both loops).
``integrator``
    The integrator failed (both loops).
``riccati``, ``blown_up``
    Braking: no verified CARE solution; the state left the blow-up box.
``V_to_zero``, ``singular_G_H``, ``no_healthy``
    Yaw: V fell to its minimum; ‖G_H‖ numerically singular; every actuator alarmed.

Only numpy is imported: the record knows no vehicle; each simulator passes its state
names for :meth:`Stop.describe`.

Examples
--------
>>> Stop("v_stop", 2.91, (0.49, 0.0), "V_x < 0.5", ("V_x", "V_y")).ok
True
>>> stop = Stop("riccati", 1.2, (13.7, 0.0), "scipy: residual 1e-3", ("V_x", "V_y"))
>>> stop.ok
False
>>> stop.describe()
'riccati at t = 1.2000 s (scipy: residual 1e-3); state [V_x=13.7, V_y=0]'
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Stop", "NORMAL_ENDS"]

#: the kinds of a run that ended as intended (:attr:`Stop.ok`)
NORMAL_ENDS = frozenset({"horizon", "v_stop"})


@dataclass(frozen=True)
class Stop:
    """Why and when a run ended (see the module docstring for the kinds).

    Attributes
    ----------
    kind : str
        What happened, e.g. ``horizon``, ``v_stop``, ``non_finite``.
    t : float
        When (s).
    state : tuple of float
        The state at ``t`` (the last state known to be finite for a non-finite stop).
    message : str
        One sentence on what happened.
    names : tuple of str
        The state's names, used by :meth:`describe` (empty: values only).
    """

    kind: str
    t: float
    state: tuple[float, ...]
    message: str
    names: tuple[str, ...] = ()

    def __post_init__(self):
        if self.names and len(self.names) != len(self.state):
            raise ValueError(f"{len(self.names)} names for a state of {len(self.state)} values")

    @classmethod
    def of(cls, kind: str, t: float, state, message: str, names: Sequence[str] = ()) -> Stop:
        """A stop from any array-like ``state`` (stored flattened, as a tuple of floats).

        Parameters
        ----------
        kind, message : str
            As in the class.
        t : float
            When; converted to a float.
        state : array_like
            The state at ``t``.
        names : sequence of str, optional
            The state's names.

        Returns
        -------
        Stop
        """
        values = tuple(np.asarray(state, dtype=float).ravel().tolist())
        return cls(kind, float(t), values, message, tuple(names))

    @property
    def ok(self) -> bool:
        """True for the normal ends (:data:`NORMAL_ENDS`: ``horizon``, ``v_stop``)."""
        return self.kind in NORMAL_ENDS

    def describe(self) -> str:
        """One line: kind, time, message and the state, named where names are known."""
        if self.names:
            st = ", ".join(f"{n}={v:.6g}" for n, v in zip(self.names, self.state, strict=True))
        else:
            st = ", ".join(f"{v:.6g}" for v in self.state)
        return f"{self.kind} at t = {self.t:.4f} s ({self.message}); state [{st}]"

