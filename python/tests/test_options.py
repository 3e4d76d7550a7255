"""Issue 19: the refused combinations of options, one table for every front end
(``crates/wheelrail-cli/tests/cli/data/refused_combinations.json``, which the CLI's
``bad_input.rs`` runs too): Python raises ``ValueError`` with exactly the CLI's message,
from the library's one rule (``wheelrail::options::check``)."""

from __future__ import annotations

import json
import pathlib
import warnings

import pytest

import wheelrail as wr

TABLE = (pathlib.Path(__file__).resolve().parents[2] / "crates" / "wheelrail-cli" / "tests" / "cli"
         / "data" / "refused_combinations.json")
ROWS = json.loads(TABLE.read_text())["rows"]
PY_ROWS = [r for r in ROWS if r["python"] is not None]


def test_the_table_has_python_rows_for_every_front_end_function():
    assert {r["python"]["function"] for r in PY_ROWS} >= {"simulate", "sweep", "continuation"}


@pytest.mark.parametrize("row", PY_ROWS, ids=[r["rule"] for r in PY_ROWS])
def test_refused_combination_has_the_cli_message(row):
    call = row["python"]
    function = getattr(wr, call["function"])
    with pytest.raises(ValueError) as e:
        function(*call["args"], **call["kwargs"])
    assert str(e.value) == row["message"]


def test_restitution_with_a_smooth_law_warns_as_the_cli_does():
    with pytest.warns(UserWarning, match=r"^`restitution` applies only to the rigid contact law"):
        wr.Model(restitution=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        wr.Model(restitution=0.5, contact="rigid")  # no warning: the law uses it


def test_lyapunov_d0_without_lyapunov_warns():
    with pytest.warns(UserWarning, match=r"\(`--lyapunov-d0`\) applies only with `lyapunov`"):
        wr.simulate(transient=5, record=2, lyapunov_d0=1e-7)


@pytest.mark.parametrize("value", ["1.1", True, None, [1.1]])
def test_a_parameter_is_a_number_not_coerced(value):
    # Before issue 19, Model(omega="1.1") and Model(omega=True) were coerced by float().
    with pytest.raises(ValueError, match=r"parameter `omega` must be a number \(int or float\)"):
        wr.Model(omega=value)


def test_a_float_count_names_the_rule_it_breaks():
    # Before issue 19: "must be an integer >= 0" for 1e8, which is >= 0.
    with pytest.raises(ValueError, match=r"invalid value 100000000.0 for `record`: must be an int "
                                         r"\(a float such as 1e8 is not one: write 10\*\*8\)"):
        wr.simulate(record=1e8)
    with pytest.raises(ValueError, match=r"invalid value -1 for `record`: must be >= 0"):
        wr.simulate(record=-1)


def test_sweeping_restitution_without_the_rigid_law_warns():
    with pytest.warns(UserWarning, match=r"^`restitution` applies only to the rigid contact law"):
        wr.sweep("restitution", 0.5, 0.6, 2, transient=1, record=1)
