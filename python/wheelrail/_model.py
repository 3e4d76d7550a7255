"""The wheel-rail model: named parameters, presets, contact laws, physical inputs (Eq 9)."""

from __future__ import annotations

import warnings
from typing import Any, Dict, Mapping, Optional

import numpy as np

from . import _wheelrail as _native

__all__ = [
    "Model",
    "PARAMETERS",
    "parameters",
    "presets",
    "contact_laws",
    "derive_physical",
    "physical_defaults",
    "speed_mappings",
    "omega_from_speed",
    "speed_from_omega",
]

#: The parameter names, in the library's order (the same names as the CLI's ``--set``).
PARAMETERS: tuple = tuple(name for name, _ in _native.parameters())


def parameters() -> Dict[str, str]:
    """Every parameter name with its symbol, meaning and rule.

    >>> import wheelrail as wr
    >>> wr.parameters()["zeta"]
    'ζ, primary damping ratio (>= 0)'
    >>> list(wr.parameters())[:3]
    ['omega', 'tau', 'b']
    """
    return dict(_native.parameters())


def presets() -> Dict[str, str]:
    """The parameter presets, name → description (the CLI's ``--preset`` names).

    >>> import wheelrail as wr
    >>> sorted(wr.presets())
    ['paper', 'paper-b0055', 'table2', 'table2-recomputed']
    """
    return dict(_native.presets())


def contact_laws() -> tuple:
    """The contact laws: ``one-sided`` (default), ``always-on`` (Eq 8 read literally),
    ``rigid`` (a stop at x1 = b with Newton restitution) and ``hertz`` (a Hertzian contact
    with Hunt–Crossley damping, parameters ``mu_kh`` and ``hc_alpha``).

    >>> import wheelrail as wr
    >>> wr.contact_laws()
    ('one-sided', 'always-on', 'rigid', 'hertz')
    """
    return tuple(_native.contact_laws())


def physical_defaults() -> Dict[str, Any]:
    """The physical inputs of Table 2 and §3 (SI units) that :meth:`Model.from_physical`
    starts from; ``rail`` is ``printed``, ``recomputed`` or ``given``.

    >>> import wheelrail as wr
    >>> d = wr.physical_defaults()
    >>> d["m1"], d["m2"], d["rail"]
    (950.0, 680.0, 'printed')
    """
    return dict(_native.physical_defaults())


def derive_physical(**inputs: Any) -> Dict[str, Any]:
    """Eq 9 applied to physical inputs (any subset of :func:`physical_defaults`), with the
    intermediate values: ``params`` (the dimensionless set; ω and τ of the ``paper``
    preset), ``k3_recomputed`` = F/X, ``c3_recomputed`` = S/∫ẋ² dt from Eqs 2–3, the K3 and
    C3 used, ``omega_1`` = sqrt(K1/M1), ``mu_k22_consistent`` = K22·L²/K1 (L = √(δ1² + δ2²), under which b is the gap),
    ``mu_k22_gap_scaled`` = K22·D²/K1 (D = δ2, Eq 9's printed x = X/D), and ``hertz``:
    the Hertz contact (``c_h_theory`` from Hertz theory, ``c_h`` used, the dimensionless
    ``mu_kh`` and ``hc_alpha``, the ``linearised_stiffness`` at the ``load`` of §3).

    >>> import wheelrail as wr
    >>> d = wr.derive_physical()
    >>> round(d["params"]["mu_m"], 4), round(d["params"]["b"], 4)  # Eq 9: 680/950, 0.2/sqrt(0.13)
    (0.7158, 0.5547)
    >>> f"{d['k3_recomputed']:.3e}"
    '8.819e+10'
    >>> wr.derive_physical(m1=-1.0)
    Traceback (most recent call last):
    ValueError: invalid value -1 for `m1`: must be > 0
    """
    return _native.derive_physical(dict(inputs))


def speed_mappings() -> Dict[str, str]:
    """The speed ↔ ω mappings (``empirical``, the default, ``eq9-printed``,
    ``eq9-consistent``) with a statement of each.

    >>> import wheelrail as wr
    >>> list(wr.speed_mappings())
    ['empirical', 'eq9-printed', 'eq9-consistent']
    """
    return dict(_native.speed_mappings())


