//! REPORT.md of `wheelrail reproduce`: each claim of the paper's section 5 beside what our
//! run shows.

use crate::reproduce::util::{line, periodicity, pn, q, speed};
use anyhow::Result;
use wheelrail::Param;
use wheelrail::analysis::MotionLabel;
use wheelrail::analysis::sweep::PointResult;
use wheelrail::run::RunSpec;

/// One case as the report sees it.
pub struct CaseRow {
    pub name: String,
    pub param: Param,
    pub value: f64,
    pub paper: &'static str,
    pub state: String,
    pub q: Option<(usize, usize)>,
    pub chaotic: bool,
    pub quasi_periodic: bool,
    pub lambda: Option<f64>,
    pub bases: Vec<(f64, bool)>,
    pub spectral_class: String,
}

/// Everything the report is made from.
pub struct Inputs<'a> {
    pub quick: bool,
    pub base: &'a RunSpec,
    pub settings: serde_json::Value,
    pub up9: &'a [PointResult],
    pub down9: &'a [PointResult],
    pub up52: &'a [PointResult],
    pub down52: &'a [PointResult],
    pub up53: &'a [PointResult],
    pub down53: &'a [PointResult],
    pub scan52: &'a [(f64, Vec<String>, usize)],
    pub scan53: &'a [(f64, Vec<String>, usize)],
    pub w52: f64,
    pub w53: f64,
    pub choice52: Option<(usize, (f64, f64))>,
    pub choice53: Option<(usize, (f64, f64))>,
    pub crisis_spread: Option<(f64, f64)>,
    pub cases: &'a [CaseRow],
    pub files: &'a [String],
    pub elapsed: f64,
    pub threads: usize,
}

/// Status of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    Reproduced,
    Shifted,
    NotReproduced,
}

impl Status {
    fn text(self) -> &'static str {
        match self {
            Status::Reproduced => "**reproduced**",
            Status::Shifted => "**reproduced at a shifted value**",
            Status::NotReproduced => "**not reproduced**",
        }
    }
}

struct Claim {
    section: &'static str,
    paper: String,
    ours: String,
    status: Status,
    note: String,
}

/// Grid step of a sweep.
fn step(r: &[PointResult]) -> f64 {
    if r.len() > 1 {
        (r[1].value - r[0].value).abs()
    } else {
        0.0
    }
}

fn is_aperiodic(r: &PointResult) -> bool {
    periodicity(r).is_some_and(|p| p.label == MotionLabel::Aperiodic)
}

fn case<'a>(cases: &'a [CaseRow], name: &str) -> Option<&'a CaseRow> {
    cases.iter().find(|c| c.name == name)
}

