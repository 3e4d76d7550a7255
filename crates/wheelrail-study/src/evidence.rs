//! The evidence a claim is judged on: runs at the claim's value, the sweep it is read from
//! (with a probe run in each aperiodic band), and, when present, bifurcation points located
//! by continuation. Every failure is kept as its typed error.

use crate::claims::{BifurcationKind, Direction};
use serde::{Deserialize, Serialize};
use wheelrail::analysis::classify::{ExponentEvidence, MotionClass, classify};
use wheelrail::analysis::convergence::{GateCounts, GateVerdict};
use wheelrail::analysis::crisis::Collision;
use wheelrail::analysis::frequency::FrequencyContent;
use wheelrail::analysis::spectrum::SpectralClass;
use wheelrail::analysis::{MotionLabel, Periodicity};
use wheelrail::error::IntegrationError;
use wheelrail::model::{Param, WheelRailParams};

/// Where a run started.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "from", rename_all = "kebab-case")]
pub enum StartSource {
    /// From rest, x = 0.
    Rest,
    /// From the final state of a sweep point.
    SweepPoint {
        /// The sweep's name, e.g. `fig09-down`.
        sweep: String,
        /// The point's parameter value.
        value: f64,
    },
    /// From the final state of another run.
    Run {
        /// The run's name.
        run: String,
    },
    /// Not started: every point of the sweep it would start from failed.
    Unstarted {
        /// The sweep.
        sweep: String,
    },
}

/// What a finished run showed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseMeasure {
    /// q = p/n from the stroboscopic section.
    pub periodicity: Periodicity,
    /// The largest Lyapunov exponent with its error evidence: `None` when not computed (a
    /// periodic motion needs none).
    pub lyapunov: Option<Result<ExponentEvidence, IntegrationError>>,
    /// Max − min of each state coordinate over the section points.
    pub section_span: [f64; 4],
    /// Number of section points.
    pub section_points: usize,
    /// Fraction of the recorded time in contact with the rail.
    pub contact_fraction: f64,
    /// The heuristic spectral class of x1 (for the report only; never a verdict).
    pub spectral_class: Option<SpectralClass>,
    /// The spectral base frequencies of x1 and whether each is flagged incommensurate.
    pub base_frequencies: Vec<(f64, bool)>,
    /// The measured frequency content of x1 ([`wheelrail::analysis::frequency`]), with the
    /// forcing as the first base; `None` when the record has too few samples.
    #[serde(default)]
    pub frequencies: Option<FrequencyContent>,
    /// The convergence gate's verdict on the record ([`wheelrail::analysis::convergence`],
    /// the gate the sweep points pass), when the case ran it.
    #[serde(default)]
    pub gate: Option<GateVerdict>,
    /// Forcing periods before the record, when the study set it: the case's transient, or
    /// more where the gate extended the run to its cap.
    #[serde(default)]
    pub transient: Option<u64>,
}

impl CaseMeasure {
    /// The motion class. Where the convergence gate ran and decided (every verdict but
    /// [`GateVerdict::Stationary`]), its class: a record converging to a stable orbit is
    /// that orbit's p/n, a record the gate does not let stand is not settled. A stationary
    /// aperiodic record (or one without the gate) is classed by the one rule of
    /// [`wheelrail::analysis::classify`](mod@wheelrail::analysis::classify) from λ1, as a
    /// sweep band takes its probe's class; the error of the Lyapunov estimate when it failed
    /// for an aperiodic motion.
    ///
    /// ```
    /// use wheelrail::analysis::convergence::GateVerdict;
    /// use wheelrail::analysis::{MotionClass, MotionLabel, Periodicity};
    /// use wheelrail_study::CaseMeasure;
    /// let periodicity = Periodicity { p: 0, n: 0, label: MotionLabel::Aperiodic,
    ///     impacts_per_period: 1.0, mismatch: None, tol_abs: 1e-6, points: 600 };
    /// let m = CaseMeasure { periodicity, lyapunov: None, section_span: [0.0; 4],
    ///     section_points: 600, contact_fraction: 0.1, spectral_class: None,
    ///     base_frequencies: vec![], frequencies: None,
    ///     gate: Some(GateVerdict::Converging { p: 1, n: 1, modulus: 0.998, distance: 1e-5 }),
    ///     transient: None };
    /// assert_eq!(m.class().unwrap(), MotionClass::Periodic { p: 1, n: 1 });
    /// assert_eq!(m.describe(), "1/1, converging, |μ|max = 0.998");
    /// ```
    pub fn class(&self) -> Result<MotionClass, IntegrationError> {
        if let Some(g) = self.decided() {
            return Ok(g.class());
        }
        match &self.lyapunov {
            Some(Err(e)) if self.periodicity.label == MotionLabel::Aperiodic => Err(e.clone()),
            Some(Ok(e)) => Ok(classify(&self.periodicity, Some(e))),
            _ => Ok(classify(&self.periodicity, None)),
        }
    }

