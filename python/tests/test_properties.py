"""Issue 19: property tests (hypothesis) for the Python API, the config loader and a
run.json fed back, each against an oracle that does not share the code under test."""

from __future__ import annotations

import json
import math
import subprocess

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import wheelrail as wr

FAST = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
SLOW = settings(max_examples=8, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
SECTIONS = ("impact", "strobe", "plane")
SECTION_OF = {"strobe_phase": "strobe", "plane_normal": "plane", "plane_offset": "plane",
              "plane_direction": "plane"}
VALUES = {"strobe_phase": 1.0, "plane_normal": (0.0, 0.0, 1.0, 0.0), "plane_offset": 0.1,
          "plane_direction": "both"}


@FAST
@given(st.floats(0.3, 3.0), st.floats(0.0, 0.3))
def test_a_model_keeps_the_numbers_it_is_given(omega, zeta):
    m = wr.Model(omega=omega, zeta=zeta)
    assert (m.omega, m.zeta) == (omega, zeta)


@FAST
@given(st.sampled_from(sorted(wr.PARAMETERS)),
       st.one_of(st.text(max_size=4), st.booleans(), st.none(), st.lists(st.floats(), max_size=2)))
def test_a_parameter_that_is_not_a_number_is_refused(name, value):
    with pytest.raises(ValueError, match=f"parameter `{name}` must be a number"):
        wr.Model(**{name: value})


@FAST
@given(st.sampled_from(SECTIONS), st.sets(st.sampled_from(sorted(SECTION_OF))))
def test_section_options_are_refused_exactly_off_their_section(section, options):
    # The oracle: an option is out of place when its section is not the one chosen; the
    # rule checks them in the order strobe_phase, plane_normal, plane_offset, plane_direction.
    kwargs = {k: VALUES[k] for k in options}
    if section == "plane" and "plane_normal" not in kwargs:
        kwargs["plane_normal"] = VALUES["plane_normal"]
    order = ["strobe_phase", "plane_normal", "plane_offset", "plane_direction"]
    wrong = [k for k in order if k in kwargs and SECTION_OF[k] != section]
    if wrong:
        with pytest.raises(ValueError) as e:
            wr.simulate(section=section, transient=2, record=1, **kwargs)
        assert str(e.value).startswith(f"`{wrong[0]}` (`--{wrong[0].replace('_', '-')}`) "
                                       f"applies only to section `{SECTION_OF[wrong[0]]}`")
    else:
        sim = wr.simulate(section=section, transient=2, record=1, **kwargs)
        assert sim.q is None or isinstance(sim.q, str)


@FAST
@given(st.sampled_from(sorted(wr.PARAMETERS)))
def test_a_second_parameter_equal_to_the_first_is_refused(name):
    with pytest.raises(ValueError, match=f"invalid value `{name}` for `second`"):
        wr.continuation(None, name, 0.5, 0.6, second=name, second_range=(0.1, 0.2))


@FAST
@given(st.floats(1e-300, 1e300) | st.floats(-1e300, -1e-300))
def test_lyapunov_d0_outside_its_range_is_refused_inside_accepted(d0):
    inside = 1e-12 <= d0 <= 1e-3
    if inside:
        wr.simulate(transient=2, record=1, lyapunov=True, lyapunov_d0=d0)
    else:
        with pytest.raises(ValueError, match="for `lyapunov_d0`"):
            wr.simulate(transient=2, record=1, lyapunov=True, lyapunov_d0=d0)


def _run(cli, *args):
    return subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)


@SLOW
@given(transient=st.integers(1, 30), record=st.integers(1, 6),
       rtol=st.sampled_from([1e-6, 1e-8, 1e-9]), method=st.sampled_from(wr.METHODS),
       section=st.sampled_from(["impact", "strobe"]), omega=st.floats(0.8, 1.3))
def test_a_config_file_gives_the_run_its_keys_say(cli, tmp_path_factory, transient, record,
                                                  rtol, method, section, omega):
    d = tmp_path_factory.mktemp("config")
    cfg = d / "run.toml"
    cfg.write_text(f'method = "{method}"\nrtol = {rtol!r}\ntransient = {transient}\n'
                   f'record = {record}\nsection = "{section}"\n[params]\nomega = {omega!r}\n')
    r = _run(cli, "simulate", "--config", cfg, "--out", d / "out")
    assert r.returncode == 0, r.stderr
    spec = json.loads((d / "out" / "run.json").read_text())["spec"]
    assert spec["solver"]["method"] == method
    assert spec["solver"]["tol"]["rtol"] == rtol
    assert (spec["transient_periods"], spec["record_periods"]) == (transient, record)
    assert spec["params"]["omega"] == omega
    # An unknown key is refused, naming it.
    cfg.write_text(cfg.read_text().replace("rtol", "rtoll"))
    r = _run(cli, "simulate", "--config", cfg, "--out", d / "bad")
    assert r.returncode != 0 and "rtoll" in r.stderr


@SLOW
@given(record=st.integers(1, 6), longer=st.integers(1, 8), lyapunov=st.booleans(),
       zero_one=st.booleans(), omega=st.floats(0.9, 1.3))
def test_a_run_json_fed_back_repeats_the_run_and_keeps_its_options(
        cli, tmp_path_factory, record, longer, lyapunov, zero_one, omega):
    d = tmp_path_factory.mktemp("record")
    flags = (["--lyapunov"] if lyapunov else []) + (["--zero-one"] if zero_one else [])
    rec = 100 + record if zero_one else record
    r = _run(cli, "simulate", "--transient", 20, "--record", rec, "--set", f"omega={omega!r}",
             *flags, "--out", d / "a")
    assert r.returncode == 0, r.stderr
    first = json.loads((d / "a" / "run.json").read_text())
    # Fed back unchanged: the same run, every field but the timing equal.
    r = _run(cli, "simulate", "--config", d / "a" / "run.json", "--out", d / "b")
    assert r.returncode == 0, r.stderr
    again = json.loads((d / "b" / "run.json").read_text())
    for key in set(first) | set(again):
        if key != "elapsed_s":
            assert first.get(key) == again.get(key), key
    # Fed back with another record length: that length, and every recorded option kept.
    n = rec + longer
    r = _run(cli, "simulate", "--config", d / "a" / "run.json", "--record", n, "--out", d / "c")
    assert r.returncode == 0, r.stderr
    third = json.loads((d / "c" / "run.json").read_text())
    assert third["spec"]["record_periods"] == n
    assert third["options"] == first["options"]
    assert (third.get("lyapunov") is not None) == lyapunov
    assert (third.get("zero_one") is not None) == zero_one
    assert math.isclose(third["spec"]["params"]["omega"], omega, rel_tol=0, abs_tol=0)
