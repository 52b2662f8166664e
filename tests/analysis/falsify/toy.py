"""A closed loop with a known answer, for the campaign engine's tests (instant runs).

x(t) = a sin(w t) on a 0.1 s grid over 2 s; the requirement always[0,2](x <= 0.95) fails
exactly where a > 0.95 and the run reaches its peak (w >= pi/4 within 2 s): a rare
corner of the box a in [0, 1], w in [0.5, 3] when a's upper part is small.
``replay_shift`` moves the replayed signal (a replay that disagrees with the batch).
"""
from dataclasses import dataclass

import numpy as np

from vehicle_workbench.analysis.falsify.campaign import Replay
from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Point, Space


@dataclass(frozen=True)
class Toy:
    replay_shift: float = 0.0
    name: str = "toy"
    signals: tuple = ("x",)
    period: float = 0.1
    horizon: float = 2.0

    def space(self, spec):
        return Space((Cell("sine", (Parameter("a", 0.0, 1.0), Parameter("w", 0.5, 3.0))),
                      Cell("flat", (Parameter("a", 0.0, 0.5),))))

    def _x(self, point):
        t = np.arange(21) * self.period
        w = point.values.get("w", 0.0)
        return point.values["a"] * (np.sin(w * t) if point.cell == "sine" else np.ones_like(t))

    def traces(self, points):
        return {"x": np.array([self._x(p) for p in points])}, ["horizon"] * len(points)

    def replay(self, point):
        return Replay({"x": self._x(point) + self.replay_shift}, "horizon", "closed form")

    def point(self, values):
        return Point(values["cell"], {}, {k: v for k, v in values.items() if k != "cell"})
