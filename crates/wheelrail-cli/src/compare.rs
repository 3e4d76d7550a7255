//! What `reproduce` draws beside the paper's figures: our motion at our matching value
//! (`wheelrail_study::view::matching`, a sweep point's section) and one figure for the
//! cases that show one periodic motion (`wheelrail_study::view::same_motion_groups`).
//! This module only reads the study's outcome.

use crate::figures::Ours;
use wheelrail::Param;
use wheelrail_study::gather::{CaseRun, JudgedClaim, StudyOutcome, case_name};
use wheelrail_study::view::{Matching, matching, same_motion_groups};
use wheelrail_study::{ClaimKind, Verdict};

/// The judged claim whose figure case is `case` (`fig11` for `5.1-fig11`).
pub fn claim_of<'a>(outcome: &'a StudyOutcome, case: &str) -> Option<&'a JudgedClaim> {
    outcome
        .report
        .claims
        .iter()
        .find(|c| case_name(&c.claim) == case)
}

/// `ω = 1.1208` or `μₖ₂₂ = 910`: at most 6 decimals, trailing zeros dropped (a sweep's
/// grid values carry the rounding of their steps, 1.1209999999999999).
pub fn symbol_value(param: Param, value: f64) -> String {
    format!("{} = {}", symbol(param), short(value))
}

/// The symbol of the study's varied parameters: ω, or μₖ₂₂ for the others.
pub fn symbol(param: Param) -> &'static str {
    if param == Param::Omega {
        "ω"
    } else {
        "μₖ₂₂"
    }
}

/// `value` with at most 6 decimals, trailing zeros and point dropped.
pub fn short(value: f64) -> String {
    let s = format!("{value:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The paper's value of a state claim, when it is one.
fn paper_value(c: &JudgedClaim) -> Option<f64> {
    match c.claim.kind {
        ClaimKind::State { value, .. } => Some(value),
        _ => None,
    }
}

/// Our matching point of the claims of `cases`, each once (two figures matched by one
/// point draw it once), as (point, its section rows, caption words).
pub fn ours_of(outcome: &StudyOutcome, cases: &[&str]) -> Vec<(Matching, Ours)> {
    let mut out: Vec<(Matching, Ours)> = Vec::new();
    for case in cases {
        let Some(c) = claim_of(outcome, case) else {
            continue;
        };
        let Some(m) = matching(&c.claim, &c.judgement.verdict, c.evidence.sweep.as_ref()) else {
            continue;
        };
        if out
            .iter()
            .any(|(o, _)| o.sweep == m.sweep && o.point == m.point)
        {
            continue;
        }
        let section: Vec<[f64; 6]> = outcome
            .sweep(&m.sweep)
            .and_then(|s| s.points.get(m.point))
            .and_then(|p| p.outcome.as_ref().ok())
            .map(|d| d.section.iter().map(|q| q.row()).collect())
            .unwrap_or_default();
        if section.is_empty() {
            continue;
        }
        let caption = format!("ours: {}", symbol_value(c.claim.param, m.value));
        let legend = m.class.name();
        out.push((
            m,
            Ours {
                caption,
                legend,
                section,
            },
        ));
    }
    out
}

/// The title of a figure at the paper's value: `name — paper: ω = X / ours: Y` where
/// the claims have our matching values (`ours` not empty; the name is left out for a group,
/// whose first panel names its figures, so that the title fits the column), else `name: ω
/// = X, ours q`. `paper` is the paper's value or range as written.
pub fn title(
    name: &str,
    group: bool,
    paper: &str,
    state: &str,
    ours: &[(Matching, Ours)],
) -> String {
    if ours.is_empty() {
        return format!("{name}: {paper}, ours {state}");
    }
    // Our values without the symbol: the paper's carries it, and the title fits the column.
    let ours = ours
        .iter()
        .map(|(m, _)| short(m.value))
        .collect::<Vec<_>>()
        .join(", ");
    if group {
        format!("paper: {paper} / ours: {ours}")
    } else {
        format!("{name} — paper: {paper} / ours: {ours}")
    }
}

/// The caption words of a case figure's Poincaré map, panel (a), so that the figure always
/// names its state (the class, or the convergence gate's line where the gate changed or
/// withheld the record's label): a group's figures with their state (`Figs 11–14: 1/1`); a
/// single case whose [`title`] shows our matching values instead of the state, its name and
/// state (`Fig 17: not settled, drifting`); else `Poincaré map` (the title carries the
/// state).
pub fn map_caption(names: &[&str], state: &str, has_ours: bool) -> String {
    let short = |n: &str| n.trim_start_matches("fig").to_string();
    match names {
        [one] if has_ours => format!("Fig {}: {state}", short(one)),
        [_] | [] => "Poincaré map".into(),
        [first, .., last] => format!("Figs {}–{}: {state}", short(first), short(last)),
    }
}

/// The figure cases (of `runs`, in order) grouped by the one rule of
/// `wheelrail_study::view::same_motion_groups`; a case alone is a group of one. A case
/// without a claim keeps its own figure.
pub fn groups<'a>(outcome: &StudyOutcome, runs: &[&'a CaseRun]) -> Vec<Vec<&'a CaseRun>> {
    let cases: Vec<_> = runs
        .iter()
        .map(|r| {
            let stands_alone = claim_of(outcome, &r.name)
                .is_none_or(|c| c.judgement.verdict == Verdict::Reproduced);
            (r.evidence.class().ok(), stands_alone)
        })
        .collect();
    let found = same_motion_groups(&cases);
    let mut out = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        match found.iter().find(|g| g.first() == Some(&i)) {
            Some(g) => {
                out.push(g.iter().map(|&k| runs[k]).collect());
                i = g.last().map_or(i, |l| l + 1);
            }
            None => {
                out.push(vec![runs[i]]);
                i += 1;
            }
        }
    }
    out
}

