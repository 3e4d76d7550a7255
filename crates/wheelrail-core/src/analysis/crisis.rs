//! Crises by their definition: the collision of a chaotic attractor with an unstable
//! periodic orbit (Grebogi, Ott & Yorke, *Physica D* 7, 1983).
//!
//! - A **boundary crisis** is a collision at which a chaotic attractor appears or vanishes:
//!   across it the motion passes between a regular attractor (periodic or quasi-periodic) and
//!   a chaotic one whose closure contains the unstable orbit.
//! - An **interior crisis** is a sudden widening of a chaotic attractor by such a collision:
//!   chaotic on both sides.
//!
//! The rule, stated once. A transition is read between two consecutive samples of a sweep,
//! `before` and `after` in the sweep's direction, `after` chaotic:
//! 1. if either sample is not settled (or its run failed), the transition is **not
//!    settled**: nothing is read from an unconverged motion;
//! 2. the change of size is **sudden** when both `after.size / before.size ≥`
//!    [`CrisisOptions::size_ratio`] and `after.size − before.size ≥`
//!    [`CrisisOptions::absolute_floor`]. The floor keeps the ratio of two sizes at the level
//!    of the integration or periodicity tolerance (a periodic orbit's section spread of 3e-7
//!    against 9e-7 is a ratio of 3 and means nothing) from counting as growth; a change that
//!    is not sudden is **gradual growth**;
//! 3. a sudden change is a crisis only when the chaotic attractor touches an unstable orbit:
//!    its section points come within [`CrisisOptions::contact_factor`] × the median
//!    nearest-neighbour spacing of those points of a section point of the orbit (the orbit
//!    lies inside the cloud as closely as the cloud's own points lie to each other, the
//!    resolution at which the sampled attractor can contain anything);
//! 4. a touching sudden change is an **interior crisis** if `before` was chaotic, and a
//!    **boundary crisis** if it was regular; a sudden change without that contact (or without
//!    a continued unstable orbit to measure it against) is **sudden, no collision**, and is
//!    not called a crisis.
//!
//! ```
//! use wheelrail_core::analysis::crisis::*;
//! let opts = CrisisOptions::default();
//! let before = AttractorSample { param: 1.0, state: SampleState::Regular, size: 1e-3 };
//! let after = AttractorSample { param: 1.1, state: SampleState::Chaotic, size: 0.5 };
//! // The chaotic attractor's section points, spaced 0.005, and an unstable orbit at 0.2501
//! // inside the cloud.
//! let points: Vec<Vec<f64>> = (0..100).map(|i| vec![i as f64 * 0.005]).collect();
//! let contact = collision(&points, &[vec![0.2501]], &opts);
//! let v = judge_crisis(&before, &after, contact.as_ref(), &opts);
//! assert!(matches!(v, CrisisVerdict::BoundaryCrisis { .. }));
//! ```

use crate::error::{ParamError, check_positive};
use serde::{Deserialize, Serialize};

/// The regularity of a sample, from the one labelling rule
/// ([`crate::analysis::classify()`]) or a convergence gate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SampleState {
    /// Periodic or quasi-periodic, settled.
    Regular,
    /// Chaotic, settled.
    Chaotic,
    /// Not settled, unclassified, or the run failed.
    NotSettled,
}

/// One sample of an attractor along a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttractorSample {
    /// The parameter value.
    pub param: f64,
    /// Its state.
    pub state: SampleState,
    /// Its size on the section (for example the span of the sweep's ordinate).
    pub size: f64,
}

/// How close a chaotic attractor comes to an unstable orbit, against the contact distance
/// of the rule ([`collision`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Collision {
    /// The smallest distance from the attractor's section points to the orbit's.
    pub distance: f64,
    /// [`CrisisOptions::contact_factor`] × the attractor's median nearest-neighbour spacing.
    pub contact: f64,
}

impl Collision {
    /// Whether the attractor touches the orbit: distance ≤ contact.
    pub fn touches(&self) -> bool {
        self.distance <= self.contact
    }
}

/// The collision evidence of an attractor's section `points` and an unstable orbit's
/// section points `orbit` (in the same coordinates); `None` when either is empty.
pub fn collision(
    points: &[Vec<f64>],
    orbit: &[Vec<f64>],
    opts: &CrisisOptions,
) -> Option<Collision> {
    if points.is_empty() || orbit.is_empty() {
        return None;
    }
    Some(Collision {
        distance: distance_to_orbit(points, orbit),
        contact: opts.contact_factor * median_spacing(points),
    })
}

/// The thresholds of the crisis rule (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrisisOptions {
    /// The smallest size ratio after/before of a sudden change.
    pub size_ratio: f64,
    /// The smallest absolute size increase of a sudden change, in the units of the size.
    pub absolute_floor: f64,
    /// The contact distance in units of the attractor's median nearest-neighbour spacing.
    pub contact_factor: f64,
}

/// The default size ratio of a sudden change: a doubling.
pub const CRISIS_SIZE_RATIO: f64 = 2.0;
/// The default absolute floor of a sudden change: 1e-3, three orders of magnitude above the
/// default periodicity tolerance (1e-6 relative on states of order one), so that a jump
/// between two sizes at the tolerance's level is never read as growth.
pub const CRISIS_ABSOLUTE_FLOOR: f64 = 1e-3;
/// The default contact factor: 3 median spacings.
pub const CRISIS_CONTACT_FACTOR: f64 = 3.0;

