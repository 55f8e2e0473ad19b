//! The `pddo` command line: the commands that are not the solver itself (`pddo check`,
//! `bench`, `study`, `crosscheck`, `plot`), the stop flag of SIGINT / SIGTERM and the counting
//! allocator of `pddo bench`. The physics is in the `pddo` library crate (`crates/pddo`).

pub mod commands;
pub mod heap;
pub mod interrupt;
