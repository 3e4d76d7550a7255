//! The crisis rule (`analysis::crisis`): every outcome on synthetic samples, each threshold
//! just above and just below, and the collision of the logistic map's chaotic attractor with
//! its unstable fixed point x* = 0 at r = 4 (the boundary crisis beyond which orbits escape
//! from [0, 1]; Grebogi, Ott & Yorke, Physica D 7, 1983, §2).

use wheelrail_core::analysis::crisis::*;

const DELTA: f64 = 1e-6;

fn cloud(n: usize, spacing: f64) -> Vec<Vec<f64>> {
    (0..n).map(|i| vec![i as f64 * spacing]).collect()
}

/// A sample and, for the chaotic one, its section points.
fn sample(
    state: SampleState,
    size: f64,
    points: Vec<Vec<f64>>,
) -> (AttractorSample, Vec<Vec<f64>>) {
    (
        AttractorSample {
            param: 0.0,
            state,
            size,
        },
        points,
    )
}

/// The rule on a pair of samples and the unstable orbit's points.
fn judge(
    before: &(AttractorSample, Vec<Vec<f64>>),
    after: &(AttractorSample, Vec<Vec<f64>>),
    orbit: &[Vec<f64>],
    o: &CrisisOptions,
) -> CrisisVerdict {
    let c = collision(&after.1, orbit, o);
    judge_crisis(&before.0, &after.0, c.as_ref(), o)
}

fn opts() -> CrisisOptions {
    CrisisOptions::default()
}

#[test]
fn boundary_and_interior_crises_are_told_by_the_state_before() {
    let after = sample(SampleState::Chaotic, 0.5, cloud(101, 0.005));
    let orbit = [vec![0.2501]];
    let regular = sample(SampleState::Regular, 0.01, vec![]);
    let chaotic = sample(SampleState::Chaotic, 0.01, vec![]);
    assert!(matches!(
        judge(&regular, &after, &orbit, &opts()),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        judge(&chaotic, &after, &orbit, &opts()),
        CrisisVerdict::InteriorCrisis { .. }
    ));
}

#[test]
fn not_settled_samples_give_no_reading() {
    let after = sample(SampleState::Chaotic, 0.5, cloud(101, 0.005));
    let orbit = [vec![0.25]];
    let unsettled = sample(SampleState::NotSettled, 0.01, vec![]);
    assert_eq!(
        judge(&unsettled, &after, &orbit, &opts()),
        CrisisVerdict::NotSettled
    );
    let regular_after = sample(SampleState::Regular, 0.5, cloud(101, 0.005));
    let before = sample(SampleState::Regular, 0.01, vec![]);
    assert_eq!(
        judge(&before, &regular_after, &orbit, &opts()),
        CrisisVerdict::NotSettled
    );
}

#[test]
fn the_size_ratio_threshold_on_both_sides() {
    let o = opts();
    let before_size = 0.1;
    let orbit = [vec![0.05]];
    let mk = |ratio: f64| {
        let after = sample(SampleState::Chaotic, before_size * ratio, cloud(101, 0.001));
        let before = sample(SampleState::Regular, before_size, vec![]);
        judge(&before, &after, &orbit, &o)
    };
    assert!(matches!(
        mk(o.size_ratio * (1.0 + DELTA)),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        mk(o.size_ratio * (1.0 - DELTA)),
        CrisisVerdict::GradualGrowth { .. }
    ));
}

#[test]
fn the_absolute_floor_on_both_sides() {
    // A ratio of 3 between sizes at the periodicity tolerance's level is noise: only an
    // increase above the floor counts (the 3.1e-7 → 9.0e-7 "growth" of issue 15).
    let o = opts();
    let orbit = [vec![0.0]];
    let mk = |increase: f64| {
        let before = sample(SampleState::Regular, increase / 2.0, vec![]);
        let size = increase * 1.5;
        let after = sample(SampleState::Chaotic, size, cloud(11, size / 10.0));
        judge(&before, &after, &orbit, &o)
    };
    assert!(matches!(
        mk(o.absolute_floor * (1.0 + DELTA)),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        mk(o.absolute_floor * (1.0 - DELTA)),
        CrisisVerdict::GradualGrowth { .. }
    ));
    let noise_before = sample(SampleState::Regular, 3.1e-7, vec![]);
    let noise_after = sample(SampleState::Chaotic, 9.0e-7, cloud(11, 9e-8));
    assert!(matches!(
        judge(&noise_before, &noise_after, &orbit, &o),
        CrisisVerdict::GradualGrowth { .. }
    ));
}

