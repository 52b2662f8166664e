r"""The chapter-4 loop as a falsification system: its signals, its scenario space, its runs.

:class:`YawLoop` is what :func:`analysis.falsify.campaign.run_campaign` searches: the
RSMC (or SMC) loop of :mod:`sim.yaw.closed_loop` with the held 1 kHz controller, batched
by :func:`sim.yaw.batch.simulate_batch`, replayed by the single-run simulator with
Dormand–Prince at rtol = atol = 1e-10 (a second, adaptive integrator, against the
batch's fixed RK4 steps; Radau was measured at about 20 s a run, one solve per hold).

**Signals** (on the recording grid, 5 ms): ``beta``, ``gamma``, ``gamma_ref`` (γd, the
filtered reference), ``e`` (γ − γd), ``V``, ``Vx`` (V cos β), ``r_1..r_4`` (observer
residuals ω − ζ), ``T_1..T_4`` (commanded torques, N m), ``T_act_1..T_act_4`` (delivered),
``omega_1..omega_4``, ``faulted`` (1 from the first fault's onset on, else 0: "after
the fault" in a formula, e.g. ``always[0,10] ((faulted >= 0.5) implies (abs(e) <= 0.06))``).

**Space** (the ``[space]`` table of a requirements file): ``faults = [m_min, m_max]``
faults (default [1, 1]) on ``wheels`` (default all four), one cell per set of wheels;
each faulty wheel has an onset in ``onset`` (s) and a κ in ``factor`` (0 outage, < 1
degradation, > 1 amplification; κ = 1 exactly is no fault); ``initial_speed`` (m/s;
z(0) scaled, the wheels at the seed's slip), ``steering_gain`` (δ scaled) and
``road_adhesion`` (every tyre curve of the plant times it; the law's φ and G keep the
seed's road, see :class:`sim.yaw.scenarios.YawScenario`) are ranges too, fixed where
lo = hi (defaults: the seed's 30 m/s, 1 and 1).

Examples
--------
>>> loop = YawLoop(t_end=10.0)
>>> space = loop.space({"faults": [1, 2], "onset": [1.0, 8.0], "factor": [0.0, 1.2]})
>>> len(space.cells), space.cells[0].name, [p.name for p in space.cells[4].parameters]
(10, 'T1', ['onset_T1', 'factor_T1', 'onset_T2', 'factor_T2'])
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vehicle_workbench.analysis.falsify.campaign import Replay
from vehicle_workbench.analysis.falsify.requirements import check_keys
from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Point, Space
from vehicle_workbench.proofs.infra.errors import FalsifyInputError
from vehicle_workbench.sim.yaw.batch import simulate_batch
from vehicle_workbench.sim.yaw.closed_loop import initial_state, simulate
from vehicle_workbench.sim.yaw.config import SCHEMES, YawConfig
from vehicle_workbench.sim.yaw.faults import Fault
from vehicle_workbench.sim.yaw.scenarios import YawScenario

__all__ = ["YawLoop", "SIGNALS", "SPACE_KEYS", "REPLAY_TOLERANCE", "SUBSTEPS"]

_WHEELS = (1, 2, 3, 4)
SIGNALS = (("beta", "gamma", "gamma_ref", "e", "V", "Vx", "faulted")
           + tuple(f"{n}_{i}" for n in ("r", "T", "T_act", "omega") for i in _WHEELS))
#: keys of the ``[space]`` table
SPACE_KEYS = ("faults", "wheels", "onset", "factor", "initial_speed", "steering_gain",
              "road_adhesion")
#: rtol = atol of the replay
REPLAY_TOLERANCE = 1e-10
#: RK4 steps per hold of the batched simulator (tests/sim/yaw/test_batch.py: within 1e-4
#: of the single-run simulator on β, γ, γd; one step per hold gives 8e-4 on γ)
SUBSTEPS = 2
_SEED_SPEED = float(initial_state()[0])
#: the ranges every cell shares: (default, lowest, highest)
_COMMON = {"initial_speed": (_SEED_SPEED, 5.0, 60.0), "steering_gain": (1.0, 0.0, 5.0),
           "road_adhesion": (1.0, 0.1, 2.0)}


def _range(spec: Mapping[str, Any], key: str, default: tuple[float, float],
           lo_limit: float, hi_limit: float) -> tuple[float, float]:
    value = spec.get(key, list(default))
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        raise FalsifyInputError(f"space.{key}: a range [lo, hi] of two numbers, got {value!r}")
    lo, hi = float(value[0]), float(value[1])
    if not (math.isfinite(lo) and math.isfinite(hi) and lo_limit <= lo <= hi <= hi_limit):
        raise FalsifyInputError(f"space.{key}: need {lo_limit:g} <= lo <= hi <= {hi_limit:g}, "
                                f"got [{value[0]}, {value[1]}]")
    return lo, hi


@dataclass(frozen=True)
class YawLoop:
    """The chapter-4 closed loop for a campaign (picklable: it crosses to workers).

    Parameters
    ----------
    scheme : str
        ``RSMC`` or ``SMC``.
    t_end : float
        The runs' horizon (s).
    tyre_units, mz_form, rho :
        The loop's options (``yaw.*`` of the option table; defaults the table's).
    """

    scheme: str = "RSMC"
    t_end: float = 10.0
    tyre_units: str | None = None
    mz_form: str | None = None
    rho: float | None = None
    name: str = "yaw"

    def __post_init__(self):
        if self.scheme not in SCHEMES:
            raise FalsifyInputError(f"scheme must be one of {SCHEMES}, got {self.scheme!r}")
        if not (isinstance(self.t_end, (int, float)) and 0 < self.t_end <= 60):
            raise FalsifyInputError(f"the horizon must be in (0, 60] s, got {self.t_end!r}")

    @property
    def config(self) -> YawConfig:
        options = {k: v for k, v in (("tyre_units", self.tyre_units), ("mz_form", self.mz_form),
                                     ("rho", self.rho)) if v is not None}
        return YawConfig(scheme=self.scheme, controller="held", t_end=float(self.t_end),
                         **options)

    @property
    def signals(self) -> tuple[str, ...]:
        return SIGNALS

    @property
    def period(self) -> float:
        return self.config.dt_record

    @property
    def horizon(self) -> float:
        return float(self.t_end)

    # -- the space ------------------------------------------------------------------
    def space(self, spec: Mapping[str, Any]) -> Space:
        """The cells of a ``[space]`` table (see the module docstring)."""
        check_keys(spec, SPACE_KEYS, "space")
        m_lo, m_hi = _range(spec, "faults", (1, 1), 0, 4)
        if m_lo != int(m_lo) or m_hi != int(m_hi):
            raise FalsifyInputError("space.faults: whole numbers of faults")
        wheels = spec.get("wheels", list(_WHEELS))
        if (not isinstance(wheels, list) or not wheels or len(set(map(repr, wheels))) != len(wheels)
                or not all(w in _WHEELS and not isinstance(w, bool) for w in wheels)):
            raise FalsifyInputError(f"space.wheels: distinct wheels among {list(_WHEELS)}, "
                                    f"got {wheels!r}")
        onset = _range(spec, "onset", (1.0, 8.0), 0.0, self.t_end)
        factor = _range(spec, "factor", (0.0, 0.0), 0.0, 10.0)
        ranges = {n: _range(spec, n, (d, d), lo, hi) for n, (d, lo, hi) in _COMMON.items()}
        common = [Parameter(n, lo, hi) for n, (lo, hi) in ranges.items() if hi > lo]
        fixed = {n: lo for n, (lo, hi) in ranges.items() if hi == lo}
        cells = []
        for m in range(int(m_lo), int(m_hi) + 1):
            for combo in itertools.combinations(sorted(wheels), m):
                params = [Parameter(f"{kind}_T{w}", *rng) for w in combo
                          for kind, rng in (("onset", onset), ("factor", factor))]
                name = "+".join(f"T{w}" for w in combo) or "no_fault"
                cells.append(Cell(name, tuple(params + common),
                                  {"wheels": list(combo), **fixed}))
        if not cells:
            raise FalsifyInputError("space: no cell (check faults and wheels)")
        return Space(tuple(cells))

    def point(self, values: Mapping[str, Any]) -> Point:
        """The point of a scenario file's ``[scenario]`` table (what
        :meth:`analysis.falsify.space.Point.as_dict` wrote), checked."""
        wheels = values.get("wheels")
        if (not isinstance(wheels, list) or len(set(map(repr, wheels))) != len(wheels)
                or not all(w in _WHEELS and not isinstance(w, bool) for w in wheels)):
            raise FalsifyInputError(f"scenario.wheels: distinct wheels among {list(_WHEELS)}, "
                                    f"got {wheels!r}")
        needed = {f"{k}_T{w}" for w in wheels for k in ("onset", "factor")}
        allowed = needed | {"cell", "wheels", *_COMMON}
        unknown, missing = sorted(set(values) - allowed), sorted(needed - set(values))
        if unknown or missing:
            raise FalsifyInputError(f"scenario: unknown keys {unknown}, missing {missing}"
                                    if unknown else f"scenario: missing keys {missing}")
        limits = {n: (lo, hi) for n, (_, lo, hi) in _COMMON.items()}
        limits |= {f"onset_T{w}": (0.0, self.t_end) for w in wheels}
        limits |= {f"factor_T{w}": (0.0, 10.0) for w in wheels}
        nums = {}
        for key, (lo, hi) in limits.items():
            if key not in values:
                continue
            v = values[key]
            if (isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
                    or not lo <= v <= hi):
                raise FalsifyInputError(f"scenario.{key}: a number in [{lo:g}, {hi:g}], got {v!r}")
            nums[key] = float(v)
        cell = values.get("cell", "+".join(f"T{w}" for w in wheels) or "no_fault")
        if not isinstance(cell, str):
            raise FalsifyInputError("scenario.cell: a string")
        return Point(cell, {"wheels": list(wheels)}, nums)

    def scenario(self, point: Point) -> YawScenario:
        """The run of a point: its faults, z(0), steering gain and road."""
        v = {**point.fixed, **point.values}
        faults = []
        for w in v["wheels"]:
            kappa = float(v[f"factor_T{w}"])
            if kappa != 1.0:  # κ = 1 is no fault
                faults.append(Fault(int(w), float(v[f"onset_T{w}"]), kappa))
        z0 = None
        speed = float(v.get("initial_speed", _SEED_SPEED))
        if speed != _SEED_SPEED:
            scale = speed / _SEED_SPEED
            z = list(initial_state())
            for i in (0, 3, 4, 5, 6, 8, 9, 10, 11):   # V, the wheels and their observers
                z[i] *= scale
            z0 = tuple(z)
        return YawScenario(point.cell, tuple(faults), "falsification", z0,
                           float(v.get("steering_gain", 1.0)),
                           float(v.get("road_adhesion", 1.0)))

    # -- runs -----------------------------------------------------------------------
    def traces(self, points: Sequence[Point]) -> tuple[dict[str, np.ndarray], list[str]]:
        """Every signal (B, n) of a batch, and each run's stop kind."""
        scenarios = [self.scenario(p) for p in points]
        out = simulate_batch(scenarios, self.config, SUBSTEPS)
        onsets = np.array([[_first_onset(sc)] for sc in scenarios])
        return (_signals(out.z, out.T_cmd, out.T_act, out.t[None, :] >= onsets),
                [s.kind for s in out.stops])

    def replay(self, point: Point) -> Replay:
        """The single-run simulator at rtol = atol = :data:`REPLAY_TOLERANCE`."""
        cfg = self.config.with_(rtol=REPLAY_TOLERANCE, atol=REPLAY_TOLERANCE)
        run = simulate(self.scenario(point), cfg)
        grid = np.linspace(0.0, cfg.t_end, int(round(cfg.t_end / cfg.dt_record)) + 1)
        rows = []
        for g in grid:
            hit = np.flatnonzero(np.abs(run.t - g) <= 1e-9)
            rows.append(hit[-1] if hit.size else (rows[-1] if rows else 0))
        rows = np.array(rows)
        z = run.z[rows][None]
        sig = _signals(z, run.wheels("T_cmd")[rows][None], run.wheels("T_act")[rows][None],
                       grid[None, :] >= _first_onset(run.scenario))
        return Replay({k: v[0] for k, v in sig.items()}, run.stop.kind,
                      f"single-run held loop, Dormand-Prince rtol = atol = {REPLAY_TOLERANCE:g}",
                      {"alarms": {f"T{w}": t for w, t in sorted(run.alarms.items())}})


def _first_onset(scenario: YawScenario) -> float:
    return min((f.time for f in scenario.faults), default=math.inf)


def _signals(z: np.ndarray, T_cmd: np.ndarray, T_act: np.ndarray,
             faulted: np.ndarray) -> dict[str, np.ndarray]:
    out = {"beta": z[..., 1], "gamma": z[..., 2], "gamma_ref": z[..., 7],
           "e": z[..., 2] - z[..., 7], "V": z[..., 0], "Vx": z[..., 0] * np.cos(z[..., 1]),
           "faulted": faulted.astype(float)}
    for i in _WHEELS:
        out[f"r_{i}"] = z[..., 2 + i] - z[..., 7 + i]
        out[f"omega_{i}"] = z[..., 2 + i]
        out[f"T_{i}"] = T_cmd[..., i - 1]
        out[f"T_act_{i}"] = T_act[..., i - 1]
    return out