    /// The gate's verdict where it decides the class (see [`CaseMeasure::class`]).
    pub fn decided(&self) -> Option<&GateVerdict> {
        self.gate
            .as_ref()
            .filter(|g| **g != GateVerdict::Stationary)
    }

    /// The class in words for titles and the report: `p/n` for a periodic class that
    /// the gate confirmed (or without the gate), the gate's line
    /// ([`GateVerdict::describe`], e.g. `1/1, converging, |μ|max = 0.998` or `not settled,
    /// …`) where it changed or withheld the record's label, else the class's name
    /// (`chaotic`, `quasi-periodic`, …); `failed` when the Lyapunov estimate failed.
    pub fn describe(&self) -> String {
        match (self.decided(), self.class()) {
            (Some(g @ GateVerdict::Confirmed { .. }), _) => g.label(),
            (Some(g), _) => g.describe(),
            (None, Ok(MotionClass::Periodic { p, n })) => format!("{p}/{n}"),
            (None, Ok(c)) => c.name(),
            (None, Err(_)) => "failed".into(),
        }
    }

    /// The exponent, when computed and successful.
    pub fn exponent(&self) -> Option<&ExponentEvidence> {
        self.lyapunov.as_ref().and_then(|l| l.as_ref().ok())
    }
}

/// One run at one parameter value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseEvidence {
    /// The run's name (a figure such as `fig11`, or a probe such as `probe-fig09-down-1.1206`).
    pub name: String,
    /// The varied parameter.
    pub param: Param,
    /// Its value.
    pub value: f64,
    /// Every parameter of the run.
    pub params: WheelRailParams,
    /// Where it started.
    pub start: StartSource,
    /// What it showed, or why it failed.
    pub outcome: Result<CaseMeasure, IntegrationError>,
}

impl CaseEvidence {
    /// The motion class, or the error of the run or of its Lyapunov estimate.
    pub fn class(&self) -> Result<MotionClass, IntegrationError> {
        match &self.outcome {
            Ok(m) => m.class(),
            Err(e) => Err(e.clone()),
        }
    }

    /// The class in words ([`CaseMeasure::describe`]), or `failed`.
    pub fn describe(&self) -> String {
        match &self.outcome {
            Ok(m) => m.describe(),
            Err(_) => "failed".into(),
        }
    }
}

/// What a sweep point showed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSummary {
    /// q = p/n.
    pub periodicity: Periodicity,
    /// Max − min of each state coordinate over the section points.
    pub section_span: [f64; 4],
    /// Number of section points.
    pub section_points: usize,
    /// The convergence gate's verdict, when the sweep ran it
    /// ([`wheelrail::analysis::convergence`]); the label that stands.
    #[serde(default)]
    pub gate: Option<GateVerdict>,
}

