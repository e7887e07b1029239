//! Criterion benchmarks of one module step — normalisation, state update (eq. 3) and readout
//! (eq. 2) — for the paper's three presets in every form, and of the whole hierarchy step (Fig. 6).
//!
//! Run with `cargo bench -p modrc-core --bench step`; filter with e.g. `-- step/scm`.
//! Large dense forms are filled in place on the heap (`bytemuck::zeroed_box`) and used by
//! reference. The spectral-radius scale is computed on the host by `modrc-tools`; here it is the
//! circular-law estimate `0.9 / sqrt(N · variance · connection_fraction)`, which gives the same
//! amount of arithmetic as the exact value.

#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use modrc_core::controller::Observation;
use modrc_core::hierarchy::Hierarchy;
use modrc_core::normalise::ZScore;
use modrc_core::readout::Readout;
use modrc_core::recurrent::{DenseF32, DenseQ15, FromDefinition, Recurrent, SeededF32, SeededQ15};
use modrc_core::reservoir::Reservoir;
use modrc_core::rng::SplitMix64;
use modrc_core::{Esn, ModuleKind, ReservoirDef, WeightScheme};

const SEED: u64 = 2024;

fn definition(kind: ModuleKind, scheme: WeightScheme) -> ReservoirDef {
    let def = match scheme {
        WeightScheme::NormalF32 => ReservoirDef::paper(kind, SEED),
        WeightScheme::UniformQ15 => ReservoirDef::paper(kind, SEED).with_q15(),
    };
    let variance = match scheme {
        WeightScheme::NormalF32 => 1.0,
        WeightScheme::UniformQ15 => 1.0 / 3.0,
    };
    let scale = def.spectral_radius / (def.neurons as f32 * variance * def.connection_fraction).sqrt();
    ReservoirDef { scale, ..def }
}

fn readout<const I: usize, const N: usize>(seed: u64) -> Readout<I, N, 2> {
    let mut rng = SplitMix64::new(seed);
    let mut r = Readout::<I, N, 2>::zero();
    for w in r.w_u.as_flattened_mut().iter_mut().chain(r.w_x.as_flattened_mut()) {
        *w = 0.1 * rng.next_normal();
    }
    r.w_y = [[0.3, 0.0], [0.0, 0.3]];
    r
}

fn normaliser<const I: usize>() -> ZScore<I> {
    ZScore::new([40.0; I], [60.0; I], 5.0).expect("valid statistics")
}

fn module<const I: usize, const N: usize, W: Recurrent<N>>(
    kind: ModuleKind,
    def: &ReservoirDef,
    weights: W,
) -> Esn<I, N, 2, W> {
    let reservoir = Reservoir::with_weights(def, weights).expect("weights of this definition");
    Esn::from_parts(kind, normaliser(), reservoir, readout(def.seed ^ 0x5EED))
}

fn dense_f32<const N: usize>(def: &ReservoirDef) -> Box<DenseF32<N>> {
    let mut w = bytemuck::zeroed_box::<DenseF32<N>>();
    w.fill(def).expect("NormalF32 definition of N neurons");
    w
}

fn dense_q15<const N: usize>(def: &ReservoirDef) -> Box<DenseQ15<N>> {
    let mut w = bytemuck::zeroed_box::<DenseQ15<N>>();
    w.fill(def).expect("UniformQ15 definition of N neurons");
    w
}

/// A varying but deterministic raw input (distance-sensor-like values in 0..255).
fn inputs<const I: usize>() -> Vec<[f32; I]> {
    let mut rng = SplitMix64::new(7);
    (0..64).map(|_| core::array::from_fn(|_| (rng.next_unit() * 255.0).floor())).collect()
}

fn bench_module<const I: usize, const N: usize, W: Recurrent<N>>(
    c: &mut Criterion,
    name: &str,
    form: &str,
    mut esn: Esn<I, N, 2, W>,
    slow: bool,
) {
    let mut group = c.benchmark_group(format!("step/{name}"));
    if slow {
        group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    }
    let us = inputs::<I>();
    let mut k = 0usize;
    group.bench_function(BenchmarkId::from_parameter(form), |b| {
        b.iter(|| {
            k = (k + 1) % us.len();
            black_box(esn.step(black_box(&us[k])).expect("finite input"))
        })
    });
    group.finish();
}

