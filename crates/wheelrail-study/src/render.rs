//! REPORT.md of the paper study: its method stated once at the top, then every claim with
//! its evidence and verdict, the cases, the scans, both directions of each sweep and the
//! bands the claims are read from. Everything printed comes from the [`StudyReport`]: the
//! parameters actually run, the verdicts the judge computed, the mechanisms it found.

use crate::claims::{BifurcationKind, ClaimKind, ClaimedState, PaperSection};
use crate::evidence::{
    CaseEvidence, LocatedBifurcation, StartSource, SweepEvidence, SweepPointEvidence, bands,
};
use crate::gather::{FIG12_CHOICE, JudgedClaim, OMEGA_FIGURES, StudyReport, study_gate};
use crate::judge::{
    BandEnd, BandSummary, EndMethod, Finding, Mechanism, NotJudged, SweepTransition, Verdict,
};
use std::fmt::Write as _;
use wheelrail::analysis::classify::{EVIDENCE_BLOCKS, ExponentEvidence, MotionClass};
use wheelrail::analysis::convergence::GateVerdict;
use wheelrail::analysis::crisis::CrisisVerdict;
use wheelrail::analysis::frequency::FrequencyContent;
use wheelrail::analysis::hysteresis::{compare_directions, differing_ranges};
use wheelrail::error::IntegrationError;
use wheelrail::model::physical::PhysicalInputs;
use wheelrail::model::speed::{PAPER_SPEED_PAIRS, SpeedMapping, empirical_fit};
use wheelrail::model::{ContactLaw, Param};
use wheelrail::stability::stability_map_options;

/// What the report says about how it was made (not part of the study's result).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RenderContext {
    /// The command line, e.g. `wheelrail reproduce --quick`.
    pub command: String,
    /// Wall-clock time in seconds.
    pub elapsed_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// The figure files written, to list.
    pub files: Vec<String>,
    /// The figures not drawn, each with why (e.g. every run behind it failed).
    pub skipped: Vec<String>,
    /// When `reproduce --sensitivity` ran: the claims whose verdict changes, each with the
    /// variants that change it ([`crate::sensitivity::SensitivityReport::changed`]).
    pub sensitivity: Option<Vec<(String, Vec<String>)>>,
}

