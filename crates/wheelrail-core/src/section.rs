//! Poincaré sections: the impact section (x1 = b crossed with x1' > 0, the paper's map),
//! the stroboscopic section (phase ωt + τ ≡ φ0 mod 2π), and user hyperplanes; and the
//! [`Recorder`] observer that collects section points, uniform time samples (with the mode
//! each falls in) and, for phase planes, a resolved trajectory (see [`TrajectorySample`]).

use crate::integrate::{ActionKind, Crossing, Flow, Observer, Segment, SurfaceId};
use crate::system::{CrossingDirection, Hyperplane};
use serde::Serialize;
use std::f64::consts::TAU;

/// A point on a section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionPoint<const N: usize> {
    /// Time.
    pub t: f64,
    /// Forcing phase (ωt + τ) mod 2π.
    pub phase: f64,
    /// Full state. For an impact it is the state reached at the stop, before any reset.
    #[serde(with = "serde_arrays")]
    pub state: [f64; N],
}

impl SectionPoint<4> {
    /// The point as a row `[t, phase, x1, x1', x2, x2']`, the column order of the CSV files.
    pub fn row(&self) -> [f64; 6] {
        [
            self.t,
            self.phase,
            self.state[0],
            self.state[1],
            self.state[2],
            self.state[3],
        ]
    }
}

mod serde_arrays {
    use serde::Serializer;
    use serde::ser::SerializeSeq;
    pub fn serialize<S: Serializer, const N: usize>(v: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(N))?;
        for x in v {
            seq.serialize_element(x)?;
        }
        seq.end()
    }
}

/// A point of a resolved trajectory: the state on the dense output, the mode of the
/// segment it belongs to, and whether the state jumped (a reset) just before it.
///
/// A resolved trajectory holds every crossing point, every integration step of the contact
/// mode (where the motion is fast and the integrator's steps are short, so the contact
/// phases are resolved without a fixed fine grid), and points every `dt` elsewhere. At a
/// switch the crossing point appears twice, once at the end of the segment in the old mode
/// and once at the start of the segment in the new mode: a polyline per mode then joins at
/// the crossing, and no line is drawn across a phase the samples skipped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectorySample<const N: usize, M> {
    /// Time.
    pub t: f64,
    /// State.
    #[serde(with = "serde_arrays")]
    pub state: [f64; N],
    /// Mode of the segment the sample belongs to.
    pub mode: M,
    /// True for the first sample after a reset: the state jumped from the sample before,
    /// so no line joins the two.
    pub after_reset: bool,
}

/// Which crossings of a hyperplane count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PlaneDirection {
    /// normal · y increasing through the offset.
    #[default]
    Rising,
    /// normal · y decreasing.
    Falling,
    /// Both.
    Both,
}

impl PlaneDirection {
    /// Parses `rising`, `falling` or `both`.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "rising" | "up" => Some(PlaneDirection::Rising),
            "falling" | "down" => Some(PlaneDirection::Falling),
            "both" => Some(PlaneDirection::Both),
            _ => None,
        }
    }

    fn accepts(self, d: CrossingDirection) -> bool {
        matches!(
            (self, d),
            (PlaneDirection::Both, _)
                | (PlaneDirection::Rising, CrossingDirection::Rising)
                | (PlaneDirection::Falling, CrossingDirection::Falling)
        )
    }
}

/// A Poincaré section of the wheel-rail model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum SectionSpec {
    /// The impact section x1 = b, x1' > 0 (the paper's Poincaré map T).
    Impact,
    /// The stroboscopic section ωt + τ ≡ `phase` (mod 2π).
    Strobe {
        /// φ0 in rad.
        phase: f64,
    },
    /// The hyperplane `normal · y = offset`, crossed in `direction`.
    Plane {
        /// Normal.
        normal: [f64; 4],
        /// Offset.
        offset: f64,
        /// Direction.
        direction: PlaneDirection,
    },
}

impl SectionSpec {
    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            SectionSpec::Impact => "impact",
            SectionSpec::Strobe { .. } => "strobe",
            SectionSpec::Plane { .. } => "plane",
        }
    }
}

