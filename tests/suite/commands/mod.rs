mod bench;
mod cli;
mod crosscheck;
mod study;
