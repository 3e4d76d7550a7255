"""wheelrail: the railway wheel-rail vibro-impact system of Jin, Li & Zhang from Python.

The Rust engine (adaptive Runge-Kutta integration that locates every impact on the dense
output) behind a numpy interface:

- :class:`Model`: the dimensionless parameters of Eq 8 by name (the CLI's names), presets,
  contact laws, physical inputs by Eq 9 (:meth:`Model.from_physical`), vehicle speed;
- :func:`simulate`: one trajectory with its impacts, section points, time series, spectra,
  q = p/n, the motion class and λ1 (a :class:`Simulation`);
- :func:`sweep`: bifurcation sweeps, independent or continuation (a :class:`Sweep`);
- :class:`System`: your own piecewise-smooth system (an impact oscillator, say) integrated
  by the same engine, from Python callables or compiled C functions (numba ``cfunc``);
- :mod:`wheelrail.distributed`: sweeps, two-parameter maps and basins of attraction on a
  Dask cluster, bit for bit the single-process results;
- :mod:`wheelrail.plot`: the five diagrams (bifurcation, Poincaré, phase plane, time
  history, spectrum) with matplotlib.

Every computation releases the GIL; sweeps run on the engine's own threads and stop
cleanly on Ctrl-C. Bad input raises ``ValueError`` naming the value and its rule; a failed
integration raises :class:`IntegrationFailed`.

>>> import wheelrail as wr
>>> sim = wr.simulate(wr.Model(omega=1.15), transient=300, record=20)
>>> sim.q
'1/1'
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
    SECTION_COLUMNS,
    SPECTRUM_COLUMNS,
    LyapunovEstimate,
    Motion,
    Simulation,
    simulate,
)
from ._sweep import POINT_COLUMNS, SUMMARY_COLUMNS, Sweep, SweepPair, sweep
from ._system import RHS_SIGNATURE, SURFACE_SIGNATURE, Plane, System, Trajectory
from . import distributed, plot

__all__ = [
    "__version__",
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
    "SECTION_COLUMNS",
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
    "Plane",
    "System",
    "Trajectory",
    "plot",
    "distributed",
]
