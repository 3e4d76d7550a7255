//! The evidence of the convergence gate ([`crate::analysis::convergence`]) for a record of
//! any forced system: shooting from the record's last stroboscopic point
//! ([`crate::stability::find_orbit`]), the distance of the record's first and last quarters
//! to the orbit found, the spread of the record's halves, and (through a closure the caller
//! gives, since how the exponents are computed depends on the run) λ1 and λ2 for a
//! stationary aperiodic record. The wheel-rail model's gate (`wheelrail::analysis::gate_run`)
//! and the generic sweep ([`crate::analysis::param_sweep`]) both gather it here.

use crate::analysis::classify::ExponentEvidence;
use crate::analysis::convergence::{GateEvidence, GateVerdict, OrbitCheck, SpreadCheck, gate};
use crate::analysis::{MotionLabel, Periodicity};
use crate::error::{IntegrationError, ParamError};
use crate::stability::{MapOptions, NewtonOptions, StabilityError, find_orbit, state_map};
use crate::system::Forced;
use crate::tangent::TangentDim;
use serde::{Deserialize, Serialize};

/// Options of the gate: the cap of the transient's extension, the periods shot from an
/// aperiodic record, and whether to compute the exponents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct GateOptions {
    /// The cap on the transient, in forcing periods: the extension doubles the transient up
    /// to this total; it is also the horizon H of the gate's rule 1.
    pub cap: u64,
    /// The periods n = 1, …, this shot from an aperiodic record (a periodic record is shot
    /// at its own n).
    pub aperiodic_periods: usize,
    /// Whether to compute λ1 and λ2 (over the recorded periods) for a stationary aperiodic
    /// record, to tell chaos, tori and slow convergence apart (rule 4).
    pub exponents: bool,
}

impl Default for GateOptions {
    /// A cap of 3000 periods (the length at which the issue's false labels resolve), shooting
    /// n = 1 and 2 from aperiodic records, and the exponents.
    fn default() -> Self {
        GateOptions {
            cap: 3000,
            aperiodic_periods: 2,
            exponents: true,
        }
    }
}

impl GateOptions {
    /// Checks the options.
    ///
    /// ```
    /// use wheelrail_core::analysis::gate_evidence::GateOptions;
    /// let bad = GateOptions { cap: 0, ..GateOptions::default() };
    /// assert!(bad.validate().unwrap_err().to_string().contains("gate cap"));
    /// ```
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.cap == 0 {
            return Err(ParamError::new(
                "gate cap",
                0.0,
                "must be >= 1 forcing period",
            ));
        }
        if self.aperiodic_periods > 64 {
            return Err(ParamError::new(
                "gate aperiodic_periods",
                self.aperiodic_periods as f64,
                "must be at most 64 (each n is one shooting)",
            ));
        }
        Ok(())
    }
}

/// A record the gate judges: its stroboscopic points (in time order, on the section at
/// `phase`), the state it ended in, its periodicity test, and the transient before it.
#[derive(Debug, Clone, Copy)]
pub struct GateRecord<'a, const N: usize> {
    /// The recorded stroboscopic states.
    pub strobe: &'a [[f64; N]],
    /// The final state of the run (shot from when the record has no point).
    pub final_state: [f64; N],
    /// The record's periodicity test.
    pub periodicity: Periodicity,
    /// The phase of the stroboscopic section.
    pub phase: f64,
    /// Forcing periods integrated before the record (for the cap, rule 3).
    pub transient: u64,
}

