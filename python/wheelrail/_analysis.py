"""Analyses of a motion: the full Lyapunov spectrum with its Liouville check
(``wheelrail::analysis::lyapunov_spectrum``) and the 0-1 test for chaos
(``wheelrail::analysis::zero_one``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _wheelrail as _native
from ._simulate import RUN_DEFAULTS as _D
from ._simulate import ModelLike, Motion, _model
from ._stability import _count, _spec, _state

__all__ = ["lyapunov_spectrum", "zero_one_test", "LyapunovSpectrum", "ZeroOne",
           "ANALYSIS_DEFAULTS"]

#: The library's defaults of the analyses: the settling periods of a Lyapunov estimate
#: after a run (``LYAPUNOV_SETTLE_PERIODS``), the 0-1 test's frequencies and seed
#: (``ZeroOneOptions::default()``) and the tangent dynamics' grazing tolerance.
ANALYSIS_DEFAULTS: Dict[str, Any] = dict(_native.analysis_defaults())
_A = ANALYSIS_DEFAULTS


@dataclass(frozen=True)
class LyapunovSpectrum:
    """The Lyapunov spectrum of :func:`lyapunov_spectrum`, with its evidence and the
    Liouville check.

    - ``exponents``: ``(4,)`` float64, largest first, per unit time;
    - ``standard_errors``, ``drifts``, ``bounds``: ``(4,)`` float64, the evidence of each
      exponent (the standard error over 8 blocks, the drift between the halves, and the
      bound ε = max(3σ, drift) the labelling rule uses);
    - ``time``: the averaging time; ``crossings``: contact switches in it;
    - ``trace_average`` (time average of tr ∂f/∂y) and ``saltation_rate`` (Σ ln |det S|
      per unit time): Liouville's formula with jumps says the exponents sum to
      ``liouville_sum`` = their sum; ``sum`` is the sum of the exponents and
      ``liouville_error`` = |sum − liouville_sum|;
    - ``kaplan_yorke_dimension``;
    - ``start_state``: where the spectrum started (t = 0, phase τ);
    - ``motion`` (:class:`Motion`) and ``q``: the library's label of the run it started
      after, with λ1 of this spectrum as the exponent evidence (``None`` with a given
      ``start_state``);
    - ``error_control``: what the step control watched (``"full"`` or ``"state-only"``)
      and ``rhs_evals``: the vector-field evaluations it cost.

    >>> import wheelrail as wr
    >>> s = wr.lyapunov_spectrum(wr.Model(omega=1.15), transient=300, record=20, periods=40,
    ...                          method="dp5")
    >>> s.exponents.shape, bool(s.exponents[0] < 0), str(s.motion)
    ((4,), True, '1/1 periodic')
    """

    exponents: np.ndarray
    standard_errors: np.ndarray
    drifts: np.ndarray
    bounds: np.ndarray
    time: float
    trace_average: float
    saltation_rate: float
    crossings: int
    sum: float
    liouville_sum: float
    kaplan_yorke_dimension: float
    start_state: np.ndarray
    motion: Optional[Motion]
    q: Optional[str]
    error_control: str = "full"
    rhs_evals: int = 0
    #: Which ∂f/∂y the tangent dynamics used (a user :class:`System`: ``"user"`` or the
    #: central-difference rule); ``None`` for the model (its closed form).
    jacobian: Optional[str] = None
    #: The re-orthonormalisation interval (a forcing period unless given).
    interval: Optional[float] = None

    @property
    def liouville_error(self) -> float:
        """|Σλ − (mean tr ∂f/∂y + mean ln |det S|)|: zero up to rounding and the
        integration error for a correct spectrum."""
        return abs(self.sum - self.liouville_sum)

    def __repr__(self) -> str:
        lam = ", ".join(f"{v:+.5f}" for v in self.exponents)
        return (f"LyapunovSpectrum([{lam}], time = {self.time:g}, "
                f"Liouville error {self.liouville_error:.1e})")


def lyapunov_spectrum(
    model: ModelLike = None,
    *,
    periods: Optional[int] = None,
    settle_periods: int = _A["lyapunov_settle_periods"],
    start_state: Optional[Sequence[float]] = None,
    grazing_tol: float = _A["grazing_tol"],
    error_control: str = _A["spectrum_error_control"],
    transient: int = _D["transient"],
    record: int = _D["record"],
    initial: Sequence[float] = tuple(_D["initial"]),
    rtol: float = _D["rtol"],
    atol: float = _D["atol"],
    method: str = _D["method"],
    max_steps: int = _D["max_steps"],
    interior_samples: int = _D["interior_samples"],
    periodicity_tol: float = _D["periodicity_tol"],
    n_max: int = _D["n_max"],
    settle: bool = _D["settle"],
    settle_min: int = _D["settle_min"],
    settle_window: int = _D["settle_window"],
) -> LyapunovSpectrum:
    """The full Lyapunov spectrum of the wheel-rail flow by tangent dynamics
    (``wheelrail::analysis::lyapunov_spectrum``): the fundamental matrix is integrated with
    the state, jumps by the saltation matrix at every contact switch (Müller 1995), and is
    re-orthonormalised by Gram-Schmidt every forcing period (Benettin et al. 1980); the
    exponents are averaged over ``periods`` periods (default ``record``) after
    ``settle_periods``.

    It starts at t = 0 (phase τ) from the end of the :func:`simulate` run of ``transient``
    + ``record`` periods with the run options given (the run ends after whole forcing
    periods, as for λ1), or from ``start_state``: with the defaults, what
    ``wheelrail simulate --lyapunov-spectrum`` computes (``run_summary::
    lyapunov_spectrum_after_run``). With a run, ``motion`` is the library's
    label (``analysis::classify``) of that run's periodicity with λ1 of the spectrum.
    Check ``liouville_error``: the exponents must sum to the mean of tr ∂f/∂y plus the mean
    ln |det S| per unit time. ``error_control`` says what the step control watches:
    ``"full"`` (the default: the state and the tangent vectors) or ``"state-only"``
    (cheaper, but the exponents of a contracting direction go wrong once the motion
    settles: ``wheelrail::analysis::lyapunov_spectrum::SPECTRUM_ERROR_CONTROL``). The GIL
    is released.

    >>> import wheelrail as wr
    >>> s = wr.lyapunov_spectrum(wr.Model(omega=1.15), transient=300, record=20,
    ...                          periods=40, method="dp5")
    >>> bool((s.exponents < 0).all()), bool(s.liouville_error < 1e-6)   # a stable orbit
    (True, True)
    >>> wr.lyapunov_spectrum(periods=1)
    Traceback (most recent call last):
    ValueError: invalid value 1 for `periods`: must be >= 2
    >>> wr.lyapunov_spectrum(periods=2, error_control="state")
    Traceback (most recent call last):
    ValueError: invalid value `state` for `error_control`: one of full, state-only
    """
    m = _model(model)
    spec = _spec(m, transient, record, initial, rtol, atol, method, max_steps,
                 interior_samples, periodicity_tol, n_max, settle, settle_min, settle_window)
    n = _count("periods", record if periods is None else periods)
    k = _count("settle_periods", settle_periods)
    for name, v in (("periods", n), ("settle_periods", k)):
        if v < 0:
            raise ValueError(f"invalid value {v} for `{name}`: must be >= 0")
    raw = _native.lyapunov_spectrum_raw(spec, _state("start_state", start_state), n, k,
                                        float(grazing_tol), str(error_control))
    motion = None if raw["motion"] is None else Motion(**raw["motion"])
    q = None if raw["periodicity"] is None else raw["periodicity"]["q"]
    return _spectrum_from_raw(raw, motion=motion, q=q)


def _spectrum_from_raw(raw: Any, motion: Optional[Motion] = None, q: Optional[str] = None,
                       **extra: Any) -> LyapunovSpectrum:
    # The native spectrum dict of the built-in model or of a user system (which adds
    # `jacobian` and `interval` through `extra`).
    return LyapunovSpectrum(
        exponents=raw["exponents"], standard_errors=raw["standard_errors"],
        drifts=raw["drifts"], bounds=raw["bounds"], time=raw["time"],
        trace_average=raw["trace_average"], saltation_rate=raw["saltation_rate"],
        crossings=raw["crossings"], sum=raw["sum"], liouville_sum=raw["liouville_sum"],
        kaplan_yorke_dimension=raw["kaplan_yorke_dimension"],
        start_state=raw["start_state"], motion=motion, q=q,
        error_control=raw["error_control"], rhs_evals=raw["rhs_evals"], **extra,
    )


@dataclass(frozen=True)
class ZeroOne:
    """The result of :func:`zero_one_test`: ``k`` (the median of K_c over the frequencies:
    near 0 for regular motion, near 1 for chaos), ``k_min`` and ``k_max`` (the range of
    K_c) and ``samples`` (the series length).

    >>> ZeroOne(0.01, -0.02, 0.05, 1000).k
    0.01
    """

    k: float
    k_min: float
    k_max: float
    samples: int


def zero_one_test(
    series: Any,
    *,
    frequencies: int = _A["zero_one_frequencies"],
    seed: int = _A["zero_one_seed"],
) -> ZeroOne:
    """The 0-1 test for chaos of Gottwald & Melbourne (2004; the correlation method of
    2009) on a scalar series sampled at equal intervals (for a forced system, once per
    forcing period: for example ``sim.strobe["x1"]``): K ≈ 0 for regular motion, K ≈ 1 for
    chaos. ``frequencies`` random frequencies c in (π/5, 4π/5) are drawn from ``seed`` (the
    test is deterministic for a seed). Needs at least 100 finite samples.

    >>> import numpy as np, wheelrail as wr
    >>> period2 = np.tile([0.3, 0.8], 1000)                     # regular
    >>> bool(abs(wr.zero_one_test(period2).k) < 0.1)
    True
    >>> x, logistic = 0.3, []                                   # the logistic map at r = 4
    >>> for _ in range(2000):
    ...     x = 4.0 * x * (1.0 - x); logistic.append(x)
    >>> bool(wr.zero_one_test(logistic).k > 0.9)
    True
    >>> wr.zero_one_test(np.zeros(50))
    Traceback (most recent call last):
    ValueError: invalid value 50 for `samples`: the 0-1 test needs at least 100 samples
    """
    arr = np.asarray(series, dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError(f"`series` must be one-dimensional, got shape {arr.shape}")
    f = _count("frequencies", frequencies)
    s = _count("seed", seed)
    if f < 0:
        raise ValueError(f"invalid value {f} for `frequencies`: must be >= 1")
    if not 0 <= s < 2**64:
        raise ValueError(f"invalid value {s} for `seed`: must lie in [0, 2^64)")
    k, lo, hi, n = _native.zero_one_raw(np.ascontiguousarray(arr), f, s)
    return ZeroOne(k, lo, hi, n)
