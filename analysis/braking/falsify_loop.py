r"""The chapter-3 loop as a falsification system: SDRE + ISMC braking over road and speed.

:class:`BrakingLoop` is what :func:`analysis.falsify.campaign.run_campaign` searches for
``system = "braking"``: the ``SDRE+ISMC`` case of :mod:`sim.braking.closed_loop` (the
uncertain plant: the degraded rear-left brake and the disturbance of §3.3.3) with the
1 kHz held controller.  Each run is one call of the single-run simulator (a Riccati
solve per tick does not batch as the yaw loop's arithmetic does): a campaign's batch is
spread over the workers run by run.  The replay integrates every hold with scipy's Radau
at rtol 1e-10 (``integrator="radau"``), a second integrator against the runs'
Dormand–Prince at rtol 1e-8.

**Signals** on the controller's ticks (1 ms): the states ``V_x``, ``V_y``, ``gamma``,
``delta``, ``e5``, ``e6``, ``e7`` (the slip errors λ − λ* of the front, rear-right and
rear-left wheels) and the commands ``delta_S``, ``T_f``, ``T_rr``, ``T_rl``.  A run ends
when V_x < 0.5 m/s (``v_stop``); its samples after the end repeat the last tick.

**Space** (``[space]``): ``road_adhesion`` (the road's peak friction relative to the
seed's dry road, the plant's c1 times it; the controller keeps the seed's model),
``initial_speed`` (V_x(0), m/s) and the uncertainty the ISMC is to reject:
``delta_G_scale`` (ΔG as a multiple of the seed's diag(0, 0, 0, −0.4), the degraded
rear-left brake; 2.5 would be a brake lost entirely) and ``disturbance_scale`` (d's
amplitude as a multiple of the seed's 0.5); ranges, fixed where lo = hi (defaults: the
seed's 1, 30 m/s, 1, 1).  One cell: the space has no discrete choice.

Examples
--------
>>> loop = BrakingLoop(t_end=6.0)
>>> space = loop.space({"road_adhesion": [0.6, 1.0], "initial_speed": [20, 35]})
>>> [p.name for p in space.cells[0].parameters], loop.period
(['road_adhesion', 'initial_speed'], 0.001)
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vehicle_workbench.analysis.falsify.campaign import Replay
from vehicle_workbench.analysis.falsify.requirements import check_keys
from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Point, Space
from vehicle_workbench.proofs.infra.errors import FalsifyInputError
from vehicle_workbench.sim.braking.closed_loop import simulate, x0
from vehicle_workbench.sim.braking.config import BrakingConfig
from vehicle_workbench.sim.braking.run import INPUT_NAMES, STATE_NAMES

__all__ = ["BrakingLoop", "SIGNALS", "SPACE_KEYS", "REPLAY_TOLERANCE"]

SIGNALS = STATE_NAMES + INPUT_NAMES
SPACE_KEYS = ("road_adhesion", "initial_speed", "delta_G_scale", "disturbance_scale")
#: rtol of the replay (Radau)
REPLAY_TOLERANCE = 1e-10
_LIMITS = {"road_adhesion": (0.1, 2.0), "initial_speed": (1.0, 60.0),
           "delta_G_scale": (0.0, 2.4), "disturbance_scale": (0.0, 20.0)}
_SEED_SPEED = float(x0()[0])
#: each key's value when the space leaves it out: the seed's
_DEFAULTS = {"road_adhesion": 1.0, "initial_speed": _SEED_SPEED, "delta_G_scale": 1.0,
             "disturbance_scale": 1.0}


@dataclass(frozen=True)
class BrakingLoop:
    """The chapter-3 SDRE+ISMC loop for a campaign (picklable).

    Parameters
    ----------
    t_end : float
        The runs' horizon (s).
    case : str
        The chapter-3 case (``SDRE+ISMC``; ``SDRE1`` and ``SDRE0`` for comparison).
    """

    t_end: float = 6.0
    case: str = "SDRE+ISMC"
    name: str = "braking"

    def __post_init__(self):
        if self.case not in ("SDRE0", "SDRE1", "SDRE+ISMC"):
            raise FalsifyInputError(f"case must be SDRE0, SDRE1 or SDRE+ISMC, got {self.case!r}")
        if not (isinstance(self.t_end, (int, float)) and 0 < self.t_end <= 30):
            raise FalsifyInputError(f"the horizon must be in (0, 30] s, got {self.t_end!r}")

    @property
    def signals(self) -> tuple[str, ...]:
        return SIGNALS

    @property
    def period(self) -> float:
        return BrakingConfig().hold

    @property
    def horizon(self) -> float:
        return float(self.t_end)

    def space(self, spec: Mapping[str, Any]) -> Space:
        """The one cell of a ``[space]`` table (see the module docstring)."""
        check_keys(spec, SPACE_KEYS, "space")
        params, fixed = [], {}
        for key, default in _DEFAULTS.items():
            value = spec.get(key, [default, default])
            lo_lim, hi_lim = _LIMITS[key]
            if (not isinstance(value, list) or len(value) != 2 or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
                raise FalsifyInputError(f"space.{key}: a range [lo, hi], got {value!r}")
            lo, hi = float(value[0]), float(value[1])
            if not (math.isfinite(lo) and math.isfinite(hi) and lo_lim <= lo <= hi <= hi_lim):
                raise FalsifyInputError(f"space.{key}: need {lo_lim:g} <= lo <= hi <= "
                                        f"{hi_lim:g}, got {value!r}")
            if hi > lo:
                params.append(Parameter(key, lo, hi))
            else:
                fixed[key] = lo
        return Space((Cell("road", tuple(params), fixed),))

    def point(self, values: Mapping[str, Any]) -> Point:
        """The point of a scenario file's ``[scenario]`` table, checked."""
        unknown = sorted(set(values) - {"cell", *SPACE_KEYS})
        if unknown:
            raise FalsifyInputError(f"scenario: unknown keys {unknown}")
        nums = {}
        for key in SPACE_KEYS:
            if key in values:
                v = values[key]
                lo, hi = _LIMITS[key]
                if (isinstance(v, bool) or not isinstance(v, (int, float))
                        or not math.isfinite(v) or not lo <= v <= hi):
                    raise FalsifyInputError(f"scenario.{key}: a number in [{lo:g}, {hi:g}], "
                                            f"got {v!r}")
                nums[key] = float(v)
        return Point("road", {}, nums)

    def config(self, point: Point, **setup) -> BrakingConfig:
        """The run of a point (its road, initial speed and uncertainty)."""
        v = _DEFAULTS | point.fixed | point.values
        e1 = x0().tolist()
        e1[0] = float(v["initial_speed"])
        return BrakingConfig(t_end=float(self.t_end), e1_0=tuple(e1),
                             **{k: float(v[k]) for k in
                                ("road_adhesion", "delta_G_scale", "disturbance_scale")},
                             **setup)

    def _signals(self, run) -> tuple[dict[str, np.ndarray], str]:
        n = int(round(self.t_end / self.period)) + 1
        x, u = run.x, run.u
        pad = n - x.shape[0]
        if pad > 0:  # after the run's end, its last tick
            x = np.vstack([x, np.repeat(x[-1:], pad, axis=0)])
            u = np.vstack([u, np.repeat(u[-1:], pad, axis=0)])
        x, u = x[:n], u[:n]
        out = {name: x[:, k] for k, name in enumerate(STATE_NAMES)}
        out |= {name: u[:, k] for k, name in enumerate(INPUT_NAMES)}
        return out, run.stop.kind

    def traces(self, points: Sequence[Point]) -> tuple[dict[str, np.ndarray], list[str]]:
        """Every signal (B, n) of the points' runs, and each run's stop kind."""
        rows, stops = [], []
        for p in points:
            sig, stop = self._signals(simulate(self.case, self.config(p)))
            rows.append(sig)
            stops.append(stop)
        return {k: np.array([r[k] for r in rows]) for k in SIGNALS}, stops

    def replay(self, point: Point) -> Replay:
        """The run again, every hold by Radau at rtol :data:`REPLAY_TOLERANCE`."""
        cfg = self.config(point, integrator="radau", rtol=REPLAY_TOLERANCE)
        sig, stop = self._signals(simulate(self.case, cfg))
        return Replay(sig, stop, f"the same loop, each hold by scipy Radau at rtol "
                                 f"{REPLAY_TOLERANCE:g}")
