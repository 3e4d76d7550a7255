//! The two-orbit largest Lyapunov exponent against known values (known-values.md).

use wheelrail_core::analysis::lyapunov::{LyapunovOptions, largest_exponent};
use wheelrail_core::reference::Duffing;
use wheelrail_core::{SolverOptions, Tolerances};

/// Forced Duffing x'' + 0.2x' − x + x³ = 0.3 cos t: λ1 ∈ (0.14, 0.18) (ChaosTools.jl's
/// continuous-time Lyapunov tests).
#[test]
fn duffing_largest_exponent() {
    let sys = Duffing::chaotic();
    let solver = SolverOptions {
        tol: Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
        },
        ..SolverOptions::default()
    };
    let opts = LyapunovOptions {
        d0: 1e-7,
        interval: std::f64::consts::TAU,
        intervals: 3000,
        settle_intervals: 50,
    };
    let est = largest_exponent(&sys, 0.0, [0.1, 0.0], solver, opts).unwrap();
    assert!(
        est.exponent > 0.14 && est.exponent < 0.18,
        "λ1 = {} (halves {} / {})",
        est.exponent,
        est.first_half,
        est.second_half
    );
}
