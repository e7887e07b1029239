//! Case 5: the machine's limits, measured in the same run as the steps.
//!
//! * `machine/stream-f32/<bytes>`: one streaming read of a buffer the size of a dense f32 weight
//!   matrix (300², 800², 1200² weights), i.e. of the cache level those weights live in;
//! * `machine/stream-i16/<bytes>`: the same for the Q15 matrices (1200², and the half a core
//!   holds when the 1200 rows are split over two cores);
//! * `machine/axpy-l1/<n>`: the dense kernel's inner loop on L1-resident data — 64 passes over
//!   `n` floats, `64·n` multiply-adds.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_bench::fixtures::dense_weight_bytes;
use modrc_bench::machine::{axpy_in_l1, stream_read, stream_read_i16};

/// Passes per `axpy-l1` iteration.
pub const AXPY_ROUNDS: usize = 64;

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("machine");
    for n in [300usize, 800, 1200] {
        let bytes = dense_weight_bytes(n, 4);
        let buf: Vec<f32> = (0..bytes / 4).map(|i| (i % 251) as f32 * 1e-3).collect();
        g.throughput(Throughput::Bytes(bytes as u64));
        g.bench_function(BenchmarkId::new("stream-f32", bytes), |b| b.iter(|| black_box(stream_read(black_box(&buf)))));
    }
    for bytes in [dense_weight_bytes(1200, 2), dense_weight_bytes(1200, 2) / 2] {
        let buf: Vec<i16> = (0..bytes / 2).map(|i| (i % 251) as i16).collect();
        g.throughput(Throughput::Bytes(bytes as u64));
        g.bench_function(BenchmarkId::new("stream-i16", bytes), |b| {
            b.iter(|| black_box(stream_read_i16(black_box(&buf))))
        });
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
