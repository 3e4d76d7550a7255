//! The runs that gather the evidence of the paper study, in order (independent parts in
//! parallel on the current rayon pool):
//! 1. Fig 9: the ω sweep as a continuation, up from rest at ω = 1.08 to 1.15, then down from
//!    the final state of the up sweep's last successful point.
//! 2. The ω scans of §5.2 and §5.3, which state no ω: at each ω of a grid the three state
//!    claims of the section are run from rest and judged; the chosen ω is the middle of the
//!    longest run of best-scoring grid values.
//! 3. Figs 20 and 23: μk22 sweeps at the chosen ω, up from rest, then down.
//! 4. The probes (the middle point of each aperiodic band of the sweeps the claims are read
//!    from, with λ1), the figure cases (each started from the nearest successful point of
//!    its sweep, λ1 where aperiodic), and the coexistence runs at ω = 1.15.
//! 5. The continuation of the orbit each torus or period-doubling claim starts from
//!    ([`crate::locate`]).
//! 6. Each claim's evidence, and its judgement.

use crate::claims::{
    BifurcationKind, Claim, ClaimKind, ClaimedState, Direction, PaperSection, paper_claims,
};
use crate::evidence::{
    CaseEvidence, CaseMeasure, ContinuationEvidence, CrisisCollision, Evidence, PointSummary,
    ProbeEvidence, StartSource, SweepEvidence, SweepPointEvidence, probe_point,
};
use crate::judge::{Judgement, Rules, Verdict, judge};
use crate::locate::{ContinuationGap, crisis_collisions, locate_bifurcations};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use wheelrail::analysis::MotionLabel;
use wheelrail::analysis::convergence::GateVerdict;
use wheelrail::analysis::gate_run::{GateOptions, gate_evidence, gate_run};
use wheelrail::analysis::lyapunov::LyapunovOptions;
use wheelrail::analysis::state_spectra::{StateSpectra, first_frequency_content, state_spectra};
use wheelrail::analysis::sweep::{
    PointAnalyses, PointResult, SweepMode, SweepSpec, regimes, run_sweep,
};
use wheelrail::error::{IntegrationError, ParamError, Tolerances};
use wheelrail::integrate::{Method, SolverOptions};
use wheelrail::model::{ContactLaw, Param, WheelRailParams};
use wheelrail::run::{
    RunOutput, RunSpec, TrajectoryRequest, largest_exponent_with, simulate,
    simulate_with_trajectory,
};
use wheelrail::section::SectionPoint;
use wheelrail::stability::Branch;

/// The sweep a claim is read from, as an index into (fig09-up, fig09-down, fig20-up,
/// fig20-down, fig23-up, fig23-down): its section's figure, in its direction.
fn claim_sweep(c: &Claim) -> usize {
    let figure = match c.section {
        PaperSection::S51 => 0,
        PaperSection::S52 => 2,
        PaperSection::S53 => 4,
    };
    figure
        + match c.direction {
            Direction::Increasing => 0,
            Direction::Decreasing => 1,
        }
}

/// What locating a claim's bifurcations by continuation gave.
type LocateResult = Result<(ContinuationEvidence, Branch<4>), ContinuationGap>;

/// The model the study runs: the parameter set (the `paper` preset with any overrides),
/// the contact law and the integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelSetup {
    /// The parameters of §5.1 (the sections change ζ, ω and μk22 from here).
    pub params: WheelRailParams,
    /// The contact law.
    pub contact: ContactLaw,
    /// The integration method.
    pub method: Method,
    /// The tolerances.
    pub tol: Tolerances,
}

impl ModelSetup {
    /// The `paper` preset, the one-sided contact, the default method and tolerances.
    pub fn paper() -> ModelSetup {
        let solver = SolverOptions::default();
        ModelSetup {
            params: WheelRailParams::paper(),
            contact: ContactLaw::OneSided,
            method: solver.method,
            tol: solver.tol,
        }
    }

    /// A run specification of this model (the default run lengths).
    pub fn run_spec(&self) -> RunSpec {
        RunSpec {
            params: self.params,
            contact: self.contact,
            solver: SolverOptions {
                method: self.method,
                tol: self.tol,
                ..SolverOptions::default()
            },
            ..RunSpec::default()
        }
    }

    /// The parameters that differ from the `paper` preset: (parameter, preset value, value
    /// run).
    pub fn overrides(&self) -> Vec<(Param, f64, f64)> {
        let paper = WheelRailParams::paper();
        Param::ALL
            .iter()
            .filter(|p| paper.get(**p) != self.params.get(**p))
            .map(|p| (*p, paper.get(*p), self.params.get(*p)))
            .collect()
    }
}

/// Run lengths (forcing periods) and grid sizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudySettings {
    /// Whether these are the coarse `--quick` settings.
    pub quick: bool,
    /// Points of the Fig 9 sweep.
    pub fig9_points: usize,
    /// Transient of a sweep point.
    pub sweep_transient: u64,
    /// Record of a sweep point.
    pub sweep_record: u64,
    /// ω values of the §5.2/§5.3 scans.
    pub scan_points: usize,
    /// Transient of a scan run.
    pub scan_transient: u64,
    /// Record of a scan run.
    pub scan_record: u64,
    /// λ1 periods of an aperiodic scan run where the claim needs it.
    pub scan_lyapunov: u64,
    /// Grid step of the μk22 sweeps.
    pub mk_step: f64,
    /// Transient of a figure case.
    pub case_transient: u64,
    /// Record of a figure case or probe.
    pub case_record: u64,
    /// Transient of a probe (it starts on the attractor of its sweep point).
    pub probe_transient: u64,
    /// λ1 periods of a case or probe.
    pub lyapunov: u64,
    /// Periods at the end of a case drawn in its time history and phase plane.
    pub plot_periods: u64,
    /// Section points drawn for an aperiodic figure case: its run is continued from its
    /// final state, for the figure only, until its section holds this many (the evidence
    /// is measured on the record before). 0 for none.
    #[serde(default)]
    pub figure_section_points: usize,
}

impl StudySettings {
    /// The full study.
    pub fn full() -> StudySettings {
        StudySettings {
            quick: false,
            fig9_points: 351,
            sweep_transient: 300,
            sweep_record: 150,
            scan_points: 71,
            scan_transient: 400,
            scan_record: 100,
            scan_lyapunov: 150,
            mk_step: 5.0,
            case_transient: 400,
            case_record: 600,
            probe_transient: 100,
            lyapunov: 300,
            plot_periods: 30,
            figure_section_points: 10_000,
        }
    }

    /// A coarse version for smoke tests: its verdicts are not conclusions.
    pub fn quick() -> StudySettings {
        StudySettings {
            quick: true,
            fig9_points: 71,
            sweep_transient: 150,
            sweep_record: 50,
            scan_points: 15,
            scan_transient: 200,
            scan_record: 50,
            scan_lyapunov: 60,
            mk_step: 25.0,
            case_transient: 200,
            case_record: 150,
            probe_transient: 50,
            lyapunov: 80,
            plot_periods: 30,
            figure_section_points: 2_000,
        }
    }

    /// Points of a μk22 sweep over [lo, hi].
    pub fn mk_points(&self, lo: f64, hi: f64) -> usize {
        ((hi - lo) / self.mk_step).round() as usize + 1
    }
}

/// Everything the study takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyOptions {
    /// The model.
    pub model: ModelSetup,
    /// Run lengths.
    pub settings: StudySettings,
    /// The judging rules.
    pub rules: Rules,
}

