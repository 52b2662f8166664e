"""``make bench``: check-sdc on a chain of masses, n = 6 to 50 states, as a growth table.

A chain of unit masses with hardening springs, as ``check-sdc`` TOML text.

``k`` masses on a line, each joined to the next by a spring with force
:math:`k_l d + k_c d^3` (:math:`d` the stretch) and a damper :math:`c` on every velocity,
the force acting on the first mass: ``n = 2k`` states, controllable at every state.

Examples
--------
>>> text = chain_toml(4)
>>> "p1" in text and "v2" in text
True
"""
from __future__ import annotations

import time

from vehicle_workbench.analysis.bench import benchmark, pick

__all__ = ["chain_toml", "growth_table", "SIZES", "TARGETS"]

#: state counts of the growth table
SIZES = (6, 8, 10, 20, 30, 50)
#: wall-time targets (s) on a 2-core machine
TARGETS = {10: 10.0, 20: 10.0, 50: 60.0}


def chain_toml(n: int, kl: float = 1.0, kc: float = 0.5, c: float = 0.2) -> str:
    r"""The TOML text of the chain with ``n = 2k`` states ``p1, v1, ..., pk, vk``.

    Parameters
    ----------
    n : int
        Number of states, even and at least 2.
    kl : float
        Linear spring constant (the parameter ``kl``).
    kc : float
        Cubic spring constant (``kc``).
    c : float
        Damping on every velocity (``c``).

    Returns
    -------
    str
        The model file: ``A(x)`` has :math:`k_l + k_c (p_i - p_j)^2` between
        neighbours, :math:`-c` on the velocities; ``b = 0``; box
        :math:`p \in [-0.5, 0.5]`, :math:`v \in [-1, 1]`; ``Q = I``, ``R = 1``.

    Examples
    --------
    >>> print(chain_toml(2).splitlines()[1])
    states = ["p1", "v1"]
    """
    if n < 2 or n % 2:
        raise ValueError(f"n = 2k states, k >= 1; got {n}")
    k = n // 2
    names = [s for i in range(1, k + 1) for s in (f"p{i}", f"v{i}")]
    index = {s: j for j, s in enumerate(names)}
    A = [["0"] * n for _ in range(n)]
    f = ["0"] * n

    def gain(i: int, j: int) -> str:
        return f"(kl + kc*(p{i} - p{j})**2)"

    for i in range(1, k + 1):
        p, v = index[f"p{i}"], index[f"v{i}"]
        A[p][v] = "1"
        f[p] = f"v{i}"
        A[v][v] = "-c"
        force = [f"-c*v{i}"]
        for j in (i - 1, i + 1):
            if 1 <= j <= k:
                g = gain(i, j)
                A[v][p] = (A[v][p] + f" - {g}") if A[v][p] != "0" else f"-{g}"
                A[v][index[f"p{j}"]] = g
                force.append(f"{g}*(p{j} - p{i})")
        f[v] = " + ".join(force)
    quoted = lambda items: ", ".join(f'"{e}"' for e in items)  # noqa: E731
    rows = ",\n  ".join(f"[{quoted(row)}]" for row in A)
    B = ", ".join('["1"]' if s == "v1" else '["0"]' for s in names)
    dom = "\n".join(f"{s} = [-0.5, 0.5]" if s[0] == "p" else f"{s} = [-1.0, 1.0]"
                    for s in names)
    eye = ",\n  ".join("[" + ", ".join("1" if i == j else "0" for j in range(n)) + "]"
                       for i in range(n))
    return (f'name = "chain{n}"\nstates = [{quoted(names)}]\ninputs = ["u"]\n\n'
            f"[parameters]\nkl = {kl}\nkc = {kc}\nc = {c}\n\n"
            f"[model]\nf = [{quoted(f)}]\nB = [{B}]\nA = [\n  {rows}]\n"
            f"b = [{quoted(['0'] * n)}]\n\n[domain]\n{dom}\n\n"
            f"[weights]\nQ = [\n  {eye}]\nR = [[1]]\n")


def growth_table(sizes=SIZES, samples: int = 64) -> list[dict]:
    """Run the checker on the chain of each size; one row per size.

    Parameters
    ----------
    sizes : sequence of int
        Even state counts.
    samples : int
        Riccati samples of each check.

    Returns
    -------
    list of dict
        ``n``, ``seconds``, ``verdict``, the ``method`` that proved controllability,
        its ``boxes``, and ``within_target`` where a target is set.
    """
    from vehicle_workbench.analysis.sdc import check_sdc, loads_sdc

    rows = []
    for n in sizes:
        start = time.perf_counter()
        report = check_sdc(loads_sdc(chain_toml(n)), samples=samples)
        seconds = time.perf_counter() - start
        ctrl = report["controllability"]
        row = {"n": n, "seconds": seconds, "verdict": report.verdict,
               "controllability": ctrl.status, "method": ctrl.method,
               "boxes": ctrl.extra.get("boxes", 0)}
        if n in TARGETS:
            row["target_seconds"] = TARGETS[n]
            row["within_target"] = seconds <= TARGETS[n]
        rows.append(row)
    return rows


@benchmark("check_sdc.chain_growth")
def chain_growth():
    """The growth table; the baseline is the 6-state chain (ratios: seconds / seconds(6))."""
    rows = growth_table(pick(SIZES, SIZES[:2]), samples=pick(64, 8))
    base = rows[0]["seconds"]
    for row in rows:
        row["ratio_to_n6"] = row["seconds"] / base
    return {"seconds": sum(r["seconds"] for r in rows), "baseline_seconds": base,
            "ratio": base / max(r["seconds"] for r in rows), "rows": rows,
            "baseline": "the 6-state chain of the same run"}
