//! Basins of attraction: a grid of initial states (two coordinates varied, the others
//! fixed, all at one forcing phase), each labelled by the attractor its run reaches.
//!
//! Attractors are found, not assumed. Each grid point is run (transient, then a recorded
//! window of stroboscopic points at the grid's phase), labelled by
//! [`crate::analysis::classify()`], and the distinct attractors are then read off the runs by
//! one rule, in the order of the grid ([`identify`]), in the spirit of the recurrence
//! method of Attractors.jl (Datseris & Wagemakers 2022), which labels a trajectory by the
//! recurring section cells it settles in:
//!
//! 1. A **periodic** run (q = p/n) ends on a cycle of n stroboscopic points (the last n of
//!    its record). The cycle is first reduced to its smallest period: the least divisor d
//!    of n (with p·d/n whole) for which the points repeat after d periods to the run's own
//!    periodicity tolerance, giving q = (p·d/n)/d (the periodicity test can reject d when
//!    an impact falls on the edge of its counting window, and report a multiple). The run
//!    reaches a known attractor when that attractor has the same reduced p and n and, for
//!    some rotation of the cycle, every point lies within `tol` times the attractor's
//!    scale (∞-norm, scale = max(1, largest |coordinate|)) of the attractor's point.
//!    Otherwise it founds a new attractor, of which it is the representative.
//! 2. A **quasi-periodic** or **chaotic** run is summarised by the box of its recorded
//!    stroboscopic points; it reaches a known attractor of the same class whose box
//!    overlaps its own (widened by `tol` times the scale in every coordinate), else it
//!    founds one. This tells apart aperiodic attractors that occupy different regions of
//!    the section; two of one class with overlapping boxes count as one.
//! 3. **Not settled**, **unclassified** (aperiodic without λ1) and **failed** runs reach no
//!    attractor; they are counted apart.
//!
//! Because the rule runs over the whole grid in index order after every point is done, the
//! attractors and their numbers do not depend on threads, chunks or shards. Each periodic
//! attractor can then be refined by shooting ([`refine`], [`crate::stability::find_orbit`]):
//! an exact representative state and its Floquet multipliers.

pub use crate::analysis::attractors::{
    Attractor, AttractorKind, BasinLabel, BasinRun, Basins, MatchOptions, RefinedOrbit, identify,
    refine,
};
use crate::analysis::classify::classify;
use crate::analysis::lyapunov::{LyapunovOptions, largest_exponent};
use crate::analysis::map2d::{LyapunovPlan, evenly_spaced};
use crate::analysis::run_summary::LYAPUNOV_SETTLE_PERIODS;
use crate::analysis::shard::{AssembleError, Shard, assemble, chunk_ranges, run_units};
use crate::analysis::sweep::Cancelled;
use crate::analysis::{MotionLabel, PeriodicityOptions, detect_period};
use crate::error::{IntegrationError, ParamError, check_finite, check_positive, format_number};
use crate::integrate::{Solver, SolverOptions};
use crate::model::WheelRail;
use crate::run::{RunSpec, SettleOptions, run_transient};
use crate::section::Recorder;
use crate::stability::{MapOptions, NewtonOptions};
use crate::system::Forced;
use crate::tangent::TangentDim;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::ops::Range;

/// Names of the wheel-rail state coordinates, in order.
pub const STATE_NAMES: [&str; 4] = ["x1", "v1", "x2", "v2"];

/// One axis of a basin grid: `points` values of state coordinate `coord`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateAxis {
    /// Which coordinate (0-based index in the state).
    pub coord: usize,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, both ends included.
    pub points: usize,
}

impl StateAxis {
    /// The values, evenly spaced.
    pub fn values(&self) -> Vec<f64> {
        evenly_spaced(self.from, self.to, self.points)
    }

