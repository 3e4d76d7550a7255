//! The Lyapunov spectrum's default error control (the tangent columns included) against
//! the exponents of a stable fixed point, which are the real parts of the Jacobian's
//! eigenvalues there (the Oseledets splitting of a hyperbolic sink: a trajectory that
//! settles on it has the linearisation's exponents).

use nalgebra::Matrix3;
use wheelrail_core::analysis::lyapunov_spectrum::{
    LyapunovSpectrum, SPECTRUM_ERROR_CONTROL, SpectrumOptions, lyapunov_spectrum,
};
use wheelrail_core::integrate::Method;
use wheelrail_core::reference::Lorenz;
use wheelrail_core::system::PiecewiseSmooth;
use wheelrail_core::tangent::{TangentDim, TangentErrorControl};
use wheelrail_core::{SolverOptions, Tolerances};

fn lorenz_20() -> Lorenz {
    Lorenz {
        sigma: 10.0,
        rho: 20.0,
        beta: 8.0 / 3.0,
    }
}

/// Re eig J at the fixed point C+ = (√(β(ρ−1)), √(β(ρ−1)), ρ − 1), largest first.
fn fixed_point_exponents(l: &Lorenz) -> ([f64; 3], [f64; 3]) {
    let x = (l.beta * (l.rho - 1.0)).sqrt();
    let c = [x, x, l.rho - 1.0];
    let j = Matrix3::new(
        -l.sigma,
        l.sigma,
        0.0,
        l.rho - c[2],
        -1.0,
        -c[0],
        c[1],
        c[0],
        -l.beta,
    );
    let mut re: Vec<f64> = j.complex_eigenvalues().iter().map(|z| z.re).collect();
    re.sort_by(|a, b| b.total_cmp(a));
    ([re[0], re[1], re[2]], c)
}

fn spectrum(control: TangentErrorControl) -> LyapunovSpectrum {
    let l = lorenz_20();
    let (_, c) = fixed_point_exponents(&l);
    let mut opts = SpectrumOptions::new(1.0, 4000, 50);
    opts.tangent.error_control = control;
    let solver = SolverOptions {
        tol: Tolerances {
            rtol: 1e-10,
            atol: 1e-13,
        },
        ..SolverOptions::default()
    };
    // Start 1e-3 off the sink: the state settles within the settling intervals, and the
    // state-only step control would then lengthen the steps until the −13.36 direction is
    // integrated wrongly.
    let y0 = [c[0] + 1e-3, c[1], c[2]];
    lyapunov_spectrum(&l, 0.0, y0, solver, &opts).unwrap()
}

/// Lorenz σ = 10, ρ = 20, β = 8/3 settles on the stable focus C+: its spectrum is
/// Re eig J(C+) = −0.15479 (×2), −13.35708 (the characteristic polynomial
/// λ³ + (σ + β + 1)λ² + β(σ + ρ)λ + 2σβ(ρ − 1), Sparrow, *The Lorenz equations*, 1982,
/// §1.2), and the sum is exactly −(σ + 1 + β).
#[test]
fn lorenz_sink_spectrum_is_the_real_parts_of_the_jacobian_eigenvalues() {
    let l = lorenz_20();
    let (expected, _) = fixed_point_exponents(&l);
    // The closed form's values, as the issue states them.
    assert!((expected[0] + 0.15479).abs() < 1e-5 && (expected[1] + 0.15479).abs() < 1e-5);
    assert!((expected[2] + 13.35708).abs() < 1e-5);
    assert_eq!(SPECTRUM_ERROR_CONTROL, TangentErrorControl::Full);
    let s = spectrum(SPECTRUM_ERROR_CONTROL);
    eprintln!(
        "Lorenz ρ = 20, full error control: {:?}, sum {}, {:?}",
        s.exponents,
        s.sum(),
        s.stats
    );
    for (i, (got, want)) in s.exponents.iter().zip(expected).enumerate() {
        assert!((got - want).abs() < 1e-3, "λ{} = {got} vs {want}", i + 1);
    }
    let exact = -(l.sigma + 1.0 + l.beta);
    assert!(
        (s.sum() - exact).abs() < 1e-6,
        "Σλ = {} vs {exact}",
        s.sum()
    );
    assert!((s.liouville_sum() - exact).abs() < 1e-9);
}