/// Why the study could not run at all (a failed run is evidence, not this).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A parameter is invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A sweep could not be run or stored (e.g. its journal could not be written).
    #[error("sweep `{name}`: {source}")]
    Sweep {
        /// The sweep's name.
        name: String,
        /// What went wrong.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// How the study runs its sweeps and reports progress; the CLI journals the sweeps.
pub trait StudyHooks: Sync {
    /// Runs one sweep; the default runs it in memory.
    fn sweep(&self, name: &str, spec: &SweepSpec) -> Result<Vec<PointResult>, StudyError> {
        let _ = name;
        Ok(run_sweep(spec, &[], &|_| self.progress(1)))
    }

    /// `runs` more runs finished.
    fn progress(&self, runs: u64) {
        let _ = runs;
    }
}

/// Runs sweeps in memory and reports no progress.
#[derive(Debug, Clone, Copy, Default)]
pub struct InMemory;

impl StudyHooks for InMemory {}

/// One entry of a scan row: a claim judged on a run from rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScanEntry {
    /// The claim's id.
    pub claim: String,
    /// The run.
    pub evidence: CaseEvidence,
    /// Its verdict (on this run alone).
    pub verdict: Verdict,
}

/// One ω of a scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScanRow {
    /// The ω.
    pub omega: f64,
    /// The section's state claims, in order.
    pub entries: Vec<ScanEntry>,
    /// The number reproduced.
    pub score: usize,
}

/// A parameter the study chose because the paper does not state it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChosenParameter {
    /// Where it is used.
    pub section: PaperSection,
    /// The parameter.
    pub param: Param,
    /// The value chosen.
    pub value: f64,
    /// How it was chosen.
    pub how: String,
    /// Whether the choice was fitted to the claims it is then used to judge.
    pub fitted_to_claims: bool,
}

/// A scan of one section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scan {
    /// The section.
    pub section: PaperSection,
    /// Its rows, by increasing ω.
    pub rows: Vec<ScanRow>,
    /// The best score, and the ω range of the longest run of best-scoring rows.
    pub best: (usize, f64, f64),
    /// The ω chosen.
    pub chosen: f64,
}

/// How a claim fares at another reading of a parameter the paper leaves unstated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reading {
    /// The parameter.
    pub param: Param,
    /// The value.
    pub value: f64,
    /// Why the reading is plausible.
    pub why: String,
    /// The verdict there (from the scan's run from rest).
    pub verdict: Verdict,
    /// The run.
    pub evidence: CaseEvidence,
}

/// A claim with its evidence and verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JudgedClaim {
    /// The claim.
    pub claim: Claim,
    /// Its evidence.
    pub evidence: Evidence,
    /// The judgement of `claim` on `evidence`.
    pub judgement: Judgement,
    /// The chosen parameters its evidence used.
    pub chosen: Vec<ChosenParameter>,
    /// The claim at other readings of the chosen parameters.
    pub readings: Vec<Reading>,
}

/// The verdicts of some rows, counted by label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct VerdictCounts {
    /// Reproduced.
    pub reproduced: usize,
    /// Reproduced at a shifted value.
    pub shifted: usize,
    /// Not reproduced.
    pub not_reproduced: usize,
    /// Could not be judged.
    pub not_judged: usize,
}

impl VerdictCounts {
    /// The rows counted.
    pub fn total(&self) -> usize {
        self.reproduced + self.shifted + self.not_reproduced + self.not_judged
    }

    /// `2 reproduced, 1 reproduced at a shifted value, 0 not reproduced, 0 could not be
    /// judged`.
    pub fn text(&self) -> String {
        format!(
            "{} reproduced, {} reproduced at a shifted value, {} not reproduced, {} could not \
             be judged",
            self.reproduced, self.shifted, self.not_reproduced, self.not_judged
        )
    }
}

/// The summary's split, by one rule: a row is judged *at chosen parameters* when its
/// evidence used a parameter the study chose because the paper does not state it
/// ([`JudgedClaim::chosen`] not empty), else *at the stated parameters*; the chosen rows
/// whose parameter was fitted to the claims are counted too.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SummaryCounts {
    /// The rows at the paper's stated parameters.
    pub stated: VerdictCounts,
    /// The rows at chosen parameters.
    pub chosen: VerdictCounts,
    /// Of the chosen rows, those with a parameter fitted to the claims.
    pub fitted: usize,
}

impl SummaryCounts {
    /// Counts `claims` by the rule of [`SummaryCounts`].
    pub fn of(claims: &[JudgedClaim]) -> SummaryCounts {
        let mut s = SummaryCounts::default();
        for c in claims {
            let group = if c.chosen.is_empty() {
                &mut s.stated
            } else {
                &mut s.chosen
            };
            match c.judgement.verdict {
                Verdict::Reproduced => group.reproduced += 1,
                Verdict::Shifted { .. } => group.shifted += 1,
                Verdict::NotReproduced => group.not_reproduced += 1,
                Verdict::CouldNotJudge { .. } => group.not_judged += 1,
            }
            if c.chosen.iter().any(|p| p.fitted_to_claims) {
                s.fitted += 1;
            }
        }
        s
    }
}

/// A finding of this implementation (not a claim of the paper): a second stable motion at
/// ω = 1.15, computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coexistence {
    /// The ω.
    pub omega: f64,
    /// The down sweep's point there (reached by continuation from below).
    pub continued: SweepPointEvidence,
    /// Runs from rest at the base tolerance, ten times tighter and ten times looser.
    pub from_rest: Vec<(Tolerances, CaseEvidence)>,
    /// A run at the base tolerance from the final state of the first run from rest whose q
    /// differs from the continued one, over a long record.
    pub confirmed: Option<CaseEvidence>,
}

impl Coexistence {
    /// The two q that coexist: the continued one and the confirmed one, when both are
    /// periodic and differ.
    pub fn coexisting(&self) -> Option<((usize, usize), (usize, usize))> {
        let a = match &self.continued.outcome {
            Ok(s) if s.periodicity.label == MotionLabel::Periodic => {
                (s.periodicity.p, s.periodicity.n)
            }
            _ => return None,
        };
        let b = match self.confirmed.as_ref().map(|c| &c.outcome) {
            Some(Ok(m)) if m.periodicity.label == MotionLabel::Periodic => {
                (m.periodicity.p, m.periodicity.n)
            }
            _ => return None,
        };
        (a != b).then_some((a, b))
    }
}

/// The serialisable result of the study: every claim with its evidence and verdict, and
/// the evidence of the scans and sweeps behind them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyReport {
    /// The options it ran with.
    pub options: StudyOptions,
    /// The claims, judged.
    pub claims: Vec<JudgedClaim>,
    /// The §5.2 and §5.3 scans.
    pub scans: Vec<Scan>,
    /// The parameters chosen by the study.
    pub chosen: Vec<ChosenParameter>,
    /// Every sweep, as evidence (probes only in those the claims are read from).
    pub sweeps: Vec<SweepEvidence>,
    /// Every figure case and probe.
    pub cases: Vec<CaseEvidence>,
    /// The coexistence finding.
    pub coexistence: Coexistence,
}

/// A case run kept for its figure.
#[derive(Debug, Clone)]
pub struct CaseRun {
    /// Its name (`fig10`, `probe-fig09-down-1.1206`, …).
    pub name: String,
    /// What the paper (or the study) says it shows.
    pub description: String,
    /// The varied parameter.
    pub param: Param,
    /// Its value.
    pub value: f64,
    /// The run.
    pub spec: RunSpec,
    /// Its output (with the resolved trajectory of the plotted periods).
    pub output: RunOutput,
    /// The spectra of its samples.
    pub spectra: Option<StateSpectra>,
    /// Its evidence.
    pub evidence: CaseEvidence,
}

