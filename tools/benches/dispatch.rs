//! The host's reservoir loops at the S&CM's paper size (1200 neurons, 20 inputs): the core's
//! kernels as built for the baseline target (`baseline/…`) against the clones
//! `modrc_tools::dispatch` picks for this CPU (`dispatched/…`). The bits are the same (tested in
//! `dispatch`); only the time differs.
#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use modrc_core::kernel;
use modrc_core::rng::SplitMix64;
use modrc_tools::dispatch;

const NEURONS: usize = 1200;
const INPUTS: usize = 20;

fn values(n: usize, seed: u64) -> Vec<f32> {
    let mut rng = SplitMix64::new(seed);
    (0..n).map(|_| 2.0 * rng.next_unit() - 1.0).collect()
}

fn reservoir_loops(c: &mut Criterion) {
    let x = values(NEURONS, 1);
    let weights = values(NEURONS * NEURONS, 2);
    let rows: Vec<i16> = weights.iter().map(|&w| kernel::quantise_q15(w)).collect();
    let input_weights: Vec<f32> = values(NEURONS * INPUTS, 3).iter().map(|w| 0.1 * w).collect();
    let (bias, u, pre) = (values(NEURONS, 4), values(INPUTS, 5), values(NEURONS, 6));
    let (mut out, mut q, mut state) = (vec![0.0f32; NEURONS], vec![0i16; NEURONS], x.clone());

    let mut group = c.benchmark_group("dispatch");
    group.bench_function("baseline/dense-f32/1200", |b| {
        b.iter(|| kernel::dense_f32_product(&weights, 0.9, black_box(&x), &mut out))
    });
    group.bench_function("dispatched/dense-f32/1200", |b| {
        b.iter(|| dispatch::dense_f32_product(&weights, 0.9, black_box(&x), &mut out))
    });
    group.bench_function("baseline/dense-q15/1200", |b| {
        b.iter(|| {
            kernel::quantise_states(black_box(&x), &mut q);
            kernel::dense_q15_product(&rows, 0.9, &q, &mut out)
        })
    });
    group.bench_function("dispatched/dense-q15/1200", |b| {
        b.iter(|| dispatch::dense_q15_product(&rows, 0.9, black_box(&x), &mut q, &mut out))
    });
    group.bench_function("baseline/input-panels-and-bias/1200x20", |b| {
        b.iter(|| kernel::add_input_panels_and_bias(&input_weights, &bias, black_box(&u), &mut out))
    });
    group.bench_function("dispatched/input-panels-and-bias/1200x20", |b| {
        b.iter(|| dispatch::add_input_panels_and_bias(&input_weights, &bias, black_box(&u), &mut out))
    });
    group.bench_function("baseline/leaky-tanh/1200", |b| {
        b.iter(|| kernel::leaky_update(0.5, black_box(&pre), &mut state))
    });
    group.bench_function("dispatched/leaky-tanh/1200", |b| {
        b.iter(|| dispatch::leaky_update(0.5, black_box(&pre), &mut state))
    });
    group.finish();
}

criterion_group!(benches, reservoir_loops);
criterion_main!(benches);