/// The state-only control, kept as an option, is what the default replaced: it is cheaper
/// and misses λ3 at the sink. Printed for the cost comparison of BENCHMARKS.md (run with
/// `--nocapture`); asserted only in what the fault was: the full control does more work.
#[test]
fn state_only_error_control_is_cheaper_and_reported() {
    let full = spectrum(TangentErrorControl::Full);
    let state = spectrum(TangentErrorControl::StateOnly);
    eprintln!(
        "Lorenz ρ = 20 over {} time units: full {:?} ({} RHS evaluations, {} steps); \
         state-only {:?} ({} RHS evaluations, {} steps)",
        full.time,
        full.exponents,
        full.stats.rhs_evals,
        full.stats.accepted_steps,
        state.exponents,
        state.stats.rhs_evals,
        state.stats.accepted_steps
    );
    assert!(full.stats.accepted_steps > state.stats.accepted_steps);
    assert!(full.stats.rhs_evals > 0 && state.stats.rhs_evals > 0);
}

/// The same Lorenz sink through the L-stable Rosenbrock method (its tangent run had no test):
/// Rodas4 steps the tangent system with the Jacobian of the whole tangent vector field, so a
/// wrong Jacobian of the tangent columns would show here as wrong λ2, λ3.
#[test]
fn rodas4_lorenz_sink_spectrum_is_the_real_parts_of_the_jacobian_eigenvalues() {
    let l = lorenz_20();
    let (expected, c) = fixed_point_exponents(&l);
    let opts = SpectrumOptions::new(1.0, 600, 50);
    let solver = SolverOptions {
        method: Method::Rodas4,
        tol: Tolerances {
            rtol: 1e-7,
            atol: 1e-10,
        },
        ..SolverOptions::default()
    };
    let y0 = [c[0] + 1e-3, c[1], c[2]];
    let s = lyapunov_spectrum(&l, 0.0, y0, solver, &opts).unwrap();
    eprintln!(
        "Lorenz ρ = 20, Rodas4: {:?}, sum {}, {:?}",
        s.exponents,
        s.sum(),
        s.stats
    );
    assert!(
        s.stats.lu_decompositions > 0,
        "Rodas4 was not used: {:?}",
        s.stats
    );
    for (i, (got, want)) in s.exponents.iter().zip(expected).enumerate() {
        assert!((got - want).abs() < 1e-3, "λ{} = {got} vs {want}", i + 1);
    }
    // The sum is set by the tangent columns' integration error, about rtol·|Σλ| = 1.4e-6.
    let exact = -(l.sigma + 1.0 + l.beta);
    assert!(
        (s.sum() - exact).abs() < 1e-5,
        "Σλ = {} vs {exact}",
        s.sum()
    );
}

/// y' = A y with A = [[−1, 1], [0, −200]] (non-normal, stiffness ratio 200): the exponents
/// of a linear autonomous system are the real parts of A's eigenvalues, −1 and −200, and
/// their sum is tr A (Oseledets; for a triangular A the QR method's R diagonal converges to
/// e^{λᵢ Δt} per interval once the frame has aligned). Through Rodas4 and DOP853 alike.
#[derive(Clone)]
struct StiffLinear;

impl PiecewiseSmooth<2> for StiffLinear {
    type Mode = ();
    fn initial_mode(&self, _t: f64, _y: &[f64; 2]) {}
    fn rhs(&self, _mode: (), _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        dy[0] = -y[0] + y[1];
        dy[1] = -200.0 * y[1];
    }
    fn jacobian(&self, _mode: (), _t: f64, _y: &[f64; 2], jac: &mut [[f64; 2]; 2]) {
        *jac = [[-1.0, 1.0], [0.0, -200.0]];
    }
    fn rhs_time_derivative(&self, _m: (), _t: f64, _y: &[f64; 2], _dt: f64, out: &mut [f64; 2]) {
        *out = [0.0; 2];
    }
}

impl TangentDim<2, 8> for StiffLinear {
    const MODE_CONSTANT_TRACE: bool = true;
}

#[test]
fn stiff_linear_exponents_are_the_eigenvalues_under_rodas4_and_dop853() {
    // Renormalised every 0.01 (the −200 direction shrinks by e^{−2} in between), after 2
    // time units of settling (the frame aligns like e^{−199 t}).
    let opts = SpectrumOptions::new(0.01, 500, 200);
    for method in [Method::Rodas4, Method::Dop853] {
        let solver = SolverOptions {
            method,
            tol: Tolerances {
                rtol: 1e-9,
                atol: 1e-14,
            },
            ..SolverOptions::default()
        };
        let s = lyapunov_spectrum(&StiffLinear, 0.0, [1.0, 1.0], solver, &opts).unwrap();
        eprintln!("{method:?}: {:?}, {:?}", s.exponents, s.stats);
        assert!(
            (s.exponents[0] + 1.0).abs() < 1e-4,
            "{method:?}: λ1 = {}",
            s.exponents[0]
        );
        assert!(
            (s.exponents[1] + 200.0).abs() < 2e-2,
            "{method:?}: λ2 = {}",
            s.exponents[1]
        );
        assert!(
            (s.sum() + 201.0).abs() < 2e-2,
            "{method:?}: Σλ = {}",
            s.sum()
        );
    }
}
