//! Early exit from the transient on settled motion: the rule, the evidence it judges, and
//! the driver that applies it to an integration (re-exported by [`crate::run`]).
//!
//! The rule is stated once, on [`SettleOptions`].

use crate::analysis::{MotionLabel, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError};
use crate::integrate::{Crossing, Flow, Observer, Segment, Solver, SolverOptions};
use crate::stability::{MapOptions, NewtonOptions, find_orbit};
use crate::system::Forced;
use crate::tangent::TangentDim;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Early exit from the transient once the motion has settled (for sweeps and maps). A
/// motion that never passes the rule below (quasi-periodic, chaotic, periodic with a period
/// above `window` / 2, or still closing in) runs the full transient. The recorded window then
/// follows as usual; only where it starts moves.
///
/// **The rule.** A transient of at most P forcing periods ends at period k (k at least the
/// minimum transient) when all of these hold:
/// 1. the last `window + 1` stroboscopic points repeat with some period n, by the test of
///    [`detect_period`] at the periodicity tolerance ([`SettleWatch`]);
/// 2. Newton's method for the stroboscopic map, with the run's own integrator, converges
///    from the newest point to a periodic orbit ([`find_orbit`]): on Pᵐ(x) = x for the first
///    proper divisor m of n that gives a stable orbit within the window's spread of that
///    point (three undamped iterations each), else on Pⁿ(x) = x. A divisor trial can only
///    make the rule wait longer, never end it on a wrong period: ending needs step 3;
/// 3. that orbit's own period, read by the same periodicity test from its stroboscopic
///    points, is n. An approach to an orbit of period m whose multipliers turn by nearly a
///    rational angle repeats over a window with a multiple n of m long before it repeats
///    with m (a 1/1 orbit with a complex pair near e^(±2πi/5), or a real multiplier near
///    −1, looks 5/5 or 2/2 over the window); the full transient would have ended closer to
///    the orbit, on m;
/// 4. the orbit is stable: its largest Floquet multiplier has modulus below 1, so the motion
///    stays near it.
///
/// [`settle_verdict`] judges 2–4 from the [`OrbitEvidence`]. When the rule holds, the
/// transient ends at the first period k′ ≥ k with k′ ≡ P (mod n), so that the recorded window
/// starts at the same point of the orbit as after the full transient (a continuation then
/// starts its next point from the same place). The labels then agree with the full
/// transient's: the recorded window lies closer to the orbit than the window that passed,
/// so it repeats with n; no shorter period can appear later, since n is the orbit's own; and
/// the motion does not leave a stable orbit. Otherwise the watch goes on. An orbit once
/// refined is remembered while the motion stays within twice its distance at the
/// refinement (no new Newton iteration, so an approach that waits for the window to show m
/// costs one refinement), and refinements are at least `window` periods apart, which bounds
/// their cost on motions that never settle.
///
/// ```
/// use wheelrail::run::{RunSpec, SettleOptions, simulate};
/// let spec = RunSpec { settle: Some(SettleOptions::default()), ..RunSpec::default() };
/// let out = simulate(&spec).unwrap();
/// // The paper preset at ω = 1.15 settles on a periodic orbit well before 500 periods.
/// assert!((100..500).contains(&out.transient_used));
/// assert_eq!(out.periodicity.label, wheelrail::analysis::MotionLabel::Periodic);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SettleOptions {
    /// Forcing periods always integrated before the test starts.
    pub min_transient: u64,
    /// Forcing periods over which the stroboscopic points must repeat.
    pub window: u64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            min_transient: 100,
            window: 32,
        }
    }
}

impl SettleOptions {
    /// Checks the options: a window of at least 2 periods.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.window < 2 {
            return Err(ParamError::new(
                "settle window",
                self.window as f64,
                "must be >= 2 forcing periods",
            ));
        }
        Ok(())
    }
}