impl PointSummary {
    /// The label that stands: the gate's ([`GateVerdict::label`]) when it ran, else the
    /// periodicity test's q.
    pub fn q(&self) -> String {
        match &self.gate {
            Some(g) => g.label(),
            None => self.periodicity.q(),
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPointEvidence {
    /// The parameter value.
    pub value: f64,
    /// What it showed, or why it failed.
    pub outcome: Result<PointSummary, IntegrationError>,
}

/// A probe: a run (with a Lyapunov exponent) at one point of an aperiodic band, which gives
/// the band its class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeEvidence {
    /// Position of the probed point in the sweep's points.
    pub point: usize,
    /// The run.
    pub case: CaseEvidence,
}

/// A continuation sweep as evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepEvidence {
    /// The sweep's name, e.g. `fig09-down`.
    pub name: String,
    /// The swept parameter.
    pub param: Param,
    /// The order of the points.
    pub direction: Direction,
    /// The grid step (absolute).
    pub step: f64,
    /// The state coordinate (index in x1, x1', x2, x2') the sweep's diagram shows; the
    /// crisis rule measures the attractor's size in it.
    pub ordinate: usize,
    /// Where its first point started.
    pub start: StartSource,
    /// The points, in sweep order.
    pub points: Vec<SweepPointEvidence>,
    /// The probes of its aperiodic bands.
    pub probes: Vec<ProbeEvidence>,
    /// The convergence gate's counts over the points (the near misses it relabelled), when
    /// the sweep ran it.
    #[serde(default)]
    pub gate: Option<GateCounts>,
}

/// A bifurcation point located by continuation of a periodic orbit, with the Floquet
/// multipliers there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocatedBifurcation {
    /// The kind, read from the multipliers.
    pub kind: BifurcationKind,
    /// The parameter value.
    pub value: f64,
    /// The q = (p, n) of the orbit continued, when known.
    pub orbit: Option<(usize, usize)>,
    /// The Floquet multipliers at the point, as (re, im).
    pub multipliers: Vec<(f64, f64)>,
    /// The uncertainty of `value` from two map tolerances
    /// ([`wheelrail::stability::Bifurcation::uncertainty`]); `None` when the relocation
    /// failed or was not made.
    #[serde(default)]
    pub uncertainty: Option<f64>,
    /// The width of the location's final bracket.
    #[serde(default)]
    pub bracket: f64,
}

/// The bifurcation points continuation located over a parameter interval. When a claim's
/// evidence holds this, the judge prefers it to the sweep (see [`crate::judge`](mod@crate::judge)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuationEvidence {
    /// The interval continued.
    pub from: f64,
    /// Its other end.
    pub to: f64,
    /// The accuracy of the located values (absolute).
    pub tolerance: f64,
    /// The located points.
    pub located: Vec<LocatedBifurcation>,
}

/// Everything a claim is judged on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Evidence {
    /// The run at the claim's value (state claims).
    pub case: Option<CaseEvidence>,
    /// The sweep the claim is read from.
    pub sweep: Option<SweepEvidence>,
    /// Located bifurcation points; preferred to the sweep when present.
    pub continuation: Option<ContinuationEvidence>,
    /// Why a bifurcation claim that continuation could locate has no continuation evidence
    /// (the shooting or the continuation failed, or the sweep never shows the orbit to start
    /// from); the judge then reads the sweep, and the report says why.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuation_missing: Option<String>,
    /// For a crisis claim: the collision evidence of each entry of the sweep into aperiodic
    /// motion ([`crate::locate::crisis_collisions`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub collisions: Vec<CrisisCollision>,
}

/// How close the attractor at an entry into aperiodic motion comes to the periodic orbit of
/// the point before, continued to the entry's parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrisisCollision {
    /// The entry's parameter value.
    pub value: f64,
    /// The q = (p, n) of the orbit.
    pub orbit: (usize, usize),
    /// Whether the orbit is stable there by its multipliers (the rule wants an unstable one).
    pub stable: bool,
    /// The distance and the contact distance.
    pub collision: Collision,
}

/// A band of a sweep: a maximal run of consecutive points with the same q (or all
/// aperiodic, or all failed), with its class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Position of the first point (sweep order).
    pub first: usize,
    /// Position of the last point.
    pub last: usize,
    /// Value of the first point.
    pub from: f64,
    /// Value of the last point.
    pub to: f64,
    /// The class: periodic p/n from the periodicity test; for an aperiodic band, the class
    /// of its probe (unclassified without one); the error for failed points or a failed
    /// probe.
    pub class: Result<MotionClass, IntegrationError>,
    /// Position of the probe in the sweep's probes, for an aperiodic band.
    pub probe: Option<usize>,
}

impl Band {
    /// The smaller and the larger end.
    pub fn span(&self) -> (f64, f64) {
        (self.from.min(self.to), self.from.max(self.to))
    }

    /// Distance from `v` to the band (0 inside) and the band's value nearest to `v`.
    pub fn distance(&self, v: f64) -> (f64, f64) {
        let (lo, hi) = self.span();
        if v < lo {
            (lo - v, lo)
        } else if v > hi {
            (v - hi, hi)
        } else {
            (0.0, v)
        }
    }

