"""sweep(): equal to `wheelrail sweep` bit for bit, shapes, errors, Ctrl-C."""

import _thread
import subprocess
import threading
import time

import numpy as np
import pytest

import wheelrail as wr
from conftest import read_csv, read_text_csv

RUN = dict(transient=60, record=8)
RUN_ARGS = ["--transient", "60", "--record", "8"]


def check_against_cli(s, folder):
    header, arr = read_csv(folder / "sweep.csv")
    # The CLI names the first column after the parameter; Python calls it `value` always.
    assert header == (s.param,) + wr.POINT_COLUMNS[1:] and s.points.columns == wr.POINT_COLUMNS
    assert np.array_equal(arr, s.points.array)
    rows = read_text_csv(folder / "summary.csv")
    assert len(rows) == len(s)
    num = lambda v: float(v) if v != "" else np.nan  # noqa: E731
    for i, row in enumerate(rows):
        got = s.summary.array[i]
        for col in ("value", "impacts_per_period", "p", "n", "mismatch", "ordinate_min",
                    "ordinate_max", "transient_used"):
            want = num(row[s.param if col == "value" else col])
            have = got[wr.SUMMARY_COLUMNS.index(col)]
            assert (np.isnan(want) and np.isnan(have)) or want == have, (i, col)
        assert row["label"] == s.label[i]
        assert [num(row[f"start_{c}"]) for c in ("x1", "v1", "x2", "v2")] == s.start[i].tolist()


def test_independent_sweep_equals_the_cli(cli, tmp_path):
    s = wr.sweep("omega", 1.15, 1.10, 6, ordinate="x2", threads=2, **RUN)
    subprocess.run([str(cli), "sweep", "--param", "omega", "--from", "1.15", "--to", "1.10",
                    "--points", "6", "--ordinate", "x2", "--threads", "2", *RUN_ARGS,
                    "--out", str(tmp_path)], check=True, capture_output=True)
    check_against_cli(s, tmp_path)
    assert s.direction == "independent" and s.values[0] == 1.15 and s.values[-1] == 1.10


def test_continuation_both_ways_equals_the_cli(cli, tmp_path):
    both = wr.sweep("mu_k22", 900, 1000, 5, wr.Model(zeta=0.013, omega=1.09), follow="both",
                    blocks=2, **RUN)
    subprocess.run([str(cli), "sweep", "--param", "mu_k22", "--from", "900", "--to", "1000",
                    "--points", "5", "--set", "zeta=0.013", "--set", "omega=1.09", "--follow",
                    "both", "--blocks", "2", *RUN_ARGS, "--out", str(tmp_path)], check=True,
                   capture_output=True)
    check_against_cli(both.up, tmp_path / "up")
    check_against_cli(both.down, tmp_path / "down")
    assert both.up.values.tolist() == [900.0, 925.0, 950.0, 975.0, 1000.0]
    assert both.down.values.tolist() == [1000.0, 975.0, 950.0, 925.0, 900.0]
    rows = read_text_csv(tmp_path / "hysteresis.csv")
    assert [(float(r["mu_k22"]), r["q_up"], r["q_down"], r["differ"] == "1") for r in rows] == \
        both.hysteresis()


