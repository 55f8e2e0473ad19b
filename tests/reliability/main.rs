//! The reliability tests in a test binary of their own: they keep `pddo` child processes
//! alive (paused, locked, signalled), and a child forked while another test thread holds an
//! HDF5 file open inherits that file's lock, so they do not share a process with the suite's
//! in-process runs. Beside them the fuzzing of the scene parser and the `--set` overrides.

#[allow(dead_code)]
#[path = "../suite/common.rs"]
mod common;
mod fuzz;
mod reliability;
