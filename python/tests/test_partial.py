"""A failed simulate() raises IntegrationFailed carrying what it integrated (as scipy's
solve_ivp returns the partial solution with status -1): ``e.partial`` is the Simulation up
to the last accepted step, the exact prefix of the run that does not fail."""

import numpy as np
import pytest

import wheelrail as wr

RUN = dict(transient=5, record=40)


def test_a_failed_run_carries_its_partial_result():
    full = wr.simulate(**RUN)
    with pytest.raises(wr.IntegrationFailed, match="maximum step count 2000 exceeded") as info:
        wr.simulate(max_steps=2000, **RUN)
    partial = info.value.partial
    assert isinstance(partial, wr.Simulation)
    assert partial.record_start < partial.final_time < full.final_time
    ts = partial.timeseries.array
    n = ts.shape[0]
    assert 0 < n < full.timeseries.array.shape[0]
    assert np.array_equal(ts, full.timeseries.array[:n])
    assert (ts[:, 0] <= partial.final_time).all()
    k = partial.section.array.shape[0]
    assert np.array_equal(partial.section.array, full.section.array[:k])
    assert partial.lyapunov is None

