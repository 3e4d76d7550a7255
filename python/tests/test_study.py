"""reproduce(): the paper study's claims and verdicts, equal to `wheelrail reproduce`."""

import json
import subprocess

import pytest

import wheelrail as wr


@pytest.fixture(scope="module")
def quick():
    return wr.reproduce(quick=True, threads=2)


def test_verdicts_equal_the_cli(cli, tmp_path, quick):
    subprocess.run([str(cli), "reproduce", "--quick", "--threads", "2", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    evidence = json.loads((tmp_path / "evidence.json").read_text())
    report = evidence.get("report", evidence)
    cli_verdicts = {c["claim"]["id"]: c["judgement"]["verdict"] for c in report["claims"]}
    assert {c.id: dict(c.detail, verdict=c.verdict) for c in quick.claims} == cli_verdicts
    # The whole evidence is the same data (the report holds no timing).
    assert quick.report["claims"] == report["claims"]


def test_claims_are_data(quick):
    assert len(quick) == len(quick.verdicts) >= 20
    assert set(quick.verdicts.values()) <= set(wr.VERDICTS)
    hopf = next(c for c in quick.claims if c.id == "5.1-hopf")
    assert hopf.section == "5.1" and hopf.param == "omega"
    # The torus claim is decided by continuation: its located point and multipliers are in
    # the evidence.
    located = hopf.evidence["continuation"]["located"]
    assert any(l["kind"] == "torus" and abs(l["value"] - 1.12233) < 1e-4 for l in located)
    if hopf.verdict == "shifted":
        assert hopf.detail["paper"] == 1.13805 and abs(hopf.detail["ours"] - 1.12233) < 1e-4
    assert "# Reproduction of section 5" in quick.markdown
    assert "5.1-hopf" in quick.markdown
    assert [c["section"] for c in quick.chosen] == ["5.2", "5.3"]
    assert "claims:" in repr(quick)
    df = quick.to_dataframe()
    assert list(df["id"]) == [c.id for c in quick.claims]


def test_bad_input():
    with pytest.raises(ValueError, match="paper preset"):
        wr.reproduce("table2", quick=True)
    with pytest.raises(ValueError, match="rtol"):
        wr.reproduce(quick=True, rtol=-1.0)
    with pytest.raises(ValueError, match="unknown method"):
        wr.reproduce(quick=True, method="euler")
    with pytest.raises(ValueError, match="threads"):
        wr.reproduce(quick=True, threads=0)
