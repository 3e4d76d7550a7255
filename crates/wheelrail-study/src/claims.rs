//! The claims of the paper's section 5, as data: where each is made, the parameter it is
//! about, the paper's value, and the state or bifurcation it states.

use serde::{Deserialize, Serialize};
use wheelrail::analysis::MotionClass;
use wheelrail::model::Param;

/// A subsection of the paper's section 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PaperSection {
    /// §5.1: the ω sweep, the Hopf and Neimark-Sacker routes (Figs 9–19).
    #[serde(rename = "5.1")]
    S51,
    /// §5.2: the μk22 sweep at ζ = 0.013, the period-doubling route (Figs 20–22).
    #[serde(rename = "5.2")]
    S52,
    /// §5.3: the μk22 sweep at ζ = 0.023, the boundary crisis (Figs 23–25).
    #[serde(rename = "5.3")]
    S53,
}

impl PaperSection {
    /// `5.1`, `5.2` or `5.3`.
    pub fn name(self) -> &'static str {
        match self {
            PaperSection::S51 => "5.1",
            PaperSection::S52 => "5.2",
            PaperSection::S53 => "5.3",
        }
    }

    /// The parameter window the section studies: the axis of its bifurcation diagram
    /// (Fig 9: ω ∈ [1.08, 1.15]; Fig 20: μk22 ∈ [100, 1100]; Fig 23: μk22 ∈ [100, 1450]).
    /// The judge's shift bound is a fraction of its width.
    ///
    /// ```
    /// use wheelrail_study::PaperSection;
    /// assert!((PaperSection::S51.window().width() - 0.07).abs() < 1e-15);
    /// assert_eq!(PaperSection::S53.window().width(), 1350.0);
    /// ```
    pub fn window(self) -> StudyWindow {
        let (param, from, to) = match self {
            PaperSection::S51 => (Param::Omega, 1.08, 1.15),
            PaperSection::S52 => (Param::MuK22, 100.0, 1100.0),
            PaperSection::S53 => (Param::MuK22, 100.0, 1450.0),
        };
        StudyWindow { param, from, to }
    }
}

/// A parameter window of the paper: the range of a bifurcation diagram's axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyWindow {
    /// The parameter on the axis.
    pub param: Param,
    /// The lower end.
    pub from: f64,
    /// The upper end.
    pub to: f64,
}

impl StudyWindow {
    /// `to − from`.
    pub fn width(&self) -> f64 {
        self.to - self.from
    }
}

/// A state of motion the paper states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "kebab-case")]
pub enum ClaimedState {
    /// Periodic q = p/n.
    Periodic {
        /// Impacts per period of the motion.
        p: usize,
        /// Forcing periods per period of the motion.
        n: usize,
    },
    /// Quasi-periodic (an invariant circle on the section).
    QuasiPeriodic,
    /// Chaotic.
    Chaotic,
}

impl ClaimedState {
    /// Whether a motion of class `class` is this state. The class comes from the one rule
    /// of [`wheelrail::analysis::classify`](mod@wheelrail::analysis::classify).
    ///
    /// ```
    /// use wheelrail::analysis::MotionClass;
    /// use wheelrail_study::ClaimedState;
    /// assert!(ClaimedState::Periodic { p: 2, n: 2 }.matches(&MotionClass::Periodic { p: 2, n: 2 }));
    /// assert!(!ClaimedState::Chaotic.matches(&MotionClass::QuasiPeriodic));
    /// ```
    pub fn matches(&self, class: &MotionClass) -> bool {
        match (self, class) {
            (ClaimedState::Periodic { p, n }, MotionClass::Periodic { p: a, n: b }) => {
                p == a && n == b
            }
            (ClaimedState::QuasiPeriodic, MotionClass::QuasiPeriodic) => true,
            (ClaimedState::Chaotic, MotionClass::Chaotic) => true,
            _ => false,
        }
    }

    /// Whether the state is periodic.
    pub fn is_periodic(&self) -> bool {
        matches!(self, ClaimedState::Periodic { .. })
    }