    /// Parses `NAME:FROM:TO:POINTS` with a coordinate name of `names` (for the wheel-rail
    /// model [`STATE_NAMES`]), for example `x2:-0.5:0.5:101`.
    ///
    /// ```
    /// use wheelrail::analysis::basins::{STATE_NAMES, StateAxis};
    /// let a = StateAxis::parse("v1:-1:1:5", &STATE_NAMES).unwrap();
    /// assert_eq!((a.coord, a.points), (1, 5));
    /// assert_eq!(StateAxis::parse("y:0:1:5", &STATE_NAMES).unwrap_err().name, "axis");
    /// ```
    pub fn parse(text: &str, names: &[&str]) -> Result<StateAxis, ParamError> {
        let bad = |rule: String| ParamError::text("axis", text, rule);
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let [name, from, to, points] = parts[..] else {
            return Err(bad(
                "expected NAME:FROM:TO:POINTS, for example x1:-1:1:101".into()
            ));
        };
        let coord = names.iter().position(|n| *n == name).ok_or_else(|| {
            bad(format!(
                "unknown coordinate `{name}`; known: {}",
                names.join(", ")
            ))
        })?;
        let number = |s: &str, what: &str| {
            s.parse::<f64>()
                .map_err(|_| bad(format!("the {what} `{s}` is not a number")))
        };
        let count = number(points, "number of points")?;
        if !(count.is_finite() && count >= 1.0 && count.fract() == 0.0 && count <= 1e9) {
            return Err(bad(format!(
                "the number of points `{points}` must be a whole number >= 1"
            )));
        }
        Ok(StateAxis {
            coord,
            from: number(from, "first value")?,
            to: number(to, "last value")?,
            points: count as usize,
        })
    }

    /// Checks the range and the count against a state of `dim` coordinates.
    pub fn validate(&self, name: &str, dim: usize) -> Result<(), ParamError> {
        if self.coord >= dim {
            return Err(ParamError::new(
                format!("{name} coordinate"),
                self.coord as f64,
                format!("must lie in 0..{dim}"),
            ));
        }
        check_finite(&format!("{name} from"), self.from)?;
        check_finite(&format!("{name} to"), self.to)?;
        if self.points < 1 {
            return Err(ParamError::new(
                format!("{name} points"),
                0.0,
                "must be >= 1",
            ));
        }
        if (self.points == 1) != (self.from == self.to) {
            return Err(ParamError::new(
                format!("{name} points"),
                self.points as f64,
                "one point needs equal first and last values, and several need different ones",
            ));
        }
        Ok(())
    }
}

/// How each grid point is run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BasinRunOptions {
    /// The integrator.
    pub solver: SolverOptions,
    /// Forcing periods before recording.
    pub transient: u64,
    /// Forcing periods recorded (at least 2).
    pub record: u64,
    /// Early exit from the transient ([`RunSpec::settle`]'s rule); `None`: off.
    pub settle: Option<SettleOptions>,
    /// The periodicity test.
    pub periodicity: PeriodicityOptions,
    /// λ1 of the points.
    pub lyapunov: LyapunovPlan,
}

