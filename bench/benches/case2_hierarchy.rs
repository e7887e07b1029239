//! Case 2: one step of the whole hierarchy of Fig. 6 (OA 300/8 + GS 800/8 → S&CM 1200/20) on
//! seeded observations, one core, dense weights; in f32 and in the UniformQ15 scheme.
//!
//! Ids: `case2/modrc-dense-f32`, `case2/modrc-dense-q15` (thread CPU time), and
//! `case2/modrc-2core-q15` (the S&CM product split over two cores, [`TwoCoreHierarchy`]; wall clock).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use modrc_bench::cputime::ThreadCpuTime;
use modrc_bench::fixtures::{self, PaperWeights};
use modrc_bench::two_core::TwoCoreHierarchy;

const STEPS: usize = 4096;

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .configure_from_args()
}

fn benches(c: &mut Criterion<ThreadCpuTime>) {
    let obs = fixtures::observations(STEPS, 11);
    let mut g = c.benchmark_group("case2");
    let weights = PaperWeights::dense_f32().expect("paper weights");
    let mut h = weights.hierarchy().expect("hierarchy");
    let mut k = 0;
    g.bench_function("modrc-dense-f32", |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(h.step(&obs[k]))
        })
    });

    let weights = PaperWeights::dense_q15().expect("paper weights");
    let mut h = weights.hierarchy().expect("hierarchy");
    g.bench_function("modrc-dense-q15", |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(h.step(&obs[k]))
        })
    });
    g.finish();
}

/// First S&CM row of the worker: it computes rows `split..1200` while the first core steps OA and
/// GS and then computes rows `..split`. OA and GS cost about what 440 rows of the S&CM cost, so
/// ≈ 220 balances the cores (250 measured best among 150–350 on the benchmark machine);
/// `MODRC_BENCH_SPLIT` overrides it.
fn split() -> usize {
    std::env::var("MODRC_BENCH_SPLIT").ok().and_then(|s| s.parse().ok()).unwrap_or(250)
}

/// The two-core hierarchy (Q15), on the wall clock: thread CPU time would miss the second core.
fn two_core(c: &mut Criterion) {
    let obs = fixtures::observations(STEPS, 11);
    let weights = PaperWeights::dense_q15().expect("paper weights");
    let (oa, gs, scm) = weights.modules().expect("modules");
    let mut h = TwoCoreHierarchy::new(oa, gs, &scm, split()).expect("two-core hierarchy");
    let mut g = c.benchmark_group("case2");
    let mut k = 0;
    g.bench_function("modrc-2core-q15", |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(h.step(&obs[k]))
        })
    });
    g.finish();
}

fn wall_config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .configure_from_args()
}

criterion_group! { name = case2; config = config(); targets = benches }
criterion_group! { name = case2_two_core; config = wall_config(); targets = two_core }
criterion_main!(case2, case2_two_core);