/// What refining a repeating window into a periodic orbit found: the evidence that
/// [`settle_verdict`] judges.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum OrbitEvidence {
    /// Newton's method converged to a periodic orbit.
    Orbit {
        /// The orbit's own period, in sampling periods: the n that the periodicity test
        /// reads from its own points.
        period: usize,
        /// The largest modulus of its Floquet multipliers.
        leading_modulus: f64,
    },
    /// No orbit: Newton's method did not converge from the window's newest point, the
    /// tangent integration failed (at a grazing, for example), the orbit's own points did
    /// not repeat, or the window's period is not a whole number of forcing periods.
    NoOrbit,
}

/// The verdict of the settling rule on a window that repeats with period n.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum SettleVerdict {
    /// A stable orbit whose own period is the window's: the transient may end.
    Settled,
    /// The window's period is not the orbit's own (it is a multiple of it): the motion is
    /// still closing in; wait until the window shows the orbit's period.
    OtherPeriod {
        /// The orbit's own period.
        orbit_period: usize,
    },
    /// The orbit is not stable (its largest multiplier has modulus 1 or more, or is not a
    /// number): the motion will leave it.
    Unstable {
        /// The largest modulus of its multipliers.
        leading_modulus: f64,
    },
    /// No orbit was found near the window.
    NoOrbit,
}

/// The settling rule's verdict on a window that repeats with period `window_period`, from
/// what refining it found (steps 2–4 of the rule of [`SettleOptions`]).
///
/// ```
/// use wheelrail::run::{OrbitEvidence, SettleVerdict, settle_verdict};
/// let orbit = |period, leading_modulus| OrbitEvidence::Orbit { period, leading_modulus };
/// assert_eq!(settle_verdict(1, &orbit(1, 0.6)), SettleVerdict::Settled);
/// // The window repeats with 5 but the orbit is a 1/1 one: not yet.
/// assert_eq!(settle_verdict(5, &orbit(1, 0.99)), SettleVerdict::OtherPeriod { orbit_period: 1 });
/// assert_eq!(settle_verdict(1, &orbit(1, 1.01)), SettleVerdict::Unstable { leading_modulus: 1.01 });
/// assert_eq!(settle_verdict(2, &OrbitEvidence::NoOrbit), SettleVerdict::NoOrbit);
/// ```
pub fn settle_verdict(window_period: usize, evidence: &OrbitEvidence) -> SettleVerdict {
    match *evidence {
        OrbitEvidence::NoOrbit => SettleVerdict::NoOrbit,
        // A NaN modulus is not inside the unit circle: unknown multipliers count as unstable.
        OrbitEvidence::Orbit {
            leading_modulus, ..
        } if leading_modulus.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) => {
            SettleVerdict::Unstable { leading_modulus }
        }
        OrbitEvidence::Orbit { period, .. } if period != window_period => {
            SettleVerdict::OtherPeriod {
                orbit_period: period,
            }
        }
        OrbitEvidence::Orbit { .. } => SettleVerdict::Settled,
    }
}

/// The window test of the settling rule (step 1): an observer that samples the
/// stroboscopic points `t0 + k T` on the dense output and asks the solver to stop after the
/// step in which the last `window + 1` points first repeat with some period n ≤ `window` / 2
/// (and ≤ the periodicity test's `n_max`), by [`detect_period`] with the periodicity
/// tolerance. It never cuts a step, so the trajectory up to the stop is bit for bit the one
/// of an uninterrupted integration, and [`SettleWatch::resume`] goes on watching from
/// there. Combine it with other observers to decide, for example, where a recording starts.
#[derive(Debug, Clone)]
pub struct SettleWatch<const N: usize> {
    t0: f64,
    period: f64,
    max_periods: u64,
    settle: SettleOptions,
    opts: PeriodicityOptions,
    next: u64,
    recent: VecDeque<[f64; N]>,
    settled_at: Option<u64>,
    window_period: usize,
}