    /// `q = p/n`, `quasi-periodic` or `chaos`.
    pub fn name(&self) -> String {
        match self {
            ClaimedState::Periodic { p, n } => format!("q = {p}/{n}"),
            ClaimedState::QuasiPeriodic => "quasi-periodic".into(),
            ClaimedState::Chaotic => "chaos".into(),
        }
    }
}

/// The direction in which the paper reads a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// The parameter increases.
    Increasing,
    /// The parameter decreases.
    Decreasing,
}

impl Direction {
    /// `increases` or `decreases`.
    pub fn verb(self) -> &'static str {
        match self {
            Direction::Increasing => "increases",
            Direction::Decreasing => "decreases",
        }
    }
}

/// A bifurcation the paper names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BifurcationKind {
    /// A torus bifurcation of a periodic motion: a pair of complex Floquet multipliers
    /// crosses the unit circle and an invariant circle is born on the section. The paper
    /// calls it a Hopf bifurcation (of the impact map), which is a Neimark-Sacker bifurcation
    /// of the periodic orbit.
    Torus,
    /// A period doubling: a Floquet multiplier crosses −1 and p/n becomes 2p/2n.
    PeriodDoubling,
    /// A fold (saddle-node) of periodic orbits: a multiplier crosses +1.
    Fold,
    /// A boundary crisis: a sudden change of the attractor, here the sudden onset of chaos.
    BoundaryCrisis,
    /// A grazing contact: the orbit touches the rail with zero normal velocity.
    Grazing,
}

impl BifurcationKind {
    /// The name used in the report.
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Torus => "torus (Hopf / Neimark-Sacker) bifurcation",
            BifurcationKind::PeriodDoubling => "period doubling",
            BifurcationKind::Fold => "fold",
            BifurcationKind::BoundaryCrisis => "boundary crisis",
            BifurcationKind::Grazing => "grazing",
        }
    }
}

/// Where the paper places a bifurcation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "location", rename_all = "kebab-case")]
pub enum Location {
    /// At a stated value.
    At {
        /// The value.
        value: f64,
    },
    /// Between two stated values (the paper shows the state before at one and after at the
    /// other).
    Between {
        /// The lower value.
        lo: f64,
        /// The upper value.
        hi: f64,
    },
}

impl Location {
    /// The distance from `v` to the location (0 inside a `Between` interval) and the
    /// paper's value nearest to `v`.
    ///
    /// ```
    /// use wheelrail_study::Location;
    /// assert_eq!(Location::Between { lo: 1.0, hi: 2.0 }.distance(1.5), (0.0, 1.5));
    /// assert_eq!(Location::Between { lo: 1.0, hi: 2.0 }.distance(2.5), (0.5, 2.0));
    /// assert_eq!(Location::At { value: 3.0 }.distance(2.5), (0.5, 3.0));
    /// ```
    pub fn distance(&self, v: f64) -> (f64, f64) {
        match *self {
            Location::At { value } => ((v - value).abs(), value),
            Location::Between { lo, hi } => {
                if v < lo {
                    (lo - v, lo)
                } else if v > hi {
                    (v - hi, hi)
                } else {
                    (0.0, v)
                }
            }
        }
    }

    /// The value the shift bound is taken relative to: the stated value, or the end of the
    /// interval of larger magnitude.
    pub fn scale(&self) -> f64 {
        match *self {
            Location::At { value } => value.abs(),
            Location::Between { lo, hi } => lo.abs().max(hi.abs()),
        }
    }
}