/// A sweep kept for its figure.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// Its name, e.g. `fig09-up`.
    pub name: String,
    /// Its specification.
    pub spec: SweepSpec,
    /// Its points.
    pub points: Vec<PointResult>,
}

/// The study's result: the report and the runs behind the figures.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// The report.
    pub report: StudyReport,
    /// The sweeps.
    pub sweeps: Vec<SweepRun>,
    /// The successful case runs.
    pub cases: Vec<CaseRun>,
    /// The branches continued for the bifurcation claims, by claim id (for figures).
    pub branches: Vec<(String, Branch<4>)>,
}

impl StudyOutcome {
    /// The sweep named `name`.
    pub fn sweep(&self, name: &str) -> Option<&SweepRun> {
        self.sweeps.iter().find(|s| s.name == name)
    }

    /// The case named `name`.
    pub fn case(&self, name: &str) -> Option<&CaseRun> {
        self.cases.iter().find(|s| s.name == name)
    }
}

/// The ω range of Fig 9.
pub const FIG9_RANGE: (f64, f64) = (1.08, 1.15);
/// The μk22 range of Fig 20.
pub const FIG20_RANGE: (f64, f64) = (100.0, 1100.0);
/// The μk22 range of Fig 23.
pub const FIG23_RANGE: (f64, f64) = (100.0, 1450.0);

/// The figure cases of §5.1 that the paper draws at stated ω (Figs 10, 11, 13–19) and the
/// two of Fig 12, whose ω the paper does not state: (name, ω, the paper's words, ω chosen).
pub const OMEGA_FIGURES: [(&str, f64, &str, bool); 11] = [
    (
        "fig10",
        1.13820,
        "stable 1/1, fundamental frequency only",
        false,
    ),
    (
        "fig11",
        1.13775,
        "quasi-periodic after the Hopf bifurcation",
        false,
    ),
    (
        "fig12a",
        1.1365,
        "quasi-periodic, the invariant ring breaks and grows",
        true,
    ),
    ("fig12b", 1.1358, "27/27 phase locking", true),
    (
        "fig13",
        1.1352,
        "quasi-periodic, two main frequencies",
        false,
    ),
    (
        "fig14",
        1.13415,
        "Neimark-Sacker: three incommensurate frequencies",
        false,
    ),
    ("fig15", 1.0972, "9/9 periodic, 9 fixed points", false),
    (
        "fig16",
        1.0961,
        "9 invariant circles T¹₉/₉ after a Hopf bifurcation",
        false,
    ),
    (
        "fig17",
        1.0957,
        "the 9 circles deform, multi-period oscillation",
        false,
    ),
    (
        "fig18",
        1.0945,
        "2T¹₉/₉ torus doubling, four main frequencies",
        false,
    ),
    ("fig19", 1.0935, "chaos, strange attractor", false),
];

/// How the two Fig 12 values were chosen.
pub const FIG12_CHOICE: &str = "the paper states no ω for Fig 12; 1.1365 (12a) and 1.1358 (12b) \
    lie between Figs 11 and 13 in the paper's order; the figure only, no verdict depends on it";

/// When a case computes λ1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lyapunov {
    /// Only if the periodicity test finds no period.
    IfAperiodic,
    /// Never.
    Never,
}

/// A run to make.
#[derive(Debug, Clone)]
struct Task {
    name: String,
    description: String,
    param: Param,
    value: f64,
    spec: RunSpec,
    start: StartSource,
    lyapunov: Lyapunov,
    lyapunov_periods: u64,
    /// Put the record through the convergence gate (figure cases and probes).
    gate: bool,
    /// Keep the run for a figure.
    keep: bool,
}

fn span_of(section: &[[f64; 4]]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (c, o) in out.iter_mut().enumerate() {
        let (lo, hi) = section
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s[c]), b.max(s[c]))
            });
        *o = if lo <= hi { hi - lo } else { 0.0 };
    }
    out
}

fn section_states(points: &[SectionPoint<4>]) -> Vec<[f64; 4]> {
    points.iter().map(|p| p.state).collect()
}

fn run_task(task: &Task, s: &StudySettings) -> (CaseEvidence, Option<CaseRun>) {
    let plot_periods = s.plot_periods;
    let evidence = |outcome| CaseEvidence {
        name: task.name.clone(),
        param: task.param,
        value: task.value,
        params: task.spec.params,
        start: task.start.clone(),
        outcome,
    };
    let run = |spec: &RunSpec| {
        if task.keep {
            let dt = spec.default_sample_dt() / 2.0;
            simulate_with_trajectory(
                spec,
                TrajectoryRequest {
                    last_periods: plot_periods,
                    dt,
                },
            )
        } else {
            simulate(spec)
        }
    };
    let out = match run(&task.spec) {
        Ok(o) => o,
        Err(e) => return (evidence(Err(e)), None),
    };
    let lyapunov = match task.lyapunov {
        Lyapunov::IfAperiodic => Some(task.lyapunov_periods),
        Lyapunov::Never => None,
    };
    let gate = task.gate.then(|| study_gate(&task.spec));
    let (spec, out, verdict) = match gate.as_ref() {
        Some(opts) => match extend_to_cap(&task.spec, out, opts, &run) {
            Ok((spec, out, verdict)) => (spec, out, verdict),
            Err(e) => return (evidence(Err(e)), None),
        },
        None => (task.spec, out, None),
    };
    // The gate's verdict on the record measured: the one extend_to_cap already gave when it
    // kept the record, else the gate asked on the new record.
    let verdict = match (verdict, gate.as_ref()) {
        (Some(v), _) => Some(v),
        (None, Some(opts)) => match gate_evidence(&spec, &out, opts) {
            Ok((_, v)) => Some(v),
            Err(e) => return (evidence(Err(e)), None),
        },
        (None, None) => None,
    };
    let (mut measure, spectra) = match measure_with(&spec, &out, lyapunov, verdict) {
        Ok(m) => m,
        Err(e) => return (evidence(Err(e)), None),
    };
    measure.transient = Some(spec.transient_periods);
    let aperiodic = out.periodicity.label == MotionLabel::Aperiodic;
    let ev = evidence(Ok(measure));
    let mut out = out;
    if task.keep && aperiodic && !task.name.starts_with("probe-") {
        extend_section(&spec, &mut out, s.figure_section_points);
    }
    let run = task.keep.then(|| CaseRun {
        name: task.name.clone(),
        description: task.description.clone(),
        param: task.param,
        value: task.value,
        spec,
        output: out,
        spectra,
        evidence: ev.clone(),
    });
    (ev, run)
}

/// The convergence gate's extension of a case, as a sweep point's
/// ([`wheelrail::analysis::gate_run::gate_run`]) but in one step: when the gate does not
/// settle the record of `out` (the run of `spec`) before the cap, the run goes on from its
/// end (`run`, which keeps the figure's trajectory) so that the transient before its new
/// record is the cap. Returns the spec the record belongs to (its transient the periods
/// before the record, its start the first run's), the record, and the gate's verdict on it
/// when the record is the first one (`None` after an extension: the new record has not been
/// asked yet).
fn extend_to_cap(
    spec: &RunSpec,
    out: RunOutput,
    opts: &GateOptions,
    run: &dyn Fn(&RunSpec) -> Result<RunOutput, IntegrationError>,
) -> Result<(RunSpec, RunOutput, Option<GateVerdict>), IntegrationError> {
    let (_, verdict) = gate_evidence(spec, &out, opts)?;
    let before = spec.transient_periods + spec.record_periods;
    if verdict.settled() || before >= opts.cap {
        return Ok((*spec, out, Some(verdict)));
    }
    let mut next = *spec;
    next.initial = out.final_state;
    next.transient_periods = opts.cap - before;
    next.settle = None;
    let longer = run(&next)?;
    let mut at_cap = *spec;
    at_cap.transient_periods = opts.cap;
    Ok((at_cap, longer, None))
}

