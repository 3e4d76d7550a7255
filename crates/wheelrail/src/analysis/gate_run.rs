//! The evidence of the convergence gate ([`crate::analysis::convergence`]) for a run of the
//! wheel-rail model, gathered with the library's own tools: shooting from the record's last
//! stroboscopic point ([`crate::stability::find_orbit`], with the map options of
//! [`crate::stability::stability_map_options`]), the spread of the record's halves, the two
//! leading Lyapunov exponents ([`crate::analysis::run_summary::lyapunov_spectrum_after_run`])
//! when asked for, and the adaptive extension of the transient: while the verdict is not
//! settled, the run goes on from its end for as many periods as it has run (doubling the
//! transient) up to the cap, and the gate asks again.

use crate::analysis::convergence::{GateEvidence, GateVerdict};
use crate::analysis::gate_evidence::{GateRecord, gate_evidence_of};
use crate::analysis::run_summary::lyapunov_spectrum_after_run;
use crate::error::IntegrationError;
use crate::model::WheelRail;
use crate::run::{RunOutput, RunSpec, simulate};
use crate::section::SectionSpec;
use crate::stability::stability_map_options;

/// Options of [`gate_run`] (the core's, where the generic sweep uses them too).
pub use crate::analysis::gate_evidence::GateOptions;

/// A run that went through the gate.
#[derive(Debug, Clone, PartialEq)]
pub struct GatedRun {
    /// The last record (after any extension).
    pub output: RunOutput,
    /// Forcing periods integrated before that record, extensions included.
    pub transient: u64,
    /// How many times the transient was extended.
    pub extensions: usize,
    /// The evidence of the last record.
    pub evidence: GateEvidence,
    /// The verdict on it.
    pub verdict: GateVerdict,
}

/// The gate's evidence and verdict on `out`, the run of `spec`, without extension: the
/// record's periodicity, shooting, its spread, and (when `opts.exponents` and the record is
/// stationary and aperiodic) λ1 and λ2. `spec.transient_periods` is taken as the transient
/// before the record (for the cap).
pub fn gate_evidence(
    spec: &RunSpec,
    out: &RunOutput,
    opts: &GateOptions,
) -> Result<(GateEvidence, GateVerdict), IntegrationError> {
    let sys = WheelRail::new(spec.params, spec.contact)?;
    let phase = match spec.section {
        SectionSpec::Strobe { phase } => phase,
        _ => spec.params.tau,
    };
    let strobe: Vec<[f64; 4]> = out.strobe.iter().map(|p| p.state).collect();
    let record = GateRecord {
        strobe: &strobe,
        final_state: out.final_state,
        periodicity: out.periodicity,
        phase,
        transient: spec.transient_periods,
    };
    gate_evidence_of(&sys, &record, opts, &stability_map_options(), || {
        lyapunov_spectrum_after_run(spec, out, spec.record_periods).map(|s| s.evidence)
    })
}

/// Puts the run `out` of `spec` through the gate, extending the transient while the
/// verdict is not settled: each extension runs on from the end for as many periods as
/// have run (doubling the transient), up to `opts.cap` in all, and records again.
///
/// ```no_run
/// use wheelrail::analysis::gate_run::{GateOptions, gate_run};
/// use wheelrail::run::{RunSpec, simulate};
/// let mut spec = RunSpec { transient_periods: 300, record_periods: 150, ..RunSpec::default() };
/// spec.params.omega = 1.123;
/// let out = simulate(&spec).unwrap();
/// let g = gate_run(&spec, out, &GateOptions::default()).unwrap();
/// println!("{}", g.verdict.describe());
/// ```
pub fn gate_run(
    spec: &RunSpec,
    out: RunOutput,
    opts: &GateOptions,
) -> Result<GatedRun, IntegrationError> {
    opts.validate()?;
    let mut transient = out.transient_used;
    let mut out = out;
    let mut extensions = 0;
    loop {
        let mut here = *spec;
        here.transient_periods = transient;
        let (evidence, verdict) = gate_evidence(&here, &out, opts)?;
        if verdict.settled() || transient >= opts.cap {
            return Ok(GatedRun {
                output: out,
                transient,
                extensions,
                evidence,
                verdict,
            });
        }
        // Double the transient (the new record starts at 2T, at least one record later),
        // up to the cap.
        let r = spec.record_periods;
        let target = (2 * transient).min(opts.cap).max(transient + r);
        let mut next = *spec;
        next.initial = out.final_state;
        next.transient_periods = target - transient - r;
        next.settle = None;
        out = simulate(&next)?;
        transient = target;
        extensions += 1;
    }
}
