//! Case 5: the machine's limits, measured in the same run as the steps.
//!
//! * `machine/stream/<bytes>`: one streaming read of a buffer the size of a weight matrix — dense
//!   f32 (4 bytes per weight), Q15 (2), and the Q15 half a core holds when the rows are split
//!   over two cores (1 byte per weight on average) — i.e. of the cache level those weights live in;
//! * `machine/axpy-l1/<n>`: the dense kernel's inner loop on L1-resident data — 64 passes over
//!   `n` floats, `64·n` multiply-adds.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_bench::cputime::ThreadCpuTime;
use modrc_bench::fixtures::dense_weight_bytes;
use modrc_bench::machine::{axpy_in_l1, stream_read};

/// Passes per `axpy-l1` iteration.
pub const AXPY_ROUNDS: usize = 64;

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args()
}

fn benches(c: &mut Criterion<ThreadCpuTime>) {
    let mut g = c.benchmark_group("machine");
    // The dense f32 matrices (300², 800², 1200² weights) and the Q15 sizes (1200² i16 and the
    // half a core holds when the rows are split): bandwidth depends on bytes, not on the type.
    let sizes = [
        dense_weight_bytes(300, 4),
        dense_weight_bytes(800, 4),
        dense_weight_bytes(1200, 4),
        dense_weight_bytes(300, 2),
        dense_weight_bytes(800, 2),
        dense_weight_bytes(1200, 2),
        dense_weight_bytes(300, 1),
        dense_weight_bytes(800, 1),
        dense_weight_bytes(1200, 1),
    ];
    for bytes in sizes {
        let buf: Vec<f32> = (0..bytes / 4).map(|i| (i % 251) as f32 * 1e-3).collect();
        g.throughput(Throughput::Bytes(bytes as u64));
        g.bench_function(BenchmarkId::new("stream", bytes), |b| b.iter(|| black_box(stream_read(black_box(&buf)))));
    }
    let n = 1024;
    let w: Vec<f32> = (0..n).map(|i| (i % 13) as f32 * 1e-3).collect();
    let mut acc = vec![0.0f32; n];
    g.throughput(Throughput::Elements((n * AXPY_ROUNDS) as u64));
    g.bench_function(BenchmarkId::new("axpy-l1", n), |b| {
        b.iter(|| axpy_in_l1(black_box(&mut acc), black_box(&w), black_box(1e-3), AXPY_ROUNDS))
    });
    g.finish();
}

criterion_group! { name = machine; config = config(); targets = benches }
criterion_main!(machine);
