//! The paper's claims, named (`names`: each claim, its statement, the verdicts), and the pure
//! rule that judges each on typed evidence (`rules`), unit-tested on synthetic rows. Gathering the
//! evidence from a study's results is the report's (`report::evidence`). May import: `protocol`
//! and below.

pub(crate) mod names;
pub mod rules;

pub use names::{Claim, ClaimCheck, Judgement, PaperSection, Verdict};
