//! The harmonically forced linear impact oscillator x'' + c x' + k x = A cos ωt with a rigid
//! stop at x = d (known-values.md): the non-impacting period-1 orbit grazes the stop at
//! A_gr(ω) = d·sqrt((k − ω²)² + (cω)²).

use crate::common::{Crossings, tolerant};
use wheelrail_core::reference::ImpactOscillator;
use wheelrail_core::{Method, Solver};

fn oscillator(omega: f64, amplitude: f64) -> ImpactOscillator {
    ImpactOscillator {
        c: 0.1,
        k: 1.0,
        amplitude,
        omega,
        stop: 1.0,
        restitution: 0.8,
    }
}

#[test]
fn grazing_amplitudes_match_published_values() {
    for (omega, a_gr) in [
        (0.5, 0.751665),
        (1.0, 0.1),
        (1.5, 1.258968),
        (2.0, 3.006659),
    ] {
        let got = oscillator(omega, 0.0).grazing_amplitude();
        assert!((got - a_gr).abs() < 1e-6, "ω = {omega}: {got} vs {a_gr}");
    }
}

/// Started on the non-impacting periodic orbit x = X cos(ωt − φ),
/// X = A / sqrt((k − ω²)² + (cω)²), tan φ = cω/(k − ω²): below the grazing amplitude it
/// never reaches the stop; above it, it impacts. (From rest the answer can differ: at
/// ω = 1.5 an impacting orbit coexists below grazing, so the transient decides.)
#[test]
fn impacts_start_at_the_grazing_amplitude() {
    for omega in [0.5, 1.0, 1.5, 2.0] {
        let a_gr = oscillator(omega, 0.0).grazing_amplitude();
        for (factor, expect_impacts) in [(0.98, false), (1.02, true)] {
            let sys = oscillator(omega, factor * a_gr);
            let (k, c) = (sys.k, sys.c);
            let x_amp = sys.amplitude / ((k - omega * omega).powi(2) + (c * omega).powi(2)).sqrt();
            let phi = (c * omega).atan2(k - omega * omega);
            let y0 = [x_amp * phi.cos(), x_amp * omega * phi.sin()];
            let mut s = Solver::new(&sys, 0.0, y0, tolerant(Method::Dp5, 1e-10)).unwrap();
            let mut rec = Crossings::default();
            s.integrate_to(20.0 * std::f64::consts::TAU / omega, &mut rec)
                .unwrap();
            assert_eq!(
                !rec.all.is_empty(),
                expect_impacts,
                "ω = {omega}, A = {factor}·A_gr: {} impacts",
                rec.all.len()
            );
        }
    }
}