impl Default for CrisisOptions {
    fn default() -> Self {
        CrisisOptions {
            size_ratio: CRISIS_SIZE_RATIO,
            absolute_floor: CRISIS_ABSOLUTE_FLOOR,
            contact_factor: CRISIS_CONTACT_FACTOR,
        }
    }
}

impl CrisisOptions {
    /// Checks that the ratio exceeds 1 and the floor and the factor are positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.size_ratio > 1.0 && self.size_ratio.is_finite()) {
            return Err(ParamError::new(
                "crisis_size_ratio",
                self.size_ratio,
                "must be a finite number above 1",
            ));
        }
        check_positive("crisis_absolute_floor", self.absolute_floor)?;
        check_positive("crisis_contact_factor", self.contact_factor)
    }
}

/// What a transition into chaos is, by the rule of the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "crisis", rename_all = "kebab-case")]
pub enum CrisisVerdict {
    /// A regular attractor gives way to a chaotic one that touches an unstable orbit.
    BoundaryCrisis {
        /// Size ratio after/before.
        ratio: f64,
        /// Distance from the attractor to the unstable orbit.
        distance: f64,
        /// The contact distance it was compared with.
        contact: f64,
    },
    /// A chaotic attractor widens suddenly and touches an unstable orbit.
    InteriorCrisis {
        /// Size ratio after/before.
        ratio: f64,
        /// Distance from the attractor to the unstable orbit.
        distance: f64,
        /// The contact distance it was compared with.
        contact: f64,
    },
    /// A sudden change without contact with an unstable orbit (or without one to measure).
    SuddenNoCollision {
        /// Size ratio after/before.
        ratio: f64,
        /// Distance to the nearest unstable orbit point, when there was one.
        distance: Option<f64>,
        /// The contact distance it was compared with, when there was one.
        contact: Option<f64>,
    },
    /// The size grows below the ratio or the floor.
    GradualGrowth {
        /// Size ratio after/before.
        ratio: f64,
        /// Size increase.
        increase: f64,
    },
    /// A sample is not settled.
    NotSettled,
}

impl CrisisVerdict {
    /// `boundary crisis`, `interior crisis`, `sudden, no collision`, `gradual growth` or
    /// `not settled`.
    pub fn name(&self) -> &'static str {
        match self {
            CrisisVerdict::BoundaryCrisis { .. } => "boundary crisis",
            CrisisVerdict::InteriorCrisis { .. } => "interior crisis",
            CrisisVerdict::SuddenNoCollision { .. } => "sudden, no collision",
            CrisisVerdict::GradualGrowth { .. } => "gradual growth",
            CrisisVerdict::NotSettled => "not settled",
        }
    }
}

/// The median distance from each point to its nearest other point (0 for fewer than two
/// points).
pub fn median_spacing(points: &[Vec<f64>]) -> f64 {
    if points.len() < 2 {
        return 0.0;
    }
    let mut nearest: Vec<f64> = points
        .iter()
        .enumerate()
        .map(|(i, a)| {
            points
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| distance(a, b))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    nearest.sort_by(f64::total_cmp);
    nearest[nearest.len() / 2]
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The smallest distance from the attractor's points to the orbit's points (infinite when
/// either is empty).
pub fn distance_to_orbit(points: &[Vec<f64>], orbit: &[Vec<f64>]) -> f64 {
    points
        .iter()
        .flat_map(|p| orbit.iter().map(move |o| distance(p, o)))
        .fold(f64::INFINITY, f64::min)
}

/// Judges the transition from `before` to the chaotic `after`, with the collision evidence
/// of `after` against an unstable orbit there (`None` when no unstable orbit is known), by
/// the rule of the module documentation. A non-chaotic `after` is not a transition into
/// chaos and is read as not settled.
pub fn judge_crisis(
    before: &AttractorSample,
    after: &AttractorSample,
    collision: Option<&Collision>,
    opts: &CrisisOptions,
) -> CrisisVerdict {
    if before.state == SampleState::NotSettled || after.state != SampleState::Chaotic {
        return CrisisVerdict::NotSettled;
    }
    let ratio = if before.size > 0.0 {
        after.size / before.size
    } else {
        f64::INFINITY
    };
    let increase = after.size - before.size;
    if !(ratio >= opts.size_ratio && increase >= opts.absolute_floor) {
        return CrisisVerdict::GradualGrowth { ratio, increase };
    }
    let Some(c) = collision.filter(|c| c.touches()) else {
        return CrisisVerdict::SuddenNoCollision {
            ratio,
            distance: collision.map(|c| c.distance),
            contact: collision.map(|c| c.contact),
        };
    };
    let (distance, contact) = (c.distance, c.contact);
    match before.state {
        SampleState::Chaotic => CrisisVerdict::InteriorCrisis {
            ratio,
            distance,
            contact,
        },
        _ => CrisisVerdict::BoundaryCrisis {
            ratio,
            distance,
            contact,
        },
    }
}