/// Runs one initial state `y0` of `sys`, starting at the first time at which the forcing
/// phase is `phase`, and records the stroboscopic points at that phase.
///
/// ```
/// use wheelrail::analysis::basins::{BasinRunOptions, run_basin_point};
/// use wheelrail::analysis::map2d::LyapunovPlan;
/// use wheelrail::reference::Duffing;
/// use wheelrail::{SolverOptions, analysis::PeriodicityOptions};
/// // The unforced double well x'' + 0.2x' − x + x³ = 0: from (0.5, 0) to the well at x = 1.
/// let sys = Duffing { delta: 0.2, alpha: -1.0, beta: 1.0, gamma: 0.0, omega: 1.0 };
/// let opts = BasinRunOptions { solver: SolverOptions::default(), transient: 60, record: 8,
///     settle: None, periodicity: PeriodicityOptions::default(), lyapunov: LyapunovPlan::default() };
/// let run = run_basin_point(&sys, [0.5, 0.0], 0.0, &opts).unwrap();
/// assert_eq!(run.periodicity.q(), "0/1");
/// assert!((run.cycle[0][0] - 1.0).abs() < 1e-6);
/// ```
pub fn run_basin_point<S: Forced<N> + TangentDim<N, M>, const N: usize, const M: usize>(
    sys: &S,
    y0: [f64; N],
    phase: f64,
    opts: &BasinRunOptions,
) -> Result<BasinRun, IntegrationError> {
    let forcing = sys.forcing();
    let period = forcing.period();
    let t0 = forcing.time_of_phase(phase);
    let mut solver = Solver::new(sys, t0, y0, opts.solver)?;
    let used = run_transient(
        &mut solver,
        period,
        opts.transient,
        opts.settle,
        opts.periodicity,
    )?;
    let record_start = t0 + used as f64 * period;
    let mut rec = Recorder::<N, S::Mode>::new(forcing.omega, forcing.tau, record_start)
        .with_strobe_phase(phase);
    if let Some((surface, direction)) = sys.impact_section() {
        rec = rec.with_impacts(surface).with_impact_direction(direction);
    }
    let end = record_start + opts.record as f64 * period;
    solver.integrate_to(end, &mut rec)?;
    let strobe: Vec<[f64; N]> = rec.strobe.iter().map(|p| p.state).collect();
    let impacts: Vec<f64> = rec.impacts.iter().map(|p| p.t).collect();
    let strobe_t0 = rec.strobe.first().map_or(record_start, |p| p.t);
    let periodicity = detect_period(&strobe, strobe_t0, period, &impacts, opts.periodicity);
    let (lyapunov, lyapunov_error) = if opts.lyapunov.wanted(&periodicity) {
        let l = LyapunovOptions {
            d0: opts.lyapunov.d0,
            interval: period,
            intervals: opts.lyapunov.periods,
            settle_intervals: LYAPUNOV_SETTLE_PERIODS,
        };
        match largest_exponent(sys, solver.time(), solver.state(), opts.solver, l) {
            Ok(e) => (Some(e.evidence), None),
            Err(e) => (None, Some(e)),
        }
    } else {
        (None, None)
    };
    let class = classify(&periodicity, lyapunov.as_ref());
    Ok(BasinRun::of_record(
        &strobe,
        periodicity,
        class,
        lyapunov,
        lyapunov_error,
        used,
        solver.stats().accepted_steps,
    ))
}

/// A basin grid of the wheel-rail model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BasinSpec {
    /// The model, solver, transient, record, periodicity test and early exit; `initial`
    /// holds the coordinates that stay fixed (the two varied ones are replaced).
    pub base: RunSpec,
    /// The horizontal axis.
    pub x: StateAxis,
    /// The vertical axis.
    pub y: StateAxis,
    /// The forcing phase ωt + τ of the initial states (and of the stroboscopic section
    /// the attractors are matched on).
    pub phase: f64,
    /// Points per chunk (0: one row).
    pub chunk: usize,
    /// λ1 of the points (needed to tell quasi-periodic and chaotic attractors apart).
    pub lyapunov: LyapunovPlan,
    /// Attractor matching.
    pub matching: MatchOptions,
    /// Whether to refine the periodic attractors by shooting.
    pub refine: bool,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinPoint {
    /// `j·nx + i`.
    pub index: usize,
    /// Column.
    pub i: usize,
    /// Row.
    pub j: usize,
    /// The initial state.
    pub start: [f64; 4],
    /// The run, or the error that stopped it.
    pub outcome: Result<BasinRun, IntegrationError>,
}

/// A chunk of consecutive grid points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinChunk {
    /// Chunk index.
    pub index: usize,
    /// Its points.
    pub points: Vec<BasinPoint>,
}

