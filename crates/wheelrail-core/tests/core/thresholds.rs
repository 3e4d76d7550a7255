//! Every threshold of the labelling rule (`analysis::classify`) and of the crisis rule
//! (`analysis::crisis`) at its documented value times (1 ± δ), δ = 1 %, on both sides.
//! The documented values are written here as numbers, not read from the library's
//! constants, so that moving a constant (or a comparison) by more than δ fails a test:
//! - classify: chaotic iff λ1 > ε, not settled iff λ1 < −ε, with ε = max(3σ, drift);
//! - crisis: size ratio 2, absolute floor 1e-3, contact 3 median spacings.

use wheelrail_core::analysis::classify::{ExponentEvidence, MotionClass, classify};
use wheelrail_core::analysis::crisis::*;
use wheelrail_core::analysis::{PeriodicityOptions, detect_period};

const DELTA: f64 = 0.01;

fn aperiodic() -> wheelrail_core::analysis::Periodicity {
    let strobe: Vec<[f64; 1]> = (0..60)
        .map(|k| [(k as f64 * 0.7).sin() + k as f64])
        .collect();
    detect_period(&strobe, 0.0, 1.0, &[], PeriodicityOptions::default())
}

fn class(exponent: f64, standard_error: f64, drift: f64) -> MotionClass {
    let e = ExponentEvidence {
        exponent,
        standard_error,
        drift,
        time: 1000.0,
    };
    classify(&aperiodic(), Some(&e))
}

/// ε = 3σ (σ = 0.01, no drift) and ε = drift (0.05 > 3σ): λ1 at ±ε(1 ± δ).
#[test]
fn the_chaos_and_contraction_margins_at_one_percent() {
    for (sigma, drift) in [(0.01f64, 0.0f64), (0.01, 0.05), (0.02, 0.059)] {
        let eps = (3.0 * sigma).max(drift);
        let at = |f: f64| class(f * eps, sigma, drift);
        assert_eq!(
            at(1.0 + DELTA),
            MotionClass::Chaotic,
            "σ {sigma} drift {drift}"
        );
        assert_eq!(
            at(1.0 - DELTA),
            MotionClass::QuasiPeriodic,
            "σ {sigma} drift {drift}"
        );
        assert_eq!(
            at(-(1.0 - DELTA)),
            MotionClass::QuasiPeriodic,
            "σ {sigma} drift {drift}"
        );
        assert_eq!(
            at(-(1.0 + DELTA)),
            MotionClass::NotSettled,
            "σ {sigma} drift {drift}"
        );
    }
    // The bound is the larger of the two: with drift just below 3σ, 3σ decides, and just
    // above, the drift.
    let sigma = 0.01;
    assert_eq!(class(0.0301, sigma, 0.0299), MotionClass::Chaotic);
    assert_eq!(class(0.0301, sigma, 0.0302), MotionClass::QuasiPeriodic);
}

fn sample(state: SampleState, size: f64) -> AttractorSample {
    AttractorSample {
        param: 0.0,
        state,
        size,
    }
}

fn crisis(before: f64, after: f64, distance: f64, contact: f64) -> CrisisVerdict {
    let c = Collision { distance, contact };
    judge_crisis(
        &sample(SampleState::Regular, before),
        &sample(SampleState::Chaotic, after),
        Some(&c),
        &CrisisOptions::default(),
    )
}

/// The size ratio 2: a size 0.1 → 0.2(1 ± δ) (increase far above the floor).
#[test]
fn the_crisis_size_ratio_is_two() {
    assert!(matches!(
        crisis(0.1, 0.2 * (1.0 + DELTA), 0.0, 1.0),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        crisis(0.1, 0.2 * (1.0 - DELTA), 0.0, 1.0),
        CrisisVerdict::GradualGrowth { .. }
    ));
}

/// The absolute floor 1e-3: a size s → 4s (ratio 4, far above 2) with an increase of
/// 3s = 1e-3 (1 ± δ).
#[test]
fn the_crisis_absolute_floor_is_1e_3() {
    let s = |f: f64| 1e-3 * f / 3.0;
    let up = s(1.0 + DELTA);
    assert!(matches!(
        crisis(up, 4.0 * up, 0.0, 1.0),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    let down = s(1.0 - DELTA);
    assert!(matches!(
        crisis(down, 4.0 * down, 0.0, 1.0),
        CrisisVerdict::GradualGrowth { .. }
    ));
}

/// The contact distance is 3 median nearest-neighbour spacings: a cloud of spacing 0.005
/// and an orbit 0.015 (1 ± δ) beyond its end.
#[test]
fn the_crisis_contact_is_three_spacings() {
    let points: Vec<Vec<f64>> = (0..101).map(|i| vec![i as f64 * 0.005]).collect();
    let o = CrisisOptions::default();
    let at = |f: f64| {
        let c = collision(&points, &[vec![0.5 + 0.015 * f]], &o).unwrap();
        judge_crisis(
            &sample(SampleState::Regular, 0.01),
            &sample(SampleState::Chaotic, 0.5),
            Some(&c),
            &o,
        )
    };
    assert!(matches!(
        at(1.0 - DELTA),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        at(1.0 + DELTA),
        CrisisVerdict::SuddenNoCollision { .. }
    ));
}
