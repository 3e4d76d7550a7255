//! `detect_period` on synthetic stroboscopic sequences whose period is known.
//!
//! The notation q = p/n (p impacts in n forcing periods) is that of Luo & Xie, the paper's
//! ref. [41]. The quasi-periodic case uses points on an invariant circle visited by a rigid
//! rotation with the golden-mean rotation number, whose closest returns come at the Fibonacci
//! numbers n = F_k with distance ≈ 2π/(√5·n) (Hurwitz's theorem; Khinchin, *Continued
//! Fractions*, 1964): never within a small tolerance for n ≤ n_max.

use std::f64::consts::PI;
use wheelrail_core::analysis::{MotionLabel, PeriodicityOptions, detect_period};

/// splitmix64 (Steele, Lea & Flood 2014): a small deterministic generator, uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−a, a].
    fn noise(&mut self, a: f64) -> f64 {
        a * (2.0 * self.uniform() - 1.0)
    }
}

const PERIOD: f64 = 2.0 * PI / 1.15;
const T0: f64 = 100.0 * PERIOD;

/// `k` stroboscopic points cycling through `n` distinct states (components of size ~1..3),
/// each perturbed by uniform noise of amplitude `noise`.
fn periodic_strobe(n: usize, k: usize, noise: f64, rng: &mut Rng) -> Vec<[f64; 4]> {
    let orbit: Vec<[f64; 4]> = (0..n)
        .map(|j| {
            let a = 2.0 * PI * j as f64 / n as f64;
            [
                1.0 + a.cos(),
                0.5 * a.sin(),
                -2.0 + 0.3 * j as f64,
                3.0 * (2.0 * a).cos(),
            ]
        })
        .collect();
    (0..k)
        .map(|i| {
            let s = orbit[i % n];
            [
                s[0] + rng.noise(noise),
                s[1] + rng.noise(noise),
                s[2] + rng.noise(noise),
                s[3] + rng.noise(noise),
            ]
        })
        .collect()
}

/// Impact times: in forcing period i (from T0) there are `counts[i % counts.len()]` impacts,
/// at phases strictly inside the period.
fn impacts(counts: &[usize], periods: usize) -> Vec<f64> {
    let mut t = Vec::new();
    for i in 0..periods {
        let c = counts[i % counts.len()];
        for j in 0..c {
            let phase = (j as f64 + 0.37) / (c as f64 + 0.5);
            t.push(T0 + (i as f64 + phase) * PERIOD);
        }
    }
    t
}

