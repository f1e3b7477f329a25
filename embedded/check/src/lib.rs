//! Checks of the geosmc C API from Rust (nothing to link against: see `src/bin` and
//! `tests`). `table1_reference` prints the core's own Table 1 samples, which the host C test
//! must equal bit for bit; `tests/rust/fuzz.rs` calls the C ABI with hostile values.