/// The measures of a case: `out`, the run of `spec`, with its spectra (from its samples,
/// when `spec.sample_dt` is set) and measured frequencies; with `gate`, the convergence
/// gate's verdict ([`wheelrail::analysis::gate_run::gate_evidence`], without exponents and
/// without extending the run: the gate the sweep points pass); with `lyapunov_periods`, λ1
/// over that many periods where the record is aperiodic and the gate (if any) did not
/// decide the class ([`CaseMeasure::class`]): a record converging to a stable orbit needs
/// no exponent.
///
/// ```no_run
/// use wheelrail::run::{RunSpec, simulate};
/// use wheelrail_study::gather::{measure_case, study_gate};
/// let mut spec = RunSpec { transient_periods: 300, record_periods: 150, ..RunSpec::default() };
/// spec.params.omega = 1.1232;
/// spec.sample_dt = Some(spec.default_sample_dt());
/// let out = simulate(&spec).unwrap();
/// let (m, _) = measure_case(&spec, &out, Some(300), Some(&study_gate(&spec))).unwrap();
/// println!("{}", m.describe());
/// ```
pub fn measure_case(
    spec: &RunSpec,
    out: &RunOutput,
    lyapunov_periods: Option<u64>,
    gate: Option<&GateOptions>,
) -> Result<(CaseMeasure, Option<StateSpectra>), IntegrationError> {
    let gate = match gate {
        Some(opts) => Some(gate_evidence(spec, out, opts)?.1),
        None => None,
    };
    measure_with(spec, out, lyapunov_periods, gate)
}

/// [`measure_case`] with the gate's verdict on `out` already known.
fn measure_with(
    spec: &RunSpec,
    out: &RunOutput,
    lyapunov_periods: Option<u64>,
    gate: Option<GateVerdict>,
) -> Result<(CaseMeasure, Option<StateSpectra>), IntegrationError> {
    let aperiodic = out.periodicity.label == MotionLabel::Aperiodic;
    let undecided = gate.is_none_or(|g| g == GateVerdict::Stationary);
    let lyapunov = lyapunov_periods
        .filter(|_| aperiodic && undecided)
        .map(|periods| {
            largest_exponent_with(
                spec,
                out,
                LyapunovOptions::every_period(out.period, periods),
            )
            .map(|l| l.evidence)
        });
    let spectra = spec
        .sample_dt
        .and_then(|dt| state_spectra(&out.samples, dt).ok().flatten());
    let frequencies = spec.sample_dt.and_then(|dt| {
        first_frequency_content(&out.samples, dt, Some(spec.params.omega))
            .ok()
            .flatten()
    });
    let measure = CaseMeasure {
        frequencies,
        periodicity: out.periodicity,
        lyapunov,
        section_span: span_of(&section_states(&out.section)),
        section_points: out.section.len(),
        contact_fraction: out.contact_fraction,
        spectral_class: spectra.as_ref().map(|s| s.basis.class),
        base_frequencies: spectra
            .as_ref()
            .map(|s| {
                s.basis
                    .bases
                    .iter()
                    .map(|b| (b.omega, b.incommensurate))
                    .collect()
            })
            .unwrap_or_default(),
        gate,
        transient: None,
    };
    Ok((measure, spectra))
}

/// Continues a run from its final state until its section holds `points` points (at most
/// 50 000 periods more), for a figure of aperiodic motion: a record long enough for the
/// measures holds a few hundred section points, too few to show an attractor's structure.
/// The continuation's points are appended to `out.section`; a failed continuation leaves
/// the section as it was (the figure then shows what the record has).
fn extend_section(spec: &RunSpec, out: &mut RunOutput, points: usize) {
    let missing = points.saturating_sub(out.section.len());
    if missing == 0 || out.final_time <= 0.0 {
        return;
    }
    // Section points per forcing period over the record, at least one in a hundred.
    let rate = (out.section.len() as f64 / spec.record_periods.max(1) as f64).max(0.01);
    let mut more = *spec;
    more.initial = out.final_state;
    more.transient_periods = 0;
    // A tenth more periods than the record's rate asks, since an aperiodic motion's rate
    // varies.
    more.record_periods = ((1.1 * missing as f64 / rate).ceil() as u64).clamp(1, 50_000);
    more.sample_dt = None;
    if let Ok(next) = simulate(&more) {
        // The continuation starts at t = 0 on the forcing phase where the run ended (it
        // ended on a whole period), so its times are shifted to follow the record.
        let shift = out.final_time;
        out.section.extend(next.section.into_iter().map(|mut q| {
            q.t += shift;
            q
        }));
    }
}

/// A value with at most 5 decimals, for run names.
fn short(v: f64) -> String {
    let s = format!("{v:.5}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn with(spec: &RunSpec, param: Param, value: f64) -> Result<RunSpec, ParamError> {
    let mut s = *spec;
    s.params.set(param, value)?;
    Ok(s)
}

/// The sweep evidence of a list of points.
fn sweep_evidence(
    name: &str,
    spec: &SweepSpec,
    points: &[PointResult],
    ordinate: usize,
    start: StartSource,
) -> SweepEvidence {
    let n = spec.points.max(2) as f64 - 1.0;
    SweepEvidence {
        name: name.into(),
        param: spec.param,
        direction: if spec.to >= spec.from {
            Direction::Increasing
        } else {
            Direction::Decreasing
        },
        step: (spec.to - spec.from).abs() / n,
        ordinate,
        start,
        points: points
            .iter()
            .map(|r| SweepPointEvidence {
                value: r.value,
                outcome: r.outcome.as_ref().map_err(Clone::clone).map(|d| {
                    let states: Vec<[f64; 4]> = d.section.iter().map(|p| p.state).collect();
                    PointSummary {
                        periodicity: d.periodicity,
                        section_span: span_of(&states),
                        section_points: states.len(),
                        gate: d.gate.as_ref().map(|g| g.verdict),
                    }
                }),
            })
            .collect(),
        probes: Vec::new(),
        gate: wheelrail::analysis::sweep::gate_counts(points),
    }
}

/// The final state of the successful point nearest `value`, with its value.
fn nearest_start(points: &[PointResult], value: f64) -> Option<([f64; 4], f64)> {
    points
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|d| (d.final_state, r.value)))
        .min_by(|a, b| (a.1 - value).abs().total_cmp(&(b.1 - value).abs()))
}

/// The cap of the convergence gate's extension over a sweep's transient: 10 × 300 = 3000
/// periods in the full study, the record length at which the false labels of a 300-period
/// transient resolve (issue 15).
pub const GATE_CAP_FACTOR: u64 = 10;

/// The convergence gate of the study's sweeps: cap [`GATE_CAP_FACTOR`] × the transient,
/// shooting n = 1, 2 from aperiodic records, and no exponents: a stationary aperiodic band
/// takes the class of its probe, which runs longer than a sweep point's record.
pub fn study_gate(base: &RunSpec) -> GateOptions {
    GateOptions {
        cap: GATE_CAP_FACTOR * base.transient_periods.max(1),
        exponents: false,
        ..GateOptions::default()
    }
}