#[test]
fn the_contact_distance_on_both_sides() {
    let o = opts();
    let spacing = 0.005;
    let points = cloud(101, spacing);
    let contact = o.contact_factor * spacing;
    assert!((median_spacing(&points) - spacing).abs() < 1e-15);
    let before = sample(SampleState::Regular, 0.01, vec![]);
    let after = sample(SampleState::Chaotic, 0.5, points);
    // The orbit just beyond the cloud's end at 0.5, at a distance of contact (1 ± δ).
    let at = |d: f64| judge(&before, &after, &[vec![0.5 + d]], &o);
    assert!(matches!(
        at(contact * (1.0 - DELTA)),
        CrisisVerdict::BoundaryCrisis { .. }
    ));
    assert!(matches!(
        at(contact * (1.0 + DELTA)),
        CrisisVerdict::SuddenNoCollision {
            distance: Some(_),
            ..
        }
    ));
    // Without a continued unstable orbit a sudden change is no crisis.
    assert!(matches!(
        judge(&before, &after, &[], &o),
        CrisisVerdict::SuddenNoCollision { distance: None, .. }
    ));
}

#[test]
fn options_are_checked() {
    let bad = CrisisOptions {
        size_ratio: 1.0,
        ..opts()
    };
    assert!(
        bad.validate()
            .unwrap_err()
            .to_string()
            .contains("crisis_size_ratio")
    );
    let bad = CrisisOptions {
        absolute_floor: 0.0,
        ..opts()
    };
    assert!(bad.validate().is_err());
    assert!(opts().validate().is_ok());
}

/// Iterates of the logistic map x → r x (1 − x) from x0 after a transient; `None` once an
/// iterate leaves [0, 1] (the orbit escapes).
fn logistic(r: f64, n: usize) -> Option<Vec<Vec<f64>>> {
    let mut x: f64 = 0.3;
    let mut out = Vec::with_capacity(n);
    for k in 0..(n + 1000) {
        x = r * x * (1.0 - x);
        if !(0.0..=1.0).contains(&x) {
            return None;
        }
        if k >= 1000 {
            out.push(vec![x]);
        }
    }
    Some(out)
}

#[test]
fn logistic_map_attractor_collides_with_its_unstable_fixed_point_at_r_4() {
    // Below r = 4 the attractor is [r²(4 − r)/16, r/4], a distance r²(4 − r)/16 from the
    // unstable fixed point 0; at r = 4 it fills [0, 1] and touches it; above, orbits escape.
    let n = 4000;
    let unstable = [vec![0.0]];
    let contact = |pts: &[Vec<f64>]| CRISIS_CONTACT_FACTOR * median_spacing(pts);
    for r in [3.98, 3.99] {
        let pts = logistic(r, n).unwrap();
        let d = distance_to_orbit(&pts, &unstable);
        let lower_edge = r * r * (4.0 - r) / 16.0;
        assert!(
            d >= lower_edge * (1.0 - 1e-9),
            "r = {r}: {d} < {lower_edge}"
        );
        assert!(
            d > contact(&pts),
            "r = {r}: the attractor touches 0 before the crisis"
        );
    }
    let pts = logistic(4.0, n).unwrap();
    let d = distance_to_orbit(&pts, &unstable);
    assert!(
        d <= contact(&pts),
        "r = 4: distance {d} above contact {}",
        contact(&pts)
    );
    assert!(
        logistic(4.01, n).is_none(),
        "r = 4.01: the attractor should be gone"
    );
}
