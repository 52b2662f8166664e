"""The configuration of a chapter-3 closed-loop run: the ``braking`` options and the set-up.

One typed, frozen value per run, built from the option table in one place
(:meth:`BrakingConfig.from_interpretation`) and checked against it once, when made.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from vehicle_workbench.proofs.infra.errors import OptionError
from vehicle_workbench.proofs.options import OPTIONS, Interpretation

__all__ = ["BrakingConfig"]


@dataclass(frozen=True)
class BrakingConfig:
    """Everything a run depends on (hashable: the cache key of the analysis layer).

    The first six fields are the interpretation options ``braking.*`` of the option
    table (:data:`proofs.options.OPTIONS`, in its order; ``actuators``: ``ideal`` or
    ``saturated``, see :func:`sim.braking.closed_loop.actuator_limits`), each checked
    against the table when the configuration is made, so no function below has to
    validate it again; the rest is the simulation set-up of §3.3.3: horizon, hold,
    the integrator's tolerance and largest step, the stop speed, the Riccati solver
    (``nk``: warm-started Newton–Kleinman; ``full``: a full verified solve every tick, the
    benchmark's baseline), an initial state other than the seed's (``e1_0``) and the
    order of the full CARE solver's backends (``care_backends``, None: slycot, then
    scipy; the ledger's perturbation family tries scipy first); then what a
    falsification campaign varies: ``road_adhesion``, the road's friction relative to the
    seed's dry road (the plant's peak coefficient c1 times it; the controller's model
    keeps the seed's c1, as a controller that does not know the road), ``delta_G_scale``
    and ``disturbance_scale``, the uncertain plant's ΔG and disturbance amplitude as
    multiples of the seed's (ΔG = s·diag(0, 0, 0, −0.4), d = s·0.5 sin 20t; the ISMC keeps
    its gains ρ_g, ρ_d, so a scale past the premises' bounds is a plant it was not
    designed for), and ``integrator``, how a hold is integrated (``dopri5``:
    Dormand–Prince with the step carried from hold to hold; ``radau``: scipy's Radau, one
    solve per hold, the replay's second integrator).

    Examples
    --------
    >>> from vehicle_workbench.proofs.options import default_interpretation
    >>> config = BrakingConfig.from_interpretation(default_interpretation(), t_end=1.0)
    >>> config.bias, config.eps, config.t_end
    ('cancel', 0.005, 1.0)
    >>> BrakingConfig(bias="ignore")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.OptionError: invalid value 'ignore' for braking.bias: ...
    """

    # the defaults are the table's (one place); test_config holds the names to it
    friction_velocity: str = OPTIONS["braking"]["friction_velocity"].default
    sdc_force: str = OPTIONS["braking"]["sdc_force"].default
    bias: str = OPTIONS["braking"]["bias"].default
    ds_coupling: float = OPTIONS["braking"]["ds_coupling"].default
    eps: float = OPTIONS["braking"]["eps"].default
    actuators: str = OPTIONS["braking"]["actuators"].default
    t_end: float = 3.0
    hold: float = 1e-3
    rtol: float = 1e-8
    max_step: float = 1e-3
    v_stop: float = 0.5
    riccati: str = "nk"
    e1_0: tuple[float, ...] | None = None
    care_backends: tuple[str, ...] | None = None
    road_adhesion: float = 1.0
    delta_G_scale: float = 1.0
    disturbance_scale: float = 1.0
    integrator: str = "dopri5"

    def __post_init__(self):
        if not (isinstance(self.road_adhesion, (int, float)) and 0 < self.road_adhesion <= 2):
            raise OptionError(f"road_adhesion must be in (0, 2], got {self.road_adhesion!r}")
        for name, top in (("delta_G_scale", 2.4), ("disturbance_scale", 20.0)):
            value = getattr(self, name)
            if (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not 0 <= value <= top):
                raise OptionError(f"{name} must be in [0, {top:g}], got {value!r}")
        if self.integrator not in ("dopri5", "radau"):
            raise OptionError(f"integrator must be dopri5 or radau, got {self.integrator!r}")
        for name, option in OPTIONS["braking"].items():
            value = getattr(self, name)
            try:
                option.convert(value if option.choices is not None else repr(float(value)))
            except (TypeError, ValueError) as exc:
                raise OptionError(f"invalid value {value!r} for braking.{name}: "
                                  f"{option.rule}") from exc

    @classmethod
    def from_interpretation(cls, interp: Interpretation, **setup) -> BrakingConfig:
        """The options of ``interp['braking']`` (every one of the table) plus any set-up
        fields."""
        options = interp["braking"]
        return cls(**{name: options[name] for name in OPTIONS["braking"]}, **setup)

    def with_(self, **changes) -> BrakingConfig:
        return replace(self, **changes)