/// An up sweep from rest, then a down sweep from the up sweep's last successful point.
struct UpDown {
    up: SweepRun,
    down: SweepRun,
    down_start: StartSource,
}

fn up_down(
    hooks: &dyn StudyHooks,
    stem: &str,
    base: &RunSpec,
    param: Param,
    (lo, hi): (f64, f64),
    points: usize,
) -> Result<UpDown, StudyError> {
    let make = |base: RunSpec, from: f64, to: f64| SweepSpec {
        base,
        param,
        from,
        to,
        points,
        mode: SweepMode::Follow,
        blocks: 1,
        analyses: PointAnalyses {
            convergence_gate: Some(study_gate(&base)),
            ..Default::default()
        },
    };
    let up_spec = make(*base, lo, hi);
    up_spec.validate()?;
    let up_name = format!("{stem}-up");
    let up = hooks.sweep(&up_name, &up_spec)?;
    let mut down_base = *base;
    let down_start = match up
        .iter()
        .rev()
        .find_map(|r| r.outcome.as_ref().ok().map(|d| (d.final_state, r.value)))
    {
        Some((state, value)) => {
            down_base.initial = state;
            StartSource::SweepPoint {
                sweep: up_name.clone(),
                value,
            }
        }
        None => StartSource::Rest,
    };
    let down_spec = make(down_base, hi, lo);
    let down_name = format!("{stem}-down");
    let down = hooks.sweep(&down_name, &down_spec)?;
    Ok(UpDown {
        up: SweepRun {
            name: up_name,
            spec: up_spec,
            points: up,
        },
        down: SweepRun {
            name: down_name,
            spec: down_spec,
            points: down,
        },
        down_start,
    })
}

/// The state claims of a section, in order.
fn state_claims(claims: &[Claim], section: PaperSection) -> Vec<&Claim> {
    claims
        .iter()
        .filter(|c| c.section == section && matches!(c.kind, ClaimKind::State { .. }))
        .collect()
}

fn claim_zeta(claim: &Claim) -> Option<f64> {
    claim
        .fixed
        .iter()
        .find(|(p, _)| *p == Param::Zeta)
        .map(|(_, v)| *v)
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n && n > 1 {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64
            }
        })
        .collect()
}

/// The measures of one scan run: `spec` run from its start, through the convergence gate
/// the sweep points pass ([`gate_run`] with [`study_gate`]: while the verdict is not
/// settled, the transient is doubled up to the cap), so that an unconverged transient (the
/// slow 1/1 focus near ω = 1.1232, whose record from rest reads "aperiodic") cannot choose
/// the section's ω; λ1 over `lyapunov_periods` where the record is aperiodic and the gate
/// did not decide the class. The measure's transient is the one the gate ended with.
///
/// ```no_run
/// use wheelrail::run::RunSpec;
/// use wheelrail_study::gather::scan_measure;
/// let mut spec = RunSpec { transient_periods: 400, record_periods: 100, ..RunSpec::default() };
/// spec.params.omega = 1.1232;
/// let m = scan_measure(&spec, None).unwrap();
/// println!("{}", m.describe()); // 1/1, converging, |μ|max = 0.987
/// ```
pub fn scan_measure(
    spec: &RunSpec,
    lyapunov_periods: Option<u64>,
) -> Result<CaseMeasure, IntegrationError> {
    let out = simulate(spec)?;
    let gated = gate_run(spec, out, &study_gate(spec))?;
    let mut at = *spec;
    at.transient_periods = gated.transient;
    let (mut measure, _) = measure_with(&at, &gated.output, lyapunov_periods, Some(gated.verdict))?;
    measure.transient = Some(gated.transient);
    Ok(measure)
}

/// The scan of one section: every (ω, state claim) from rest, judged alone.
fn scan(
    hooks: &dyn StudyHooks,
    claims: &[&Claim],
    base: &RunSpec,
    o: &StudyOptions,
) -> Result<Vec<ScanRow>, StudyError> {
    let s = &o.settings;
    let omegas = grid(FIG9_RANGE.0, FIG9_RANGE.1, s.scan_points);
    let mut tasks = Vec::new();
    for &omega in &omegas {
        for c in claims {
            let ClaimKind::State { value, state } = &c.kind else {
                continue;
            };
            let mut spec = with(base, Param::Omega, omega)?;
            for (p, v) in &c.fixed {
                spec.params.set(*p, *v)?;
            }
            spec.params.set(c.param, *value)?;
            spec.transient_periods = s.scan_transient;
            spec.record_periods = s.scan_record;
            spec.initial = [0.0; 4];
            tasks.push((
                c.id.clone(),
                Task {
                    name: format!("scan-{}-{omega:.4}", c.id),
                    description: String::new(),
                    param: c.param,
                    value: *value,
                    spec,
                    start: StartSource::Rest,
                    lyapunov: if state.is_periodic() {
                        Lyapunov::Never
                    } else {
                        Lyapunov::IfAperiodic
                    },
                    lyapunov_periods: s.scan_lyapunov,
                    gate: false,
                    keep: false,
                },
            ));
        }
    }
    let results: Vec<CaseEvidence> = tasks
        .par_iter()
        .map(|(_, t)| {
            let lyapunov = match t.lyapunov {
                Lyapunov::IfAperiodic => Some(t.lyapunov_periods),
                Lyapunov::Never => None,
            };
            let r = CaseEvidence {
                name: t.name.clone(),
                param: t.param,
                value: t.value,
                params: t.spec.params,
                start: t.start.clone(),
                outcome: scan_measure(&t.spec, lyapunov),
            };
            hooks.progress(1);
            r
        })
        .collect();
    let per = claims.len();
    let rows = omegas
        .iter()
        .enumerate()
        .map(|(i, &omega)| {
            let entries: Vec<ScanEntry> = (0..per)
                .map(|j| {
                    let evidence = results[i * per + j].clone();
                    let ev = Evidence {
                        case: Some(evidence.clone()),
                        ..Evidence::default()
                    };
                    ScanEntry {
                        claim: claims[j].id.clone(),
                        verdict: judge(claims[j], &ev, &o.rules).verdict,
                        evidence,
                    }
                })
                .collect();
            let score = entries
                .iter()
                .filter(|e| e.verdict == Verdict::Reproduced)
                .count();
            ScanRow {
                omega,
                entries,
                score,
            }
        })
        .collect();
    Ok(rows)
}

/// The ω a section is judged at, picked from its scan by [`pick_omega`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmegaPick {
    /// The ω used.
    pub omega: f64,
    /// Whether it was fitted to the claims ([`choose`]) rather than an unfitted reading.
    pub fitted: bool,
    /// Its row's score.
    pub score: usize,
    /// Why an unfitted reading is plausible (empty for the fitted choice).
    pub why: &'static str,
}

