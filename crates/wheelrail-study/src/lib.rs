//! The paper study: the claims of section 5 of Jin, Li & Zhang as data
//! ([`paper_claims`]), the runs that gather their evidence ([`run_study`]), a pure judge
//! from a claim and its evidence to a verdict ([`judge()`], rules in [`judge`](mod@judge)),
//! and a Markdown renderer of the result ([`render_markdown`]).
//!
//! Inputs and outputs are plain serialisable data: [`StudyOptions`] in, a [`StudyReport`]
//! (every claim with its evidence and verdict) out, so that the written evidence can be
//! judged again ([`StudyReport::rejudge`]) and other front ends can call the study.
//!
//! The evidence of a bifurcation claim has a slot for points located by continuation
//! ([`ContinuationEvidence`]); the judge prefers it to the sweep when present, without any
//! change to the claims.

pub mod claims;
pub mod evidence;
pub mod gather;
pub mod judge;
pub mod locate;
pub mod render;
pub mod sensitivity;
pub mod view;

pub use claims::{
    BifurcationKind, Claim, ClaimKind, ClaimedState, Direction, Location, PaperSection,
    StudyWindow, paper_claims,
};
pub use evidence::{
    Band, CaseEvidence, CaseMeasure, ContinuationEvidence, CrisisCollision, Evidence,
    LocatedBifurcation, StartSource, SweepEvidence, bands,
};
pub use gather::{
    InMemory, ModelSetup, StudyError, StudyHooks, StudyOptions, StudyOutcome, StudyReport,
    StudySettings, run_study,
};
pub use judge::{Judgement, Rules, Verdict, judge};
pub use render::{RenderContext, render_markdown};

impl StudyReport {
    /// Judges every claim again on its written evidence with `rules`: the verdicts of a
    /// report read back from its JSON must equal the ones it holds.
    pub fn rejudge(&self, rules: &Rules) -> Vec<(String, Judgement)> {
        self.claims
            .iter()
            .map(|c| (c.claim.id.clone(), judge(&c.claim, &c.evidence, rules)))
            .collect()
    }
}
