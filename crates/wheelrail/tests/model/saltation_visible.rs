//! The saltation correction where it is visible on the wheel-rail model, so that dropping
//! the saltation matrices (or getting them wrong) fails here (issue 15 item 8):
//! - the rigid law (x1' → −r x1' at x1 = b): each impact's saltation matrix has det r², so
//!   det Φ = r^(2p) exp(−T n (2ζ + 2ζ(1 + μc2)/μm)) (known-values.md, rigid impacts; tr Df
//!   of the free mode); without saltation det Φ would miss the factor r^(2p) = 0.64^p;
//! - the one-sided law with a contact damper 80 times the paper's (μc3 = 3.12, so the
//!   damping force jumps by 2ζμc3 x1' = 0.08 x1' at each touch) and a soft rail (μk3 = 5):
//!   the variational monodromy against central differences of the stroboscopic map, and its
//!   multipliers against the differences' multipliers. The rail must be soft: with the
//!   paper's μk3 = 34125 a contact lasts a half-turn of the fast contact oscillation, over
//!   which the flow is nearly −I in (x1, x1'), and the entry and exit saltations
//!   I ∓ 2ζμc3 e₂e₁ᵀ cancel to first order (dropping them passed every test at μk3 = 34125,
//!   μc3 = 3.12; tried 2026-12-19).

// Index loops mirror the component-wise formulas.
#![allow(clippy::needless_range_loop)]

use crate::common::map_options;
use wheelrail::model::{ContactLaw, WheelRail, WheelRailParams};
use wheelrail::run::{RunSpec, simulate};
use wheelrail::stability::{MapOptions, floquet_multipliers, stroboscopic_map};
use wheelrail::system::CrossingDirection;

fn end_of_run(params: WheelRailParams, contact: ContactLaw) -> [f64; 4] {
    let spec = RunSpec {
        params,
        contact,
        transient_periods: 300,
        record_periods: 5,
        ..RunSpec::default()
    };
    simulate(&spec).unwrap().final_state
}

fn fd_monodromy(sys: &WheelRail, x: [f64; 4], h: f64, o: &MapOptions) -> [[f64; 4]; 4] {
    let mut out = [[0.0; 4]; 4];
    for j in 0..4 {
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let p = stroboscopic_map(sys, xp, 0.0, 1, None, o).unwrap();
        let m = stroboscopic_map(sys, xm, 0.0, 1, None, o).unwrap();
        for i in 0..4 {
            out[i][j] = (p.coords[i] - m.coords[i]) / (2.0 * h);
        }
    }
    out
}

fn relative_difference(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> f64 {
    let d = (0..16).fold(0.0f64, |m, k| {
        m.max((a[k / 4][k % 4] - b[k / 4][k % 4]).abs())
    });
    let s = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    d / s
}

/// Multipliers sorted by modulus, as (re, im).
fn multipliers(j: &[[f64; 4]; 4]) -> Vec<(f64, f64)> {
    let mut m: Vec<(f64, f64)> = floquet_multipliers(j)
        .unwrap()
        .multipliers
        .iter()
        .map(|m| (m.re, m.im))
        .collect();
    m.sort_by(|a, b| {
        (a.0.hypot(a.1), a.1)
            .partial_cmp(&(b.0.hypot(b.1), b.1))
            .unwrap()
    });
    m
}

#[test]
fn rigid_impacts_carry_det_r_squared_into_the_monodromy() {
    let params = WheelRailParams::paper();
    let x = end_of_run(params, ContactLaw::Rigid);
    let sys = WheelRail::new(params, ContactLaw::Rigid).unwrap();
    let o = map_options(1e-12);
    let image = stroboscopic_map(&sys, x, 0.0, 1, None, &o).unwrap();
    let impacts = image
        .crossings
        .iter()
        .filter(|c| c.direction == CrossingDirection::Rising)
        .count() as i32;
    assert!(impacts >= 1, "the rigid law impacts within the period");
    let r = params.restitution;
    let period = std::f64::consts::TAU / params.omega;
    let free = 2.0 * params.zeta + 2.0 * params.zeta * (1.0 + params.mu_c2) / params.mu_m;
    let closed = r.powi(2 * impacts) * (-period * free).exp();
    let det = wheelrail::tangent::determinant(&image.jacobian);
    assert!(
        ((det - closed) / closed).abs() < 1e-8,
        "{impacts} impacts: det Φ = {det:e} vs r^2p exp(−T tr) = {closed:e}"
    );
    // Far from what the flow alone would give: the saltation is visible.
    assert!(((det - (-period * free).exp()) / closed).abs() > 0.5);
    // And the whole matrix agrees with central differences of the map.
    let fd = fd_monodromy(&sys, x, 1e-6, &o);
    let err = relative_difference(&image.jacobian, &fd);
    assert!(err < 1e-5, "rigid law: relative difference {err:e}");
}

#[test]
fn a_strong_contact_damper_jump_is_in_the_multipliers() {
    let params = WheelRailParams {
        mu_c3: 3.12,
        mu_k3: 5.0,
        ..WheelRailParams::paper()
    };
    let x = end_of_run(params, ContactLaw::OneSided);
    let sys = WheelRail::new(params, ContactLaw::OneSided).unwrap();
    let o = map_options(1e-12);
    let image = stroboscopic_map(&sys, x, 0.0, 1, None, &o).unwrap();
    assert!(
        image.impacts >= 1,
        "the wheel touches the rail within the period"
    );
    let fd = fd_monodromy(&sys, x, 1e-6, &o);
    let err = relative_difference(&image.jacobian, &fd);
    assert!(err < 1e-5, "relative difference {err:e}");
    let (a, b) = (multipliers(&image.jacobian), multipliers(&fd));
    for (m, f) in a.iter().zip(&b) {
        let d = (m.0 - f.0).hypot(m.1 - f.1);
        assert!(d < 1e-5, "multiplier {m:?} vs central differences {f:?}");
    }
}