impl<const N: usize> SettleWatch<N> {
    /// Watches periods `1..=max_periods` after `t0`, whose point at `t0` is `y0`.
    pub fn new(
        t0: f64,
        y0: [f64; N],
        period: f64,
        max_periods: u64,
        settle: SettleOptions,
        periodicity: PeriodicityOptions,
    ) -> Self {
        let window = settle.window as usize;
        let mut recent = VecDeque::with_capacity(window + 2);
        recent.push_back(y0);
        SettleWatch {
            t0,
            period,
            max_periods,
            settle,
            opts: PeriodicityOptions {
                tol: periodicity.tol,
                n_max: periodicity.n_max.min(window / 2).max(1),
            },
            next: 1,
            recent,
            settled_at: None,
            window_period: 0,
        }
    }

    /// The period k at which the window was found to repeat, if it was (and the watch was
    /// not resumed since).
    pub fn settled_at(&self) -> Option<u64> {
        self.settled_at
    }

    /// The period n with which the window repeated at [`SettleWatch::settled_at`] (0 before).
    pub fn window_period(&self) -> usize {
        self.window_period
    }

    /// The newest stroboscopic point (at period [`SettleWatch::settled_at`] after a stop).
    pub fn newest(&self) -> [f64; N] {
        *self.recent.back().expect("the watch holds its start point")
    }

    /// The largest distance (∞-norm) of a point of the window from the newest one.
    pub fn spread(&self) -> f64 {
        let x = self.newest();
        self.recent
            .iter()
            .map(|p| distance(p, &x))
            .fold(0.0f64, f64::max)
    }

    /// The time of period `k`, `t0 + k T`.
    pub fn time_of(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.period
    }

    /// Drops the repeat found at [`SettleWatch::settled_at`] and goes on watching the periods
    /// after it.
    pub fn resume(&mut self) {
        self.settled_at = None;
    }

    /// Stops watching: no later period is tested.
    pub fn finish(&mut self) {
        self.settled_at = None;
        self.next = self.max_periods + 1;
    }

    /// The whole number of periods from `t0` to the first period boundary at or after `t`
    /// (where a recording that follows the stop can start).
    pub fn periods_to(&self, t: f64) -> u64 {
        let k = ((t - self.t0) / self.period).ceil().max(0.0) as u64;
        // Guard the rounding of the division: the boundary must not lie before t.
        if self.t0 + (k as f64) * self.period < t {
            k + 1
        } else {
            k
        }
    }
}

impl<const N: usize, M> Observer<N, M> for SettleWatch<N> {
    fn on_segment(&mut self, seg: &Segment<'_, N, M>) {
        let window = self.settle.window as usize;
        while self.settled_at.is_none() && self.next <= self.max_periods {
            let tk = self.time_of(self.next);
            if tk > seg.t_end {
                break;
            }
            if tk >= seg.t_start {
                self.recent.push_back(seg.dense.state(tk));
                if self.recent.len() > window + 1 {
                    self.recent.pop_front();
                }
                if self.next >= self.settle.min_transient && self.recent.len() == window + 1 {
                    let points: Vec<[f64; N]> = self.recent.iter().copied().collect();
                    let test = detect_period(&points, 0.0, self.period, &[], self.opts);
                    if test.label == MotionLabel::Periodic {
                        self.settled_at = Some(self.next);
                        self.window_period = test.n;
                    }
                }
            }
            self.next += 1;
        }
    }

    fn stop_requested(&self) -> bool {
        self.settled_at.is_some()
    }
}

/// Two observers fed the same trajectory; the second one's stop request is ignored.
struct Both<'a, A, B>(&'a mut A, &'a mut B);

