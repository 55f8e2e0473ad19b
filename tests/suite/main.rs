//! One integration-test binary; its modules mirror `src/`.

mod neighbours;
mod operators;