def test_settled_continuation_equals_the_cli(cli, tmp_path):
    s = wr.sweep("omega", 1.14, 1.12, 3, follow="down", blocks=1, settle=True, settle_min=40,
                 settle_window=16, method="vern6", transient=300, record=8)
    subprocess.run([str(cli), "sweep", "--param", "omega", "--from", "1.14", "--to", "1.12",
                    "--points", "3", "--follow", "down", "--blocks", "1", "--settle",
                    "--settle-min", "40", "--settle-window", "16", "--method", "vern6",
                    "--transient", "300", "--record", "8", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    check_against_cli(s, tmp_path)
    used = s.summary["transient_used"]
    assert ((40 <= used) & (used <= 300)).all() and (used < 300).any(), used


def test_the_convergence_gate_equals_the_cli_and_relabels_a_slow_focus(cli, tmp_path):
    # Issue 15: with 300 transient periods the points at ω = 1.1232 and 1.1236 lie on the
    # slowly converging focus of the stable 1/1 orbit (|μ|max ≈ 0.98) and the record reads
    # aperiodic; the gate shoots the 1/1 and relabels them "1/1, converging", as
    # `wheelrail sweep --gate` does (same columns, same numbers).
    args = dict(transient=300, record=100)
    plain = wr.sweep("omega", 1.1232, 1.1236, 2, **args)
    assert plain.q.tolist() == ["aperiodic", "aperiodic"]
    assert plain.gated_label == [None, None] and np.isnan(plain.modulus_max).all()
    s = wr.sweep("omega", 1.1232, 1.1236, 2, gate=True, **args)
    assert s.gated_label == ["1/1", "1/1"] and s.convergence == ["converging", "converging"]
    assert ((s.modulus_max > 0.95) & (s.modulus_max < 1.0)).all()
    subprocess.run([str(cli), "sweep", "--param", "omega", "--from", "1.1232", "--to", "1.1236",
                    "--points", "2", "--transient", "300", "--record", "100", "--gate",
                    "--out", str(tmp_path)], check=True, capture_output=True)
    rows = read_text_csv(tmp_path / "summary.csv")
    assert [r["gated_label"] for r in rows] == s.gated_label
    assert [r["convergence"] for r in rows] == s.convergence
    assert [float(r["modulus_max"]) for r in rows] == s.modulus_max.tolist()
    assert [int(r["gate_extensions"]) for r in rows] == s.gate_extensions.astype(int).tolist()
    with pytest.raises(ValueError, match="invalid value 0 for `gate_cap`"):
        wr.sweep("omega", 1.1232, 1.1236, 2, gate=True, gate_cap=0, **args)


def test_results_do_not_depend_on_the_thread_count():
    a = wr.sweep("omega", 1.12, 1.14, 4, follow="up", blocks=2, threads=1, **RUN)
    b = wr.sweep("omega", 1.12, 1.14, 4, follow="up", blocks=2, threads=2, **RUN)
    assert a.points == b.points and a.summary == b.summary


def test_arrays_have_the_documented_shapes_and_dtypes():
    s = wr.sweep("omega", 1.15, 1.13, 3, **RUN)
    assert s.values.shape == (3,) and s.values.dtype == np.float64
    assert s.summary.shape == (3, len(wr.SUMMARY_COLUMNS))
    assert s.points.shape[1] == 7 and len(s.point_index) == len(s.points)
    assert s.start.shape == (3, 4) and s.final_state.shape == (3, 4)
    assert s.label.shape == s.q.shape == (3,) and len(s.motion) == len(s.errors) == 3
    # Each point's rows carry its value.
    assert np.array_equal(s.points["value"], s.values[s.point_index])
    df = s.to_dataframe()
    assert list(df["q"]) == list(s.q) and "start_x1" in df
    assert len(s.to_dataframe("points")) == len(s.points)


def test_bad_input():
    with pytest.raises(ValueError, match="unknown parameter `omga`"):
        wr.sweep("omga", 1.0, 1.1, 3)
    with pytest.raises(ValueError, match="invalid value 0 for `points`: must be >= 1"):
        wr.sweep("omega", 1.0, 1.1, 0)
    with pytest.raises(ValueError, match="equals `from`"):
        wr.sweep("omega", 1.1, 1.1, 3)
    with pytest.raises(ValueError, match="invalid value -0.5 for `omega`: must be > 0"):
        wr.sweep("omega", -0.5, 1.1, 3)
    with pytest.raises(ValueError, match="unknown follow `sideways`"):
        wr.sweep("omega", 1.0, 1.1, 3, follow="sideways")
    with pytest.raises(ValueError, match="`blocks`: must be >= 1"):
        wr.sweep("omega", 1.0, 1.1, 3, follow="up", blocks=0)
    with pytest.raises(ValueError, match="`threads`: must be >= 1"):
        wr.sweep("omega", 1.0, 1.1, 3, threads=0)
    with pytest.raises(ValueError, match="unknown ordinate `x3`"):
        wr.sweep("omega", 1.0, 1.1, 3, ordinate="x3")


def test_ctrl_c_stops_a_long_sweep_cleanly():
    # 64 points of 20 000 periods each (about 2.5 s a point) take over a minute on 2 cores;
    # an interrupt after 0.5 s must stop it once the points already running finish.
    timer = threading.Timer(0.5, _thread.interrupt_main)
    started = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wr.sweep("omega", 1.08, 1.15, 64, transient=20000, record=10, threads=2)
    elapsed = time.perf_counter() - started
    timer.cancel()
    assert elapsed < 8.0, elapsed
    # The interpreter and the package still work.
    assert wr.sweep("omega", 1.15, 1.14, 2, transient=10, record=2).values.shape == (2,)