impl<const N: usize, M, A, B> Observer<N, M> for Both<'_, A, B>
where
    A: Observer<N, M>,
    B: Observer<N, M>,
{
    fn on_segment(&mut self, seg: &Segment<'_, N, M>) {
        self.0.on_segment(seg);
        self.1.on_segment(seg);
    }
    fn on_crossing(&mut self, c: &Crossing<N, M>) -> Flow {
        let a = self.0.on_crossing(c);
        let b = self.1.on_crossing(c);
        if a == Flow::Stop || b == Flow::Stop {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
    fn stop_requested(&self) -> bool {
        self.0.stop_requested() || self.1.stop_requested()
    }
}

/// Newton's method for the refinement: a window that repeats to the periodicity tolerance
/// starts within a few tolerances of the orbit, where the iteration converges
/// quadratically in two or three steps; a few more allow for a weakly hyperbolic orbit.
/// The residual asked for lies two orders below the periodicity tolerance, above the
/// floor that the run's integration tolerance sets on the map's smoothness. A trial at a
/// proper divisor of the window's period (see [`SettleRule::refine`]) gets three
/// undamped iterations: it only has to recognise an orbit that the window lies close to.
fn refinement_newton(periodicity: &PeriodicityOptions, divisor_trial: bool) -> NewtonOptions {
    NewtonOptions {
        max_iterations: if divisor_trial { 3 } else { 8 },
        tol: 1e-2 * periodicity.tol,
        max_halvings: if divisor_trial { 0 } else { 3 },
    }
}

/// An orbit refined from a window, remembered while the motion stays near it.
#[derive(Debug, Clone)]
struct KnownOrbit<const N: usize> {
    /// Its stroboscopic points over one own period.
    points: Vec<[f64; N]>,
    evidence: OrbitEvidence,
    /// Twice the distance of the window's newest point from it at the refinement.
    reach: f64,
}

fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Steps 2–4 of the rule for one integration: refines the windows that [`SettleWatch`]
/// finds, remembers what it found, and gives the verdict.
struct SettleRule<'a, S, const N: usize> {
    sys: &'a S,
    solver: SolverOptions,
    periodicity: PeriodicityOptions,
    period: f64,
    window: u64,
    known: Option<KnownOrbit<N>>,
    /// No refinement before this period.
    next_refinement: u64,
}

impl<'a, S: Forced<N>, const N: usize> SettleRule<'a, S, N> {
    /// Whether the window `watch` stopped at passes steps 2–4.
    fn settled<const M: usize>(&mut self, watch: &SettleWatch<N>) -> bool
    where
        S: TangentDim<N, M>,
    {
        let k = watch.settled_at().unwrap_or(0);
        let n = watch.window_period();
        let x = watch.newest();
        if let Some(known) = &self.known {
            let d = known
                .points
                .iter()
                .map(|p| distance(p, &x))
                .fold(f64::INFINITY, f64::min);
            if d <= known.reach {
                return settle_verdict(n, &known.evidence) == SettleVerdict::Settled;
            }
        }
        if k < self.next_refinement {
            return false;
        }
        self.next_refinement = k + self.window;
        let (evidence, known) = self.refine::<M>(watch.time_of(k), x, n, watch.spread());
        self.known = known;
        settle_verdict(n, &evidence) == SettleVerdict::Settled
    }

    /// The orbit the window points to, from its newest point `x` at time `t`. A slowly
    /// turning approach to an orbit of period m repeats with a multiple n of m, so the
    /// proper divisors m of n are tried first (a map over m periods costs m/n of one over
    /// n): the first that gives a stable orbit within the window's spread of `x` is the
    /// one; otherwise Newton's method for the period-n orbit decides. Each orbit found
    /// comes with its own period, read from its points, and its leading multiplier.
    fn refine<const M: usize>(
        &self,
        t: f64,
        x: [f64; N],
        n: usize,
        spread: f64,
    ) -> (OrbitEvidence, Option<KnownOrbit<N>>)
    where
        S: TangentDim<N, M>,
    {
        for m in (1..n).filter(|m| n.is_multiple_of(*m)) {
            if let Some((evidence, known, d)) = self.orbit_of_period::<M>(t, x, m, true)
                && d <= spread
                && matches!(evidence, OrbitEvidence::Orbit { leading_modulus, .. } if leading_modulus < 1.0)
            {
                return (evidence, Some(known));
            }
        }
        match self.orbit_of_period::<M>(t, x, n, false) {
            Some((evidence, known, _)) => (evidence, Some(known)),
            None => (OrbitEvidence::NoOrbit, None),
        }
    }

    /// Newton's method from `x` at time `t` for an orbit of `n` sampling periods, its own
    /// period from its 2n + 1 points and its leading multiplier; with the distance of `x`
    /// from it. `None` where no orbit was found.
    fn orbit_of_period<const M: usize>(
        &self,
        t: f64,
        x: [f64; N],
        n: usize,
        divisor_trial: bool,
    ) -> Option<(OrbitEvidence, KnownOrbit<N>, f64)>
    where
        S: TangentDim<N, M>,
    {
        let forcing = self.sys.forcing();
        let span = n as f64 * self.period;
        let periods = (span / forcing.period()).round();
        if periods < 1.0 || (span - periods * forcing.period()).abs() > 1e-9 * span {
            return None;
        }
        let map = MapOptions {
            solver: self.solver,
            ..MapOptions::default()
        };
        let phase = forcing.omega * t + forcing.tau;
        let newton = refinement_newton(&self.periodicity, divisor_trial);
        let orbit = find_orbit(self.sys, x, phase, periods as usize, &newton, &map).ok()?;
        let points = self
            .orbit_points(orbit.image.t_start, orbit.state, 2 * n)
            .ok()?;
        let own = detect_period(
            &points,
            orbit.image.t_start,
            self.period,
            &[],
            PeriodicityOptions {
                tol: self.periodicity.tol,
                n_max: n,
            },
        );
        if own.label != MotionLabel::Periodic {
            return None;
        }
        let evidence = OrbitEvidence::Orbit {
            period: own.n,
            leading_modulus: orbit.floquet.leading().modulus,
        };
        let d = distance(&x, &orbit.state);
        let known = KnownOrbit {
            points: points[..own.n].to_vec(),
            evidence,
            reach: (2.0 * d).max(own.tol_abs),
        };
        Some((evidence, known, d))
    }

    /// `count + 1` points, one per sampling period, of the trajectory from `(t0, y0)`.
    fn orbit_points(
        &self,
        t0: f64,
        y0: [f64; N],
        count: usize,
    ) -> Result<Vec<[f64; N]>, IntegrationError> {
        let mut solver = Solver::new(self.sys, t0, y0, self.solver)?;
        let mut points = vec![y0];
        for j in 1..=count {
            solver.integrate_to(t0 + j as f64 * self.period, &mut ())?;
            points.push(solver.state());
        }
        Ok(points)
    }
}

/// Integrates from the solver's time to `t_end` with `observer`, watching the transient of
/// `watch` by the settling rule. Returns the number of periods P′ ≤ P (`watch`'s
/// `max_periods`) after which the transient ended, aligned as the rule says, with the
/// solver stopped at or before period P′; or `None` when it did not end early (the
/// solver is then at `t_end`).
pub(super) fn integrate_settling<S, O, const N: usize, const M: usize>(
    solver: &mut Solver<'_, S, N>,
    t_end: f64,
    watch: &mut SettleWatch<N>,
    periodicity: PeriodicityOptions,
    observer: &mut O,
) -> Result<Option<u64>, IntegrationError>
where
    S: Forced<N> + TangentDim<N, M>,
    O: Observer<N, S::Mode>,
{
    let mut rule = SettleRule {
        sys: solver.system(),
        solver: *solver.options(),
        periodicity,
        period: watch.period,
        window: watch.settle.window,
        known: None,
        next_refinement: 0,
    };
    loop {
        solver.integrate_to(t_end, &mut Both(watch, observer))?;
        if watch.settled_at().is_none() {
            return Ok(None);
        }
        if !rule.settled::<M>(watch) {
            watch.resume();
            continue;
        }
        let total = watch.max_periods;
        let first = watch.periods_to(solver.time());
        let n = watch.window_period() as u64;
        if first < total {
            // The first period at or after the stop at which the full transient's phase on
            // the n-periodic orbit comes round again (it may be P itself).
            let used = first + (total - first) % n;
            if used < total {
                return Ok(Some(used));
            }
        }
        watch.finish();
    }
}

/// Integrates the transient of a periodically forced system: up to `max_periods` sampling
/// periods of length `period` (usually the forcing period) from the solver's current time
/// `t0`, ending early once the motion has settled by the rule of [`SettleOptions`] (never
/// when `settle` is `None`: then it is one plain call of [`Solver::integrate_to`]). Returns
/// the number P of periods used. When the transient ended early, the solver stands at or
/// before `t0 + P·period`, past the last stroboscopic point the rule looked at; a recording
/// that starts at `t0 + P·period` sees none of the transient.
///
/// Generic over the system, so that any command that runs a transient before sampling (a
/// sweep point, a map) uses the same rule.
///
/// ```
/// use wheelrail::analysis::PeriodicityOptions;
/// use wheelrail::reference::Duffing;
/// use wheelrail::run::{SettleOptions, run_transient};
/// use wheelrail::{Solver, SolverOptions};
/// // A damped linear oscillator: every motion decays onto its 1/1 response.
/// let sys = Duffing { delta: 0.5, alpha: 1.0, beta: 0.0, gamma: 1.0, omega: 1.3 };
/// let period = std::f64::consts::TAU / sys.omega;
/// let mut solver = Solver::new(&sys, 0.0, [2.0, 0.0], SolverOptions::default()).unwrap();
/// let settle = SettleOptions { min_transient: 5, window: 8 };
/// let used = run_transient(&mut solver, period, 500, Some(settle), PeriodicityOptions::default()).unwrap();
/// assert!((5..60).contains(&used));
/// ```
pub fn run_transient<S, const N: usize, const M: usize>(
    solver: &mut Solver<'_, S, N>,
    period: f64,
    max_periods: u64,
    settle: Option<SettleOptions>,
    periodicity: PeriodicityOptions,
) -> Result<u64, IntegrationError>
where
    S: Forced<N> + TangentDim<N, M>,
{
    let t0 = solver.time();
    let t_full = t0 + max_periods as f64 * period;
    let Some(settle) = settle else {
        solver.integrate_to(t_full, &mut ())?;
        return Ok(max_periods);
    };
    settle.validate()?;
    let mut watch = SettleWatch::new(t0, solver.state(), period, max_periods, settle, periodicity);
    match integrate_settling(solver, t_full, &mut watch, periodicity, &mut ())? {
        Some(used) => {
            // Aligned to the orbit's phase, P may lie whole periods after the stop.
            if watch.periods_to(solver.time()) < used {
                solver.integrate_to(t0 + used as f64 * period, &mut ())?;
            }
            Ok(used)
        }
        None => Ok(max_periods),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orbit(period: usize, leading_modulus: f64) -> OrbitEvidence {
        OrbitEvidence::Orbit {
            period,
            leading_modulus,
        }
    }

    #[test]
    fn the_verdict_covers_every_outcome() {
        assert_eq!(settle_verdict(1, &orbit(1, 0.3)), SettleVerdict::Settled);
        assert_eq!(settle_verdict(4, &orbit(4, 0.999)), SettleVerdict::Settled);
        assert_eq!(
            settle_verdict(5, &orbit(1, 0.995)),
            SettleVerdict::OtherPeriod { orbit_period: 1 }
        );
        assert_eq!(
            settle_verdict(8, &orbit(4, 0.9)),
            SettleVerdict::OtherPeriod { orbit_period: 4 }
        );
        assert_eq!(
            settle_verdict(1, &orbit(1, 1.2)),
            SettleVerdict::Unstable {
                leading_modulus: 1.2
            }
        );
        // On the unit circle is not inside it; an unstable orbit of another period is
        // unstable first.
        assert_eq!(
            settle_verdict(1, &orbit(1, 1.0)),
            SettleVerdict::Unstable {
                leading_modulus: 1.0
            }
        );
        assert_eq!(
            settle_verdict(2, &orbit(1, 1.5)),
            SettleVerdict::Unstable {
                leading_modulus: 1.5
            }
        );
        assert!(matches!(
            settle_verdict(1, &orbit(1, f64::NAN)),
            SettleVerdict::Unstable { .. }
        ));
        assert_eq!(
            settle_verdict(3, &OrbitEvidence::NoOrbit),
            SettleVerdict::NoOrbit
        );
    }
}
