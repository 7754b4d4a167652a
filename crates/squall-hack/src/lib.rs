//! Feature unification for the squall workspace; it has no code.
//!
//! Its `Cargo.toml` asks for the union of the features that the workspace's builds turn on
//! in shared dependencies, so `cargo test --workspace`, `cargo build -p squall-cli` and
//! maturin's build of the Python package compile squall once between them instead of once
//! each. See the comment in its `Cargo.toml` for how to check it.
