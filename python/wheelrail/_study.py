"""The paper study from Python: ``reproduce()`` runs what ``wheelrail reproduce`` runs and
returns the claims with their evidence and verdicts as data."""

import json
from dataclasses import dataclass
from typing import Any, Dict, List, Optional

from . import _wheelrail as _native
from ._simulate import RUN_DEFAULTS, ModelLike, _model

__all__ = ["reproduce", "Study", "ClaimVerdict", "VERDICTS"]

#: The verdicts a claim can get (``wheelrail::study::judge``): at the paper's value, at a
#: shifted value within the report's bound, not reproduced, or not judged (with why).
VERDICTS = ("reproduced", "shifted", "not-reproduced", "could-not-judge")


@dataclass(frozen=True)
class ClaimVerdict:
    """One claim of the paper's section 5 and how it fared.

    - ``id`` (e.g. ``"5.1-hopf"``), ``section`` (``"5.1"``…), ``figure``, ``statement``
      (the paper's claim in words), ``param`` (the parameter it is stated in);
    - ``verdict``: one of :data:`VERDICTS`; ``detail``: the verdict's data (for
      ``shifted``: ``paper``, ``ours`` and ``shift``; for ``could-not-judge``: the reason);
    - ``claim``, ``evidence``, ``judgement``: the full records, as in evidence.json;
    - ``chosen``: the parameters the program chose for this claim (with how).

    >>> import wheelrail as wr
    >>> hopf = next(c for c in wr.reproduce(quick=True).claims if c.id == "5.1-hopf")
    >>> hopf.figure, hopf.verdict in wr.VERDICTS
    ('Figs 9–11', True)
    """

    id: str
    section: str
    figure: str
    statement: str
    param: str
    verdict: str
    detail: Dict[str, Any]
    claim: Dict[str, Any]
    evidence: Dict[str, Any]
    judgement: Dict[str, Any]
    chosen: List[Dict[str, Any]]


class Study:
    """The result of :func:`reproduce`.

    - ``claims``: a :class:`ClaimVerdict` per claim, in the report's order; ``verdicts``:
      ``{id: verdict}``;
    - ``report``: the whole report as a dictionary (the content of evidence.json: options,
      claims with evidence and judgements, scans, chosen parameters, sweeps, cases,
      coexistence);
    - ``markdown``: the report text, as REPORT.md (without the list of figure files);
    - ``chosen``: the parameters the program chose (the ω of §5.2 and §5.3, with how);
    - ``elapsed_s``, ``threads``.

    >>> import wheelrail as wr
    >>> s = wr.reproduce(quick=True)
    >>> len(s) == len(s.verdicts) and set(s.verdicts.values()) <= set(wr.VERDICTS)
    True
    >>> [c["section"] for c in s.chosen]
    ['5.2', '5.3']
    """

    def __init__(self, report_json: str, markdown: str, elapsed: float, threads: int):
        self.report: Dict[str, Any] = json.loads(report_json)
        self.markdown: str = markdown
        self.elapsed_s: float = elapsed
        self.threads: int = threads
        self.chosen: List[Dict[str, Any]] = self.report["chosen"]
        self.claims: List[ClaimVerdict] = [
            ClaimVerdict(
                id=c["claim"]["id"],
                section=c["claim"]["section"],
                figure=c["claim"]["figure"],
                statement=c["claim"]["statement"],
                param=c["claim"]["param"],
                verdict=c["judgement"]["verdict"]["verdict"],
                detail={k: v for k, v in c["judgement"]["verdict"].items() if k != "verdict"},
                claim=c["claim"],
                evidence=c["evidence"],
                judgement=c["judgement"],
                chosen=c["chosen"],
            )
            for c in self.report["claims"]
        ]
        self.verdicts: Dict[str, str] = {c.id: c.verdict for c in self.claims}

    def __len__(self) -> int:
        return len(self.claims)

    def __repr__(self) -> str:
        counts = {v: sum(c.verdict == v for c in self.claims) for v in VERDICTS}
        text = ", ".join(f"{n} {v}" for v, n in counts.items() if n)
        return f"<Study {len(self.claims)} claims: {text}>"

    def to_dataframe(self) -> Any:
        """The claims as a pandas DataFrame (``id, section, figure, param, verdict,
        statement``); needs pandas."""
        import pandas as pd

        return pd.DataFrame(
            [
                dict(id=c.id, section=c.section, figure=c.figure, param=c.param,
                     verdict=c.verdict, statement=c.statement)
                for c in self.claims
            ]
        )


def reproduce(
    model: ModelLike = None,
    *,
    quick: bool = False,
    method: Optional[str] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    threads: Optional[int] = None,
) -> Study:
    """Runs the paper study of ``wheelrail reproduce`` (``--quick`` with ``quick=True``)
    and returns its claims and verdicts (:class:`Study`). The model is the ``paper`` preset
    with any overrides (``wr.Model(b=0.055)`` is ``reproduce --set b=0.055``) and its
    contact law; the sections change ζ, ω and μk22 from there as the paper does. Writes no
    files. The GIL is released; Ctrl-C stops it between sweep points (KeyboardInterrupt).

    The verdicts equal those of ``wheelrail reproduce`` with the same options: the same
    library function computes them.

    >>> import wheelrail as wr
    >>> s = wr.reproduce(quick=True)
    >>> s.verdicts["5.1-hopf"] in wr.VERDICTS   # decided by the continued 1/1 orbit's torus point
    True
    >>> hopf = next(c for c in s.claims if c.id == "5.1-hopf")
    >>> torus = [p["value"] for p in hopf.evidence["continuation"]["located"] if p["kind"] == "torus"]
    >>> round(max(torus), 4)   # the Neimark-Sacker point of the 1/1 orbit (the paper: 1.13805)
    1.1223
    """
    m = _model(model)
    if m.preset != "paper":
        raise ValueError(
            f"reproduce() studies the paper preset (with overrides); got preset `{m.preset}`"
        )
    raw = _native.reproduce_raw(
        m.params,
        m.contact,
        RUN_DEFAULTS["method"] if method is None else method,
        RUN_DEFAULTS["rtol"] if rtol is None else float(rtol),
        RUN_DEFAULTS["atol"] if atol is None else float(atol),
        bool(quick),
        threads,
    )
    return Study(*raw)