/// The unfitted readings of a section's ω, in order of preference, with why each is
/// plausible: the scan's last row (ω = 1.15, the upper end of §5.1's window and the preset's
/// ω) and its first (1.08, the lower end). Neither looks at the claims.
pub fn unfitted_rows(rows: &[ScanRow]) -> [(Option<&ScanRow>, &'static str); 2] {
    [
        (
            rows.last(),
            "the upper end of §5.1's ω range, the preset's ω",
        ),
        (rows.first(), "the lower end of §5.1's ω range"),
    ]
}

/// The one rule for the ω of §5.2 and §5.3 (which the paper does not state): where an
/// unfitted reading ([`unfitted_rows`]) scores as well as the best row of the scan, the
/// first such reading is used, not fitted to the claims it then judges; otherwise the
/// fitted choice of [`choose`]. `None` for an empty scan.
///
/// ```
/// use wheelrail_study::gather::{ScanRow, pick_omega};
/// let row = |omega, score| ScanRow { omega, entries: vec![], score };
/// // ω = 1.15 scores 3 as the best rows do: it is used, unfitted.
/// let p = pick_omega(&[row(1.08, 1), row(1.1, 3), row(1.15, 3)]).unwrap();
/// assert_eq!((p.omega, p.fitted), (1.15, false));
/// // Both ends score less than the best: the fitted middle of the best run.
/// let p = pick_omega(&[row(1.08, 2), row(1.1, 3), row(1.15, 2)]).unwrap();
/// assert_eq!((p.omega, p.fitted), (1.1, true));
/// ```
pub fn pick_omega(rows: &[ScanRow]) -> Option<OmegaPick> {
    let (fitted, (best, _, _)) = choose(rows)?;
    for (row, why) in unfitted_rows(rows) {
        if let Some(r) = row.filter(|r| r.score >= best) {
            return Some(OmegaPick {
                omega: r.omega,
                fitted: false,
                score: r.score,
                why,
            });
        }
    }
    Some(OmegaPick {
        omega: fitted,
        fitted: true,
        score: best,
        why: "",
    })
}

/// The middle of the longest run of consecutive best-scoring rows (the first on a tie):
/// (ω, (best score, first ω of the run, last ω of the run)).
pub fn choose(rows: &[ScanRow]) -> Option<(f64, (usize, f64, f64))> {
    let best = rows.iter().map(|r| r.score).max()?;
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.score == best {
            match runs.last_mut() {
                Some((_, end)) if *end + 1 == i => *end = i,
                _ => runs.push((i, i)),
            }
        }
    }
    let (a, b) = *runs.iter().max_by_key(|(a, b)| (b - a, usize::MAX - a))?;
    Some((
        rows[(a + b) / 2].omega,
        (best, rows[a].omega, rows[b].omega),
    ))
}

/// Probe tasks for the aperiodic bands of a sweep: the middle point of each, started from
/// that point's final state.
fn probe_tasks(sweep: &SweepRun, o: &StudyOptions) -> Vec<(usize, Task)> {
    let s = &o.settings;
    regimes(&sweep.points)
        .iter()
        .filter(|r| r.label == wheelrail::analysis::sweep::PointLabel::Aperiodic)
        .filter_map(|r| {
            let i = probe_point(r.first, r.last);
            let point = &sweep.points[i];
            let d = point.outcome.as_ref().ok()?;
            let mut spec = sweep.spec.point_spec(point.value, d.final_state);
            spec.transient_periods = s.probe_transient;
            spec.record_periods = s.case_record;
            spec.sample_dt = Some(spec.default_sample_dt());
            Some((
                i,
                Task {
                    name: format!("probe-{}-{}", sweep.name, short(point.value)),
                    description: format!(
                        "the probe of the aperiodic band {} to {} of {}",
                        r.from, r.to, sweep.name
                    ),
                    param: sweep.spec.param,
                    value: point.value,
                    spec,
                    start: StartSource::SweepPoint {
                        sweep: sweep.name.clone(),
                        value: point.value,
                    },
                    lyapunov: Lyapunov::IfAperiodic,
                    lyapunov_periods: s.lyapunov,
                    gate: true,
                    keep: true,
                },
            ))
        })
        .collect()
}

/// A figure case at `value` of `param`, started from the nearest successful point of
/// `sweep`; `None` when every point of the sweep failed (the case then has no start).
#[allow(clippy::too_many_arguments)]
fn figure_task(
    name: &str,
    description: &str,
    spec: RunSpec,
    param: Param,
    value: f64,
    sweep: &SweepRun,
    o: &StudyOptions,
) -> Result<Option<Task>, StudyError> {
    let s = &o.settings;
    let mut spec = with(&spec, param, value)?;
    spec.transient_periods = s.case_transient;
    spec.record_periods = s.case_record;
    spec.sample_dt = Some(spec.default_sample_dt());
    let Some((state, from)) = nearest_start(&sweep.points, value) else {
        return Ok(None);
    };
    spec.initial = state;
    Ok(Some(Task {
        name: name.into(),
        description: description.into(),
        param,
        value,
        spec,
        start: StartSource::SweepPoint {
            sweep: sweep.name.clone(),
            value: from,
        },
        lyapunov: Lyapunov::IfAperiodic,
        lyapunov_periods: s.lyapunov,
        gate: true,
        keep: true,
    }))
}

/// A case with no start: every point of its sweep failed.
fn unstarted(
    name: &str,
    param: Param,
    value: f64,
    spec: &RunSpec,
    sweep: &SweepRun,
) -> CaseEvidence {
    let error = sweep
        .points
        .iter()
        .find_map(|r| r.outcome.as_ref().err().cloned())
        .unwrap_or(IntegrationError::Invalid(ParamError::new(
            "sweep points",
            0.0,
            "the sweep has no points",
        )));
    CaseEvidence {
        name: name.into(),
        param,
        value,
        params: spec.params,
        start: StartSource::Unstarted {
            sweep: sweep.name.clone(),
        },
        outcome: Err(error),
    }
}

/// The name of the figure case of a state claim: its figure's case (`fig11` for
/// `5.1-fig11`), or `case-<id>` for a claim whose figure has none.
pub fn case_name(claim: &Claim) -> String {
    match claim.id.split_once("-fig") {
        Some((_, fig)) => format!("fig{fig}"),
        None => format!("case-{}", claim.id),
    }
}

