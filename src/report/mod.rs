//! What `biped plan` writes: `plan.csv`, `plan.json` and the servo export
//! ([`plan`]), and the PNG plots ([`plots`]).

pub mod plan;
pub mod plots;
