//! modrc-bench: fixtures and measurements behind `BENCHMARKS.md` (run `bench/compare.sh`).
//!
//! The criterion benches in `benches/` time modrc at the paper's sizes (300/8, 800/8, 1200/20
//! neurons/inputs, 2 outputs), the Rust peers `reservoir-infer`/`reservoir-train`, and the
//! machine's own limits; the `train-timing` binary times the seconds-long training case; and
//! `bench/reservoirpy_bench.py` times ReservoirPy on the same sizes. This library holds what they
//! share, so every case builds its networks and inputs the same way:
//!
//! * [`fixtures`]: paper-size definitions, heap-allocated dense weight forms, modules and inputs;
//! * [`split`]: one reservoir step spread over two cores (rows split in halves), bit-identical to
//!   the one-core step;
//! * [`two_core`]: the whole hierarchy step with the S&CM product split over two cores,
//!   bit-identical to the one-core hierarchy;
//! * [`train`]: harvesting S&CM states and the ridge fit (f64 `MᵀM`, Cholesky);
//! * [`machine`]: streaming-read bandwidth and the mul-add rate of the compiled inner loop;
//! * [`cputime`]: thread CPU time as a criterion measurement (the machine is shared).
//!
//! Everything is seeded; nothing here is used by the robot.

pub mod cputime;
pub mod fixtures;
pub mod machine;
pub mod split;
pub mod train;
pub mod two_core;