/// Runs the study.
///
/// ```no_run
/// use wheelrail_study::{InMemory, StudyOptions, StudySettings, ModelSetup, Rules, run_study};
/// let options = StudyOptions { model: ModelSetup::paper(), settings: StudySettings::quick(), rules: Rules::default() };
/// let outcome = run_study(&options, &InMemory).unwrap();
/// for c in &outcome.report.claims {
///     println!("{}: {}", c.claim.id, c.judgement.verdict.label());
/// }
/// ```
pub fn run_study(o: &StudyOptions, hooks: &dyn StudyHooks) -> Result<StudyOutcome, StudyError> {
    let s = &o.settings;
    let claims = paper_claims();
    let base = o.model.run_spec();
    base.validate()?;
    let mut sweep_base = base;
    sweep_base.transient_periods = s.sweep_transient;
    sweep_base.record_periods = s.sweep_record;
    let s52 = state_claims(&claims, PaperSection::S52);
    let s53 = state_claims(&claims, PaperSection::S53);
    let zeta52 = s52
        .first()
        .and_then(|c| claim_zeta(c))
        .unwrap_or(base.params.zeta);
    let zeta53 = s53
        .first()
        .and_then(|c| claim_zeta(c))
        .unwrap_or(base.params.zeta);

    // 1.–3. Fig 9 beside the scans and the μk22 sweeps.
    type Mu = (Vec<ScanRow>, Vec<ScanRow>, f64, f64, UpDown, UpDown);
    let (fig9, mu): (Result<UpDown, StudyError>, Result<Mu, StudyError>) = rayon::join(
        || {
            up_down(
                hooks,
                "fig09",
                &sweep_base,
                Param::Omega,
                FIG9_RANGE,
                s.fig9_points,
            )
        },
        || {
            let (a, b) = rayon::join(
                || scan(hooks, &s52, &base, o),
                || scan(hooks, &s53, &base, o),
            );
            let (scan52, scan53) = (a?, b?);
            let w52 = pick_omega(&scan52).map_or(base.params.omega, |c| c.omega);
            let w53 = pick_omega(&scan53).map_or(base.params.omega, |c| c.omega);
            let b52 = with(&with(&sweep_base, Param::Zeta, zeta52)?, Param::Omega, w52)?;
            let b53 = with(&with(&sweep_base, Param::Zeta, zeta53)?, Param::Omega, w53)?;
            let (m52, m53) = rayon::join(
                || {
                    let n = s.mk_points(FIG20_RANGE.0, FIG20_RANGE.1);
                    up_down(hooks, "fig20", &b52, Param::MuK22, FIG20_RANGE, n)
                },
                || {
                    let n = s.mk_points(FIG23_RANGE.0, FIG23_RANGE.1);
                    up_down(hooks, "fig23", &b53, Param::MuK22, FIG23_RANGE, n)
                },
            );
            Ok((scan52, scan53, w52, w53, m52?, m53?))
        },
    );
    let fig9 = fig9?;
    let (scan52, scan53, w52, w53, fig20, fig23) = mu?;

    // 4. Probes, figure cases and the coexistence runs.
    let mut tasks: Vec<Task> = Vec::new();
    let mut probe_of: Vec<(String, usize, usize)> = Vec::new(); // (sweep, point, task)
    for sweep in [&fig9.down, &fig20.up, &fig23.up] {
        for (point, t) in probe_tasks(sweep, o) {
            probe_of.push((sweep.name.clone(), point, tasks.len()));
            tasks.push(t);
        }
    }
    let mut unstarted_cases = Vec::new();
    for (name, omega, paper, _) in OMEGA_FIGURES {
        match figure_task(name, paper, base, Param::Omega, omega, &fig9.down, o)? {
            Some(t) => tasks.push(t),
            None => unstarted_cases.push(unstarted(name, Param::Omega, omega, &base, &fig9.down)),
        }
    }
    for (claims_of, zeta, omega, sweep) in [
        (&s52, zeta52, w52, &fig20.up),
        (&s53, zeta53, w53, &fig23.up),
    ] {
        for c in claims_of {
            let ClaimKind::State { value, .. } = c.kind else {
                continue;
            };
            let spec = with(&with(&base, Param::Zeta, zeta)?, Param::Omega, omega)?;
            let name = case_name(c);
            match figure_task(&name, &c.statement, spec, c.param, value, sweep, o)? {
                Some(t) => tasks.push(t),
                None => unstarted_cases.push(unstarted(&name, c.param, value, &spec, sweep)),
            }
        }
    }
    // Runs from rest at ω = 1.15 at three tolerances.
    let omega_hi = FIG9_RANGE.1;
    let t0 = base.solver.tol;
    let tols = [
        t0,
        Tolerances {
            rtol: (t0.rtol / 10.0).max(1e-15),
            atol: t0.atol / 10.0,
        },
        Tolerances {
            rtol: (t0.rtol * 10.0).min(1e-3),
            atol: t0.atol * 10.0,
        },
    ];
    let first_rest = tasks.len();
    for tol in tols {
        let mut spec = with(&base, Param::Omega, omega_hi)?;
        spec.solver.tol = tol;
        spec.transient_periods = s.scan_transient;
        spec.record_periods = s.scan_record;
        spec.initial = [0.0; 4];
        tasks.push(Task {
            name: format!("coexistence-rest-rtol{:e}", tol.rtol),
            description: String::new(),
            param: Param::Omega,
            value: omega_hi,
            spec,
            start: StartSource::Rest,
            lyapunov: Lyapunov::Never,
            lyapunov_periods: 0,
            gate: false,
            keep: true,
        });
    }
    let results: Vec<(CaseEvidence, Option<CaseRun>)> = tasks
        .par_iter()
        .map(|t| {
            let r = run_task(t, s);
            hooks.progress(1);
            r
        })
        .collect();

    // The coexistence confirmation: from the first run from rest whose q differs.
    let continued_point = fig9.down.points.first().cloned();
    let continued_q = continued_point.as_ref().and_then(|p| match &p.outcome {
        Ok(d) if d.periodicity.label == MotionLabel::Periodic => {
            Some((d.periodicity.p, d.periodicity.n))
        }
        _ => None,
    });
    let differing = (first_rest..first_rest + tols.len()).find(|&k| {
        matches!(&results[k].0.outcome, Ok(m) if m.periodicity.label == MotionLabel::Periodic
            && Some((m.periodicity.p, m.periodicity.n)) != continued_q)
    });
    let confirmed = differing.and_then(|k| {
        let run = results[k].1.as_ref()?;
        let mut spec = base;
        spec.params.omega = omega_hi;
        spec.initial = run.output.final_state;
        spec.transient_periods = 0;
        spec.record_periods = s.case_record;
        spec.sample_dt = Some(spec.default_sample_dt());
        let task = Task {
            name: "coexistence-confirmed".into(),
            description: "the second motion at ω = 1.15, continued at the base tolerance".into(),
            param: Param::Omega,
            value: omega_hi,
            spec,
            start: StartSource::Run {
                run: tasks[k].name.clone(),
            },
            lyapunov: Lyapunov::Never,
            lyapunov_periods: 0,
            gate: false,
            keep: true,
        };
        let r = run_task(&task, s);
        hooks.progress(1);
        Some(r)
    });

    // The sweeps as evidence, with their probes.
    let evidence_of = |run: &SweepRun, ordinate: usize, start: StartSource| {
        let mut ev = sweep_evidence(&run.name, &run.spec, &run.points, ordinate, start);
        for (name, point, k) in &probe_of {
            if *name == run.name {
                ev.probes.push(ProbeEvidence {
                    point: *point,
                    case: results[*k].0.clone(),
                });
            }
        }
        ev
    };
    let (v1, x2) = (1, 2);
    let fig9_up = evidence_of(&fig9.up, v1, StartSource::Rest);
    let fig9_down = evidence_of(&fig9.down, v1, fig9.down_start.clone());
    let fig20_up = evidence_of(&fig20.up, x2, StartSource::Rest);
    let fig20_down = evidence_of(&fig20.down, x2, fig20.down_start.clone());
    let fig23_up = evidence_of(&fig23.up, x2, StartSource::Rest);
    let fig23_down = evidence_of(&fig23.down, x2, fig23.down_start.clone());

    // The chosen parameters.
    let fitted = |section: PaperSection, rows: &[ScanRow], w: f64| {
        let (best, a, b) = choose(rows).map_or((0, w, w), |c| c.1);
        let n = rows.first().map_or(0, |r| r.entries.len());
        let scan = "a scan judges this section's state claims on runs from rest at each ω of \
                    [1.08, 1.15]";
        let pick = pick_omega(rows);
        let (how, fitted_to_claims) = match pick {
            Some(p) if !p.fitted => (
                format!(
                    "{scan}; the unfitted reading ω = {} ({}) scores {}/{n}, as well as the \
                     best rows ([{a:.4}, {b:.4}]), so it is used, not fitted to the claims",
                    p.omega, p.why, p.score
                ),
                false,
            ),
            _ => (
                format!(
                    "{scan}; the chosen ω is the middle of the longest run of best-scoring ω, \
                     here a score of {best}/{n} on [{a:.4}, {b:.4}] (no unfitted reading, \
                     ω = 1.15 or 1.08, scores as well)"
                ),
                true,
            ),
        };
        ChosenParameter {
            section,
            param: Param::Omega,
            value: w,
            how,
            fitted_to_claims,
        }
    };
    let chosen = vec![
        fitted(PaperSection::S52, &scan52, w52),
        fitted(PaperSection::S53, &scan53, w53),
    ];
    let scans = [
        (PaperSection::S52, &scan52, w52),
        (PaperSection::S53, &scan53, w53),
    ]
    .into_iter()
    .map(|(section, rows, w)| Scan {
        section,
        rows: rows.clone(),
        best: choose(rows).map_or((0, w, w), |c| c.1),
        chosen: w,
    })
    .collect::<Vec<_>>();

    // 5. Continuation of the orbit each bifurcation claim starts from.
    let runs_by_claim = [
        &fig9.up,
        &fig9.down,
        &fig20.up,
        &fig20.down,
        &fig23.up,
        &fig23.down,
    ];
    let located: Vec<Option<LocateResult>> = claims
        .par_iter()
        .map(
            |c| match locate_bifurcations(c, runs_by_claim[claim_sweep(c)]) {
                Err(ContinuationGap::NotLocatable) => None,
                r => {
                    hooks.progress(1);
                    Some(r)
                }
            },
        )
        .collect();

    // 5b. The collision evidence of each crisis claim's entries into chaos.
    let collisions: Vec<Vec<CrisisCollision>> = claims
        .par_iter()
        .map(|c| match c.kind {
            ClaimKind::Bifurcation {
                bifurcation: BifurcationKind::BoundaryCrisis,
                ..
            } => crisis_collisions(runs_by_claim[claim_sweep(c)], &o.rules.crisis),
            _ => Vec::new(),
        })
        .collect();

    // 6. Evidence and judgement of every claim.
    let case_evidence = |name: &str| {
        results
            .iter()
            .map(|r| &r.0)
            .chain(&unstarted_cases)
            .find(|c| c.name == name)
            .cloned()
    };
    let all_located = &located;
    let judged = claims
        .iter()
        .zip(&located)
        .zip(collisions)
        .map(|((c, located), collisions)| {
            let sweep = [
                &fig9_up,
                &fig9_down,
                &fig20_up,
                &fig20_down,
                &fig23_up,
                &fig23_down,
            ][claim_sweep(c)];
            let scan_rows = match c.section {
                PaperSection::S51 => None,
                PaperSection::S52 => Some(&scan52),
                PaperSection::S53 => Some(&scan53),
            };
            let case = match c.kind {
                ClaimKind::State { .. } => case_evidence(&case_name(c)),
                _ => None,
            };
            let (continuation, continuation_missing) = match located {
                None => (range_branch(c, &claims, all_located), None),
                Some(Ok((ev, _))) => (Some(ev.clone()), None),
                Some(Err(gap)) => (None, Some(gap.to_string())),
            };
            let evidence = Evidence {
                case,
                sweep: Some(sweep.clone()),
                continuation,
                continuation_missing,
                collisions,
            };
            let judgement = judge(c, &evidence, &o.rules);
            let used: Vec<ChosenParameter> = chosen
                .iter()
                .filter(|p| p.section == c.section && c.unstated.contains(&p.param))
                .cloned()
                .collect();
            let readings = match (scan_rows, &c.kind) {
                (Some(rows), ClaimKind::State { .. }) => readings(c, rows)
                    .into_iter()
                    .filter(|r| !used.iter().any(|p| p.value == r.value))
                    .collect(),
                _ => Vec::new(),
            };
            JudgedClaim {
                claim: c.clone(),
                evidence,
                judgement,
                chosen: used,
                readings,
            }
        })
        .collect();

    let coexistence = Coexistence {
        omega: omega_hi,
        continued: fig9_down
            .points
            .first()
            .cloned()
            .unwrap_or(SweepPointEvidence {
                value: omega_hi,
                outcome: Err(IntegrationError::Invalid(ParamError::new(
                    "points",
                    0.0,
                    "the down sweep has no points",
                ))),
            }),
        from_rest: tols
            .iter()
            .enumerate()
            .map(|(i, t)| (*t, results[first_rest + i].0.clone()))
            .collect(),
        confirmed: confirmed.as_ref().map(|r| r.0.clone()),
    };

    let mut cases: Vec<CaseEvidence> = results
        .iter()
        .map(|r| r.0.clone())
        .filter(|c| !c.name.starts_with("coexistence"))
        .collect();
    cases.extend(unstarted_cases);
    let mut runs: Vec<CaseRun> = results.into_iter().filter_map(|r| r.1).collect();
    if let Some((_, Some(run))) = confirmed {
        runs.push(run);
    }
    let report = StudyReport {
        options: *o,
        claims: judged,
        scans,
        chosen,
        sweeps: vec![
            fig9_up, fig9_down, fig20_up, fig20_down, fig23_up, fig23_down,
        ],
        cases,
        coexistence,
    };
    let branches = claims
        .iter()
        .zip(located)
        .filter_map(|(c, l)| match l {
            Some(Ok((_, branch))) => Some((c.id.clone(), branch)),
            _ => None,
        })
        .collect();
    Ok(StudyOutcome {
        report,
        branches,
        sweeps: vec![
            fig9.up, fig9.down, fig20.up, fig20.down, fig23.up, fig23.down,
        ],
        cases: runs,
    })
}