impl BasinSpec {
    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.x.points.saturating_mul(self.y.points)
    }

    /// Whether the grid has no point (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The options each point is run with.
    pub fn run_options(&self) -> BasinRunOptions {
        BasinRunOptions {
            solver: self.base.solver,
            transient: self.base.transient_periods,
            record: self.base.record_periods,
            settle: self.base.settle,
            periodicity: self.base.periodicity,
            lyapunov: self.lyapunov,
        }
    }

    /// Checks the axes, the options and every initial state.
    pub fn validate(&self) -> Result<WheelRail, ParamError> {
        self.x.validate("x", 4)?;
        self.y.validate("y", 4)?;
        if self.x.coord == self.y.coord {
            return Err(ParamError::new(
                "y coordinate",
                self.y.coord as f64,
                format!(
                    "the y axis varies `{}`, the same coordinate as the x axis",
                    STATE_NAMES[self.y.coord]
                ),
            ));
        }
        if self.len() > crate::analysis::map2d::MAX_MAP_POINTS {
            return Err(ParamError::new(
                "points",
                self.len() as f64,
                format!(
                    "a basin grid may have at most {} points",
                    crate::analysis::map2d::MAX_MAP_POINTS
                ),
            ));
        }
        if self.base.record_periods < 2 {
            return Err(ParamError::new(
                "record",
                self.base.record_periods as f64,
                "must be >= 2 forcing periods for the periodicity test",
            ));
        }
        check_finite("phase", self.phase)?;
        check_positive("match tolerance", self.matching.tol)?;
        self.lyapunov.validate()?;
        let sys = self.base.validate()?;
        for index in 0..self.len() {
            let spec = RunSpec {
                initial: self.start(index),
                ..self.base
            };
            spec.validate()?;
        }
        Ok(sys)
    }

    /// Refuses, before any point runs, a basin grid whose runs would exceed the step
    /// budget: the pilot of [`crate::run::budget::check_step_budget`] from the grid's first
    /// initial state (every point shares the model and the run length). Call it after
    /// [`BasinSpec::validate`].
    pub fn check_step_budget(&self) -> Result<(), ParamError> {
        let spec = RunSpec {
            initial: self.start(0),
            ..self.base
        };
        crate::run::budget::check_points_budget([("the first grid point".to_string(), spec)])
    }

    /// The initial state of grid point `index`.
    pub fn start(&self, index: usize) -> [f64; 4] {
        let nx = self.x.points.max(1);
        let (i, j) = (index % nx, index / nx);
        let mut y0 = self.base.initial;
        y0[self.x.coord] = evenly_spaced(self.x.from, self.x.to, self.x.points)[i];
        y0[self.y.coord] = evenly_spaced(self.y.from, self.y.to, self.y.points)[j];
        y0
    }

    /// The chunks' index ranges (`chunk` points each, a row when 0).
    pub fn chunks(&self) -> Vec<Range<usize>> {
        let size = if self.chunk == 0 {
            self.x.points
        } else {
            self.chunk
        };
        chunk_ranges(self.len(), size)
    }

    /// Runs grid point `index`.
    pub fn run_point(&self, index: usize) -> BasinPoint {
        let nx = self.x.points.max(1);
        let start = self.start(index);
        let outcome = WheelRail::new(self.base.params, self.base.contact)
            .map_err(IntegrationError::from)
            .and_then(|sys| run_basin_point(&sys, start, self.phase, &self.run_options()));
        BasinPoint {
            index,
            i: index % nx,
            j: index / nx,
            start,
            outcome,
        }
    }

    /// Runs chunk `k` (a pure function of the specification and `k`).
    pub fn run_chunk(&self, k: usize) -> BasinChunk {
        let range = self.chunks().get(k).cloned().unwrap_or(0..0);
        BasinChunk {
            index: k,
            points: range.map(|i| self.run_point(i)).collect(),
        }
    }
}

/// Runs the chunks of `shard` in parallel on the current rayon pool (see [`run_units`]).
pub fn run_basins(
    spec: &BasinSpec,
    shard: Shard,
    done: &[Option<BasinChunk>],
    on_chunk: &(dyn Fn(usize, &BasinChunk) + Sync),
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<BasinChunk>, Cancelled> {
    let units = shard.units(spec.chunks().len());
    run_units(&units, done, &|k| spec.run_chunk(k), on_chunk, cancel)
}

/// A whole basin grid: every point, the attractors and the labels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinResult {
    /// Every grid point, in index order.
    pub points: Vec<BasinPoint>,
    /// The attractors and labels.
    pub basins: Basins,
}

