"""Which C4.sim.* claims hold under which reading of ``tyre_units``, ``mz_form`` and ``rho``.

A *reading* is a set of yaw option settings applied to an interpretation; the table
gives the status of every C4.sim.* claim under each (the statuses are those of
:mod:`analysis.yaw.sim_claims`, in brief mode: the convergence runs and the ρ study do
not change a status).  :func:`one_at_a_time` switches one option at a time away from
the given interpretation (the report's table); :func:`factorial` is the full
tyre_units × mz_form × ρ grid (the notebook's).

Examples
--------
>>> from vehicle_workbench.proofs.options import default_interpretation
>>> [label for label, _ in one_at_a_time(default_interpretation())]
['as set', 'tyre_units=ratio_radian', 'mz_form=printed', 'rho=2']
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import product

from vehicle_workbench.analysis.yaw.sim_claims import CLAIM_FUNCTIONS
from vehicle_workbench.proofs.options import OPTIONS, Interpretation

__all__ = ["Reading", "one_at_a_time", "factorial", "SensitivityRow", "sensitivity",
           "ALTERNATIVE_RHO", "format_table"]

#: the ρ of the alternative reading: about the disturbance bound (C4.sim.speed's study)
ALTERNATIVE_RHO = 2.0

Reading = tuple[str, Interpretation]


def _other(option: str, value) -> str:
    choices = OPTIONS["yaw"][option].choices
    return next(c for c in choices if c != value)


def one_at_a_time(interp: Interpretation) -> list[Reading]:
    """The interpretation itself, then each of tyre_units, mz_form, rho switched alone."""
    yaw = interp["yaw"]
    out = [("as set", interp)]
    for option in ("tyre_units", "mz_form"):
        value = _other(option, yaw[option])
        out.append((f"{option}={value}", interp.with_setting(f"yaw.{option}={value}")))
    rho = ALTERNATIVE_RHO if yaw["rho"] != ALTERNATIVE_RHO else OPTIONS["yaw"]["rho"].default
    out.append((f"rho={rho:g}", interp.with_setting(f"yaw.rho={rho}")))
    return out


def factorial(interp: Interpretation, rhos=(ALTERNATIVE_RHO, 7.0)) -> list[Reading]:
    """Every tyre_units × mz_form × ρ combination (other options as in ``interp``)."""
    out = []
    for units, mz, rho in product(OPTIONS["yaw"]["tyre_units"].choices,
                                  OPTIONS["yaw"]["mz_form"].choices, rhos):
        reading = (interp.with_setting(f"yaw.tyre_units={units}")
                   .with_setting(f"yaw.mz_form={mz}").with_setting(f"yaw.rho={rho}"))
        out.append((f"{units}, {mz}, rho={rho:g}", reading))
    return out


@dataclass(frozen=True)
class SensitivityRow:
    """One reading: the status and the value of every claim."""

    label: str
    statuses: dict[str, str]
    values: dict[str, object]

    @property
    def reproduced(self) -> int:
        return sum(s == "reproduced" for s in self.statuses.values())


def sensitivity(readings: list[Reading]) -> list[SensitivityRow]:
    """Status and value of every C4.sim.* claim under each reading."""
    rows = []
    for label, interp in readings:
        found = {cid: fn(interp, brief=True) for cid, fn in CLAIM_FUNCTIONS.items()}
        rows.append(SensitivityRow(label, {c: f.status for c, f in found.items()},
                                   {c: f.value for c, f in found.items()}))
    return rows


def format_table(rows: list[SensitivityRow]) -> str:
    """Plain-text table, one line per reading."""
    ids = list(CLAIM_FUNCTIONS)
    short = [cid.removeprefix("C4.sim.") for cid in ids]
    width = max(len(r.label) for r in rows)
    head = f"{'reading':<{width}}  " + "  ".join(f"{s:<12}" for s in short)
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r.label:<{width}}  " + "  ".join(f"{r.statuses[c]:<12}" for c in ids))
    return "\n".join(lines)
