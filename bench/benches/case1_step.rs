//! Case 1: one state update + readout of one module at the paper's sizes (300/8, 800/8, 1200/20),
//! per step, over a long seeded input — modrc's forms and the `reservoir-infer` peer.
//!
//! Ids: `case1/<variant>/<neurons>`. Variants: `modrc-dense-f32` (the default host form, one
//! core), `modrc-dense-q15` (UniformQ15 scheme, i16 weights), `modrc-2core-q15` (rows split over
//! both cores, bit-identical), `reservoir-infer-f32`/`-f64` (nalgebra `DenseReservoir` +
//! `RidgeReadout`). One-thread cases are timed in thread CPU time ([`ThreadCpuTime`]), the
//! two-core case on the wall clock. Throughput is reported in recurrent weights streamed per second.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_bench::cputime::ThreadCpuTime;
use modrc_bench::fixtures::{self, paper_def, paper_def_q15};
use modrc_bench::split::SplitModule;
use modrc_core::normalise::ZScore;
use modrc_core::recurrent::Recurrent;
use modrc_core::ModuleKind;
use nalgebra::{DMatrix, DVector};
use reservoir_core::readout::Readout as _;
use reservoir_core::reservoir::Reservoir as _;
use reservoir_core::types::Scalar as PeerScalar;
use reservoir_infer::{DenseReservoir, RidgeReadout};

/// Steps in the input cycle (long enough that nothing repeats within a sample's warm cache).
const STEPS: usize = 4096;

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args()
}

fn normalised<const I: usize>(kind: ModuleKind) -> Vec<[f32; I]> {
    let norm: ZScore<I> = fixtures::normaliser(kind);
    fixtures::raw_inputs::<I>(kind, STEPS, 7).iter().map(|raw| norm.apply(raw).unwrap_or([0.0; I])).collect()
}

fn size<const I: usize, const N: usize>(c: &mut Criterion<ThreadCpuTime>, kind: ModuleKind) {
    let mut g = c.benchmark_group("case1");
    g.throughput(Throughput::Elements((N * N) as u64));
    let raw = fixtures::raw_inputs::<I>(kind, STEPS, 7);
    let us = normalised::<I>(kind);

    let def = paper_def(kind);
    let dense = fixtures::dense_f32::<N>(&def).expect("paper definition");
    let mut esn = fixtures::module::<I, N, _>(kind, &def, &*dense).expect("module");
    let mut k = 0;
    g.bench_function(BenchmarkId::new("modrc-dense-f32", N), |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(esn.step(&raw[k]))
        })
    });

    let def_q = paper_def_q15(kind);
    let dense_q = fixtures::dense_q15::<N>(&def_q).expect("paper definition");
    let mut esn_q = fixtures::module::<I, N, _>(kind, &def_q, &*dense_q).expect("module");
    g.bench_function(BenchmarkId::new("modrc-dense-q15", N), |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(esn_q.step(&raw[k]))
        })
    });

    peer::<f32, I, N>(&mut g, &def, &us);
    peer::<f64, I, N>(&mut g, &def, &us);
    g.finish();
}

/// The `reservoir-infer` 0.1.0 peer on the same weights: nalgebra `DenseReservoir` (pre =
/// W·r + W_in·u, leaky tanh, extended state `[1; u; r]`) and `RidgeReadout` (`W_out · state`).
fn peer<S, const I: usize, const N: usize>(
    g: &mut criterion::BenchmarkGroup<'_, ThreadCpuTime>,
    def: &modrc_core::ReservoirDef,
    us: &[[f32; I]],
) where
    S: PeerScalar + nalgebra::Scalar + From<f32>,
{
    let w = DMatrix::<S>::from_fn(N, N, |i, j| S::from(def.recurrent_raw(i as u32, j as u32) * def.scale));
    let w_in = DMatrix::<S>::from_fn(N, I, |i, j| {
        S::from(f32::from(def.input_code(i as u32, j as u32)) * def.input_magnitude)
    });
    let mut res = DenseReservoir::create(w_in, w, S::from(def.leak_rate), I, N);
    let ext = 1 + I + N;
    let ro = RidgeReadout::create(DMatrix::<S>::from_fn(2, ext, |o, j| S::from(0.01 * ((o + j) % 7) as f32)));
    let inputs: Vec<DVector<S>> = us.iter().map(|u| DVector::from_iterator(I, u.iter().map(|&v| S::from(v)))).collect();
    let name = if core::mem::size_of::<S>() == 4 { "reservoir-infer-f32" } else { "reservoir-infer-f64" };
    let mut k = 0;
    g.bench_function(BenchmarkId::new(name, N), |b| {
        b.iter(|| {
            k = (k + 1) % inputs.len();
            let state = res.step(&inputs[k]);
            black_box(ro.predict(state))
        })
    });
}