/// The continued branch a range claim's band ends are read from
/// ([`crate::judge::band_end`]): for a range of periodic p/n, the continuation of a
/// bifurcation claim read from the same sweep whose orbit before is that p/n, when it
/// succeeded; `None` otherwise (the band's ends then come from the sweep).
fn range_branch(
    claim: &Claim,
    claims: &[Claim],
    located: &[Option<LocateResult>],
) -> Option<ContinuationEvidence> {
    let ClaimKind::Range {
        state: state @ ClaimedState::Periodic { .. },
        ..
    } = &claim.kind
    else {
        return None;
    };
    claims
        .iter()
        .zip(located)
        .find_map(|(c, l)| match (&c.kind, l) {
            (
                ClaimKind::Bifurcation {
                    before: Some(before),
                    ..
                },
                Some(Ok((ev, _))),
            ) if before == state && claim_sweep(c) == claim_sweep(claim) => Some(ev.clone()),
            _ => None,
        })
}

/// The claim at the ends of the scan's ω range, the paper's other plausible readings: 1.15
/// (the upper end of §5.1's range and the `paper` preset's ω) and 1.08 (its lower end).
fn readings(claim: &Claim, rows: &[ScanRow]) -> Vec<Reading> {
    let pick = |row: Option<&ScanRow>, why: &str| {
        let row = row?;
        let e = row.entries.iter().find(|e| e.claim == claim.id)?;
        Some(Reading {
            param: Param::Omega,
            value: row.omega,
            why: why.into(),
            verdict: e.verdict.clone(),
            evidence: e.evidence.clone(),
        })
    };
    unfitted_rows(rows)
        .into_iter()
        .filter_map(|(row, why)| pick(row, why))
        .collect()
}

/// The total number of runs of the study (for a progress bar), approximately.
pub fn planned_runs(s: &StudySettings) -> u64 {
    let n = 2 * s.fig9_points
        + 2 * s.mk_points(FIG20_RANGE.0, FIG20_RANGE.1)
        + 2 * s.mk_points(FIG23_RANGE.0, FIG23_RANGE.1)
        + 6 * s.scan_points
        + OMEGA_FIGURES.len()
        + 6
        + 4
        + 10
        + 4; // the continuations of the bifurcation claims
    n as u64
}

/// The claimed state of a state claim.
pub fn claimed_state(claim: &Claim) -> Option<ClaimedState> {
    match claim.kind {
        ClaimKind::State { state, .. } => Some(state),
        _ => None,
    }
}