fn preset<const I: usize, const N: usize>(c: &mut Criterion, kind: ModuleKind) {
    let name = format!("{}_{N}x{I}", kind.short_name());
    let f = definition(kind, WeightScheme::NormalF32);
    let q = definition(kind, WeightScheme::UniformQ15);
    let dense = dense_f32::<N>(&f);
    bench_module::<I, N, _>(c, &name, "dense_f32", module(kind, &f, &*dense), false);
    let seeded = SeededF32::<N>::from_definition(&f).expect("valid");
    bench_module::<I, N, _>(c, &name, "seeded_f32", module(kind, &f, seeded), true);
    let dense = dense_q15::<N>(&q);
    bench_module::<I, N, _>(c, &name, "dense_q15", module(kind, &q, &*dense), false);
    let seeded = SeededQ15::<N>::from_definition(&q).expect("valid");
    bench_module::<I, N, _>(c, &name, "seeded_q15", module(kind, &q, seeded), N >= 800);
}

fn presets(c: &mut Criterion) {
    preset::<8, 300>(c, ModuleKind::ObstacleAvoidance);
    preset::<8, 800>(c, ModuleKind::GoalSeeking);
    preset::<20, 1200>(c, ModuleKind::SwitchCombination);
}

fn observations() -> Vec<Observation> {
    let mut rng = SplitMix64::new(11);
    (0..64)
        .map(|_| Observation {
            distances: core::array::from_fn(|_| (rng.next_unit() * 255.0).floor()),
            camera: core::array::from_fn(|_| (rng.next_unit() < 0.2) as u8 as f32),
        })
        .collect()
}

fn bench_hierarchy<WO: Recurrent<300>, WG: Recurrent<800>, WS: Recurrent<1200>>(
    c: &mut Criterion,
    form: &str,
    mut h: Hierarchy<300, 800, 1200, WO, WG, WS>,
    slow: bool,
) {
    let mut group = c.benchmark_group("hierarchy_step");
    if slow {
        group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    }
    let obs = observations();
    let mut k = 0usize;
    group.bench_function(BenchmarkId::from_parameter(form), |b| {
        b.iter(|| {
            k = (k + 1) % obs.len();
            black_box(h.step(black_box(&obs[k])).expect("finite senses"))
        })
    });
    group.finish();
}

fn hierarchy(c: &mut Criterion) {
    use ModuleKind::{GoalSeeking as Gs, ObstacleAvoidance as Oa, SwitchCombination as Scm};
    let f = [Oa, Gs, Scm].map(|k| definition(k, WeightScheme::NormalF32));
    let (oa, gs, scm) = (dense_f32::<300>(&f[0]), dense_f32::<800>(&f[1]), dense_f32::<1200>(&f[2]));
    let h = Hierarchy::new(module(Oa, &f[0], &*oa), module(Gs, &f[1], &*gs), module(Scm, &f[2], &*scm));
    bench_hierarchy(c, "dense_f32", h, false);

    let q = [Oa, Gs, Scm].map(|k| definition(k, WeightScheme::UniformQ15));
    let (oa, gs, scm) = (dense_q15::<300>(&q[0]), dense_q15::<800>(&q[1]), dense_q15::<1200>(&q[2]));
    let h = Hierarchy::new(module(Oa, &q[0], &*oa), module(Gs, &q[1], &*gs), module(Scm, &q[2], &*scm));
    bench_hierarchy(c, "dense_q15", h, false);

    let h = Hierarchy::new(
        module(Oa, &q[0], SeededQ15::<300>::from_definition(&q[0]).expect("valid")),
        module(Gs, &q[1], SeededQ15::<800>::from_definition(&q[1]).expect("valid")),
        module(Scm, &q[2], SeededQ15::<1200>::from_definition(&q[2]).expect("valid")),
    );
    bench_hierarchy(c, "seeded_q15", h, true);
}

criterion_group!(benches, presets, hierarchy);
criterion_main!(benches);