/// The paper's value (or values, `a … b`) of a group's claims, as written in its title.
pub fn paper_values(outcome: &StudyOutcome, group: &[&CaseRun]) -> String {
    let values: Vec<f64> = group
        .iter()
        .map(|r| {
            claim_of(outcome, &r.name)
                .and_then(paper_value)
                .unwrap_or(r.value)
        })
        .collect();
    let param = group.first().map_or(Param::Omega, |r| r.param);
    match values.as_slice() {
        [v] => symbol_value(param, *v),
        [a, .., b] => format!("{}…{}", symbol_value(param, a.min(*b)), short(a.max(*b))),
        [] => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wheelrail::analysis::MotionClass;
    use wheelrail::analysis::convergence::{GateVerdict, Unconfirmed};

    fn ours(value: f64) -> (Matching, Ours) {
        (
            Matching {
                sweep: "fig09-down".into(),
                point: 3,
                value,
                class: MotionClass::QuasiPeriodic,
            },
            Ours {
                caption: format!("ours: ω = {value}"),
                legend: "quasi-periodic".into(),
                section: vec![[0.0; 6]],
            },
        )
    }

    /// Every gate verdict's line (`GateVerdict::describe`, what `state_of` gives a gated
    /// case) appears in the title or in panel (a) of every kind of case figure: alone or a
    /// group, with or without our matching values. A figure that dropped the state where the
    /// title shows our values (the single case beside its matching point) fails here.
    #[test]
    fn every_case_figure_names_the_gate_line() {
        let verdicts = [
            GateVerdict::Confirmed {
                p: 1,
                n: 1,
                modulus: 0.94,
            },
            GateVerdict::Converging {
                p: 1,
                n: 1,
                modulus: 0.998,
                distance: 1e-5,
            },
            GateVerdict::Approaching {
                p: 1,
                n: 1,
                modulus: 0.999,
                distance: 1e-3,
                bound: 1e-4,
            },
            GateVerdict::Unconfirmed {
                p: 5,
                n: 5,
                why: Unconfirmed::NoOrbit,
            },
            GateVerdict::BesideStable {
                p: 2,
                n: 2,
                modulus: 0.9,
            },
            GateVerdict::Drifting,
            GateVerdict::TooShort,
            GateVerdict::Contracting,
        ];
        for v in verdicts {
            let state = if matches!(v, GateVerdict::Confirmed { .. }) {
                v.label()
            } else {
                v.describe()
            };
            for names in [vec!["fig17"], vec!["fig11", "fig12a", "fig13"]] {
                for with_ours in [vec![], vec![ours(1.1222)]] {
                    let group = names.len() > 1;
                    let t = title("Fig 17", group, "ω = 1.1", &state, &with_ours);
                    let c = map_caption(&names, &state, !with_ours.is_empty());
                    assert!(
                        t.contains(&state) || c.contains(&state),
                        "{v:?}, {names:?}, ours {}: title {t:?}, caption {c:?}",
                        with_ours.len()
                    );
                }
            }
        }
    }
}
