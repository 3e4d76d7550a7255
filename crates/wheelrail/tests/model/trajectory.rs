//! The resolved trajectory of a run (for phase planes) and the contact mode of the uniform
//! samples.

use wheelrail::ContactLaw;
use wheelrail::ContactMode;
use wheelrail::run::{RunSpec, TrajectoryRequest, simulate, simulate_with_trajectory};

fn spec(contact: ContactLaw) -> RunSpec {
    let mut s = RunSpec {
        transient_periods: 100,
        record_periods: 6,
        contact,
        ..RunSpec::default()
    };
    s.sample_dt = Some(s.default_sample_dt());
    s
}

/// Every impact of the tail is a sample of the trajectory (on the rail, x1 = b), the
/// contact phase after it is sampled by more points than the uniform grid gives it, and the
/// samples are in time order.
#[test]
fn trajectory_holds_every_crossing_and_resolves_the_contact() {
    let s = spec(ContactLaw::OneSided);
    let dt = s.default_sample_dt();
    let out = simulate_with_trajectory(
        &s,
        TrajectoryRequest {
            last_periods: 4,
            dt,
        },
    )
    .unwrap();
    let from = out.final_time - 4.0 * out.period;
    let tr = &out.trajectory;
    assert!(tr.first().unwrap().t >= from - 1e-9 && tr.first().unwrap().t <= from + 1e-9);
    assert!(tr.last().unwrap().t >= out.final_time - dt - 1e-9);
    assert!(tr.windows(2).all(|w| w[0].t <= w[1].t));
    let b = s.params.b;
    let impacts: Vec<f64> = out
        .impacts
        .iter()
        .map(|p| p.t)
        .filter(|&t| t >= from)
        .collect();
    assert!(impacts.len() >= 4, "{impacts:?}");
    for t in &impacts {
        // The crossing point ends the free segment and starts the contact one.
        let at: Vec<_> = tr.iter().filter(|p| p.t == *t).collect();
        assert_eq!(at.len(), 2, "impact at {t}: {at:?}");
        assert_eq!(at[0].mode, ContactMode::Free);
        assert_eq!(at[1].mode, ContactMode::Contact);
        assert!((at[0].state[0] - b).abs() < 1e-9 * b.max(1.0));
        // The contact phase that follows is resolved by several samples, although it is
        // much shorter than the uniform step.
        let contact: Vec<_> = tr
            .iter()
            .skip_while(|p| p.t < *t || p.mode != ContactMode::Contact)
            .take_while(|p| p.mode == ContactMode::Contact)
            .collect();
        let duration = contact.last().unwrap().t - contact[0].t;
        assert!(duration < dt, "contact of {duration} vs dt {dt}");
        assert!(contact.len() >= 4, "{} samples in contact", contact.len());
        assert!(contact.iter().all(|p| p.state[0] >= b - 1e-9));
    }
    assert!(
        tr.iter().all(|p| !p.after_reset),
        "no resets in the one-sided law"
    );
}

/// With the rigid law each impact resets the velocity: the sample after it is marked, so
/// no line joins the states before and after the jump.
#[test]
fn rigid_impacts_mark_the_jump() {
    let s = RunSpec {
        params: wheelrail::WheelRailParams {
            restitution: 0.8,
            ..wheelrail::WheelRailParams::paper()
        },
        ..spec(ContactLaw::Rigid)
    };
    let out = simulate_with_trajectory(
        &s,
        TrajectoryRequest {
            last_periods: 3,
            dt: s.default_sample_dt(),
        },
    )
    .unwrap();
    let from = out.final_time - 3.0 * out.period;
    let impacts = out.impacts.iter().filter(|p| p.t > from).count();
    let marked: Vec<_> = out.trajectory.iter().filter(|p| p.after_reset).collect();
    assert!(impacts > 0);
    assert_eq!(marked.len(), impacts);
    for m in marked {
        // After the reset the wheelset moves up (x1' < 0) from the stop.
        assert!(m.state[1] < 0.0, "{m:?}");
    }
}

/// The mode of each uniform sample is the side of the rail it lies on.
#[test]
fn sample_modes_follow_the_contact() {
    let s = spec(ContactLaw::OneSided);
    let out = simulate(&s).unwrap();
    assert_eq!(out.samples.len(), out.sample_modes.len());
    assert!(out.trajectory.is_empty());
    let b = s.params.b;
    let mut contact = 0;
    for ((_, y), m) in out.samples.iter().zip(&out.sample_modes) {
        let expected = if y[0] > b {
            ContactMode::Contact
        } else {
            ContactMode::Free
        };
        if (y[0] - b).abs() > 1e-9 {
            assert_eq!(*m, expected, "{y:?}");
        }
        contact += usize::from(*m == ContactMode::Contact);
    }
    assert!(contact < out.samples.len());
}
