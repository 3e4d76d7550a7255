//! The uncertainty of a located bifurcation point, from two map tolerances.
//!
//! The location's bracket (the width of the final Illinois or bisection interval) says how
//! finely the test function's sign change was pinned down on the computed branch, not how
//! far the computed branch lies from the true one. The error that dominates is the
//! integration error of the Poincaré map, which moves the whole branch and its test
//! functions. So every located point is located a second time, between the same two branch
//! points, with the map's integration tolerances tightened by [`TIGHTENING`] (rtol and atol
//! × 1/100, rtol floored at [`MIN_RTOL`]); the corrector's tolerance is kept. The stated
//! uncertainty is
//!
//! `uncertainty = max(SAFETY · |p_tight − p|, bracket)`, with [`SAFETY`] = 2,
//!
//! where `p` is the value located at the given tolerance (the one reported) and `p_tight`
//! the relocated one. For a method whose error scales at least linearly with the tolerance
//! the tight location's error is at most about 1/100 of the loose one's, so the difference
//! estimates the reported value's error to about 1 %; the factor 2 covers the departures
//! from that scaling seen on the impact oscillator's grazing (the true error was up to
//! 1.012 times the difference, `tests/core/located_uncertainty.rs`). The estimate is `None`
//! when the relocation fails (the tight corrector does not converge, or the sign change is
//! not found again), and the point then carries only its bracket. A branch that ends at a
//! rigid grazing is relocated the same way: two of its last points are corrected again at
//! the tight tolerance and the touch distance extrapolated from them (the last two whose
//! tight orbits still miss the surface on the same side, among the last
//! [`GRAZING_END_POINTS`]: a point within the loose map's error of the surface may touch it
//! at the tight tolerance).
//!
//! Two-parameter curve points ([`super::two_param`]) carry the same uncertainty in the first
//! parameter: each is corrected again at its second parameter with the tightened map, and
//! the shift of the first parameter is stated by the same rule, with the corrector's
//! tolerance in place of the bracket.
//!
//! Cost: each located point costs one more location at the tight tolerance (about
//! 100^(1/8) ≈ 1.8 times the integration work per map evaluation for DOP853).

use super::StabilityError;
use super::arclength::Evaluated;
use super::continuation::{BifurcationKind, BranchPoint, OrbitData, Tracer, extrapolate_grazing};
use super::map::MapOptions;
use super::orbit::find_orbit;
use crate::system::Forced;
use crate::tangent::TangentDim;

/// The factor applied to the map's rtol and atol for the relocation.
pub const TIGHTENING: f64 = 0.01;

/// The factor on the shift between the two locations.
pub const SAFETY: f64 = 2.0;

/// How many of a branch's last points the relocation of an end at a grazing may use.
pub const GRAZING_END_POINTS: usize = 6;

/// The smallest rtol of the relocation (the integrator's own floor,
/// [`crate::Tolerances::validate`]).
pub const MIN_RTOL: f64 = 1e-15;

type Eval<S, const N: usize> = Evaluated<OrbitData<S, N>>;

/// The map's options with its rtol and atol tightened by [`TIGHTENING`] (rtol floored at
/// [`MIN_RTOL`]): the second of the two map tolerances of every uncertainty of this module,
/// for one-parameter located points and two-parameter curve points alike.
pub(super) fn tightened_map(map: &MapOptions) -> MapOptions {
    let mut map = *map;
    map.solver.tol.rtol = (map.solver.tol.rtol * TIGHTENING).max(MIN_RTOL);
    map.solver.tol.atol *= TIGHTENING;
    map
}

/// The stated uncertainty from the shift between the two locations:
/// `max(SAFETY · |shift|, floor)`, `None` when the shift is not finite.
pub(super) fn stated(shift: f64, floor: f64) -> Option<f64> {
    let u = SAFETY * shift.abs();
    u.is_finite().then_some(u.max(floor))
}

impl<'a, S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize> Tracer<'a, S, N, M> {
    /// The same equations with the map's tolerances tightened by [`TIGHTENING`].
    fn tightened(&self) -> Tracer<'a, S, N, M> {
        let map = tightened_map(&self.map);
        Tracer {
            sys: self.sys,
            param: self.param,
            phase: self.phase,
            periods: self.periods,
            sigma: self.sigma,
            lo: self.lo,
            hi: self.hi,
            opts: self.opts,
            map,
        }
    }

    /// The uncertainty (module documentation) of a point of `kind` located at `param` with
    /// bracket `bracket` between `a` and the point at arclength `h` along `va`.
    pub(super) fn uncertainty(
        &self,
        a: &Eval<S, N>,
        va: &[f64],
        h: f64,
        kind: &BifurcationKind,
        param: f64,
        bracket: f64,
    ) -> Option<f64> {
        let tight = self.tightened();
        let relocated = match *kind {
            BifurcationKind::Fold | BifurcationKind::BranchPoint => {
                tight.locate(a, va, h, |e| e.point.test.fold)
            }
            BifurcationKind::PeriodDoubling => {
                tight.locate(a, va, h, |e| e.point.test.period_doubling)
            }
            BifurcationKind::NeimarkSacker { .. } => {
                tight.locate(a, va, h, |e| e.point.test.neimark_sacker)
            }
            BifurcationKind::Grazing { impacts_before, .. } => tight
                .locate_count(a, va, h, impacts_before)
                .map(|(e, width, s, _)| (e, width, s)),
        }?;
        stated(relocated.0.point.p - param, bracket)
    }

    /// The uncertainty of a grazing extrapolated to `param` from the last two points of a
    /// branch that ended there: the same extrapolation from those points corrected again at
    /// the tight tolerance.
    pub(super) fn grazing_end_uncertainty(
        &self,
        points: &[BranchPoint<N>],
        param: f64,
        bracket: f64,
    ) -> Option<f64> {
        let tight = self.tightened();
        let touch = |p: &BranchPoint<N>| -> Result<Option<f64>, StabilityError> {
            let sys = tight.sys.with_param(tight.param, p.param)?;
            let orbit = find_orbit(
                &sys,
                p.state,
                tight.phase,
                tight.periods,
                &tight.opts.newton,
                &tight.map,
            )?;
            Ok(tight.evaluate_at(orbit.state, p.param)?.point.test.grazing)
        };
        let last = &points[points.len().saturating_sub(GRAZING_END_POINTS)..];
        // The touch distances from the end backward, while the tight orbits keep the sign
        // of the last loose one.
        let side = points.last()?.test.grazing?.signum();
        let mut touches: Vec<(f64, f64)> = Vec::new();
        for p in last.iter().rev() {
            if touches.len() == 2 {
                break;
            }
            match touch(p) {
                Ok(Some(g)) if g.signum() == side => touches.push((p.param, g)),
                _ if touches.is_empty() => continue,
                _ => break,
            }
        }
        let [(pb, gb), (pa, ga)] = touches[..] else {
            return None;
        };
        if gb.abs() >= ga.abs() {
            return None;
        }
        let relocated = extrapolate_grazing(pa, ga, pb, gb);
        stated(relocated - param, bracket)
    }
}
