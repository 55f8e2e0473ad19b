//! One module per command of the `pddo` binary besides `run` (which `main.rs` drives through
//! `pddo::solver::run`).

pub mod baseline;
pub mod bench;
pub mod check;
pub mod crosscheck;
pub mod machine;
pub mod plot;
pub mod roofline;
pub mod study;
