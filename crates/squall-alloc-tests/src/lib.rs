//! Empty: this crate only hosts the counting-allocator tests in `tests/`.