/// Collects, from `record_from` on: impacts (rising crossings of `impact_surface`),
/// stroboscopic points at phase `strobe_phase`, crossings of one watched hyperplane, and
/// uniform time samples every `sample_dt`.
#[derive(Debug, Clone)]
pub struct Recorder<const N: usize, M> {
    omega: f64,
    tau: f64,
    record_from: f64,
    impact_surface: Option<usize>,
    impact_direction: CrossingDirection,
    watch_direction: Option<PlaneDirection>,
    strobe_phase: f64,
    next_strobe: i64,
    sample_dt: Option<f64>,
    next_sample: u64,
    trajectory_from: f64,
    trajectory_dt: Option<f64>,
    reset_pending: bool,
    /// Impacts: the state at the stop, before any reset.
    pub impacts: Vec<SectionPoint<N>>,
    /// Stroboscopic points.
    pub strobe: Vec<SectionPoint<N>>,
    /// Hyperplane crossings.
    pub plane: Vec<SectionPoint<N>>,
    /// Uniform samples (t, state).
    pub samples: Vec<(f64, [f64; N])>,
    /// The mode of the segment each uniform sample fell in, aligned with `samples`.
    pub sample_modes: Vec<M>,
    /// The resolved trajectory, see [`Recorder::with_trajectory`].
    pub trajectory: Vec<TrajectorySample<N, M>>,
    /// Time spent in segments whose mode satisfies the contact predicate.
    pub time_in_contact: f64,
    /// Total recorded time.
    pub time_recorded: f64,
    contact_mode: Option<M>,
}

impl<const N: usize, M: Copy + PartialEq> Recorder<N, M> {
    /// A recorder for forcing ωt + τ, recording from `record_from` on.
    pub fn new(omega: f64, tau: f64, record_from: f64) -> Self {
        let mut r = Recorder {
            omega,
            tau,
            record_from,
            impact_surface: None,
            impact_direction: CrossingDirection::Rising,
            watch_direction: None,
            strobe_phase: 0.0,
            next_strobe: 0,
            sample_dt: None,
            next_sample: 0,
            trajectory_from: f64::INFINITY,
            trajectory_dt: None,
            reset_pending: false,
            impacts: Vec::new(),
            strobe: Vec::new(),
            plane: Vec::new(),
            samples: Vec::new(),
            sample_modes: Vec::new(),
            trajectory: Vec::new(),
            time_in_contact: 0.0,
            time_recorded: 0.0,
            contact_mode: None,
        };
        r.set_strobe_phase(0.0);
        r
    }

    /// Records rising crossings of system surface `k` as impacts.
    pub fn with_impacts(mut self, k: usize) -> Self {
        self.impact_surface = Some(k);
        self
    }

    /// Records the crossings of the impact surface in `direction` instead (a falling ball
    /// meets its table with g = y − z decreasing).
    pub fn with_impact_direction(mut self, direction: CrossingDirection) -> Self {
        self.impact_direction = direction;
        self
    }

    /// Records crossings of watched hyperplane 0 in `direction`.
    pub fn with_plane(mut self, direction: PlaneDirection) -> Self {
        self.watch_direction = Some(direction);
        self
    }

    /// Records stroboscopic points at phase `phase`.
    pub fn with_strobe_phase(mut self, phase: f64) -> Self {
        self.set_strobe_phase(phase);
        self
    }

    /// Samples the dense output every `dt` from `record_from`.
    pub fn with_samples(mut self, dt: f64) -> Self {
        self.sample_dt = Some(dt);
        self
    }

    /// Records a resolved trajectory (see [`TrajectorySample`]) from time `from` on: every
    /// crossing point, the ends of every segment in the contact mode (all of them when no
    /// contact mode is set) and points every `dt` on the grid `from + k·dt`.
    pub fn with_trajectory(mut self, from: f64, dt: f64) -> Self {
        self.trajectory_from = from;
        self.trajectory_dt = Some(dt);
        self
    }

    /// Counts the time spent in `mode` (for the contact fraction).
    pub fn with_contact_mode(mut self, mode: M) -> Self {
        self.contact_mode = Some(mode);
        self
    }

    fn set_strobe_phase(&mut self, phase: f64) {
        self.strobe_phase = phase.rem_euclid(TAU);
        // Smallest k with t_k >= record_from.
        let k =
            ((self.omega * self.record_from + self.tau - self.strobe_phase) / TAU).ceil() as i64;
        self.next_strobe = k;
        while self.strobe_time(self.next_strobe) < self.record_from {
            self.next_strobe += 1;
        }
        while self.next_strobe > i64::MIN + 1
            && self.strobe_time(self.next_strobe - 1) >= self.record_from
        {
            self.next_strobe -= 1;
        }
    }

    fn strobe_time(&self, k: i64) -> f64 {
        (self.strobe_phase - self.tau + TAU * k as f64) / self.omega
    }

    fn phase(&self, t: f64) -> f64 {
        (self.omega * t + self.tau).rem_euclid(TAU)
    }
}

