//! Piecewise-smooth dynamical systems: a vector field per mode, switching surfaces, and what
//! happens when the flow crosses one of them.
//!
//! The integrator ([`crate::integrate`]) locates every crossing of every surface and asks the
//! system what to do there: record it, switch the vector field (a Filippov-type
//! discontinuity with continuous state, like the one-sided wheel-rail contact), or apply a
//! reset map (a rigid impact with Newton restitution). This follows the hybrid-system form of
//! di Bernardo, Budd, Champneys & Kowalczyk, *Piecewise-smooth Dynamical Systems* (2008), §2.

use std::fmt::Debug;

/// Direction of a crossing of a surface `g(t, y) = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CrossingDirection {
    /// `g` goes from negative to positive.
    Rising,
    /// `g` goes from positive to negative.
    Falling,
}

/// What the flow does at a located crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CrossingAction<M, const N: usize> {
    /// Nothing changes; the crossing is only reported (a Poincaré section, or a contact law
    /// without a switch).
    Record,
    /// The vector field switches to another mode; the state is continuous.
    Switch(M),
    /// The state jumps (for example a velocity reversal at a rigid stop) and the mode becomes
    /// `mode`.
    Reset {
        /// Mode after the reset.
        mode: M,
        /// State after the reset.
        state: [f64; N],
    },
}

/// A piecewise-smooth system `y' = f_m(t, y)` with `N` state variables, modes `m`, and
/// switching surfaces `g_k(t, y) = 0`.
///
/// Implementations are immutable and `Sync`, so that one model can serve many integrations
/// at once (a parallel sweep).
pub trait PiecewiseSmooth<const N: usize>: Sync {
    /// The mode type: which smooth vector field is active. Use `()` for smooth systems.
    type Mode: Copy + PartialEq + Debug + Send + Sync;

    /// The mode in which a trajectory starting at `(t, y)` begins.
    fn initial_mode(&self, t: f64, y: &[f64; N]) -> Self::Mode;

    /// The vector field of `mode` at `(t, y)`, written into `dy`.
    fn rhs(&self, mode: Self::Mode, t: f64, y: &[f64; N], dy: &mut [f64; N]);

    /// Number of switching surfaces.
    fn surface_count(&self) -> usize {
        0
    }

    /// Value of surface function `k` at `(t, y)`.
    fn surface_value(&self, _k: usize, _t: f64, _y: &[f64; N]) -> f64 {
        0.0
    }

    /// Total time derivative of surface function `k` along `y' = dy`:
    /// `∂g/∂t + ∇g · dy`.
    fn surface_rate(&self, _k: usize, _t: f64, _y: &[f64; N], _dy: &[f64; N]) -> f64 {
        0.0
    }

    /// What happens when the flow crosses surface `k` in direction `direction` at `(t, y)`
    /// while in `mode`.
    fn on_crossing(
        &self,
        _k: usize,
        _direction: CrossingDirection,
        _mode: Self::Mode,
        _t: f64,
        _y: &[f64; N],
    ) -> CrossingAction<Self::Mode, N> {
        CrossingAction::Record
    }
}

/// A user-given hyperplane `normal · y = offset`, watched by the integrator as an extra
/// surface that never changes the dynamics (a general Poincaré section).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hyperplane<const N: usize> {
    /// Normal vector.
    pub normal: [f64; N],
    /// Offset.
    pub offset: f64,
}

impl<const N: usize> Hyperplane<N> {
    /// `normal · y - offset`.
    pub fn value(&self, y: &[f64; N]) -> f64 {
        dot(&self.normal, y) - self.offset
    }

    /// `normal · dy`.
    pub fn rate(&self, dy: &[f64; N]) -> f64 {
        dot(&self.normal, dy)
    }
}

fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