/// Largest |component| of a sequence, the scale of the relative tolerance.
fn scale(strobe: &[[f64; 4]]) -> f64 {
    strobe
        .iter()
        .flat_map(|s| s.iter())
        .fold(1.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn exactly_periodic_with_small_noise() {
    let opts = PeriodicityOptions::default();
    let mut rng = Rng(1);
    // (n, impacts in each forcing period of the orbit): p is their sum.
    let cases: [(usize, &[usize]); 5] = [
        (1, &[1]),
        (1, &[0]),
        (2, &[1, 0]),
        (3, &[2, 1, 0]),
        (9, &[1, 0, 1, 1, 0, 2, 0, 1, 1]),
    ];
    for (n, counts) in cases {
        let k = 300;
        // Noise of a third of `tol` (tol_abs = tol·scale ≥ tol): two points differ by at
        // most 2/3 of the tolerance.
        let noise = opts.tol / 3.0;
        let strobe = periodic_strobe(n, k, noise, &mut rng);
        let times = impacts(counts, k - 1);
        let r = detect_period(&strobe, T0, PERIOD, &times, opts);
        let p: usize = counts.iter().sum();
        assert_eq!(r.label, MotionLabel::Periodic, "n = {n}: {r:?}");
        assert_eq!((r.p, r.n), (p, n), "n = {n}: {r:?}");
        assert_eq!(r.q(), format!("{p}/{n}"));
        assert_eq!(r.points, k);
        assert!((r.tol_abs - opts.tol * scale(&strobe)).abs() < 1e-18);
        let m = r.mismatch.unwrap();
        assert!(m <= r.tol_abs && m > 0.0, "{r:?}");
        let expected_rate = times.len() as f64 / (k - 1) as f64;
        assert!((r.impacts_per_period - expected_rate).abs() < 1e-12);
    }
}

#[test]
fn smallest_period_is_reported() {
    // A 3-periodic sequence is also 6- and 9-periodic: n = 3 must come out.
    let mut rng = Rng(2);
    let strobe = periodic_strobe(3, 200, 0.0, &mut rng);
    let times = impacts(&[1, 1, 1], 199);
    let r = detect_period(&strobe, T0, PERIOD, &times, PeriodicityOptions::default());
    assert_eq!((r.p, r.n), (3, 3));
    assert_eq!(r.mismatch, Some(0.0));
}

#[test]
fn too_short_a_record_is_not_periodic_at_that_n() {
    // Every point must be compared once: 17 points cannot show n = 9.
    let mut rng = Rng(3);
    let strobe = periodic_strobe(9, 17, 0.0, &mut rng);
    let r = detect_period(&strobe, T0, PERIOD, &[], PeriodicityOptions::default());
    assert_eq!(r.label, MotionLabel::Aperiodic);
    let strobe = periodic_strobe(9, 18, 0.0, &mut rng);
    let r = detect_period(&strobe, T0, PERIOD, &[], PeriodicityOptions::default());
    assert_eq!((r.p, r.n), (0, 9));
}

#[test]
fn golden_mean_invariant_circle_is_aperiodic() {
    let rho = (5f64.sqrt() - 1.0) / 2.0;
    let strobe: Vec<[f64; 4]> = (0..2000)
        .map(|i| {
            let th = 2.0 * PI * rho * i as f64;
            // An ellipse in a plane of the 4-d state space, offset from the origin.
            [0.4 + 0.8 * th.cos(), 0.3 * th.sin(), 0.1 * th.cos(), -1.0]
        })
        .collect();
    let times = impacts(&[1], 1999);
    let opts = PeriodicityOptions::default();
    let r = detect_period(&strobe, T0, PERIOD, &times, opts);
    assert_eq!(r.label, MotionLabel::Aperiodic, "{r:?}");
    assert_eq!((r.p, r.n), (0, 0));
    assert_eq!(r.q(), "aperiodic");
    // Closest return within n ≤ 64 is at the Fibonacci number 55: |55ρ − 34| ≈ 0.0081 turn,
    // an angle of 0.051 rad, which moves the first component by up to 0.8·0.051.
    let m = r.mismatch.unwrap();
    assert!(m > 1e-2 && m < 0.1, "{r:?}");
}

#[test]
fn uniform_random_points_are_aperiodic() {
    let mut rng = Rng(4);
    let strobe: Vec<[f64; 4]> = (0..500)
        .map(|_| [rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform()])
        .collect();
    let times = impacts(&[1], 499);
    let r = detect_period(&strobe, T0, PERIOD, &times, PeriodicityOptions::default());
    assert_eq!(r.label, MotionLabel::Aperiodic, "{r:?}");
    assert!(r.mismatch.unwrap() > 0.1);
}

#[test]
fn noise_above_the_tolerance_is_aperiodic() {
    let opts = PeriodicityOptions::default();
    let mut rng = Rng(5);
    for n in [1, 2, 3, 9] {
        // Noise of 100 times the tolerance scale on a periodic orbit.
        let strobe = periodic_strobe(n, 300, 100.0 * opts.tol * 3.0, &mut rng);
        let times = impacts(&[1], 299);
        let r = detect_period(&strobe, T0, PERIOD, &times, opts);
        assert_eq!(r.label, MotionLabel::Aperiodic, "n = {n}: {r:?}");
        assert!(r.mismatch.unwrap() > r.tol_abs);
    }
    // The same sequences pass with a looser tolerance.
    let loose = PeriodicityOptions { tol: 1e-3, ..opts };
    let strobe = periodic_strobe(2, 300, 100.0 * opts.tol * 3.0, &mut rng);
    let r = detect_period(&strobe, T0, PERIOD, &impacts(&[1], 299), loose);
    assert_eq!((r.p, r.n), (2, 2));
}

#[test]
fn differing_impact_counts_are_not_accepted() {
    let opts = PeriodicityOptions::default();
    let mut rng = Rng(6);
    let k = 101;
    let strobe = periodic_strobe(2, k, 0.0, &mut rng);
    // 2-periodic states, but one block of two periods has an extra impact: no n works.
    let mut times = impacts(&[1, 0], k - 1);
    times.push(T0 + 40.5 * PERIOD);
    times.sort_by(f64::total_cmp);
    let r = detect_period(&strobe, T0, PERIOD, &times, opts);
    assert_ne!(r.n, 2, "{r:?}");
    assert_eq!(r.label, MotionLabel::Aperiodic, "{r:?}");
    // The states do match at n = 2: the mismatch reported is below the tolerance even so.
    assert!(r.mismatch.unwrap() <= r.tol_abs);

    // Counts alternating 1, 2 between the blocks of two periods: rejected at n = 2. (The
    // states are also 4-periodic and blocks of four periods hold 3 impacts each, so the
    // present detect_period goes on to report 3/4; not asserted here, as it is debatable.)
    let times = impacts(&[1, 0, 1, 1], k - 1);
    let r = detect_period(&strobe, T0, PERIOD, &times, opts);
    assert_ne!(r.n, 2, "{r:?}");
}

#[test]
fn non_finite_points_never_match() {
    let opts = PeriodicityOptions::default();
    let strobe = vec![[f64::NAN; 4]; 40];
    let r = detect_period(&strobe, T0, PERIOD, &[], opts);
    assert_eq!(r.label, MotionLabel::Aperiodic, "{r:?}");
    // A drifting sequence with NaN in every other point is not periodic either.
    let strobe: Vec<[f64; 4]> = (0..40)
        .map(|i| {
            if i % 2 == 0 {
                [f64::NAN; 4]
            } else {
                [i as f64, 0.0, 0.0, 0.0]
            }
        })
        .collect();
    let r = detect_period(&strobe, T0, PERIOD, &[], opts);
    assert_eq!(r.label, MotionLabel::Aperiodic, "{r:?}");
}

#[test]
fn an_extra_impact_after_the_last_full_block_is_seen() {
    // 2-periodic states, one impact every second period, and one extra impact in the final
    // (incomplete) two-period window: every window of two periods must agree, so n = 2 is
    // rejected.
    let opts = PeriodicityOptions::default();
    let mut rng = Rng(9);
    let k = 22; // 21 periods: blocks of two leave the last period out.
    let strobe = periodic_strobe(2, k, 0.0, &mut rng);
    let mut times = impacts(&[1, 0], k - 1);
    times.push(T0 + 20.5 * PERIOD);
    times.sort_by(f64::total_cmp);
    let r = detect_period(&strobe, T0, PERIOD, &times, opts);
    assert_ne!((r.p, r.n), (1, 2), "{r:?}");
}
