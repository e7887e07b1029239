//! Criterion benchmarks of one state update + readout (filled in with the core).

fn main() {}