    /// Whether the band is a not-settled motion (contracting: a periodic motion not yet
    /// reached, typical next to a bifurcation, where the multipliers lie near the unit
    /// circle).
    pub fn not_settled(&self) -> bool {
        matches!(self.class, Ok(MotionClass::NotSettled))
    }
}

/// The label of a point for grouping into bands: `Some(Ok(class))` for the class the
/// convergence gate lets stand (or, without the gate, periodic p/n), `Some(Err(()))` for an
/// aperiodic record without the gate, `None` failed.
fn point_label(p: &SweepPointEvidence) -> Option<Result<MotionClass, ()>> {
    match &p.outcome {
        Ok(s) => match &s.gate {
            Some(g) => Some(Ok(g.class())),
            None if s.periodicity.label == MotionLabel::Periodic => {
                Some(Ok(classify(&s.periodicity, None)))
            }
            None => Some(Err(())),
        },
        Err(_) => None,
    }
}

/// The convergence gate over a band's points: their counts and the largest |μ|max of the
/// orbits the gate found; `None` when the sweep did not run the gate.
///
/// ```
/// use wheelrail_study::evidence::{band_gate, Band, SweepEvidence, StartSource};
/// use wheelrail_study::Direction;
/// let empty = SweepEvidence { name: "s".into(), param: wheelrail::Param::Omega,
///     direction: Direction::Decreasing, step: 0.01, ordinate: 1, start: StartSource::Rest,
///     points: vec![], probes: vec![], gate: None };
/// let band = Band { first: 0, last: 0, from: 1.0, to: 1.0, class: Ok(wheelrail::analysis::MotionClass::Chaotic), probe: None };
/// assert_eq!(band_gate(&empty, &band), None);
/// ```
pub fn band_gate(sweep: &SweepEvidence, band: &Band) -> Option<(GateCounts, Option<f64>)> {
    let verdicts: Vec<&GateVerdict> = sweep
        .points
        .get(band.first..=band.last)?
        .iter()
        .filter_map(|p| p.outcome.as_ref().ok()?.gate.as_ref())
        .collect();
    if verdicts.is_empty() {
        return None;
    }
    let modulus = verdicts
        .iter()
        .filter_map(|v| v.modulus())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    Some((GateCounts::of(verdicts), modulus))
}

/// The bands of a sweep, in sweep order: maximal runs of points with the same label that
/// stands (the convergence gate's class when the sweep ran it). A band the gate leaves
/// unclassified (aperiodic and stationary, no exponents), or an aperiodic band without the
/// gate, takes the class of the probe at one of its points (the rule of the study places it
/// at the middle point).
///
/// ```
/// use wheelrail_study::evidence::{bands, SweepEvidence, StartSource};
/// use wheelrail_study::Direction;
/// let empty = SweepEvidence { name: "s".into(), param: wheelrail::Param::Omega,
///     direction: Direction::Decreasing, step: 0.01, ordinate: 1, start: StartSource::Rest,
///     points: vec![], probes: vec![], gate: None };
/// assert!(bands(&empty).is_empty());
/// ```
pub fn bands(sweep: &SweepEvidence) -> Vec<Band> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (i, p) in sweep.points.iter().enumerate() {
        match out.last_mut() {
            Some((_, last)) if point_label(&sweep.points[*last]) == point_label(p) => *last = i,
            _ => out.push((i, i)),
        }
    }
    out.into_iter()
        .map(|(first, last)| {
            let probe = sweep
                .probes
                .iter()
                .position(|pr| (first..=last).contains(&pr.point));
            let class = match (
                &sweep.points[first].outcome,
                point_label(&sweep.points[first]),
            ) {
                (Err(e), _) => Err(e.clone()),
                (_, Some(Ok(c))) if c != MotionClass::Unclassified => Ok(c),
                _ => match probe {
                    Some(k) => sweep.probes[k].case.class(),
                    None => Ok(MotionClass::Unclassified),
                },
            };
            Band {
                first,
                last,
                from: sweep.points[first].value,
                to: sweep.points[last].value,
                class,
                probe,
            }
        })
        .collect()
}

/// The point the study probes in an aperiodic band: its middle point (at the band's edge a
/// periodic motion with multipliers near the unit circle converges too slowly to be told
/// from a torus in a finite record).
pub fn probe_point(first: usize, last: usize) -> usize {
    (first + last) / 2
}
