//! The integration tests of the paper study.
//! (One binary with a module per topic: each file in `tests/` would be a binary of its own,
//! linked against the whole library.)

mod band_ends;
mod case_gate;
mod gated_bands;
mod scan_gate;
mod sensitivity;
mod study_judge;
mod study_locate;
mod summary_pick;