/// A number with at most 5 decimals, trailing zeros dropped.
fn num(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let s = format!("{v:.5}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// A parameter's symbol.
fn symbol(p: Param) -> &'static str {
    match p {
        Param::Omega => "ω",
        Param::Tau => "τ",
        Param::B => "b",
        Param::Zeta => "ζ",
        Param::MuM => "μm",
        Param::MuC2 => "μc2",
        Param::MuC3 => "μc3",
        Param::MuK21 => "μk21",
        Param::MuK22 => "μk22",
        Param::MuK3 => "μk3",
        Param::P2 => "p2",
        Param::Restitution => "r",
        Param::Forcing => "F",
        Param::MuKh => "μkH",
        Param::HcAlpha => "α",
    }
}

fn class_name(c: &MotionClass) -> String {
    match c {
        MotionClass::Periodic { p, n } => format!("{p}/{n}"),
        other => other.name(),
    }
}

fn error_text(e: &IntegrationError) -> String {
    // The states in an error are long; the first clause says what happened.
    let s = e.to_string();
    match s.find(" (state") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

fn class_text(c: &Result<MotionClass, IntegrationError>) -> String {
    match c {
        Ok(c) => class_name(c),
        Err(e) => format!("failed ({})", error_text(e)),
    }
}

fn exponent_text(e: &ExponentEvidence) -> String {
    format!("λ1 = {:.4} ± {:.4}", e.exponent, e.bound())
}

fn start_text(s: &StartSource) -> String {
    match s {
        StartSource::Rest => "from rest".into(),
        StartSource::SweepPoint { sweep, value } => format!("from {sweep} at {}", num(*value)),
        StartSource::Run { run } => format!("from the end of {run}"),
        StartSource::Unstarted { sweep } => format!("no start: every point of {sweep} failed"),
    }
}

fn band_text(b: &BandSummary) -> String {
    let range = if b.from == b.to {
        format!("at {}", num(b.from))
    } else {
        format!("on {}…{}", num(b.from), num(b.to))
    };
    let probe = match &b.probe {
        Some(p) => match &p.exponent {
            Some(e) => format!(" (probe at {}: {})", num(p.value), exponent_text(e)),
            None => format!(" (probe at {})", num(p.value)),
        },
        None => String::new(),
    };
    format!("{} {range}{probe}", class_text(&b.class))
}

fn mechanism_text(m: &Mechanism) -> String {
    match m {
        Mechanism::PeriodDoubling => "a period doubling".into(),
        Mechanism::Torus { lock: None } => "a torus (quasi-periodic motion follows)".into(),
        Mechanism::Torus { lock: Some((p, n)) } => {
            format!("a torus, locked first at {p}/{n}, then quasi-periodic")
        }
        Mechanism::Jump { to } => format!("a jump to {}", class_name(to)),
        Mechanism::Failed => "failed points".into(),
        Mechanism::EndOfSweep => "the end of the sweep".into(),
        Mechanism::Crisis(v) => crisis_text(v),
    }
}

fn crisis_text(v: &CrisisVerdict) -> String {
    let touch = |d: f64, c: f64| {
        format!(
            "distance {} to the unstable orbit, contact {}",
            num(d),
            num(c)
        )
    };
    match *v {
        CrisisVerdict::BoundaryCrisis {
            ratio,
            distance,
            contact,
        } => format!(
            "a boundary crisis (size ×{ratio:.2} on the section; {})",
            touch(distance, contact)
        ),
        CrisisVerdict::InteriorCrisis {
            ratio,
            distance,
            contact,
        } => format!(
            "an interior crisis (size ×{ratio:.2} on the section; {})",
            touch(distance, contact)
        ),
        CrisisVerdict::SuddenNoCollision {
            ratio,
            distance: Some(d),
            contact: Some(c),
        } => format!(
            "a sudden change without collision (size ×{ratio:.2} on the section; {})",
            touch(d, c)
        ),
        CrisisVerdict::SuddenNoCollision { ratio, .. } => format!(
            "a sudden change (size ×{ratio:.2} on the section) with no unstable orbit continued \
             to the entry to collide with"
        ),
        CrisisVerdict::GradualGrowth { ratio, increase } => format!(
            "a gradual growth of the attractor (size ×{ratio:.2}, +{increase:.2e} on the \
             section)"
        ),
        CrisisVerdict::NotSettled => "a not-settled point beside the entry".into(),
    }
}

fn transition_text(t: &SweepTransition) -> String {
    let after: Vec<String> = t.after.iter().map(band_text).collect();
    match t.mechanism {
        Mechanism::Crisis(_) => format!(
            "{}, then {}: chaos begins at {} with {}",
            band_text(&t.before),
            after.join(", then "),
            num(t.at),
            mechanism_text(&t.mechanism)
        ),
        _ => format!(
            "{} ends at {}; then {}: {}",
            band_text(&t.before),
            num(t.at),
            after.join(", then "),
            mechanism_text(&t.mechanism)
        ),
    }
}

/// The state of a run: its class, the convergence gate's line where the gate changed or
/// withheld the record's label, or "aperiodic" where no λ1 was needed to say more.
fn run_state(e: &CaseEvidence) -> String {
    if let Ok(m) = &e.outcome
        && let Some(g) = m.decided()
        && !matches!(g, GateVerdict::Confirmed { .. })
    {
        return g.describe();
    }
    match (e.class(), &e.outcome) {
        (Ok(MotionClass::Unclassified), Ok(m)) if m.lyapunov.is_none() => "aperiodic".into(),
        (c, _) => class_text(&c),
    }
}

/// "our evidence" of a row.
fn finding_text(f: &Finding, sweep: Option<&SweepEvidence>) -> String {
    let sweep_name = sweep.map_or("the sweep".to_string(), |s| s.name.clone());
    match f {
        Finding::Nothing => "—".into(),
        Finding::State {
            run,
            value,
            class,
            exponent,
            gate,
            start,
            nearest,
        } => {
            // The gate's line where it changed or withheld the record's label.
            let state = match gate {
                Some(g) if !matches!(g, GateVerdict::Confirmed { .. }) => g.describe(),
                _ => class.as_ref().map_or("failed".into(), class_name),
            };
            let mut s = format!(
                "{run} at {}: {}{} ({})",
                num(*value),
                state,
                exponent.map_or(String::new(), |e| format!(", {}", exponent_text(&e))),
                start_text(start)
            );
            if let Some((v, b)) = nearest {
                let _ = write!(
                    s,
                    "; on {sweep_name} nearest at {}: {}",
                    num(*v),
                    band_text(b)
                );
            }
            s
        }
        Finding::Range { band, inside, ends } => match band {
            Some(b) => {
                let param = sweep.map_or(Param::Omega, |s| s.param);
                let mut s = format!("{sweep_name}: {}", band_text(b));
                for e in ends {
                    let _ = write!(s, "; {}", band_end_text(e, param));
                }
                s
            }
            None => format!(
                "{sweep_name}: no such band in the range; there: {}",
                inside.iter().map(band_text).collect::<Vec<_>>().join("; ")
            ),
        },
        Finding::Window { nearest, step } => match nearest {
            Some(b) => format!("{sweep_name} (step {}): {}", num(*step), band_text(b)),
            None => format!(
                "{sweep_name} (step {}): no band of this state anywhere",
                num(*step)
            ),
        },
        Finding::Transition {
            kind,
            before_found,
            sweep: t,
            located,
        } => {
            let mut s = match t {
                Some(t) => format!("{sweep_name}: {}", transition_text(t)),
                None if *kind == BifurcationKind::BoundaryCrisis => {
                    format!("{sweep_name}: no chaotic band is entered from a non-chaotic one")
                }
                None if !before_found => format!("{sweep_name}: no band of the state before it"),
                None => format!("{sweep_name}: the state before never ends within the sweep"),
            };
            if let Some(l) = located {
                let _ = write!(
                    s,
                    "; continuation locates a {} at {} ± {} (multipliers {})",
                    l.kind.name(),
                    num(l.value),
                    uncertainty_text(l.uncertainty, l.bracket),
                    l.multipliers
                        .iter()
                        .map(|(re, im)| format!("{re:.3}{im:+.3}i"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
            s
        }
        Finding::Route { matched, missing } => {
            let mut s = format!(
                "{sweep_name}: {}",
                matched
                    .iter()
                    .map(band_text)
                    .collect::<Vec<_>>()
                    .join(" → ")
            );
            if let Some(m) = missing {
                let _ = write!(s, "; no {} after that", m.name());
            }
            s
        }
    }
}

/// How a band's end was read ([`crate::judge::band_end`]), with both numbers where the
/// sweep and the continuation disagree.
fn band_end_text(e: &BandEnd, param: Param) -> String {
    let event = |l: &LocatedBifurcation| {
        format!(
            "{}{}",
            l.kind.name(),
            l.orbit
                .map_or(String::new(), |(p, n)| format!(" of the {p}/{n} orbit"))
        )
    };
    let head = format!(
        "the band's end at the paper's {}",
        value_text(param, e.paper)
    );
    match &e.method {
        EndMethod::Sweep => format!(
            "{head}: {} from the sweep (no located point of the band's orbit within the bound)",
            value_text(param, e.sweep)
        ),
        EndMethod::Continuation { located } => format!(
            "{head}: {} ± {} from continuation (the {}; the sweep's last point {} lies within \
             one step)",
            value_text(param, located.value),
            uncertainty_text(located.uncertainty, located.bracket),
            event(located),
            value_text(param, e.sweep)
        ),
        EndMethod::Disagree { located } => format!(
            "{head}: the sweep's {} and the continuation's {} at {} disagree by {}, more than \
             the step {}; both kept",
            value_text(param, e.sweep),
            event(located),
            value_text(param, located.value),
            num((located.value - e.sweep).abs()),
            num(e.step)
        ),
    }
}

/// A located point's uncertainty from two map tolerances, with its bracket beside it.
fn uncertainty_text(uncertainty: Option<f64>, bracket: f64) -> String {
    match uncertainty {
        Some(u) => format!("{u:.1e} (bracket {bracket:.1e})"),
        None => format!("? (the relocation at the tight tolerance failed; bracket {bracket:.1e})"),
    }
}

/// A value of `param` as printed in a verdict: ω with its speed beside it, by the paper's
/// empirical mapping with Table 2's M1 and K1 (the conversion of Fig 9's top axis,
/// [`SpeedMapping::speed_from_omega`]): `1.1226 (255.8 km/h)`; any other parameter as
/// [`num`].
fn value_text(param: Param, v: f64) -> String {
    if param != Param::Omega {
        return num(v);
    }
    let phys = PhysicalInputs::default();
    match SpeedMapping::PaperEmpirical.speed_from_omega(v, phys.m1, phys.k1) {
        Ok(kmh) => format!("{} ({kmh:.1} km/h)", num(v)),
        Err(_) => num(v),
    }
}

fn verdict_text(v: &Verdict, param: Param) -> String {
    match v {
        Verdict::Reproduced => "**reproduced**".into(),
        Verdict::Shifted { paper, ours, shift } => format!(
            "**reproduced at a shifted value**: {} = {} instead of {} (shift {}{}, {:+.2} %)",
            symbol(param),
            value_text(param, *ours),
            value_text(param, *paper),
            if *shift >= 0.0 { "+" } else { "" },
            num(*shift),
            100.0 * shift / paper.abs()
        ),
        Verdict::NotReproduced => "**not reproduced**".into(),
        Verdict::CouldNotJudge { reason } => match reason {
            NotJudged::RunFailed { run, error } => format!(
                "**could not be judged**: {run} failed: {}",
                error_text(error)
            ),
            NotJudged::MissingEvidence { what } => {
                format!("**could not be judged**: no evidence: {what}")
            }
            NotJudged::EndsDisagree {
                paper,
                sweep,
                continuation,
            } => format!(
                "**could not be judged**: the band's end at the paper's {} is {} by the sweep \
                 and {} by continuation, which give different verdicts",
                value_text(param, *paper),
                value_text(param, *sweep),
                value_text(param, *continuation)
            ),
            NotJudged::Unmeasured { part, measured } => format!(
                "**could not be judged**: {part} is not measured (the measured part: {})",
                verdict_text(measured, param).replace("**", "")
            ),
        },
    }
}

/// The note of a row: the mechanism found, the chosen parameters and the other readings.
fn note(c: &JudgedClaim) -> String {
    let mut parts: Vec<String> = Vec::new();
    if let Finding::Transition { sweep, located, .. } = &c.judgement.finding {
        if let Some(l) = located {
            parts.push(format!(
                "mechanism found by continuation: a {} of the {} orbit at {} = {}",
                l.kind.name(),
                l.orbit
                    .map_or("continued".into(), |(p, n)| format!("{p}/{n}")),
                symbol(c.claim.param),
                value_text(c.claim.param, l.value)
            ));
        }
        if let Some(t) = sweep {
            parts.push(format!(
                "mechanism found{}: {} at {} = {}",
                if located.is_some() {
                    " in the sweep"
                } else {
                    ""
                },
                mechanism_text(&t.mechanism),
                symbol(c.claim.param),
                value_text(c.claim.param, t.at)
            ));
        }
    }
    if let ClaimKind::Window {
        state: ClaimedState::Periodic { n, .. },
        ..
    } = &c.claim.kind
        && let Some(s) = &c.evidence.sweep
    {
        parts.push(format!(
            "a {n}-period window narrower than the step {} can be missed",
            num(s.step)
        ));
    }
    if c.claim.id.starts_with("5.1-fig12") {
        parts.push(format!("figure: {FIG12_CHOICE}"));
    }
    for p in &c.chosen {
        parts.push(if p.fitted_to_claims {
            format!(
                "{} = {} *chosen*: fitted by the §{} scan to this section's state claims, so a \
                 match of a state claim is partly by construction",
                symbol(p.param),
                value_text(p.param, p.value),
                p.section.name()
            )
        } else {
            format!(
                "{} = {} *chosen*, not fitted: an unfitted reading that the §{} scan scores as \
                 well as its best",
                symbol(p.param),
                value_text(p.param, p.value),
                p.section.name()
            )
        });
    }
    if !c.readings.is_empty() {
        let r: Vec<String> = c
            .readings
            .iter()
            .map(|r| {
                format!(
                    "{} = {} ({}): {}, {}",
                    symbol(r.param),
                    num(r.value),
                    r.why,
                    run_state(&r.evidence),
                    r.verdict.label()
                )
            })
            .collect();
        parts.push(format!(
            "at other readings (runs from rest): {}",
            r.join("; ")
        ));
    }
    parts.join(". ")
}

fn line(out: &mut String, text: impl AsRef<str>) {
    out.push_str(text.as_ref());
    out.push('\n');
}

fn model_lines(r: &StudyReport, out: &mut String) {
    let m = &r.options.model;
    let p = &m.params;
    let overrides = m.overrides();
    let preset = if overrides.is_empty() {
        "the `paper` preset (the printed set of §5)".to_string()
    } else {
        format!(
            "the `paper` preset (the printed set of §5) with {}",
            overrides
                .iter()
                .map(|(q, was, now)| format!("{} = {} (preset {})", q.name(), num(*now), num(*was)))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    line(
        out,
        format!(
            "- **Model as run**: {preset}: b = {}, ζ = {}, μm = {}, μc2 = {}, μc3 = {}, μk21 = \
             {}, μk22 = {}, μk3 = {}, p2 = {}, τ = {}, F = {}. §5.2 and §5.3 change ζ (to {} and \
             {}), ω and μk22 only.",
            num(p.b),
            num(p.zeta),
            num(p.mu_m),
            num(p.mu_c2),
            num(p.mu_c3),
            num(p.mu_k21),
            num(p.mu_k22),
            num(p.mu_k3),
            num(p.p2),
            num(p.tau),
            num(p.forcing),
            crate::claims::ZETA_5_2,
            crate::claims::ZETA_5_3
        ),
    );
    let b_text = if p.b == 0.55 {
        "b = 0.55, this study's reading: §5.2 reuses \"the same system\" with 0.55 and Eq 9 \
         gives δ2/√(δ1²+δ2²) = 0.5547, while §5.1 prints 0.055 (read as a dropped digit)"
            .to_string()
    } else if p.b == 0.055 {
        "b = 0.055, as §5.1 prints it (the default of this study reads 0.55, as §5.2 and Eq 9 \
         give)"
            .to_string()
    } else {
        format!(
            "b = {}, set for this run (the paper prints 0.055 in §5.1 and 0.55 in §5.2)",
            num(p.b)
        )
    };
    line(out, format!("- **Gap**: {b_text}."));
    let contact = match m.contact {
        ContactLaw::OneSided => "one-sided: the rail spring and damper act only while x1 > b \
             (Eq 8 prints them as always present); the spring force is continuous at x1 = b, the \
             damping force jumps"
            .to_string(),
        ContactLaw::AlwaysOn => {
            "always-on: Eq 8 read literally, the rail spring and damper act at all times".into()
        }
        ContactLaw::Rigid => format!(
            "rigid: a stop at x1 = b with Newton restitution x1' → −r x1', r = {} (the \
             Kelvin-Voigt contact's equivalent would be r = {:.5})",
            num(p.restitution),
            p.equivalent_restitution()
        ),
        ContactLaw::Hertz => format!(
            "hertz: the Hertz force μkH δ^(3/2)(1 + 1.5 α δ') while x1 > b, μkH = {}, α = {} \
             (no force jump at first touch)",
            num(p.mu_kh),
            num(p.hc_alpha)
        ),
    };
    line(out, format!("- **Contact law**: {contact}."));
    line(
        out,
        format!(
            "- **Integration**: {} with rtol = {:e}, atol = {:e}; every contact switch located \
             on the dense output.",
            m.method.name(),
            m.tol.rtol,
            m.tol.atol
        ),
    );
}

/// The frequency rule, with its numbers read from the library's defaults.
fn frequency_method_lines(out: &mut String) {
    use wheelrail::analysis::frequency::{FrequencyOptions, STEADY_ROUNDING};
    let o = FrequencyOptions::default();
    line(
        out,
        format!(
            "- **Measured frequencies** (the one rule of `wheelrail::analysis::frequency`): x1 \
             of each case, by NAFF (Hann^{p} window, at most {terms} lines down to {amp:e} of the \
             strongest) on the record and on its halves; a line's uncertainty σ is the spread of \
             its three frequencies, at least the rounding floor; it is *unresolved* if it moves \
             by more than a half-record bin. Each line is an integer combination of the forcing \
             ω₀ (any harmonic, subharmonics ω₀/q up to q = {q}) and at most {bases} bases \
             (coefficients up to {m}, one halving each) within its propagated σ, counted only \
             when a random frequency would match as closely with a chance below {fm:e}. \
             *Steady* if the standard deviation is below {steady}ε·max|x1|; *broadband* if a line \
             is unresolved or unidentified or the lines leave more than {res:e} of the variance; \
             else the number of bases used (1: periodic). A claim stating k frequencies (Figs \
             10, 11, 13, 14, 18) keeps its state verdict at the paper's value only if the \
             measured count there is k; at a shifted value the count is not measured. A claim \
             with an unmeasured part is not judged when its measured parts hold, and takes \
             their verdict when they fail.",
            p = o.naff.window_power,
            terms = o.naff.max_terms,
            amp = o.naff.min_relative_amplitude,
            q = o.identify.max_subharmonic,
            bases = o.identify.max_bases,
            m = o.identify.max_coefficient,
            fm = o.identify.false_match,
            steady = STEADY_ROUNDING,
            res = o.identify.max_residual_fraction,
        ),
    );
}

fn method_lines(r: &StudyReport, out: &mut String) {
    let s = &r.options.settings;
    let rules = &r.options.rules;
    let spec = r.options.model.run_spec();
    line(out, "## Method");
    line(out, "");
    line(out, "Stated once; every row below follows it.");
    line(out, "");
    model_lines(r, out);
    frequency_method_lines(out);
    line(
        out,
        "- **Sections and q = p/n**: the impact section x1 = b, ẋ1 > 0 (the paper's map T); p \
         impacts in n forcing periods, n from the stroboscopic points, which must repeat after n \
         periods across the whole record.",
    );
    line(
        out,
        format!(
            "- **Motion labels** (the one rule of `wheelrail::analysis::classify`): *periodic \
             p/n* when the stroboscopic points repeat within a relative {:e} (n ≤ {}); otherwise \
             the largest Lyapunov exponent λ1 (two orbits {:e} apart, renormalised every forcing \
             period) decides against its bound ε = max(3σ, drift), σ the standard error over {} \
             blocks and the drift the difference of its two halves: *chaotic* if λ1 > ε, \
             *quasi-periodic* if |λ1| ≤ ε, *not settled* if λ1 < −ε (contracting: a periodic \
             motion not yet reached). λ1 is computed where a label needs it: aperiodic runs.",
            spec.periodicity.tol,
            spec.periodicity.n_max,
            wheelrail::analysis::lyapunov::DEFAULT_D0,
            EVIDENCE_BLOCKS
        ),
    );
    gate_method_line(r, out);
    line(
        out,
        format!(
            "- **Sweeps and bands**: continuations, each point started from the final state of \
             the one before ({} transient and {} recorded periods per point); Fig 9 runs up from \
             rest at ω = 1.08, then down from the up sweep's last point; the μk22 sweeps the same \
             way from 100. A *band* is a run of consecutive points with the same label that \
             stands after the convergence gate (below), or all failed; an aperiodic band the \
             gate leaves unclassified takes the class of a *probe* at its \
             middle point ({} + {} periods from that point's final state, λ1 over {} periods). \
             Cases at the paper's values run {} + {} periods from the nearest successful sweep \
             point, λ1 over {} periods.",
            s.sweep_transient,
            s.sweep_record,
            s.probe_transient,
            s.case_record,
            s.lyapunov,
            s.case_transient,
            s.case_record,
            s.lyapunov
        ),
    );
    line(
        out,
        format!(
            "- **Verdicts**: *reproduced* — the claim holds at the paper's value (a value read \
             off a sweep: within one grid step); *reproduced at a shifted value* — it holds at \
             another value with |shift| ≤ {} % of the width of the parameter window the \
             claim's section studies ({}): a location on the paper's diagram read with the \
             figure's precision (the shift is printed); *not reproduced* — otherwise; *could \
             not be judged* — evidence missing, a run it needs failed (a failure within the \
             bound turns \"not reproduced\" into this: it may hide the state), or the claim \
             has a part this program does not measure (the measured part's verdict is printed \
             beside).",
            100.0 * rules.shift_bound,
            [PaperSection::S51, PaperSection::S52, PaperSection::S53]
                .iter()
                .map(|s| {
                    let w = s.window();
                    format!(
                        "§{}: {} ∈ [{}, {}], bound ±{}",
                        s.name(),
                        w.param.name(),
                        w.from,
                        w.to,
                        num(rules.shift_bound * w.width())
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        ),
    );
    line(
        out,
        "- **Rules per claim kind** (`wheelrail_study::judge`):",
    );
    for rule in [
        "*state at v*: the case at v decides; if it shows another state, the nearest sweep point more than half a step away in a band of the claimed state gives the shift;".to_string(),
        format!("*range [a, b]*: the band of the claimed state overlapping it most; each end of the range inside the sweep is compared with the band's end. **Band ends** (one rule, `wheelrail_study::judge::band_end`): a p/n band's end comes from continuation where a branch of that orbit is known: the located point (fold, period doubling, torus, grazing) of the p/n orbit nearest the sweep's last p/n point, if within the shift bound; within one grid step of it the located value is the end (*continuation*); farther, both are printed (*disagree*) and the row is judged with either, the same label standing and different labels making it *could not be judged*; with no such point the sweep's end stands (*sweep*). The end farthest from the paper's decides, within one grid step (a sweep's end) or the continuation's tolerance (a located one), bound ±{} % of the window;", 100.0 * rules.shift_bound),
        "*window [a, b]*: a band of the claimed state overlapping it, else the nearest one;".to_string(),
        format!(
            "*torus or period doubling of p/n*: where each p/n band ends, in the paper's direction, the next band (not-settled bands skipped) names the mechanism: 2p/2n a period doubling; quasi-periodic a torus, also after one locked band of period k·n with k ≥ {} (a resonance on the torus; k = 1, 2 would be a fold or a period doubling); anything else a jump. The end nearest the paper's location decides: its mechanism must be the claimed one, and its value gives the shift;",
            rules.torus_min_resonance
        ),
        format!(
            "*boundary crisis* (Grebogi, Ott & Yorke 1983): the entry into a chaotic band nearest the paper's value; the size of the attractor (the span of the sweep's ordinate on the section) must grow suddenly, at least ×{} and by at least {} from the point before (the floor keeps sizes at the tolerance's level from counting), and the chaotic attractor must touch the orbit of the point before, found by shooting at the entry and unstable there (its section points within {} median nearest-neighbour spacings of the attractor's); a regular motion before makes it a boundary crisis, a chaotic one an interior crisis; without the contact it is a sudden change without collision, not a crisis;",
            rules.crisis.size_ratio, rules.crisis.absolute_floor, rules.crisis.contact_factor
        ),
        "*route*: the states occur as bands in this order along the paper's direction, among the bands within the paper's span of the route widened by the bound.".to_string(),
    ] {
        line(out, format!("  - {rule}"));
    }
    let map = stability_map_options();
    line(
        out,
        format!(
            "- **Continuation**: for a torus or period-doubling row the orbit of the state before \
         (its q = p/n) is found by shooting from the point of the row's sweep with that q nearest \
         the paper's location, and continued over the sweep's range in both directions, stable \
         and unstable parts alike (pseudo-arclength, {} at {}). The located point of \
         the claimed kind on that orbit nearest the paper's location decides, within the \
         location uncertainty or by the shift bound; its Floquet multipliers are printed, and \
         the sweep's reading beside it. A located point's uncertainty is the larger of its \
         bracket and {} times its shift when it is located again with the map's tolerances \
         ×{} (the bracket alone says nothing of the map's error); both are printed. Where \
         continuation fails or finds no start, the row says why and is read from its sweep by \
         the rules above.",
            map.solver.method.name(),
            map.solver.tol,
            wheelrail::stability::SAFETY,
            wheelrail::stability::TIGHTENING
        ),
    );
    let mut chosen: Vec<String> = r
        .chosen
        .iter()
        .map(|c| {
            format!(
                "{} = {} for §{}: {}",
                symbol(c.param),
                num(c.value),
                c.section.name(),
                c.how
            )
        })
        .collect();
    chosen.push(format!("Fig 12: {FIG12_CHOICE}"));
    chosen.push(
        "the probes: the middle point of each aperiodic band (the rule above); their figures are \
         `probe-…`"
            .into(),
    );
    line(
        out,
        format!(
            "- **Chosen parameters** (the paper does not state them; marked *chosen* in every row \
             that uses them; beside each state claim of §5.2 and §5.3, its verdict on the scan's \
             runs from rest at the other plausible readings ω = {} and ω = {}, the ends of \
             §5.1's window; a bifurcation or route row would need a whole sweep per reading and \
             has none): {}.",
            num(PaperSection::S51.window().to),
            num(PaperSection::S51.window().from),
            chosen.join("; ")
        ),
    );
    line(
        out,
        format!(
            "- **Speed**: the paper's empirical mapping v = {:.2} km/h per unit ω (least squares \
             over its printed pairs); {}",
            empirical_fit().0,
            eq9_text()
        ),
    );
}

/// What Eq 9 makes of the paper's first printed (speed, ω) pair, with Table 2's M1 and K1.
fn eq9_text() -> String {
    let (v, w) = PAPER_SPEED_PAIRS[0];
    let phys = PhysicalInputs::default();
    let of = |m: SpeedMapping| {
        m.omega_from_speed(v, phys.m1, phys.k1)
            .map_or_else(|e| e.to_string(), num)
    };
    format!(
        "Eq 9 with Table 2's M1 and K1 maps the printed {} km/h to ω = {} as printed and to \
         ω = {} made dimensionally consistent, where the paper pairs it with ω = {}.",
        num(v),
        of(SpeedMapping::Eq9Printed),
        of(SpeedMapping::Eq9Consistent),
        num(w)
    )
}

fn claims_table(
    r: &StudyReport,
    sensitivity: Option<&Vec<(String, Vec<String>)>>,
    out: &mut String,
) {
    line(out, "## Claims of section 5 against our results");
    line(out, "");
    let count = |label: &str| {
        r.claims
            .iter()
            .filter(|c| c.judgement.verdict.label() == label)
            .count()
    };
    line(
        out,
        format!(
            "Summary: {} reproduced, {} reproduced at a shifted value, {} not reproduced, {} \
             could not be judged (of {}).",
            count("reproduced"),
            count("reproduced at a shifted value"),
            count("not reproduced"),
            count("could not be judged"),
            r.claims.len()
        ),
    );
    let split = crate::gather::SummaryCounts::of(&r.claims);
    line(out, "");
    line(
        out,
        format!(
            "Apart: the {} rows judged at the paper's stated parameters: {}; the {} rows \
             judged at parameters the study chose ({} of them fitted to the claims they \
             judge): {}.",
            split.stated.total(),
            split.stated.text(),
            split.chosen.total(),
            split.fitted,
            split.chosen.text()
        ),
    );
    line(out, "");
    if let Some(changed) = sensitivity {
        line(
            out,
            format!(
                "Sensitivity (SENSITIVITY.md): {} of {} verdicts change under at least one \
                 variant of the tolerance, method, transient, b or contact law (marked ⚠).",
                changed.len(),
                r.claims.len()
            ),
        );
        line(out, "");
    }
    line(
        out,
        "| § | id | figure | the paper | our evidence | verdict | note |",
    );
    line(out, "|---|---|---|---|---|---|---|");
    for c in &r.claims {
        let mark = sensitivity
            .and_then(|s| s.iter().find(|(id, _)| *id == c.claim.id))
            .map_or(String::new(), |(_, under)| {
                format!(" ⚠ changes under {}", under.join(", "))
            });
        line(
            out,
            format!(
                "| {} | {} | {} | {} | {} | {} | {} |",
                c.claim.section.name(),
                c.claim.id,
                c.claim.figure,
                c.claim.statement,
                finding_with_gap(c) + &frequency_claim_text(c),
                verdict_text(&c.judgement.verdict, c.claim.param) + &mark,
                note(c)
            ),
        );
    }
}

/// The finding, with why continuation gave no evidence where it was tried.
fn finding_with_gap(c: &JudgedClaim) -> String {
    let mut s = finding_text(&c.judgement.finding, c.evidence.sweep.as_ref());
    if let (
        Finding::Transition {
            kind,
            located: None,
            ..
        },
        Some(cont),
    ) = (&c.judgement.finding, &c.evidence.continuation)
    {
        let found: Vec<String> = cont
            .located
            .iter()
            .map(|l| format!("{} at {}", l.kind.name(), num(l.value)))
            .collect();
        let _ = write!(
            s,
            "; continuation of the orbit over [{}, {}] locates no {}{}",
            num(cont.from),
            num(cont.to),
            kind.name(),
            if found.is_empty() {
                String::new()
            } else {
                format!(" (it locates: {})", found.join(", "))
            }
        );
    }
    if let Some(why) = &c.evidence.continuation_missing {
        let _ = write!(s, "; no continuation evidence ({why})");
    }
    s
}

fn point_q(p: &SweepPointEvidence) -> String {
    match &p.outcome {
        Ok(s) => s.q(),
        Err(_) => "failed".into(),
    }
}

fn coexistence_lines(r: &StudyReport, out: &mut String) {
    let c = &r.coexistence;
    line(
        out,
        format!(
            "## A finding of this implementation: two motions at ω = {}",
            num(c.omega)
        ),
    );
    line(out, "");
    let q = |e: &CaseEvidence| {
        e.outcome.as_ref().map_or_else(
            |e| format!("failed ({})", error_text(e)),
            |m| m.periodicity.q(),
        )
    };
    let rest: Vec<String> = c
        .from_rest
        .iter()
        .map(|(t, e)| format!("rtol = {:.0e}: {}", t.rtol, q(e)))
        .collect();
    line(
        out,
        format!(
            "Continued from below (the first point of fig09-down): {}. From rest: {}.",
            point_q(&c.continued),
            rest.join(", ")
        ),
    );
    // What decides which motion a run from rest reaches, read from these runs: the
    // tolerance only if the runs from rest disagree among themselves.
    let rest_q: Vec<String> = c.from_rest.iter().map(|(_, e)| q(e)).collect();
    let tolerance_matters = rest_q.windows(2).any(|w| w[0] != w[1]);
    let method = r.options.model.method.name();
    match (c.coexisting(), &c.confirmed) {
        (Some((a, b)), Some(e)) => line(
            out,
            format!(
                "The {}/{} motion reached from rest, continued {} at the base tolerance, stays \
                 {} over {} recorded periods: a stable {}/{} motion coexists with the {}/{} one \
                 at the same parameters, and which one a run reaches depends on its start. {}",
                b.0,
                b.1,
                start_text(&e.start),
                q(e),
                r.options.settings.case_record,
                b.0,
                b.1,
                a.0,
                a.1,
                if tolerance_matters {
                    format!(
                        "From rest, {method} reaches different motions at different tolerances \
                         (above)."
                    )
                } else {
                    format!(
                        "From rest, {method} reaches the same motion at all {} tolerances: here \
                         the tolerance does not decide (the method or the start can).",
                        c.from_rest.len()
                    )
                }
            ),
        ),
        (None, Some(e)) => line(
            out,
            format!(
                "The differing motion from rest did not persist at the base tolerance ({}): no \
                 second stable motion is shown.",
                q(e)
            ),
        ),
        (_, None) => line(
            out,
            "No run from rest reached a periodic motion other than the continued one: no \
             second stable motion is shown by these runs.",
        ),
    }
    line(out, "");
    line(out, branch_jumps_text(r));
}

/// Where the continuation sweeps must leave a branch: the folds that continuation located
/// on the orbits it continued over each sweep's range (past a fold the followed orbit no
/// longer exists, so the sweep jumps to another attractor there).
fn branch_jumps_text(r: &StudyReport) -> String {
    let mut jumps: Vec<String> = Vec::new();
    for c in &r.claims {
        let (Some(sweep), Some(cont)) = (&c.evidence.sweep, &c.evidence.continuation) else {
            continue;
        };
        let (lo, hi) = sweep
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.value), b.max(p.value))
            });
        for l in &cont.located {
            if l.kind != BifurcationKind::Fold || l.value < lo || l.value > hi {
                continue;
            }
            let orbit = l
                .orbit
                .map_or(String::new(), |(p, n)| format!(" of the {p}/{n} orbit"));
            let text = format!(
                "{} at {} = {}{orbit}",
                sweep.name,
                symbol(sweep.param),
                num(l.value)
            );
            if !jumps.contains(&text) {
                jumps.push(text);
            }
        }
    }
    if jumps.is_empty() {
        "Branch jumps: continuation located no fold on the continued orbits within the \
         continuation sweeps' ranges, so none of them is forced off a branch there."
            .into()
    } else {
        format!(
            "Branch jumps: a continuation sweep that follows an orbit to a fold must leave its \
             branch there (past the fold the orbit does not exist); continuation located such \
             folds within the sweeps' ranges: {}.",
            jumps.join("; ")
        )
    }
}

fn paper_words(name: &str, r: &StudyReport) -> String {
    if let Some((_, _, words, chosen)) = OMEGA_FIGURES.iter().find(|f| f.0 == name) {
        return format!("{words}{}", if *chosen { " (ω chosen)" } else { "" });
    }
    if name.starts_with("probe-") {
        return "probe of an aperiodic band".into();
    }
    r.claims
        .iter()
        .find(|c| crate::gather::case_name(&c.claim) == name)
        .map_or(String::new(), |c| c.claim.statement.clone())
}

/// The `n` strongest measured lines as `ν = combination` (`ν (?)` where the verdict names
/// none), with the record's bin.
fn frequency_lines(f: &FrequencyContent, n: usize) -> String {
    let list: Vec<String> = f
        .lines
        .iter()
        .zip(f.labels())
        .take(n)
        .map(|(l, label)| match label {
            Some(label) => format!("{:.6} = {label}", l.omega),
            None => format!("{:.6} (?)", l.omega),
        })
        .collect();
    format!(
        "{}{} (bin {:.1e})",
        list.join(", "),
        if f.lines.len() > n { ", …" } else { "" },
        f.d_omega
    )
}

/// For a claim stating a number of frequencies: what the run at the paper's value measured.
fn frequency_claim_text(c: &JudgedClaim) -> String {
    let Some(k) = c.claim.frequencies else {
        return String::new();
    };
    let measured = c
        .evidence
        .case
        .as_ref()
        .and_then(|e| e.outcome.as_ref().ok())
        .and_then(|m| m.frequencies.as_ref());
    match measured {
        Some(f) => format!(
            "; frequencies (paper: {k}): {} — {}",
            f.verdict.describe(),
            frequency_lines(f, 3)
        ),
        None => format!("; frequencies (paper: {k}): not measured"),
    }
}

/// Where a case started, and its transient where the gate extended it.
fn case_start(c: &CaseEvidence, r: &StudyReport) -> String {
    let s = &r.options.settings;
    let planned = if c.name.starts_with("probe-") {
        s.probe_transient
    } else {
        s.case_transient
    };
    match c.outcome.as_ref().ok().and_then(|m| m.transient) {
        Some(t) if t > planned => format!(
            "{}; extended by the gate to a {t}-period transient",
            start_text(&c.start)
        ),
        _ => start_text(&c.start),
    }
}

fn cases_table(r: &StudyReport, out: &mut String) {
    line(out, "## The cases and probes");
    line(out, "");
    line(
        out,
        "| case | parameter | the paper | start | our state | λ1 ± ε | measured frequencies of x1 (NAFF, strongest first; ω₀ the forcing) | frequency verdict |",
    );
    line(out, "|---|---|---|---|---|---|---|---|");
    for c in &r.cases {
        let (lambda, bases, spectral) = match &c.outcome {
            Ok(m) => (
                match &m.lyapunov {
                    Some(Ok(e)) => format!("{:.4} ± {:.4}", e.exponent, e.bound()),
                    Some(Err(e)) => format!("failed ({})", error_text(e)),
                    None => "—".into(),
                },
                m.frequencies
                    .as_ref()
                    .map_or("—".into(), |f| frequency_lines(f, 5)),
                m.frequencies
                    .as_ref()
                    .map_or("—".into(), |f| f.verdict.describe()),
            ),
            Err(_) => ("—".into(), "—".into(), "—".into()),
        };
        line(
            out,
            format!(
                "| {} | {} = {} | {} | {} | {} | {} | {} | {} |",
                c.name,
                symbol(c.param),
                num(c.value),
                paper_words(&c.name, r),
                case_start(c, r),
                run_state(c),
                lambda,
                bases,
                spectral
            ),
        );
    }
}

fn scans(r: &StudyReport, out: &mut String) {
    line(out, "## The ω scans of §5.2 and §5.3");
    line(out, "");
    let transient = r.options.settings.scan_transient;
    line(
        out,
        format!(
            "Each row runs the section's state claims from rest at that ω ({transient} periods of \
             transient, then the record) through the convergence gate of the sweep points (a \
             run that is not settled has its transient doubled, up to {} periods), and judges \
             each alone (✓ reproduced); the score counts them. The chosen ω is the middle of the \
             longest run of best-scoring rows: it is fitted to the very claims judged in §5.2 \
             and §5.3.",
            crate::gather::GATE_CAP_FACTOR * transient.max(1)
        ),
    );
    for s in &r.scans {
        line(out, "");
        line(
            out,
            format!(
                "§{}: best score {}/{} on ω ∈ [{}, {}] → ω = {} (*chosen*).",
                s.section.name(),
                s.best.0,
                s.rows.first().map_or(0, |x| x.entries.len()),
                num(s.best.1),
                num(s.best.2),
                num(s.chosen)
            ),
        );
        line(out, "");
        let heads: Vec<String> = r
            .claims
            .iter()
            .filter(|c| {
                s.rows
                    .first()
                    .is_some_and(|row| row.entries.iter().any(|e| e.claim == c.claim.id))
            })
            .map(|c| c.claim.statement.clone())
            .collect();
        line(out, format!("| ω | {} | score |", heads.join(" | ")));
        line(out, format!("|---|{}---|", "---|".repeat(heads.len())));
        for row in &s.rows {
            let cells: Vec<String> = row
                .entries
                .iter()
                .map(|e| {
                    let mut t = run_state(&e.evidence);
                    if e.verdict == Verdict::Reproduced {
                        t.push_str(" ✓");
                    }
                    t
                })
                .collect();
            line(
                out,
                format!(
                    "| {} | {} | {} |",
                    num(row.omega),
                    cells.join(" | "),
                    row.score
                ),
            );
        }
    }
}

fn hysteresis(up: &SweepEvidence, down: &SweepEvidence) -> String {
    let q = |s: &SweepEvidence| -> Vec<(f64, String)> {
        s.points.iter().map(|p| (p.value, point_q(p))).collect()
    };
    let Some(pairs) = compare_directions(&q(up), &q(down)) else {
        return format!(
            "not compared: {} points up, {} down",
            up.points.len(),
            down.points.len()
        );
    };
    let ranges = differing_ranges(&pairs, up.step);
    if ranges.is_empty() {
        "the two directions give the same q at every point".into()
    } else {
        format!(
            "the two directions differ on {} ranges: {}",
            ranges.len(),
            ranges
                .iter()
                .map(|(a, b)| format!("[{}, {}]", num(*a), num(*b)))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// The convergence gate's rule, stated once (the rule of
/// [`wheelrail::analysis::convergence`], with this run's numbers).
fn gate_method_line(r: &StudyReport, out: &mut String) {
    let s = &r.options.settings;
    let mut base = r.options.model.run_spec();
    base.transient_periods = s.sweep_transient;
    let g = study_gate(&base);
    line(
        out,
        format!(
            "- **Convergence gate** (the one rule of `wheelrail::analysis::convergence`, applied \
             to every sweep point): shooting (Newton on the stroboscopic map, DOP853 at rtol \
             1e-11) from the record's last stroboscopic point, at every divisor of a periodic \
             record's n and at n = 1…{} for an aperiodic one. A label p/n stands (*confirmed*) \
             only when the orbit found has minimal period n, is stable (|μ|max < 1) and the \
             record approaches it: its last quarter's largest distance d₁ to the orbit is at \
             most half the decay |μ|max^(k/n) the multipliers predict over the k periods from \
             its first quarter (d₀), or already within the periodicity tolerance tol. A record \
             that approaches a stable orbit of another q within d₁ ≤ tol·|μ|max^(−H/n) (H = {} \
             periods, the cap: the distance then falls below tol within H periods) takes that \
             orbit's label, *converging*. Otherwise a periodic label does not stand \
             (*unconfirmed*), a record approaching from further is *approaching*, and an \
             aperiodic record beside a stable orbit it does not approach waits for the cap; \
             these are *not settled*, and the point's transient is doubled (up to H) and \
             gated again. From there an aperiodic record needs a stationary spread: the \
             standard deviations of each coordinate of the stroboscopic points over its two \
             halves (h ≥ {} points each) agree within max(3·sqrt((s₁² + s₂²)/(2(h − 1))), \
             tol), else it is *not settled*; a stationary one takes the class of its band's \
             probe. The figure cases and the probes pass the same gate (cap {} × their \
             transient, reached in one extension from the record's end): a case converging \
             to a stable orbit takes that orbit's p/n (*converging*), a case the gate does \
             not settle is *not settled*, and only a stationary aperiodic record is classed \
             by λ1 (the motion labels above). Why two ways to the cap: a sweep point's record \
             is short ({} periods), so doubling lets each point stop at the first transient \
             where it settles, for one short record per doubling; a case's record is long ({} periods, sampled for its spectrum, its \
             trajectory kept for the figures), so every intermediate stop would record it \
             again, and one extension records it once, at the cap.",
            g.aperiodic_periods,
            g.cap,
            wheelrail::analysis::convergence::MIN_HALF_POINTS,
            crate::gather::GATE_CAP_FACTOR,
            s.sweep_record,
            s.case_record,
        ),
    );
}

/// The convergence text of a band: the gate's counts over its points and the largest
/// |μ|max, empty without the gate.
fn band_gate_text(s: &SweepEvidence, b: &crate::evidence::Band) -> String {
    let Some((c, modulus)) = crate::evidence::band_gate(s, b) else {
        return String::new();
    };
    let mut parts = Vec::new();
    for (k, name) in [
        (c.confirmed, "confirmed"),
        (c.converging, "converging"),
        (c.approaching, "approaching"),
        (c.unconfirmed, "unconfirmed"),
        (c.not_settled, "not settled"),
        (c.stationary, "stationary"),
    ] {
        if k > 0 {
            parts.push(format!("{k} {name}"));
        }
    }
    let mut t = parts.join(", ");
    if let Some(m) = modulus {
        let _ = write!(t, "; \\|μ\\|max ≤ {m:.4}");
    }
    t
}

/// The sweep's near-miss counts: how many record labels the gate changed.
fn gate_counts_text(s: &SweepEvidence) -> Option<String> {
    let c = s.gate?;
    Some(format!(
        "Convergence gate over {} points: {} confirmed, {} converging (record labels of an \
         unconverged transient, relabelled), {} approaching, {} unconfirmed, {} aperiodic not \
         settled, {} stationary.",
        c.points,
        c.confirmed,
        c.converging,
        c.approaching,
        c.unconfirmed,
        c.not_settled,
        c.stationary
    ))
}

fn sweeps(r: &StudyReport, out: &mut String) {
    line(out, "## Both directions of each sweep");
    line(out, "");
    for pair in r.sweeps.chunks(2) {
        if let [up, down] = pair {
            let stem = up.name.trim_end_matches("-up");
            line(out, format!("- {stem}: {}.", hysteresis(up, down)));
        }
    }
    line(out, "");
    line(out, "## The bands the claims are read from");
    for s in r
        .sweeps
        .iter()
        .filter(|s| !s.probes.is_empty() || s.name == "fig09-down")
    {
        line(out, "");
        line(
            out,
            format!("### {} ({}, step {})", s.name, s.param.name(), num(s.step)),
        );
        line(out, "");
        if let Some(t) = gate_counts_text(s) {
            line(out, t);
            line(out, "");
        }
        line(out, "| from | to | class | convergence |");
        line(out, "|---|---|---|---|");
        for b in bands(s) {
            let probe = b.probe.map_or(String::new(), |k| {
                let p = &s.probes[k].case;
                match p.outcome.as_ref().ok().and_then(|m| m.exponent()) {
                    Some(e) => format!(" (probe at {}: {})", num(p.value), exponent_text(e)),
                    None => format!(" (probe at {})", num(p.value)),
                }
            });
            line(
                out,
                format!(
                    "| {} | {} | {}{probe} | {} |",
                    num(b.from),
                    num(b.to),
                    class_text(&b.class),
                    band_gate_text(s, &b)
                ),
            );
        }
    }
}

/// Writes REPORT.md.
///
/// ```no_run
/// use wheelrail_study::{InMemory, RenderContext, StudyOptions, StudySettings, ModelSetup, Rules, render_markdown, run_study};
/// let o = StudyOptions { model: ModelSetup::paper(), settings: StudySettings::quick(), rules: Rules::default() };
/// let outcome = run_study(&o, &InMemory).unwrap();
/// let md = render_markdown(&outcome.report, &RenderContext::default());
/// assert!(md.starts_with("# Reproduction"));
/// ```
pub fn render_markdown(r: &StudyReport, ctx: &RenderContext) -> String {
    let mut out = String::new();
    line(&mut out, "# Reproduction of section 5 of Jin, Li & Zhang");
    line(&mut out, "");
    line(
        &mut out,
        format!(
            "Generated by `{}` (wheelrail {}) in {:.0} s on {} threads.{}",
            ctx.command,
            env!("CARGO_PKG_VERSION"),
            ctx.elapsed_s,
            ctx.threads,
            if r.options.settings.quick {
                " **This is the coarse --quick version: its grids and records are too short for \
                 conclusions; run without --quick.**"
            } else {
                ""
            }
        ),
    );
    line(&mut out, "");
    method_lines(r, &mut out);
    line(&mut out, "");
    claims_table(r, ctx.sensitivity.as_ref(), &mut out);
    line(&mut out, "");
    coexistence_lines(r, &mut out);
    line(&mut out, "");
    cases_table(r, &mut out);
    line(&mut out, "");
    scans(r, &mut out);
    line(&mut out, "");
    sweeps(r, &mut out);
    line(&mut out, "");
    line(&mut out, "## Files");
    line(&mut out, "");
    for f in &ctx.files {
        line(&mut out, format!("- [{f}]({f}) (and the .svg beside it)"));
    }
    for f in &ctx.skipped {
        line(&mut out, format!("- not drawn: {f}"));
    }
    line(
        &mut out,
        "- `evidence.json`: every claim with its evidence and verdict (`wheelrail_study::StudyReport`), to judge again.",
    );
    line(
        &mut out,
        "- `fig09/`, `fig20/`, `fig23/`: the sweeps (`up/`, `down/`: sweep.csv, summary.csv, run.json), `hysteresis.csv`.",
    );
    line(
        &mut out,
        "- one folder per case and probe: section.csv, timeseries.csv (with the contact state), trajectory.csv (the resolved last periods), spectrum.csv, run.json.",
    );
    line(&mut out, "- `omega_scan.csv`: the ω scans.");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every ω value printed in a verdict cell (after `ω = ` or `instead of `) carries its
    /// speed in km/h, from the same conversion as Fig 9's top axis; μk22 values carry none.
    #[test]
    fn every_omega_in_a_verdict_carries_its_speed() {
        let shifted = Verdict::Shifted {
            paper: 1.13805,
            ours: 1.1226,
            shift: 1.1226 - 1.13805,
        };
        let unmeasured = Verdict::CouldNotJudge {
            reason: NotJudged::Unmeasured {
                part: "the frequencies".into(),
                measured: Box::new(shifted.clone()),
            },
        };
        let phys = PhysicalInputs::default();
        let kmh = |w: f64| {
            SpeedMapping::PaperEmpirical
                .speed_from_omega(w, phys.m1, phys.k1)
                .unwrap()
        };
        for v in [&shifted, &unmeasured] {
            let cell = verdict_text(v, Param::Omega);
            let mut values = 0;
            for key in ["ω = ", "instead of "] {
                for (i, _) in cell.match_indices(key) {
                    let rest = &cell[i + key.len()..];
                    let end = rest.find(' ').unwrap_or(rest.len());
                    let w: f64 = rest[..end].parse().unwrap();
                    let speed = format!(" ({:.1} km/h)", kmh(w));
                    assert!(
                        rest[end..].starts_with(&speed),
                        "{cell}: {w} without{speed}"
                    );
                    values += 1;
                }
            }
            assert_eq!(values, 2, "{cell}");
        }
        // The speed of ω = 1.13805 by the paper's pairs (v ≈ 227.9·ω): 259.4 km/h.
        assert!(verdict_text(&shifted, Param::Omega).contains("1.13805 (259.4 km/h)"));
        let mu = verdict_text(&shifted, Param::MuK22);
        assert!(!mu.contains("km/h"), "{mu}");
    }
}
