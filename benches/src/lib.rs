//! Criterion benchmarks of marine-core live in `benches/benches/*.rs` (`cargo bench -p marine-benches`).

pub mod hydro;
pub mod sim;