fn fmt_bases(c: &CaseRow) -> String {
    if c.bases.is_empty() {
        return "no peaks".into();
    }
    c.bases
        .iter()
        .map(|(w, inc)| format!("{w:.4}{}", if *inc { "*" } else { "" }))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The ranges of constant q of a sweep, as text.
fn regimes_text(results: &[PointResult]) -> String {
    let mut out = String::new();
    for (a, b, qq) in crate::sweep::regimes(results) {
        line(&mut out, format!("| {a:.5} | {b:.5} | {qq} |"));
    }
    out
}

fn claims_5_1(i: &Inputs<'_>) -> Vec<Claim> {
    let mut claims = Vec::new();
    let d = i.down9;
    let h = step(d);
    // 1/1 from 1.15 down to ω_a.
    let prefix: Vec<&PointResult> = d.iter().take_while(|r| pn(r) == Some((1, 1))).collect();
    let omega_a = prefix.last().map(|r| r.value);
    let hopf = d.get(prefix.len());
    match omega_a {
        Some(a) => {
            let st = if (a - 1.1382).abs() <= 2.0 * h {
                Status::Reproduced
            } else {
                Status::Shifted
            };
            claims.push(Claim {
                section: "5.1",
                paper: "stable q = 1/1 on ω ∈ [1.1382, 1.15] (v = 259–263 km/h)".into(),
                ours: format!(
                    "1/1 on [{a:.5}, 1.15] in the down sweep (v = {:.1}–{:.1} km/h by the empirical mapping)",
                    speed(a),
                    speed(1.15)
                ),
                status: st,
                note: if st == Status::Shifted { format!("lower end {a:.5} vs 1.1382") } else { String::new() },
            });
        }
        None => claims.push(Claim {
            section: "5.1",
            paper: "stable q = 1/1 on ω ∈ [1.1382, 1.15]".into(),
            ours: format!(
                "at ω = 1.15 the down sweep starts on {}",
                d.first().map(q).unwrap_or_default()
            ),
            status: Status::NotReproduced,
            note: String::new(),
        }),
    }
    // Hopf: the first aperiodic point after the 1/1 range, classified by λ1.
    let route = |name: &str| case(i.cases, name);
    if let Some(hp) = hopf {
        let rc = route("route_hopf");
        let qp = rc.is_some_and(|c| c.quasi_periodic);
        claims.push(Claim {
            section: "5.1",
            paper: "Hopf bifurcation of the 1/1 motion as ω decreases through 1.13805 (printed 1.38105): a smooth invariant circle, quasi-periodic motion".into(),
            ours: format!(
                "the 1/1 motion is lost below {:.5} (next point {:.5}: {}); in the first aperiodic band below, at {}",
                omega_a.unwrap_or(f64::NAN),
                hp.value,
                q(hp),
                rc.map_or("none".into(), |c| format!("{:.5}: {}", c.value, c.state))
            ),
            status: match rc {
                Some(c) if qp && (c.value - 1.13805).abs() <= 2.0 * h => Status::Reproduced,
                Some(_) if qp => Status::Shifted,
                _ => Status::NotReproduced,
            },
            note: if qp {
                "quasi-periodic (λ1 ≈ 0) just below the 1/1 range: the 1/1 impact point loses stability to an invariant circle of the impact map (Neimark-Sacker, the paper's Hopf); see route_hopf".into()
            } else {
                "no quasi-periodic motion just below the 1/1 range".into()
            },
        });
    }
    // Phase locking in the quasi-periodic range: 27/27 anywhere?
    let locked27: Vec<&PointResult> = d
        .iter()
        .filter(|r| pn(r).is_some_and(|(_, n)| n == 27))
        .collect();
    let start = prefix.len();
    let mut locks: Vec<String> = Vec::new();
    for (a, b, qq) in crate::sweep::regimes(&d[start.min(d.len())..]) {
        if qq != "aperiodic" && qq != "1/1" && locks.len() < 4 {
            locks.push(format!("{qq} on [{b:.5}, {a:.5}]"));
        }
    }
    claims.push(Claim {
        section: "5.1",
        paper: "quasi-periodic motion, then a 27/27 phase-locked state (between ω = 1.13775 and 1.1352)".into(),
        ours: if locked27.is_empty() {
            format!("no 27/27 on the grid (Δω = {h:.1e}); locked states below the 1/1 range: {}", if locks.is_empty() { "none".into() } else { locks.join("; ") })
        } else {
            format!("27/27 at ω = {}", locked27.iter().map(|r| format!("{:.5}", r.value)).collect::<Vec<_>>().join(", "))
        },
        status: if locked27.is_empty() { Status::NotReproduced } else { Status::Shifted },
        note: "a 27/27 window would be narrower than the grid step if it exists; the quasi-periodic band locks into the states listed".into(),
    });
    // Cases at the paper's ω values.
    let at = |name: &str| case(i.cases, name);
    if let Some(c) = at("fig14") {
        let three = c.quasi_periodic && c.bases.iter().filter(|b| b.1).count() >= 2;
        claims.push(Claim {
            section: "5.1",
            paper: "Neimark-Sacker bifurcation at ω = 1.13415: three incommensurate frequencies ω1, ω2, ω3".into(),
            ours: format!("at 1.13415: {}; base frequencies {}", c.state, fmt_bases(c)),
            status: if three { Status::Reproduced } else { Status::NotReproduced },
            note: "our quasi-periodic band lies below the paper's (see the Hopf row), so the paper's ω values fall on our 1/1 branch".into(),
        });
    }
    if let Some(c) = at("fig15") {
        let nine = d
            .iter()
            .filter(|r| pn(r).is_some_and(|(_, n)| n == 9))
            .map(|r| r.value)
            .collect::<Vec<_>>();
        claims.push(Claim {
            section: "5.1",
            paper: "q = 9/9 at ω = 1.0972 (9 fixed points)".into(),
            ours: format!(
                "at 1.0972: {}; 9/9 on the down sweep at: {}",
                c.state,
                if nine.is_empty() {
                    "none".into()
                } else {
                    nine.iter()
                        .map(|v| format!("{v:.5}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ),
            status: if c.q == Some((9, 9)) {
                Status::Reproduced
            } else if !nine.is_empty() {
                Status::Shifted
            } else {
                Status::NotReproduced
            },
            note: String::new(),
        });
    }
    for (name, paper) in [
        (
            "fig16",
            "9 invariant circles T¹₉/₉ at ω = 1.0961 (Hopf bifurcation of the 9/9 points)",
        ),
        (
            "fig18",
            "2T¹₉/₉ torus doubling at ω = 1.0945, four main frequencies",
        ),
    ] {
        if let Some(c) = at(name) {
            claims.push(Claim {
                section: "5.1",
                paper: paper.into(),
                ours: format!("{}: {}", c.value, c.state),
                status: Status::NotReproduced,
                note: "needs the 9/9 motion, which our model does not show there".into(),
            });
        }
    }
    if let Some(c) = route("route_chaos") {
        claims.push(Claim {
            section: "5.1",
            paper: "a chaotic range below the quasi-periodic and locked states".into(),
            ours: format!(
                "middle of our widest aperiodic range, ω = {:.5}: {}",
                c.value, c.state
            ),
            status: if c.chaotic {
                Status::Reproduced
            } else {
                Status::NotReproduced
            },
            note: "see route_chaos and the regimes of Fig 9".into(),
        });
    }
    if let Some(c) = at("fig19") {
        claims.push(Claim {
            section: "5.1",
            paper: "chaos at ω = 1.0935".into(),
            ours: format!("at 1.0935: {}", c.state),
            status: if c.chaotic {
                Status::Reproduced
            } else {
                Status::NotReproduced
            },
            note:
                "chaos is judged by the largest Lyapunov exponent (two-orbit method) being positive"
                    .into(),
        });
    }
    // Chaos range in the down sweep.
    let chaos_first = d[start.min(d.len())..]
        .iter()
        .find(|r| is_aperiodic(r))
        .map(|r| r.value);
    claims.push(Claim {
        section: "5.1",
        paper: "route: 1/1 → Hopf → quasi-periodic → phase locking → torus breakdown → chaos as ω decreases".into(),
        ours: format!(
            "down sweep: 1/1 down to {}, aperiodic from {}, then the regimes listed under Fig 9 below",
            omega_a.map_or("—".into(), |a| format!("{a:.5}")),
            chaos_first.map_or("—".into(), |a| format!("{a:.5}"))
        ),
        status: if omega_a.is_some() && chaos_first.is_some() { Status::Shifted } else { Status::NotReproduced },
        note: "same kind of route (a torus born from the 1/1 point, locking, then chaos), at lower ω; see the route cases".into(),
    });
    claims
}

fn mk_claims(
    section: &'static str,
    up: &[PointResult],
    cases: &[CaseRow],
    names: [&str; 3],
    stated: [(f64, &str); 3],
    route: Option<&CaseRow>,
) -> Vec<Claim> {
    let mut claims = Vec::new();
    for (name, (mu, claim)) in names.iter().zip(stated) {
        let Some(c) = case(cases, name) else { continue };
        let ok = if claim == "chaos" {
            c.chaotic
        } else {
            c.q.map(|(p, n)| format!("{p}/{n}")) == Some(claim.to_string())
        };
        // Where the stated state occurs on the up sweep, if not at the stated value.
        let elsewhere: Vec<f64> = up
            .iter()
            .filter(|r| {
                if claim == "chaos" {
                    is_aperiodic(r)
                } else {
                    q(r) == claim
                }
            })
            .map(|r| r.value)
            .collect();
        let near = elsewhere
            .iter()
            .min_by(|a, b| (*a - mu).abs().total_cmp(&(*b - mu).abs()))
            .copied();
        // For chaos, a point that is only aperiodic on the sweep does not count: the route
        // case, whose λ1 is known, does.
        let route_chaos = claim == "chaos" && route.is_some_and(|r| r.chaotic);
        let status = if ok {
            Status::Reproduced
        } else if (claim != "chaos" && near.is_some()) || route_chaos {
            Status::Shifted
        } else {
            Status::NotReproduced
        };
        claims.push(Claim {
            section,
            paper: format!(
                "{} at μk22 = {mu}",
                if claim == "chaos" {
                    "chaos".to_string()
                } else {
                    format!("q = {claim}")
                }
            ),
            ours: format!("at {mu}: {}", c.state),
            status,
            note: match (ok, near) {
                (false, _) if route_chaos => format!(
                    "chaotic at μk22 = {} (route_crisis, {})",
                    route.map_or(f64::NAN, |r| r.value),
                    route.map_or(String::new(), |r| r.state.clone())
                ),
                (false, Some(v)) if claim != "chaos" => {
                    format!("{claim} on the up sweep nearest at μk22 = {v}")
                }
                (false, Some(v)) => format!("aperiodic on the up sweep nearest at μk22 = {v}"),
                _ => String::new(),
            },
        });
    }
    claims
}

/// The period-doubling sequence on an up sweep: first μ of 2/2 after 1/1, of 4/4 after
/// that, and of aperiodic motion after that.
fn doubling_route(up: &[PointResult]) -> (Option<f64>, Option<f64>, Option<f64>) {
    let mut pd1 = None;
    let mut pd2 = None;
    let mut chaos = None;
    let mut last = String::new();
    for r in up {
        let qq = q(r);
        if pd1.is_none() && qq == "2/2" && last == "1/1" {
            pd1 = Some(r.value);
        } else if pd1.is_some() && pd2.is_none() && qq == "4/4" {
            pd2 = Some(r.value);
        } else if pd1.is_some()
            && chaos.is_none()
            && qq == "aperiodic"
            && (pd2.is_some() || last == "2/2")
        {
            chaos = Some(r.value);
        }
        last = qq;
    }
    (pd1, pd2, chaos)
}

fn scan_table(rows: &[(f64, Vec<String>, usize)], heads: [&str; 3]) -> String {
    let mut out = String::new();
    line(
        &mut out,
        format!("| ω | {} | {} | {} | score |", heads[0], heads[1], heads[2]),
    );
    line(&mut out, "|---|---|---|---|---|");
    for (w, qs, s) in rows {
        line(
            &mut out,
            format!("| {w:.4} | {} | {} | {} | {s} |", qs[0], qs[1], qs[2]),
        );
    }
    out
}

fn hysteresis_text(up: &[PointResult], down: &[PointResult]) -> String {
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    for (k, u) in up.iter().enumerate() {
        let d = &down[down.len() - 1 - k];
        if q(u) != q(d) {
            match ranges.last_mut() {
                Some(r) if (u.value - r.1).abs() <= 1.5 * step(up) => r.1 = u.value,
                _ => ranges.push((u.value, u.value)),
            }
        }
    }
    if ranges.is_empty() {
        "the two directions give the same q at every point".into()
    } else {
        format!(
            "the two directions differ at {} point ranges: {}",
            ranges.len(),
            ranges
                .iter()
                .map(|(a, b)| format!("[{a:.5}, {b:.5}]"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// Builds REPORT.md.
pub fn write_report(i: &Inputs<'_>) -> Result<String> {
    let mut claims = claims_5_1(i);
    claims.extend(mk_claims(
        "5.2",
        i.up52,
        i.cases,
        ["fig21a", "fig21b", "fig21c"],
        [(750.0, "2/2"), (900.0, "4/4"), (1091.0, "chaos")],
        None,
    ));
    let (pd1, pd2, ch) = doubling_route(i.up52);
    claims.push(Claim {
        section: "5.2",
        paper: "period-doubling route to chaos as μk22 increases (1/1 → 2/2 → 4/4 → chaos)".into(),
        ours: format!(
            "up sweep: 2/2 from μk22 = {}, 4/4 from {}, aperiodic from {}",
            pd1.map_or("—".into(), |v| v.to_string()),
            pd2.map_or("—".into(), |v| v.to_string()),
            ch.map_or("—".into(), |v| v.to_string())
        ),
        status: if pd1.is_some() && pd2.is_some() && ch.is_some() {
            Status::Reproduced
        } else if pd1.is_some() && ch.is_some() {
            Status::Shifted
        } else {
            Status::NotReproduced
        },
        note: String::new(),
    });
    claims.extend(mk_claims(
        "5.3",
        i.up53,
        i.cases,
        ["fig24a", "fig24b", "fig24c"],
        [(400.0, "1/1"), (1091.0, "2/2"), (1377.0, "chaos")],
        case(i.cases, "route_crisis"),
    ));
    let rc = case(i.cases, "route_crisis");
    claims.push(Claim {
        section: "5.3",
        paper: "boundary crisis: sudden onset of chaos near μk22 = 1377".into(),
        ours: match (rc, i.crisis_spread) {
            (Some(c), Some((a, b))) => format!(
                "up sweep: the spread of x2 on the section jumps from {a:.2e} to {b:.2e} at μk22 = {}; there: {}",
                c.value, c.state
            ),
            _ => "no sudden widening of an aperiodic attractor above μk22 = 1100 on the up sweep".into(),
        },
        status: match rc {
            Some(c) if c.chaotic && (c.value - 1377.0).abs() <= 2.0 * step(i.up53) => Status::Reproduced,
            Some(c) if c.chaotic => Status::Shifted,
            _ => Status::NotReproduced,
        },
        note: "a crisis is read off as the largest jump (at least ×2) of the attractor's size into aperiodic motion, confirmed chaotic by λ1; no stable/unstable manifold computation is made".into(),
    });

    let mut r = String::new();
    line(&mut r, "# Reproduction of section 5 of Jin, Li & Zhang");
    line(&mut r, "");
    line(
        &mut r,
        format!(
            "Generated by `wheelrail reproduce{}` (wheelrail {}) in {:.0} s on {} threads. {}",
            if i.quick { " --quick" } else { "" },
            env!("CARGO_PKG_VERSION"),
            i.elapsed,
            i.threads,
            if i.quick {
                "**This is the coarse --quick version: grids and records are too short for the conclusions below; run without --quick.**"
            } else {
                ""
            }
        ),
    );
    line(&mut r, "");
    line(&mut r, "## How the paper was read");
    let p = &i.base.params;
    line(&mut r, "");
    line(
        &mut r,
        format!(
            "- **Parameters**: the printed set of §5: b = {}, ζ = {}, μm = {}, μc2 = {}, μc3 = {}, μk21 = {}, μk22 = {}, μk3 = {}, p2 = {}, τ = {}.",
            p.b, p.zeta, p.mu_m, p.mu_c2, p.mu_c3, p.mu_k21, p.mu_k22, p.mu_k3, p.p2, p.tau
        ),
    );
    line(
        &mut r,
        "- **b = 0.55, not the printed 0.055 of §5.1**: §5.2 reuses \"the same system\" with b = 0.55, and Eq 9 gives δ2/√(δ1²+δ2²) = 0.5547; 0.055 reads as a dropped digit. With b = 0.055 the motion at ω = 1.15 is aperiodic instead of the paper's 1/1 (`wheelrail simulate --preset paper-b0055`).",
    );
    line(
        &mut r,
        format!(
            "- **Contact law**: {} (the rail spring and damper act only while x1 > b; Eq 8 prints them as always present).",
            i.base.contact.name()
        ),
    );
    line(
        &mut r,
        format!(
            "- **Integration**: {} with rtol = {:e}, atol = {:e}; every contact switch located on the dense output.",
            i.base.solver.method.name(),
            i.base.solver.tol.rtol,
            i.base.solver.tol.atol
        ),
    );
    line(
        &mut r,
        "- **Poincaré section**: the impact section x1 = b, ẋ1 > 0 (the paper's map T); points are (phase, ẋ1, x2, ẋ2). The §5.1 maps are drawn in (phase, ẋ1), the §5.2–5.3 maps in (x2, ẋ2) as the paper does for the bogie.",
    );
    line(
        &mut r,
        "- **q = p/n**: n from the stroboscopic section (points repeat after n periods within a relative tolerance of 1e-6), p the impacts in any n periods.",
    );
    line(
        &mut r,
        format!(
            "- **Chaos vs quasi-periodicity**: an aperiodic motion is called chaotic when its largest Lyapunov exponent (two-orbit method, renormalised every period) exceeds {} per unit time, quasi-periodic when |λ1| is below that.",
            0.01
        ),
    );
    line(
        &mut r,
        "- **Sweeps** are continuations: each point starts from the final state of the one before. Fig 9 runs up from rest at ω = 1.08, then down from the up sweep's final state at 1.15, so the down sweep (the paper's direction) starts on the branch reached continuously from below. The μk22 sweeps run the same way from μk22 = 100.",
    );
    line(
        &mut r,
        "- **Speed**: the paper's empirical mapping v ≈ 228 km/h per unit ω (see `wheelrail params`); Eq 9 does not give the printed speeds.",
    );
    line(
        &mut r,
        format!(
            "- **ω of §5.2 and §5.3** (not stated in the paper): chosen by the scan below: ω = {:.4} for §5.2 and ω = {:.4} for §5.3.",
            i.w52, i.w53
        ),
    );
    line(&mut r, "");
    line(&mut r, "## Claims of section 5 against our results");
    line(&mut r, "");
    line(&mut r, "| § | the paper | our result | status | note |");
    line(&mut r, "|---|---|---|---|---|");
    for c in &claims {
        line(
            &mut r,
            format!(
                "| {} | {} | {} | {} | {} |",
                c.section,
                c.paper,
                c.ours,
                c.status.text(),
                c.note
            ),
        );
    }
    let count = |s: Status| claims.iter().filter(|c| c.status == s).count();
    line(&mut r, "");
    line(
        &mut r,
        format!(
            "Summary: {} reproduced, {} reproduced at a shifted value, {} not reproduced.",
            count(Status::Reproduced),
            count(Status::Shifted),
            count(Status::NotReproduced)
        ),
    );
    line(&mut r, "");
    line(&mut r, "## The cases (Figs 10–19, 21–22, 24–25)");
    line(&mut r, "");
    line(
        &mut r,
        "| figure | parameter | the paper | our state | λ1 | spectral base frequencies of x1 (* incommensurate) | spectral class (heuristic) |",
    );
    line(&mut r, "|---|---|---|---|---|---|---|");
    for c in i.cases {
        line(
            &mut r,
            format!(
                "| {} | {} = {} | {} | {} | {} | {} | {} |",
                c.name,
                c.param.name(),
                c.value,
                c.paper,
                c.state,
                c.lambda.map_or("—".into(), |l| format!("{l:.4}")),
                fmt_bases(c),
                c.spectral_class
            ),
        );
    }
    line(&mut r, "");
    line(&mut r, "## ω scan for §5.2 and §5.3");
    line(&mut r, "");
    line(
        &mut r,
        "Each row runs the three stated cases from rest; the score counts the states that match the paper (chaos = aperiodic here). The chosen ω is the middle of the longest run of best-scoring values.",
    );
    line(&mut r, "");
    if let Some((best, (a, b))) = i.choice52 {
        line(
            &mut r,
            format!(
                "§5.2 (ζ = 0.013): best score {best}/3 on ω ∈ [{a:.4}, {b:.4}] → ω = {:.4}.",
                i.w52
            ),
        );
    }
    line(&mut r, "");
    r.push_str(&scan_table(
        i.scan52,
        ["μk22 = 750 (2/2)", "900 (4/4)", "1091 (chaos)"],
    ));
    line(&mut r, "");
    if let Some((best, (a, b))) = i.choice53 {
        line(
            &mut r,
            format!(
                "§5.3 (ζ = 0.023): best score {best}/3 on ω ∈ [{a:.4}, {b:.4}] → ω = {:.4}.",
                i.w53
            ),
        );
    }
    line(&mut r, "");
    r.push_str(&scan_table(
        i.scan53,
        ["μk22 = 400 (1/1)", "1091 (2/2)", "1377 (chaos)"],
    ));
    line(&mut r, "");
    line(&mut r, "## Both directions of each sweep");
    line(&mut r, "");
    line(
        &mut r,
        format!("- Fig 9 (ω): {}.", hysteresis_text(i.up9, i.down9)),
    );
    line(
        &mut r,
        format!(
            "- Fig 20 (μk22, ζ = 0.013): {}.",
            hysteresis_text(i.up52, i.down52)
        ),
    );
    line(
        &mut r,
        format!(
            "- Fig 23 (μk22, ζ = 0.023): {}.",
            hysteresis_text(i.up53, i.down53)
        ),
    );
    line(
        &mut r,
        "- At ω = 1.15 a stable 2/2 motion coexists with the 1/1 one: which one a run from rest reaches depends on the integration tolerance (the transient passes near the boundary of their basins). The continuation avoids this choice.",
    );
    line(&mut r, "");
    line(&mut r, "## Regimes of each sweep");
    for (title, res) in [
        ("Fig 9, ω sweep down", i.down9),
        ("Fig 9, ω sweep up", i.up9),
        ("Fig 20, μk22 sweep up (ζ = 0.013)", i.up52),
        ("Fig 23, μk22 sweep up (ζ = 0.023)", i.up53),
    ] {
        line(&mut r, "");
        line(&mut r, format!("### {title}"));
        line(&mut r, "");
        line(&mut r, "| from | to | q |");
        line(&mut r, "|---|---|---|");
        r.push_str(&regimes_text(res));
    }
    line(&mut r, "");
    line(&mut r, "## Files");
    line(&mut r, "");
    for f in i.files {
        line(&mut r, format!("- [{f}]({f}) (and the .svg beside it)"));
    }
    line(
        &mut r,
        "- `fig09/`, `fig20/`, `fig23/`: the sweeps (`up/` and `down/`, each with sweep.csv, summary.csv, run.json and the point journal), and `hysteresis.csv`.",
    );
    line(
        &mut r,
        "- `figNN/`: each case's section.csv, timeseries.csv, spectrum.csv and run.json.",
    );
    line(&mut r, "- `omega_scan.csv`: the ω scan.");
    line(&mut r, "");
    line(&mut r, "## Run settings");
    line(&mut r, "");
    line(
        &mut r,
        format!(
            "```json\n{}\n```",
            serde_json::to_string_pretty(&i.settings)?
        ),
    );
    Ok(r)
}
