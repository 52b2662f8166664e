r"""The two searches of a campaign: CMA-ES per cell, and uniform random sampling.

Both propose points in batches and learn the robustness of each (from the campaign's
evaluator, :func:`analysis.falsify.campaign.run_campaign`); neither knows what a run is.

* :class:`RandomSearch`: batches of points of the space's uniform distribution
  (:meth:`analysis.falsify.space.Space.uniform`), the baseline of ARCH-COMP's tables.
* :class:`CmaSearch`: one CMA-ES (``cma.CMAEvolutionStrategy``, Hansen's) per cell over
  its active parameters in unit coordinates [0, 1]^d (bounds handled by cma), σ0 = 0.3,
  cma's default population 4 + ⌊3 ln d⌋; every cell's generation goes into one batch, so
  the discrete choices are enumerated and searched side by side.  A cell's CMA-ES that
  has converged without a falsification, or whose best robustness has stalled (no
  improvement by :data:`STALL_SHARE` of its first generation's spread in
  :data:`STALL_GENERATIONS` generations), restarts from a new random point (the restart
  strategy of IPOP-CMA-ES, population kept).  A cell without continuous parameters is
  one point.  Minimises robustness.

Each search is seeded (``numpy.random.default_rng(seed)``; each CMA-ES's seed from it,
and a generator of its own passed as cma's ``randn``, since cma otherwise draws from
numpy's global one, shared with every other CMA-ES and any other code), so a
seed gives the same sequence of batches on every run.

Examples
--------
>>> from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Space
>>> space = Space((Cell("a", (Parameter("x", -1.0, 1.0), Parameter("y", -1.0, 1.0))),))
>>> search = CmaSearch(space, seed=1)
>>> for _ in range(30):
...     batch = search.ask()
...     search.tell([p.values["x"] ** 2 + (p.values["y"] - 0.5) ** 2 - 0.01 for p in batch])
>>> search.best[0] < 0
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from vehicle_workbench.analysis.falsify.space import Point, Space

__all__ = [
    "RandomSearch",
    "CmaSearch",
    "SEARCHES",
    "SIGMA0",
    "RESTART_SIGMA",
    "STALL_GENERATIONS",
    "STALL_SHARE",
]

#: CMA-ES's initial step in unit coordinates
SIGMA0 = 0.3
#: a cell's CMA-ES restarts when its step falls below this (unit coordinates)
RESTART_SIGMA = 1e-3
#: ... or when its best robustness has not improved by STALL_SHARE of its first
#: generation's spread for STALL_GENERATIONS generations (cma's own stagnation tests
#: need the step to shrink; on a minimum at the box's edge it need not)
STALL_GENERATIONS = 8
STALL_SHARE = 0.01
#: the search names of a campaign
SEARCHES = ("cma-es", "random")


class _Search:
    def __init__(self, space: Space, seed: int):
        self.space, self.seed = space, int(seed)
        self.rng = np.random.default_rng(self.seed)
        self.best: tuple[float, Point | None] = (math.inf, None)
        self._pending: list[Point] = []

    def tell(self, robustness: Sequence[float]) -> None:
        """The robustness of each point of the last :meth:`ask`, in its order."""
        for p, r in zip(self._pending, robustness):
            if r < self.best[0]:
                self.best = (float(r), p)


class RandomSearch(_Search):
    """Uniform random sampling of the space, ``batch`` points at a time."""

    name = "random"

    def __init__(self, space: Space, seed: int, batch: int = 100):
        super().__init__(space, seed)
        self.batch = int(batch)

    def ask(self) -> list[Point]:
        self._pending = self.space.uniform(self.rng, self.batch)
        return self._pending


class CmaSearch(_Search):
    """One CMA-ES per cell, every cell's generation in one batch."""

    name = "cma-es"

    def __init__(self, space: Space, seed: int):
        import cma  # imported when a campaign runs

        super().__init__(space, seed)
        self._cma = cma
        self._es: list = []
        self._fixed_done: list[bool] = []
        self.restarts = 0
        # per cell: (best robustness of its current CMA-ES, the first generation's
        # spread, generations since the best last improved by STALL_SHARE of it)
        self._progress: list[list] = []
        for cell in space.cells:
            self._es.append(None if cell.dim == 0 else self._start(cell.dim))
            self._fixed_done.append(False)
            self._progress.append([math.inf, None, 0])
        self._asked: list[tuple[int, list]] = []

    def _start(self, dim: int):
        """A CMA-ES from a uniform random x0 in the unit box (seeded from the search's rng)."""
        x0 = self.rng.random(max(dim, 2))  # cma needs d >= 2: a dummy coordinate, ignored
        seed = int(self.rng.integers(1, 2**31 - 1))
        # cma samples from numpy's global generator unless given ``randn``: each CMA-ES
        # gets a generator of its own, so no other cell, search or code that draws from
        # the global one changes its sequence (cma seeds the global one at construction:
        # it is put back)
        own = np.random.default_rng(seed)
        opts = {
            "bounds": [0.0, 1.0],
            "seed": seed,
            "randn": lambda *shape: own.standard_normal(shape),
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            # stagnation ends a run sooner than cma's defaults: a flat best (a minimum on
            # the box's edge, where the step shrinks slowly) restarts the cell
            "tolfunhist": 1e-4,
            "tolstagnation": 10,
        }
        outer = np.random.get_state()
        try:
            return self._cma.CMAEvolutionStrategy(x0.tolist(), SIGMA0, opts)
        finally:
            np.random.set_state(outer)

    def ask(self) -> list[Point]:
        """The next generation of every cell; a CMA-ES that has converged (its step below
        :data:`RESTART_SIGMA`, or a stop condition of cma) or stalled (its best not
        improved by :data:`STALL_SHARE` of its first generation's spread in
        :data:`STALL_GENERATIONS` generations) restarts from a new random point: a search
        caught in a cell's local minimum goes on elsewhere."""
        for k, es in enumerate(self._es):
            stalled = self._progress[k][2] >= STALL_GENERATIONS
            if es is not None and (es.sigma < RESTART_SIGMA or es.stop() or stalled):
                self._es[k] = self._start(self.space.cells[k].dim)
                self._progress[k] = [math.inf, None, 0]
                self.restarts += 1
        batch, self._asked = [], []
        for k, (cell, es) in enumerate(zip(self.space.cells, self._es)):
            if es is None:
                if not self._fixed_done[k]:
                    self._fixed_done[k] = True
                    batch.append(self.space.point(k, []))
                    self._asked.append((k, []))
                continue
            xs = es.ask()
            self._asked.append((k, xs))
            batch.extend(self.space.point(k, np.asarray(x)[: cell.dim]) for x in xs)
        self._pending = batch
        return batch

    def tell(self, robustness: Sequence[float]) -> None:
        """The robustness of the points asked, in order; a generation cut short by the
        budget (the campaign's last batch) is not told to its CMA-ES."""
        super().tell(robustness)
        i = 0
        for k, xs in self._asked:
            es = self._es[k]
            if es is None:
                i += 1
                continue
            values = robustness[i : i + len(xs)]
            i += len(xs)
            if len(values) == len(xs):
                f = [float(r) if math.isfinite(r) else 1e300 for r in values]
                es.tell(xs, f)
                self._note(k, f)

    def _note(self, k: int, f: list[float]) -> None:
        """Count the generations since cell ``k``'s best last improved markedly."""
        best, spread, since = self._progress[k]
        if spread is None:
            finite = [v for v in f if v < 1e300]
            spread = (max(finite) - min(finite)) if len(finite) > 1 else 0.0
        low = min(f)
        if low < best - STALL_SHARE * spread or best == math.inf:
            self._progress[k] = [min(low, best), spread, 0]
        else:
            self._progress[k] = [min(low, best), spread, since + 1]
