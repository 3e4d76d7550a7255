//! Item 5 of issue 15: the ω of §5.2 and §5.3 is an unfitted reading wherever one scores as
//! well as the fitted one (`pick_omega`), and the summary counts the rows judged at chosen
//! parameters apart from the others (`SummaryCounts`). Each outcome of each rule, on
//! synthetic scans and verdicts.

use wheelrail::Param;
use wheelrail_study::gather::{
    ChosenParameter, JudgedClaim, ScanRow, SummaryCounts, choose, pick_omega,
};
use wheelrail_study::judge::{Finding, Judgement, NotJudged};
use wheelrail_study::{Evidence, Verdict, paper_claims};

fn rows(scores: &[usize]) -> Vec<ScanRow> {
    let n = scores.len();
    scores
        .iter()
        .enumerate()
        .map(|(i, &score)| ScanRow {
            // The ends exactly, as the study's grid has them.
            omega: if i + 1 == n {
                1.15
            } else {
                1.08 + 0.07 * i as f64 / (n - 1) as f64
            },
            entries: Vec::new(),
            score,
        })
        .collect()
}

#[test]
fn an_unfitted_reading_that_scores_as_well_is_used() {
    // ω = 1.15 (the last row) scores the best 3: used, unfitted (§5.3 today).
    let p = pick_omega(&rows(&[1, 2, 3, 3, 3])).unwrap();
    assert_eq!((p.omega, p.fitted, p.score), (1.15, false, 3));
    assert!(p.why.contains("preset"));
    // One below the best at 1.15, the best at 1.08: 1.08, unfitted.
    let p = pick_omega(&rows(&[3, 3, 3, 1, 2])).unwrap();
    assert_eq!((p.omega, p.fitted), (1.08, false));
    // Both ends the best: the preset's ω comes first.
    let p = pick_omega(&rows(&[2, 1, 1, 1, 2])).unwrap();
    assert_eq!((p.omega, p.fitted), (1.15, false));
}

#[test]
fn without_an_unfitted_reading_as_good_the_fitted_choice_stands() {
    // Both ends one below the best: the middle of the longest best run, fitted.
    let r = rows(&[2, 3, 3, 3, 2]);
    let p = pick_omega(&r).unwrap();
    assert!(p.fitted);
    assert_eq!(p.omega, choose(&r).unwrap().0);
    assert_eq!(p.omega, r[2].omega);
    assert_eq!(p.score, 3);
    assert!(pick_omega(&[]).is_none());
}

fn judged(id: &str, verdict: Verdict, chosen: Option<bool>) -> JudgedClaim {
    let claim = paper_claims().into_iter().find(|c| c.id == id).unwrap();
    JudgedClaim {
        chosen: chosen
            .map(|fitted| ChosenParameter {
                section: claim.section,
                param: Param::Omega,
                value: 1.146,
                how: String::new(),
                fitted_to_claims: fitted,
            })
            .into_iter()
            .collect(),
        claim,
        evidence: Evidence::default(),
        judgement: Judgement {
            verdict,
            finding: Finding::Nothing,
        },
        readings: Vec::new(),
    }
}

#[test]
fn the_summary_counts_chosen_rows_apart_by_verdict() {
    let shifted = Verdict::Shifted {
        paper: 900.0,
        ours: 910.0,
        shift: 10.0,
    };
    let unjudged = Verdict::CouldNotJudge {
        reason: NotJudged::MissingEvidence {
            what: "a run".into(),
        },
    };
    let claims = vec![
        judged("5.1-fig10", Verdict::Reproduced, None),
        judged("5.1-fig11", Verdict::NotReproduced, None),
        judged("5.1-fig19", unjudged.clone(), None),
        judged("5.2-fig21a", Verdict::Reproduced, Some(true)),
        judged("5.2-fig21b", shifted.clone(), Some(true)),
        judged("5.3-fig24a", Verdict::Reproduced, Some(false)),
        judged("5.3-fig24c", Verdict::NotReproduced, Some(false)),
        judged("5.3-fig24b", unjudged, Some(false)),
        judged("5.1-hopf", shifted, None),
    ];
    let s = SummaryCounts::of(&claims);
    assert_eq!(
        (
            s.stated.reproduced,
            s.stated.shifted,
            s.stated.not_reproduced,
            s.stated.not_judged
        ),
        (1, 1, 1, 1)
    );
    assert_eq!(
        (
            s.chosen.reproduced,
            s.chosen.shifted,
            s.chosen.not_reproduced,
            s.chosen.not_judged
        ),
        (2, 1, 1, 1)
    );
    assert_eq!((s.stated.total(), s.chosen.total(), s.fitted), (4, 5, 2));
    assert_eq!(
        s.chosen.text(),
        "2 reproduced, 1 reproduced at a shifted value, 1 not reproduced, 1 could not be judged"
    );
}