/// Columns of basins.csv after `i,j,<x>,<y>`.
pub const BASIN_COLUMNS: &str =
    "label,attractor,q,impacts_per_period,lambda1,lambda1_bound,transient_used,accepted_steps";

impl BasinResult {
    /// Puts the chunks of every shard in order, identifies the attractors ([`identify`])
    /// and, when the specification asks, refines them ([`refine`]) with `map` (for example
    /// [`crate::stability::stability_map_options`]).
    pub fn assemble(
        spec: &BasinSpec,
        chunks: Vec<BasinChunk>,
        map: &MapOptions,
    ) -> Result<BasinResult, AssembleError> {
        let ranges = spec.chunks();
        let parts = chunks.into_iter().map(|c| (c.index, c)).collect();
        let ordered = assemble(ranges.len(), parts)?;
        let mut points = Vec::with_capacity(spec.len());
        for (c, range) in ordered.into_iter().zip(ranges) {
            let indices: Vec<usize> = c.points.iter().map(|p| p.index).collect();
            if indices != range.clone().collect::<Vec<_>>() {
                return Err(AssembleError::Damaged {
                    unit: c.index,
                    reason: format!("it holds points {indices:?}, not the points {range:?}"),
                });
            }
            points.extend(c.points);
        }
        let runs: Vec<Result<BasinRun, IntegrationError>> =
            points.iter().map(|p| p.outcome.clone()).collect();
        let starts: Vec<Vec<f64>> = points.iter().map(|p| p.start.to_vec()).collect();
        let mut basins = identify(&runs, &starts, &spec.matching);
        if spec.refine
            && let Ok(sys) = WheelRail::new(spec.base.params, spec.base.contact)
        {
            refine(
                &sys,
                spec.phase,
                &mut basins,
                &NewtonOptions::default(),
                map,
            );
        }
        Ok(BasinResult { points, basins })
    }

    /// Writes basins.csv: `i,j,<x>,<y>,` + [`BASIN_COLUMNS`], one line per grid point.
    pub fn write_csv(&self, spec: &BasinSpec, w: &mut dyn Write) -> std::io::Result<()> {
        writeln!(
            w,
            "i,j,{},{},{BASIN_COLUMNS}",
            STATE_NAMES[spec.x.coord], STATE_NAMES[spec.y.coord]
        )?;
        let num = |v: f64| format_number(v);
        for (p, label) in self.points.iter().zip(&self.basins.labels) {
            let (xv, yv) = (p.start[spec.x.coord], p.start[spec.y.coord]);
            let id = match label {
                BasinLabel::Attractor { id } => id.to_string(),
                _ => String::new(),
            };
            write!(
                w,
                "{},{},{},{},{},{id},",
                p.i,
                p.j,
                num(xv),
                num(yv),
                label.column()
            )?;
            match &p.outcome {
                Ok(r) => {
                    let q = if r.periodicity.label == MotionLabel::Periodic {
                        r.periodicity.q()
                    } else {
                        String::new()
                    };
                    let (l1, bound) = r.lyapunov.map_or((String::new(), String::new()), |l| {
                        (num(l.exponent), num(l.bound()))
                    });
                    writeln!(
                        w,
                        "{q},{},{l1},{bound},{},{}",
                        num(r.periodicity.impacts_per_period),
                        r.transient_used,
                        r.accepted_steps
                    )?;
                }
                Err(_) => writeln!(w, ",,,,,")?,
            }
        }
        Ok(())
    }
}