/// The gate's evidence and verdict on `record`, a run of `sys`, without extension: the
/// record's periodicity, shooting (with `map`), its spread, and (when `opts.exponents` and
/// the record is stationary and aperiodic) λ1 and λ2 from `exponents`, which returns the
/// leading exponents of the run (at least two, largest first).
pub fn gate_evidence_of<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    record: &GateRecord<'_, N>,
    opts: &GateOptions,
    map: &MapOptions,
    exponents: impl FnOnce() -> Result<Vec<ExponentEvidence>, IntegrationError>,
) -> Result<(GateEvidence, GateVerdict), IntegrationError> {
    let strobe = record.strobe;
    let start = strobe.last().copied().unwrap_or(record.final_state);
    // A periodic record is shot at every divisor of its n, lowest first: a false 5/5 next to
    // a 1/1 focus is a fixed point of P⁵ too, and the minimal period that shooting at n = 5
    // reports rests on a return test that an ill-conditioned P⁵ − I can fail.
    let tries: Vec<usize> = match record.periodicity.label {
        MotionLabel::Periodic => {
            let n = record.periodicity.n;
            (1..=n).filter(|d| n.is_multiple_of(*d)).collect()
        }
        MotionLabel::Aperiodic => (1..=opts.aperiodic_periods).collect(),
    };
    let tol = record.periodicity.tol_abs;
    // The orbit the gate decides on: the first that is stable and approached by the record,
    // else the last stable one, else the last found (the record's own n comes last).
    let rank = |o: &OrbitCheck| match (o.stable(), o.approached(tol)) {
        (true, true) => 2,
        (true, false) => 1,
        _ => 0,
    };
    let mut orbit: Option<OrbitCheck> = None;
    let mut shooting_error = None;
    for n in tries {
        match orbit_check(sys, start, record.phase, n, strobe, map) {
            Ok(o) => {
                if orbit.is_none_or(|found| rank(&o) >= rank(&found)) {
                    orbit = Some(o);
                }
                if rank(&o) == 2 {
                    break;
                }
            }
            Err(e) => {
                shooting_error.get_or_insert(format!("n = {n}: {e}"));
            }
        }
    }
    if orbit.is_some() {
        shooting_error = None;
    }
    let mut evidence = GateEvidence {
        periodicity: record.periodicity,
        orbit,
        shooting_error,
        spread: SpreadCheck::of(strobe),
        exponents: None,
        horizon: opts.cap,
        at_cap: record.transient >= opts.cap,
    };
    let mut verdict = gate(&evidence);
    if opts.exponents && verdict == GateVerdict::Stationary {
        let e = exponents()?;
        let pair: Option<[ExponentEvidence; 2]> = e.get(..2).map(|e| [e[0], e[1]]);
        evidence.exponents = pair;
        verdict = gate(&evidence);
    }
    Ok((evidence, verdict))
}

/// Shoots the n-period orbit from `start` and measures the record's distance to it: the
/// largest distance (∞-norm) of the first and of the last quarter of `strobe` to the
/// nearest point of the orbit, which is what rule 1 of the gate compares.
pub fn orbit_check<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    start: [f64; N],
    phase: f64,
    n: usize,
    strobe: &[[f64; N]],
    map: &MapOptions,
) -> Result<OrbitCheck, StabilityError> {
    let orbit = find_orbit(sys, start, phase, n, &NewtonOptions::default(), map)?;
    let m = orbit.minimal_periods;
    // The multipliers are those of the n-period map; the m-period map's are their m/n-th
    // powers in modulus.
    let modulus = orbit
        .floquet
        .leading()
        .modulus
        .powf(m as f64 / orbit.periods as f64);
    let mut points = vec![orbit.state];
    for _ in 1..m {
        let last = points[points.len() - 1];
        points.push(state_map(sys, last, phase, 1, map)?);
    }
    let dist = |s: &[f64; N]| {
        points
            .iter()
            .map(|o| (0..N).fold(0.0f64, |d, j| d.max((s[j] - o[j]).abs())))
            .fold(f64::INFINITY, f64::min)
    };
    let quarter = (strobe.len() / 4).max(1);
    let max_dist = |pts: &[[f64; N]]| pts.iter().map(dist).fold(0.0f64, f64::max);
    Ok(OrbitCheck {
        p: orbit.image.impacts * m / orbit.periods,
        n: m,
        modulus,
        distance_start: max_dist(&strobe[..quarter.min(strobe.len())]),
        distance_end: max_dist(&strobe[strobe.len().saturating_sub(quarter)..]),
        separation: strobe.len().saturating_sub(quarter) as u64,
    })
}
