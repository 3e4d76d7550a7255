"""wheelrail: the railway wheel-rail vibro-impact system of Jin, Li & Zhang from Python.

The Rust engine (adaptive Runge-Kutta integration that locates every impact on the dense
output) behind a numpy interface:

- :class:`Model`: the dimensionless parameters of Eq 8 by name (the CLI's names), presets,
  contact laws, physical inputs by Eq 9 (:meth:`Model.from_physical`), vehicle speed;
- :func:`simulate`: one trajectory with its impacts, section points, time series, spectra,
  q = p/n, the motion class and λ1 (a :class:`Simulation`);
- :func:`sweep`: bifurcation sweeps, independent or continuation (a :class:`Sweep`);
- :class:`System`: your own piecewise-smooth system (an impact oscillator, say) integrated
  by the same engine, from Python callables or compiled C functions (numba ``cfunc``), and
  through the same analyses (:meth:`System.orbit`, :meth:`System.continuation`,
  :meth:`System.lyapunov_spectrum`);
- :mod:`wheelrail.distributed`: sweeps, two-parameter maps and basins of attraction on a
  Dask cluster, bit for bit the single-process results;
- :func:`orbit`: a periodic orbit by shooting, with its monodromy matrix and Floquet
  multipliers (an :class:`Orbit`); :func:`stroboscopic_map` and :func:`impact_map`: the
  map primitives (x′, DP, ∂P/∂p) for Newton's method and continuation in Python;
- :func:`continuation`: pseudo-arclength continuation of an orbit with its located
  bifurcations, branch switching at period doublings and two-parameter curves
  (:func:`continue_bifurcation`);
- :func:`lyapunov_spectrum` (with the Liouville check) and :func:`zero_one_test`;
- :mod:`wheelrail.plot`: the five diagrams (bifurcation, Poincaré, phase plane, time
  history, spectrum), the branch diagram and the multipliers, with matplotlib.

Every computation releases the GIL; sweeps run on the engine's own threads and stop
cleanly on Ctrl-C. Bad input raises ``ValueError`` naming the value and its rule; a failed
integration raises :class:`IntegrationFailed`.

>>> import wheelrail as wr
>>> sim = wr.simulate(wr.Model(omega=1.15), transient=300, record=20, method="dp5")
>>> sim.q
'1/1'

At ω = 1.15 a stable 2/2 orbit coexists with the paper's 1/1 (see the README); which one
a run from rest reaches depends on the method and tolerance: DP5 reaches the 1/1, the
default DOP853 the 2/2.
"""

from ._wheelrail import IntegrationFailed, __version__
from ._model import (
    PARAMETERS,
    Model,
    contact_laws,
    derive_physical,
    omega_from_speed,
    parameters,
    physical_defaults,
    presets,
    speed_from_omega,
    speed_mappings,
)
from ._table import Table
from ._simulate import (
    METHODS,
    RUN_DEFAULTS,
    SECTION_COLUMNS,
    TIMESERIES_COLUMNS,
    SPECTRUM_COLUMNS,
    LyapunovEstimate,
    Motion,
    Simulation,
    simulate,
)
from ._sweep import POINT_COLUMNS, SUMMARY_COLUMNS, Sweep, SweepPair, sweep
from ._system import (
    SYSTEM_DIMS,
    JACOBIAN_SIGNATURE,
    RHS_SIGNATURE,
    SURFACE_SIGNATURE,
    Plane,
    System,
    Trajectory,
)
from ._user_sweep import SYSTEM_SUMMARY_COLUMNS, SystemBasins, SystemMap, SystemSweep
from ._stability import (
    STABILITY_DEFAULTS,
    Bifurcation,
    Branch,
    Continuation,
    Curve,
    Floquet,
    MapImage,
    Orbit,
    StabilityFailed,
    continuation,
    continue_bifurcation,
    impact_map,
    orbit,
    stroboscopic_map,
)
from ._analysis import (
    ANALYSIS_DEFAULTS,
    LyapunovSpectrum,
    ZeroOne,
    lyapunov_spectrum,
    zero_one_test,
)
from ._study import VERDICTS, ClaimVerdict, Study, reproduce
from . import distributed, plot

__all__ = [
    "__version__",
    "VERDICTS",
    "ClaimVerdict",
    "Study",
    "reproduce",
    "IntegrationFailed",
    "PARAMETERS",
    "Model",
    "contact_laws",
    "derive_physical",
    "omega_from_speed",
    "parameters",
    "physical_defaults",
    "presets",
    "speed_from_omega",
    "speed_mappings",
    "Table",
    "METHODS",
    "RUN_DEFAULTS",
    "SECTION_COLUMNS",
    "TIMESERIES_COLUMNS",
    "SPECTRUM_COLUMNS",
    "LyapunovEstimate",
    "Motion",
    "Simulation",
    "simulate",
    "POINT_COLUMNS",
    "SUMMARY_COLUMNS",
    "Sweep",
    "SweepPair",
    "sweep",
    "RHS_SIGNATURE",
    "SURFACE_SIGNATURE",
    "JACOBIAN_SIGNATURE",
    "SYSTEM_DIMS",
    "Plane",
    "System",
    "Trajectory",
    "SYSTEM_SUMMARY_COLUMNS",
    "SystemSweep",
    "SystemMap",
    "SystemBasins",
    "plot",
    # Stability and analyses (phase 2).
    "STABILITY_DEFAULTS",
    "StabilityFailed",
    "Floquet",
    "Orbit",
    "MapImage",
    "Bifurcation",
    "Branch",
    "Curve",
    "Continuation",
    "orbit",
    "stroboscopic_map",
    "impact_map",
    "continuation",
    "continue_bifurcation",
    "ANALYSIS_DEFAULTS",
    "LyapunovSpectrum",
    "ZeroOne",
    "lyapunov_spectrum",
    "zero_one_test",
    "distributed",
]