impl<const N: usize, M: Copy + PartialEq> Observer<N, M> for Recorder<N, M> {
    fn on_segment(&mut self, seg: &Segment<'_, N, M>) {
        if seg.t_end < self.record_from {
            return;
        }
        let start = seg.t_start.max(self.record_from);
        let dt = seg.t_end - start;
        self.time_recorded += dt;
        if self.contact_mode == Some(seg.mode) {
            self.time_in_contact += dt;
        }
        loop {
            let ts = self.strobe_time(self.next_strobe);
            if ts > seg.t_end {
                break;
            }
            if ts >= seg.t_start {
                self.strobe.push(SectionPoint {
                    t: ts,
                    phase: self.strobe_phase,
                    state: seg.dense.state(ts),
                });
            }
            self.next_strobe += 1;
        }
        if let Some(dt) = self.sample_dt {
            loop {
                let ts = self.record_from + dt * self.next_sample as f64;
                if ts > seg.t_end {
                    break;
                }
                if ts >= seg.t_start {
                    self.samples.push((ts, seg.dense.state(ts)));
                    self.sample_modes.push(seg.mode);
                }
                self.next_sample += 1;
            }
        }
        if let Some(dt) = self.trajectory_dt {
            self.sample_trajectory(seg, dt);
        }
    }

    fn on_crossing(&mut self, c: &Crossing<N, M>) -> Flow {
        if c.action == ActionKind::Reset {
            self.reset_pending = true;
        }
        // The crossing point ends the segment before it in the old mode.
        if self.trajectory_dt.is_some()
            && c.t >= self.trajectory_from
            && c.action != ActionKind::Record
        {
            self.push_trajectory(TrajectorySample {
                t: c.t,
                state: c.state_before,
                mode: c.mode_before,
                after_reset: false,
            });
        }
        if c.t < self.record_from {
            return Flow::Continue;
        }
        let point = SectionPoint {
            t: c.t,
            phase: self.phase(c.t),
            state: c.state_before,
        };
        match c.surface {
            SurfaceId::System(k)
                if Some(k) == self.impact_surface && c.direction == self.impact_direction =>
            {
                self.impacts.push(point);
            }
            SurfaceId::Watch(0) if self.watch_direction.is_some_and(|d| d.accepts(c.direction)) => {
                self.plane.push(point);
            }
            _ => {}
        }
        Flow::Continue
    }
}

impl<const N: usize, M: Copy + PartialEq> Recorder<N, M> {
    /// Appends `sample` unless it repeats the last one (same time and mode, no reset).
    fn push_trajectory(&mut self, sample: TrajectorySample<N, M>) {
        let repeats = self.trajectory.last().is_some_and(|last| {
            last.t == sample.t && last.mode == sample.mode && !sample.after_reset
        });
        if !repeats {
            self.trajectory.push(sample);
        }
    }

    /// Appends the resolved samples of one segment: its start where a phase begins, the grid
    /// points inside, and, in the contact mode (the fast one, where the integrator's steps
    /// are short), its end.
    fn sample_trajectory(&mut self, seg: &Segment<'_, N, M>, dt: f64) {
        let after_reset = std::mem::take(&mut self.reset_pending);
        if seg.t_end < self.trajectory_from {
            return;
        }
        let start = seg.t_start.max(self.trajectory_from);
        let at = |t: f64, after_reset: bool| TrajectorySample {
            t,
            state: seg.dense.state(t),
            mode: seg.mode,
            after_reset,
        };
        // A segment's start is a new sample only at the window's start, after a crossing
        // (a new mode) or after a reset; otherwise it is the end of the step before.
        let new_phase = self
            .trajectory
            .last()
            .is_none_or(|last| last.mode != seg.mode);
        if new_phase || after_reset {
            self.push_trajectory(at(start, after_reset));
        }
        // Grid points strictly inside the segment.
        let mut k = ((start - self.trajectory_from) / dt).floor() as u64 + 1;
        loop {
            let t = self.trajectory_from + dt * k as f64;
            if t >= seg.t_end {
                break;
            }
            if t > start {
                self.trajectory.push(at(t, false));
            }
            k += 1;
        }
        let fast = self.contact_mode.is_none_or(|m| m == seg.mode);
        if fast && seg.t_end > start {
            self.trajectory.push(at(seg.t_end, false));
        }
    }
}

/// Builds the watched hyperplane of a [`SectionSpec::Plane`].
pub fn plane_of(spec: &SectionSpec) -> Option<Hyperplane<4>> {
    match spec {
        SectionSpec::Plane { normal, offset, .. } => Some(Hyperplane {
            normal: *normal,
            offset: *offset,
        }),
        _ => None,
    }
}