/// The deterministic content of a basin grid's attractors.json, the same from every front
/// end; the front end adds an `execution` object (threads, time, shards, reused chunks).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasinRecord<'a> {
    /// `wheelrail`.
    pub tool: &'static str,
    /// The library's version.
    pub version: &'static str,
    /// `basins`.
    pub command: &'static str,
    /// The preset the parameters started from, when known.
    pub preset: Option<&'a str>,
    /// The specification.
    pub basins: &'a BasinSpec,
    /// Grid points.
    pub points: usize,
    /// The attractors with their basin fractions (and refined orbits).
    pub attractors: &'a [Attractor],
    /// Share of the grid not settled.
    pub not_settled_fraction: f64,
    /// Share of the grid unclassified.
    pub unclassified_fraction: f64,
    /// Share of the grid whose integration failed.
    pub failed_fraction: f64,
    /// The matching rule, stated.
    pub rule: &'static str,
    /// The files of the output folder.
    pub files: &'static [&'static str],
}

/// Columns of fractions.csv after the varied parameter's column (`wheelrail basins
/// --along`).
pub const FRACTION_COLUMNS: &str = "attractor,kind,points,fraction,stable,largest_multiplier";

/// Writes fractions.csv for basin grids run at several values of one parameter `param`
/// (its name heads the first column), in the order given: for each value one line per
/// attractor (its number, q or class, basin points and fraction, and, when refined, whether
/// it is stable and its largest |μ|), then one line each for the not-settled, unclassified
/// and failed runs where there are any (attractor empty, `kind` naming them). Attractors
/// are identified per grid: their numbers at two values need not be the same motion.
pub fn write_fractions_csv(
    param: crate::model::Param,
    grids: &[(f64, &BasinResult)],
    w: &mut dyn Write,
) -> std::io::Result<()> {
    writeln!(w, "{},{FRACTION_COLUMNS}", param.name())?;
    for (value, grid) in grids {
        let total = grid.points.len().max(1) as f64;
        for a in &grid.basins.attractors {
            let (stable, largest) = match &a.orbit {
                Some(o) => (
                    o.stable.to_string(),
                    o.multipliers
                        .first()
                        .map_or(String::new(), |m| m.modulus.to_string()),
                ),
                None => (String::new(), String::new()),
            };
            writeln!(
                w,
                "{value},{},{},{},{},{stable},{largest}",
                a.id,
                a.kind.name(),
                a.basin_points,
                a.fraction
            )?;
        }
        let b = &grid.basins;
        for (kind, n) in [
            ("not-settled", b.not_settled),
            ("unclassified", b.unclassified),
            ("failed", b.failed),
        ] {
            if n > 0 {
                writeln!(w, "{value},,{kind},{n},{},,", n as f64 / total)?;
            }
        }
    }
    Ok(())
}

/// The rule of attractor matching, as attractors.json states it.
pub const MATCHING_RULE: &str = "each periodic run's cycle is reduced to its smallest period (to the run's periodicity tolerance); periodic runs reach the same attractor when they have the same reduced p and n and their cycles of n stroboscopic points agree, up to a rotation, within tol times max(1, largest |coordinate|) in the max norm; quasi-periodic and chaotic runs when they have the same class and the boxes of their recorded stroboscopic points overlap (widened by the same margin); not-settled, unclassified and failed runs reach none; attractors are numbered in grid order";

impl BasinResult {
    /// The record of attractors.json (see [`BasinRecord`]).
    pub fn record<'a>(&'a self, spec: &'a BasinSpec, preset: Option<&'a str>) -> BasinRecord<'a> {
        let total = self.points.len().max(1) as f64;
        BasinRecord {
            tool: "wheelrail",
            version: env!("CARGO_PKG_VERSION"),
            command: "basins",
            preset,
            basins: spec,
            points: self.points.len(),
            attractors: &self.basins.attractors,
            not_settled_fraction: self.basins.not_settled as f64 / total,
            unclassified_fraction: self.basins.unclassified as f64 / total,
            failed_fraction: self.basins.failed as f64 / total,
            rule: MATCHING_RULE,
            files: &["basins.csv", "attractors.json", "chunks/"],
        }
    }
}
