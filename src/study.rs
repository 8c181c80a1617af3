//! Design studies: many variants of one scenario (or a list of scenarios), solved as
//! ordinary member jobs and read together. [`expand`] turns a study body into validated
//! members, [`report`] derives the study's status and its results table, [`plots`] draws
//! the study's figures, [`search`] the one-parameter search by bisection.

pub mod expand;
pub mod member;
pub mod names;
pub mod plots;
pub mod pointer;
pub mod progress;
pub mod report;
pub mod report_html;
mod report_input;
mod report_members;
pub mod search;

pub use expand::{Study, StudyLimits, expand};
pub use member::Member;