/// The two-core row split (Q15), on the wall clock: thread CPU time would miss the second core.
fn two_core<const I: usize, const N: usize>(c: &mut Criterion, kind: ModuleKind) {
    let us = normalised::<I>(kind);
    let def_q = paper_def_q15(kind);
    let mut split = SplitModule::new(&def_q, &fixtures::readout::<I, N>(def_q.seed ^ kind as u64)).expect("Q15");
    let mut g = c.benchmark_group("case1");
    g.throughput(Throughput::Elements((N * N) as u64));
    let mut k = 0;
    g.bench_function(BenchmarkId::new("modrc-2core-q15", N), |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(split.step_normalised(&us[k]))
        })
    });
    g.finish();
}

fn wall_config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args()
}

fn two_core_benches(c: &mut Criterion) {
    two_core::<8, 300>(c, ModuleKind::ObstacleAvoidance);
    two_core::<8, 800>(c, ModuleKind::GoalSeeking);
    two_core::<20, 1200>(c, ModuleKind::SwitchCombination);
}

/// Where a 1200/20 step's time goes: each part of `Esn::step` alone, on the same data.
fn profile(c: &mut Criterion<ThreadCpuTime>) {
    const N: usize = 1200;
    let kind = ModuleKind::SwitchCombination;
    let def = paper_def(kind);
    let def_q = paper_def_q15(kind);
    let dense = fixtures::dense_f32::<N>(&def).expect("paper definition");
    let dense_q = fixtures::dense_q15::<N>(&def_q).expect("paper definition");
    let x: [f32; N] = core::array::from_fn(|i| ((i as f32) * 0.37).sin() * 0.8);
    let mut out = [0.0f32; N];
    let raw = fixtures::raw_inputs::<20>(kind, 1, 3)[0];
    let norm: ZScore<20> = fixtures::normaliser(kind);
    let u = norm.apply(&raw).unwrap_or([0.0; 20]);
    let codes: Vec<i8> =
        (0..N).flat_map(|i| (0..20).map(move |j| (i, j))).map(|(i, j)| def.input_code(i as u32, j as u32)).collect();
    let bias: Vec<f32> = (0..N).map(|i| def.bias_weight(i as u32)).collect();
    let ro = fixtures::readout::<20, N>(1);
    let mut g = c.benchmark_group("profile");
    g.bench_function("product-f32/1200", |b| b.iter(|| dense.product(black_box(&x), &mut out)));
    g.bench_function("product-q15/1200", |b| b.iter(|| dense_q.product(black_box(&x), &mut out)));
    g.bench_function("input-and-bias/1200x20", |b| {
        b.iter(|| modrc_core::kernel::add_input_and_bias(&codes, def.input_magnitude, &bias, black_box(&u), &mut out))
    });
    let input_panels: Vec<f32> = modrc_core::kernel::input_weight_panels(&def).collect();
    g.bench_function("input-panels-and-bias/1200x20", |b| {
        b.iter(|| modrc_core::kernel::add_input_panels_and_bias(&input_panels, &bias, black_box(&u), &mut out))
    });
    let mut state = x;
    g.bench_function("leaky-tanh/1200", |b| {
        b.iter(|| modrc_core::kernel::leaky_update(def.leak_rate, black_box(&x), &mut state))
    });
    g.bench_function("readout/1200x20x2", |b| b.iter(|| black_box(ro.output(black_box(&u), &x, &[0.1, 0.2]))));
    g.bench_function("normalise/20", |b| b.iter(|| black_box(norm.apply(black_box(&raw)))));
    g.finish();
}

fn benches(c: &mut Criterion<ThreadCpuTime>) {
    size::<8, 300>(c, ModuleKind::ObstacleAvoidance);
    size::<8, 800>(c, ModuleKind::GoalSeeking);
    size::<20, 1200>(c, ModuleKind::SwitchCombination);
    profile(c);
}

criterion_group! { name = case1; config = config(); targets = benches }
criterion_group! { name = case1_two_core; config = wall_config(); targets = two_core_benches }
criterion_main!(case1, case1_two_core);
