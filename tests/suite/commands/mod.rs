mod bench;
mod cli;
mod crosscheck;
mod machine;
mod roofline;
mod study;