def omega_from_speed(
    speed_kmh: float, mapping: str = "empirical", m1: float = 950.0, k1: float = 2.4e6
) -> float:
    """ω for a vehicle speed in km/h (``m1`` in kg and ``k1`` in N/m enter the Eq 9 forms).

    >>> import wheelrail as wr
    >>> round(wr.omega_from_speed(263.0), 3)
    1.154
    """
    return _native.omega_from_speed(float(speed_kmh), mapping, float(m1), float(k1))


def speed_from_omega(
    omega: float, mapping: str = "empirical", m1: float = 950.0, k1: float = 2.4e6
) -> float:
    """The vehicle speed in km/h for ω, the inverse of :func:`omega_from_speed`.

    >>> import wheelrail as wr
    >>> round(wr.speed_from_omega(1.15), 1)
    262.1
    """
    return _native.speed_from_omega(float(omega), mapping, float(m1), float(k1))


class Model:
    """The wheel-rail model of paper Eq 8: fifteen dimensionless parameters (the thirteen
    of Eq 8 and the Hertz law's ``mu_kh`` and ``hc_alpha``) and a contact law.

    ``Model(preset="paper", *, contact="one-sided", speed=None, speed_map="empirical",
    **params)`` starts from a preset (see :func:`presets`), sets any parameter by its name
    (see :func:`parameters`; the same names as the CLI's ``--set``), and, with ``speed``
    in km/h, sets ω through a speed mapping (see :func:`speed_mappings`). Every value is
    checked: a bad one raises ``ValueError`` naming the parameter and the rule.

    A model is immutable: read parameters as attributes (``m.omega``) or all at once
    (``m.params``), and make changed copies with :meth:`replace`.

    >>> import wheelrail as wr
    >>> m = wr.Model()                       # the paper preset, one-sided contact
    >>> m.omega, m.b, m.mu_k22, m.contact
    (1.15, 0.55, 1091.0, 'one-sided')
    >>> m2 = m.replace(omega=1.1, zeta=0.02)
    >>> m2.omega, m.omega
    (1.1, 1.15)
    >>> wr.Model(zeta=-0.1)
    Traceback (most recent call last):
    ValueError: invalid value -0.1 for `zeta`: must be >= 0
    >>> wr.Model(omgea=1.1)
    Traceback (most recent call last):
    ValueError: unknown parameter `omgea`; known: omega, tau, b, zeta, mu_m, mu_c2, mu_c3, mu_k21, mu_k22, mu_k3, p2, restitution, forcing, mu_kh, hc_alpha
    """

    __slots__ = ("_params", "_contact", "_preset")

    omega: float
    tau: float
    b: float
    zeta: float
    mu_m: float
    mu_c2: float
    mu_c3: float
    mu_k21: float
    mu_k22: float
    mu_k3: float
    p2: float
    restitution: float
    forcing: float

    def __init__(
        self,
        preset: str = "paper",
        *,
        contact: str = "one-sided",
        speed: Optional[float] = None,
        speed_map: str = "empirical",
        **params: float,
    ) -> None:
        values = dict(_native.preset(preset))
        if speed is not None:
            if "omega" in params:
                raise ValueError("give either `speed` or `omega`, not both")
            params = dict(params, omega=omega_from_speed(speed, speed_map))
        values.update(params)
        self._init(values, contact, preset)
        # The library's rule for combinations (`restitution` with a law other than rigid).
        for message in _native.check_options({"set": list(params), "contact": contact}):
            warnings.warn(message, stacklevel=2)

    def _init(self, values: Mapping[str, float], contact: str, preset: str) -> None:
        if contact not in contact_laws():
            raise ValueError(
                f"unknown contact law `{contact}`; known: {', '.join(contact_laws())}"
            )
        # The native side checks every name and value against its rule.
        checked = _native.preset("paper")
        for name, value in values.items():
            if name not in checked:
                _native.check_param(name, 0.0)  # raises the library's unknown-name error
            # A string or a bool is not coerced: `Model(omega="1.1")` is a mistake.
            if isinstance(value, (bool, np.bool_)) or not isinstance(
                value, (int, float, np.integer, np.floating)
            ):
                raise ValueError(
                    f"parameter `{name}` must be a number (int or float), got {value!r}"
                )
            value = float(value)
            _native.check_param(name, value)
            checked[name] = value
        object.__setattr__(self, "_params", checked)
        object.__setattr__(self, "_contact", contact)
        object.__setattr__(self, "_preset", preset)

    @classmethod
    def from_physical(
        cls,
        *,
        omega: float = 1.15,
        tau: float = 0.0,
        contact: str = "one-sided",
        **inputs: Any,
    ) -> "Model":
        """The model whose parameters Eq 9 derives from physical inputs (any subset of
        :func:`physical_defaults`, SI units), as a config file's ``[physical]`` table does.
        Eq 9 does not give the printed μm and ζ: see :func:`derive_physical`.

        >>> import wheelrail as wr
        >>> m = wr.Model.from_physical(m1=900.0, rail="recomputed")
        >>> round(m.mu_m, 4)
        0.7556
        """
        d = derive_physical(**inputs)
        params = dict(d["params"], omega=omega, tau=tau)
        model = cls.__new__(cls)
        model._init(params, contact, "physical")
        return model

    @property
    def params(self) -> Dict[str, float]:
        """All parameters as a new dictionary ``{name: value}``.

        >>> import wheelrail as wr
        >>> wr.Model().params["p2"]
        0.4
        """
        return dict(self._params)

    @property
    def contact(self) -> str:
        """The contact law (see :func:`contact_laws`)."""
        return self._contact

    @property
    def preset(self) -> str:
        """The preset the parameters started from (``physical`` for :meth:`from_physical`)."""
        return self._preset

    @property
    def forcing_period(self) -> float:
        """The forcing period 2π/ω.

        >>> import wheelrail as wr
        >>> round(wr.Model(omega=1.0).forcing_period, 6)
        6.283185
        """
        import math

        return 2.0 * math.pi / self._params["omega"]

    def replace(self, *, contact: Optional[str] = None, **params: float) -> "Model":
        """A copy with some parameters (and optionally the contact law) changed, checked.

        >>> import wheelrail as wr
        >>> wr.Model().replace(contact="rigid", restitution=0.9).restitution
        0.9
        """
        model = Model.__new__(Model)
        model._init(
            dict(self._params, **params),
            self._contact if contact is None else contact,
            self._preset,
        )
        return model

    def copy(self) -> "Model":
        """An equal copy (a model is immutable, so this is rarely needed).

        >>> import wheelrail as wr
        >>> m = wr.Model(); m.copy() == m
        True
        """
        return self.replace()

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(
            f"a Model is immutable; use model.replace({name}=...) for a changed copy"
        )

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Model)
            and self._params == other._params
            and self._contact == other._contact
        )

    def __hash__(self) -> int:
        return hash((tuple(sorted(self._params.items())), self._contact))

    def __reduce__(self) -> Any:
        return (_rebuild, (self._params, self._contact, self._preset))

    def __repr__(self) -> str:
        changed = _native.preset(self._preset) if self._preset in presets() else {}
        diff = [
            f"{k}={v!r}" for k, v in self._params.items() if changed.get(k) != v
        ]
        args = [repr(self._preset)] if self._preset in presets() else []
        if self._contact != "one-sided":
            args.append(f"contact={self._contact!r}")
        if not changed:
            diff = [f"{k}={v!r}" for k, v in self._params.items()]
        return f"Model({', '.join(args + diff)})"


def _parameter_property(name: str, description: str) -> property:
    def get(self: Model) -> float:
        return self._params[name]

    get.__name__ = name
    return property(get, doc=f"{description}; read-only (use replace({name}=...)).")


for _name, _description in _native.parameters():
    setattr(Model, _name, _parameter_property(_name, _description))


def _rebuild(params: Mapping[str, float], contact: str, preset: str) -> Model:
    model = Model.__new__(Model)
    model._init(dict(params), contact, preset)
    return model