/// What a claim states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ClaimKind {
    /// The motion at `value` is `state`.
    State {
        /// The parameter value.
        value: f64,
        /// The state.
        state: ClaimedState,
    },
    /// The motion is `state` throughout `[from, to]`.
    Range {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
        /// The state.
        state: ClaimedState,
    },
    /// The motion is `state` somewhere in `[from, to]`.
    Window {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
        /// The state.
        state: ClaimedState,
    },
    /// A bifurcation of kind `kind` at `location`, from `before` (if stated) to `after`, as
    /// the parameter moves in the claim's direction.
    Bifurcation {
        /// The kind.
        bifurcation: BifurcationKind,
        /// Where.
        at: Location,
        /// The state that loses stability (None: not stated).
        before: Option<ClaimedState>,
        /// The state that follows.
        after: ClaimedState,
    },
    /// The states occur in this order as the parameter moves in the claim's direction,
    /// within the span of values at which the paper shows them.
    Route {
        /// The states, in order.
        states: Vec<ClaimedState>,
        /// The lowest value at which the paper shows a state of the route.
        from: f64,
        /// The highest.
        to: f64,
    },
}

/// One claim of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// A short stable identifier, e.g. `5.1-fig11`.
    pub id: String,
    /// Where the paper makes it.
    pub section: PaperSection,
    /// The figure it refers to, e.g. `Fig 11`; empty when none.
    pub figure: String,
    /// The parameter varied.
    pub param: Param,
    /// The direction in which the paper reads the sweep.
    pub direction: Direction,
    /// Parameters the section fixes away from the §5.1 set, e.g. ζ = 0.013 in §5.2.
    pub fixed: Vec<(Param, f64)>,
    /// Parameters the paper leaves unstated for this claim, which the study must choose
    /// (the ω of §5.2 and §5.3).
    pub unstated: Vec<Param>,
    /// What it states.
    pub kind: ClaimKind,
    /// The paper's words, shortened.
    pub statement: String,
    /// A part of the claim this program does not measure (e.g. the number of tori); such a
    /// claim is never judged reproduced, see [`crate::judge`](mod@crate::judge).
    pub unmeasured: Option<String>,
    /// The number of incommensurate frequencies the paper states for the motion at the
    /// claim's value (Figs 10, 11, 13, 14, 18), judged on the measured frequency content of
    /// the run there (see [`crate::judge`](mod@crate::judge)); `None` when it
    /// states none.
    #[serde(default)]
    pub frequencies: Option<usize>,
}

/// The §5.2 and §5.3 values of ζ.
pub const ZETA_5_2: f64 = 0.013;
/// See [`ZETA_5_2`].
pub const ZETA_5_3: f64 = 0.023;

