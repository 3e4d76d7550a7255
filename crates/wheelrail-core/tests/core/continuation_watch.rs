//! The continuation's watch (`continue_orbit_watched`, what the explorer's progress and Stop
//! use): a watch that never stops gives the plain continuation bit for bit and sees every
//! point once, in order; a watch that stops after k points leaves exactly the first k points
//! of the full branch and ends it `Stopped` at the last one's parameter.

use wheelrail_core::reference::{BouncingBall, BouncingBallParam};
use wheelrail_core::stability::{
    BranchEnd, BranchSpec, ContinuationOptions, MapOptions, continue_orbit, continue_orbit_watched,
};

fn setup() -> (BouncingBall, [f64; 2], BranchSpec<BouncingBallParam>) {
    // The period-1 orbit of the bouncing ball at e = 0.5, continued in Γ up to 1.7.
    let ball = BouncingBall {
        gamma: 1.2,
        restitution: 0.5,
    };
    let phi = ball.period1_phase().unwrap();
    let pi = std::f64::consts::PI;
    let spec = BranchSpec {
        param: BouncingBallParam::Gamma,
        from: 1.2,
        to: 1.7,
        phase: phi + 1.0,
        periods: 1,
    };
    let start = [ball.table(phi) + pi - 0.5, pi - 1.0];
    (ball, start, spec)
}

#[test]
fn a_watch_that_never_stops_changes_nothing_and_sees_every_point() {
    let (ball, start, spec) = setup();
    let (opts, map) = (ContinuationOptions::default(), MapOptions::default());
    let plain = continue_orbit(&ball, start, &spec, &opts, &map).unwrap();
    let seen = std::cell::RefCell::new(Vec::new());
    let watched = continue_orbit_watched(&ball, start, &spec, &opts, &map, &|p| {
        seen.borrow_mut().push(p.param);
        true
    })
    .unwrap();
    assert_eq!(watched, plain);
    assert!(
        matches!(plain.end, BranchEnd::Bound { .. }),
        "{:?}",
        plain.end
    );
    let params: Vec<f64> = plain.points.iter().map(|p| p.param).collect();
    assert_eq!(
        *seen.borrow(),
        params,
        "every point once, the last on the bound too"
    );
}

#[test]
fn a_watch_that_stops_after_k_points_keeps_the_first_k() {
    let (ball, start, spec) = setup();
    let (opts, map) = (ContinuationOptions::default(), MapOptions::default());
    let plain = continue_orbit(&ball, start, &spec, &opts, &map).unwrap();
    assert!(plain.points.len() > 6);
    for k in [1, 2, 5] {
        let count = std::cell::Cell::new(0);
        let stopped = continue_orbit_watched(&ball, start, &spec, &opts, &map, &|_| {
            count.set(count.get() + 1);
            count.get() < k
        })
        .unwrap();
        assert_eq!(stopped.points.len(), k);
        assert_eq!(stopped.points[..], plain.points[..k]);
        assert_eq!(
            stopped.end,
            BranchEnd::Stopped {
                param: plain.points[k - 1].param
            }
        );
    }
}
