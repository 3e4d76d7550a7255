//! Study bands over gated labels: the labels that stand group the points, where the record
//! labels would split them (issue 15: a converging 1/1 read as 5/5 and aperiodic).

use wheelrail::analysis::MotionClass;
use wheelrail::analysis::convergence::GateVerdict;

#[test]
fn study_bands_group_the_labels_that_stand() {
    use wheelrail::Param;
    use wheelrail::analysis::{MotionLabel, Periodicity};
    use wheelrail_study::Direction;
    use wheelrail_study::evidence::{
        PointSummary, StartSource, SweepEvidence, SweepPointEvidence, band_gate, bands,
    };
    let rec = |p: usize, n: usize| Periodicity {
        p,
        n,
        label: if n > 0 {
            MotionLabel::Periodic
        } else {
            MotionLabel::Aperiodic
        },
        impacts_per_period: 1.0,
        mismatch: Some(1e-5),
        tol_abs: 1e-6,
        points: 151,
    };
    let conv = |modulus: f64| GateVerdict::Converging {
        p: 1,
        n: 1,
        modulus,
        distance: 1e-5,
    };
    let points = [
        (
            rec(1, 1),
            Some(GateVerdict::Confirmed {
                p: 1,
                n: 1,
                modulus: 0.97,
            }),
        ),
        (rec(0, 0), Some(conv(0.99))),
        (rec(5, 5), Some(conv(0.98))),
        (rec(0, 0), Some(GateVerdict::Drifting)),
    ];
    let sweep = |gated: bool| SweepEvidence {
        name: "s".into(),
        param: Param::Omega,
        direction: Direction::Decreasing,
        step: 0.0002,
        ordinate: 1,
        start: StartSource::Rest,
        points: points
            .iter()
            .enumerate()
            .map(|(i, (periodicity, gate))| SweepPointEvidence {
                value: 1.124 - 0.0002 * i as f64,
                outcome: Ok(PointSummary {
                    periodicity: *periodicity,
                    section_span: [0.0; 4],
                    section_points: 150,
                    gate: if gated { *gate } else { None },
                }),
            })
            .collect(),
        probes: vec![],
        gate: None,
    };
    let gated = sweep(true);
    let b = bands(&gated);
    assert_eq!(b.len(), 2);
    assert_eq!((b[0].first, b[0].last), (0, 2));
    assert_eq!(b[0].class, Ok(MotionClass::Periodic { p: 1, n: 1 }));
    assert_eq!(b[1].class, Ok(MotionClass::NotSettled));
    let (counts, modulus) = band_gate(&gated, &b[0]).unwrap();
    assert_eq!((counts.confirmed, counts.converging), (1, 2));
    assert_eq!(modulus, Some(0.99));
    // Without the gate the record labels split the same points into four bands.
    assert_eq!(bands(&sweep(false)).len(), 4);
}