/// The claims of the paper's section 5 and the three ranges of its conclusion 2 (1/1, 9/9
/// and chaos), in the order of the paper.
///
/// ```
/// let claims = wheelrail_study::paper_claims();
/// assert!(claims.iter().any(|c| c.id == "5.3-crisis"));
/// // Ids are unique.
/// let mut ids: Vec<_> = claims.iter().map(|c| c.id.clone()).collect();
/// ids.sort();
/// ids.dedup();
/// assert_eq!(ids.len(), claims.len());
/// ```
pub fn paper_claims() -> Vec<Claim> {
    use BifurcationKind as B;
    use ClaimKind as K;
    use ClaimedState as S;
    let p = |p: usize, n: usize| S::Periodic { p, n };
    let omega = |id: &str, figure: &str, kind: K, statement: &str| Claim {
        id: id.into(),
        section: PaperSection::S51,
        figure: figure.into(),
        param: Param::Omega,
        direction: Direction::Decreasing,
        fixed: Vec::new(),
        unstated: Vec::new(),
        kind,
        statement: statement.into(),
        unmeasured: None,
        frequencies: None,
    };
    let mu = |section: PaperSection, id: &str, figure: &str, kind: K, statement: &str| Claim {
        id: id.into(),
        section,
        figure: figure.into(),
        param: Param::MuK22,
        direction: Direction::Increasing,
        fixed: vec![(
            Param::Zeta,
            if section == PaperSection::S52 {
                ZETA_5_2
            } else {
                ZETA_5_3
            },
        )],
        unstated: vec![Param::Omega],
        kind,
        statement: statement.into(),
        unmeasured: None,
        frequencies: None,
    };
    let (s52, s53) = (PaperSection::S52, PaperSection::S53);
    vec![
        omega(
            "5.1-range-1/1",
            "Fig 9",
            K::Range {
                from: 1.1382,
                to: 1.15,
                state: p(1, 1),
            },
            "stable q = 1/1 on ω ∈ [1.1382, 1.15] (v = 259–263 km/h; conclusion 2)",
        ),
        omega(
            "5.1-hopf",
            "Figs 9–11",
            K::Bifurcation {
                bifurcation: B::Torus,
                at: Location::At { value: 1.13805 },
                before: Some(p(1, 1)),
                after: S::QuasiPeriodic,
            },
            "Hopf bifurcation of the 1/1 motion as ω decreases through 1.13805 (printed \
             1.38105): a smooth invariant circle",
        ),
        Claim {
            frequencies: Some(1),
            ..omega(
                "5.1-fig10",
                "Fig 10",
                K::State {
                    value: 1.1382,
                    state: p(1, 1),
                },
                "q = 1/1 at ω = 1.1382, the forcing frequency and its harmonics only",
            )
        },
        Claim {
            frequencies: Some(2),
            ..omega(
                "5.1-fig11",
                "Fig 11",
                K::State {
                    value: 1.13775,
                    state: S::QuasiPeriodic,
                },
                "quasi-periodic at ω = 1.13775, two incommensurate main frequencies",
            )
        },
        omega(
            "5.1-fig12a",
            "Fig 12(a)",
            K::Window {
                from: 1.1352,
                to: 1.13775,
                state: S::QuasiPeriodic,
            },
            "quasi-periodic between Figs 11 and 13, the invariant ring breaks and grows (ω \
             not stated)",
        ),
        omega(
            "5.1-fig12b",
            "Fig 12(b)",
            K::Window {
                from: 1.1352,
                to: 1.13775,
                state: p(27, 27),
            },
            "q = 27/27 phase locking between Figs 11 and 13 (ω not stated)",
        ),
        Claim {
            frequencies: Some(2),
            ..omega(
                "5.1-fig13",
                "Fig 13",
                K::State {
                    value: 1.1352,
                    state: S::QuasiPeriodic,
                },
                "quasi-periodic at ω = 1.1352, two main frequencies with more secondary ones",
            )
        },
        Claim {
            unmeasured: Some("the Neimark-Sacker bifurcation of the torus".into()),
            frequencies: Some(3),
            ..omega(
                "5.1-fig14",
                "Fig 14",
                K::State {
                    value: 1.13415,
                    state: S::QuasiPeriodic,
                },
                "Neimark-Sacker bifurcation at ω = 1.13415: quasi-periodic with three \
                 incommensurate frequencies",
            )
        },
        omega(
            "5.1-fig15",
            "Fig 15",
            K::State {
                value: 1.0972,
                state: p(9, 9),
            },
            "q = 9/9 at ω = 1.0972 (9 fixed points)",
        ),
        omega(
            "5.1-fig16",
            "Fig 16",
            K::Bifurcation {
                bifurcation: B::Torus,
                at: Location::Between {
                    lo: 1.0961,
                    hi: 1.0972,
                },
                before: Some(p(9, 9)),
                after: S::QuasiPeriodic,
            },
            "9 invariant circles T¹₉/₉ at ω = 1.0961, born in a Hopf bifurcation of the 9/9 \
             points",
        ),
        Claim {
            unmeasured: Some("the deformation of the 9 circles".into()),
            ..omega(
                "5.1-fig17",
                "Fig 17",
                K::State {
                    value: 1.0957,
                    state: S::QuasiPeriodic,
                },
                "at ω = 1.0957 the 9 invariant circles deform and the motion becomes a \
                 multi-period (quasi-periodic) oscillation",
            )
        },
        Claim {
            unmeasured: Some("the doubling of the 9 tori".into()),
            frequencies: Some(4),
            ..omega(
                "5.1-fig18",
                "Fig 18",
                K::State {
                    value: 1.0945,
                    state: S::QuasiPeriodic,
                },
                "2T¹₉/₉ torus doubling at ω = 1.0945: quasi-periodic, four main frequencies",
            )
        },
        omega(
            "5.1-fig19",
            "Fig 19",
            K::State {
                value: 1.0935,
                state: S::Chaotic,
            },
            "chaos at ω = 1.0935, a strange attractor",
        ),
        omega(
            "5.1-range-9/9",
            "Figs 9, 15",
            K::Range {
                from: 1.0972,
                to: 1.1245,
                state: p(9, 9),
            },
            "q = 9/9 on ω ∈ [1.0972, 1.1245] (v = 250–256 km/h; conclusion 2)",
        ),
        omega(
            "5.1-range-chaos",
            "Figs 9, 19",
            K::Range {
                from: 1.08,
                to: 1.0945,
                state: S::Chaotic,
            },
            "chaos on ω ∈ [1.08, 1.0945], entered by the 2T¹₉/₉ torus doubling at 1.0945 \
             (v = 249.4 km/h; conclusion 2)",
        ),
        omega(
            "5.1-route",
            "Figs 9–19",
            K::Route {
                states: vec![p(1, 1), S::QuasiPeriodic, S::Chaotic],
                from: 1.0935,
                to: 1.15,
            },
            "as ω decreases: 1/1, then quasi-periodic motion (a torus), then chaos",
        ),
        mu(
            s52,
            "5.2-fig21a",
            "Figs 21(a), 22(a)",
            K::State {
                value: 750.0,
                state: p(2, 2),
            },
            "q = 2/2 at μk22 = 750",
        ),
        mu(
            s52,
            "5.2-pd",
            "Figs 20–22",
            K::Bifurcation {
                bifurcation: B::PeriodDoubling,
                at: Location::Between {
                    lo: 750.0,
                    hi: 900.0,
                },
                before: Some(p(2, 2)),
                after: p(4, 4),
            },
            "the 2/2 motion period-doubles to 4/4 between μk22 = 750 and 900",
        ),
        mu(
            s52,
            "5.2-fig21b",
            "Figs 21(b), 22(b)",
            K::State {
                value: 900.0,
                state: p(4, 4),
            },
            "q = 4/4 at μk22 = 900",
        ),
        mu(
            s52,
            "5.2-fig21c",
            "Figs 21(c), 22(c)",
            K::State {
                value: 1091.0,
                state: S::Chaotic,
            },
            "chaos at μk22 = 1091",
        ),
        mu(
            s52,
            "5.2-route",
            "Fig 20",
            K::Route {
                states: vec![p(2, 2), p(4, 4), S::Chaotic],
                from: 750.0,
                to: 1091.0,
            },
            "as μk22 increases: 2/2, 4/4 by period doubling, then chaos",
        ),
        mu(
            s53,
            "5.3-fig24a",
            "Figs 24(a), 25(a)",
            K::State {
                value: 400.0,
                state: p(1, 1),
            },
            "q = 1/1 at μk22 = 400",
        ),
        mu(
            s53,
            "5.3-pd",
            "Figs 23–25",
            K::Bifurcation {
                bifurcation: B::PeriodDoubling,
                at: Location::Between {
                    lo: 400.0,
                    hi: 1091.0,
                },
                before: Some(p(1, 1)),
                after: p(2, 2),
            },
            "the 1/1 motion period-doubles to 2/2 between μk22 = 400 and 1091",
        ),
        mu(
            s53,
            "5.3-fig24b",
            "Figs 24(b), 25(b)",
            K::State {
                value: 1091.0,
                state: p(2, 2),
            },
            "q = 2/2 at μk22 = 1091",
        ),
        mu(
            s53,
            "5.3-fig24c",
            "Figs 24(c), 25(c)",
            K::State {
                value: 1377.0,
                state: S::Chaotic,
            },
            "chaos at μk22 = 1377",
        ),
        mu(
            s53,
            "5.3-crisis",
            "Fig 23",
            K::Bifurcation {
                bifurcation: B::BoundaryCrisis,
                at: Location::At { value: 1377.0 },
                before: None,
                after: S::Chaotic,
            },
            "a boundary crisis at μk22 = 1377: the motion suddenly becomes chaotic",
        ),
    ]
}
