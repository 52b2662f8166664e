"""The configuration of a chapter-4 closed-loop run: the loop's ``yaw`` options and the set-up.

One typed, frozen value per run, built from the option table in one place
(:meth:`YawConfig.from_interpretation`) and checked against it once, when made; the
analysis layer hands it on as it is (no option is mapped there).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from vehicle_workbench.proofs.infra.errors import OptionError
from vehicle_workbench.proofs.options import OPTIONS, Interpretation

__all__ = ["YawConfig", "LOOP_OPTIONS", "SCHEMES", "CONTROLLERS"]

#: The ``yaw`` options the closed loop depends on (``beta_coeffs`` is the linear bound's
#: of §4.3.1, not the loop's).
LOOP_OPTIONS = ("tyre_units", "mz_form", "rho", "controller")
#: The schemes of §4.3: the reliable sliding mode controller and the plain one.
SCHEMES = ("RSMC", "SMC")
#: The readings of option ``yaw.controller`` (the table's choices).
CONTROLLERS = OPTIONS["yaw"]["controller"].choices


@dataclass(frozen=True)
class YawConfig:
    """Everything but the scenario (faults, z(0)) that defines a run (hashable: a cache key).

    ``scheme`` ``RSMC`` or ``SMC``; then the options of :data:`LOOP_OPTIONS`, each a field
    whose default is the option table's (:data:`proofs.options.OPTIONS`) and which is
    checked against the table when the configuration is made: ``tyre_units`` and
    ``mz_form`` the model's readings, ``rho`` the switching gain of (4.24),
    ``controller`` ``continuous`` or ``held``; then the set-up: ``disturbance`` whether d
    of §4.3 acts, the horizon, the integrator's tolerances and method, ``dt_record`` the
    recording grid (s, plus every segment's ends) and ``hold`` the held controller's
    period (s; ``method`` is then unused: Dormand–Prince).

    Examples
    --------
    >>> from vehicle_workbench.proofs.options import default_interpretation
    >>> interp = default_interpretation().with_setting("yaw.rho=2")
    >>> config = YawConfig.from_interpretation(interp, scheme="SMC", t_end=3.0)
    >>> config.rho, config.tyre_units, config.scheme, config.t_end
    (2.0, 'percent_degree', 'SMC', 3.0)
    >>> YawConfig(controller="sampled")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.OptionError: invalid value 'sampled' for yaw.controller...
    """

    scheme: str = "RSMC"
    # the defaults are the table's (one place); test_config holds the names to it
    tyre_units: str = OPTIONS["yaw"]["tyre_units"].default
    mz_form: str = OPTIONS["yaw"]["mz_form"].default
    rho: float = OPTIONS["yaw"]["rho"].default
    controller: str = OPTIONS["yaw"]["controller"].default
    disturbance: bool = True
    t_end: float = 10.0
    rtol: float = 1e-8
    atol: float = 1e-8
    method: str = "LSODA"
    dt_record: float = 5e-3
    hold: float = 1e-3

    def __post_init__(self):
        if self.scheme not in SCHEMES:
            raise OptionError(f"scheme must be one of {SCHEMES}, got {self.scheme!r}")
        for name in LOOP_OPTIONS:
            option, value = OPTIONS["yaw"][name], getattr(self, name)
            try:
                converted = option.convert(
                    value if option.choices is not None else repr(float(value))
                )
            except (TypeError, ValueError) as exc:
                raise OptionError(f"invalid value {value!r} for yaw.{name}: "
                                  f"{option.rule}") from exc
            object.__setattr__(self, name, converted)  # frozen: normalised once, here

    @classmethod
    def from_interpretation(cls, interp: Interpretation, **setup) -> YawConfig:
        """The loop's options of ``interp['yaw']`` (:data:`LOOP_OPTIONS`) plus the scheme
        and any set-up fields."""
        options = interp["yaw"]
        return cls(**{name: options[name] for name in LOOP_OPTIONS}, **setup)

    def with_(self, **changes) -> YawConfig:
        """The same configuration with ``changes`` (checked again)."""
        return replace(self, **changes)

    def refined(self, factor: float = 100.0) -> YawConfig:
        """The same run with both tolerances divided by ``factor`` (convergence checks)."""
        return replace(self, rtol=self.rtol / factor, atol=self.atol / factor)
