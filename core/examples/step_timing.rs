//! Per-step times of the paper's presets that stay meaningful on a busy machine.
//!
//! The criterion bench (`benches/step.rs`) reports mean wall time, which a loaded machine (other
//! builds on the same cores) inflates by preemption. This example repeats short batches of steps
//! many times and reports the *minimum* batch time per step: a batch that ran without being
//! preempted. Use it to compare layouts on a shared machine; quote criterion on an idle one.
//!
//! `cargo run --release -p modrc-core --example step_timing [-- --quick]`

use std::hint::black_box;
use std::time::Instant;

use modrc_core::controller::Observation;
use modrc_core::hierarchy::Hierarchy;
use modrc_core::normalise::ZScore;
use modrc_core::readout::Readout;
use modrc_core::recurrent::{DenseF32, DenseQ15, FromDefinition, Recurrent, SeededF32, SeededQ15};
use modrc_core::reservoir::Reservoir;
use modrc_core::rng::SplitMix64;
use modrc_core::{Esn, ModuleKind, ReservoirDef, WeightScheme};

/// Minimum over `repeats` batches of the time per call, in µs; a batch lasts about `batch_us`.
fn min_time(repeats: usize, batch_us: f64, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    f();
    let once = start.elapsed().as_secs_f64() * 1e6;
    let calls = ((batch_us / once.max(1e-3)) as usize).clamp(1, 10_000);
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let t = Instant::now();
        for _ in 0..calls {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e6 / calls as f64);
    }
    best
}

fn definition(kind: ModuleKind, scheme: WeightScheme) -> ReservoirDef {
    let (def, variance) = match scheme {
        WeightScheme::NormalF32 => (ReservoirDef::paper(kind, 2024), 1.0),
        WeightScheme::UniformQ15 => (ReservoirDef::paper(kind, 2024).with_q15(), 1.0 / 3.0),
    };
    let scale = def.spectral_radius / (def.neurons as f32 * variance * def.connection_fraction).sqrt();
    ReservoirDef { scale, ..def }
}

fn module<const I: usize, const N: usize, W: Recurrent<N>>(
    kind: ModuleKind,
    def: &ReservoirDef,
    weights: W,
) -> Esn<I, N, 2, W> {
    let mut rng = SplitMix64::new(def.seed);
    let mut readout = Readout::<I, N, 2>::zero();
    for w in readout.w_u.as_flattened_mut().iter_mut().chain(readout.w_x.as_flattened_mut()) {
        *w = 0.1 * rng.next_normal();
    }
    let reservoir = Reservoir::with_weights(def, weights).expect("weights of this definition");
    Esn::from_parts(kind, ZScore::new([40.0; I], [60.0; I], 5.0).expect("valid"), reservoir, readout)
}

fn time_module<const I: usize, const N: usize, W: Recurrent<N>>(mut esn: Esn<I, N, 2, W>, repeats: usize) -> f64 {
    let mut rng = SplitMix64::new(7);
    let inputs: Vec<[f32; I]> = (0..64).map(|_| core::array::from_fn(|_| (rng.next_unit() * 255.0).floor())).collect();
    let mut k = 0;
    min_time(repeats, 2000.0, || {
        k = (k + 1) % inputs.len();
        black_box(esn.step(black_box(&inputs[k])).expect("finite"));
    })
}

fn preset<const I: usize, const N: usize>(kind: ModuleKind, quick: bool) {
    let (f, q) = (definition(kind, WeightScheme::NormalF32), definition(kind, WeightScheme::UniformQ15));
    let repeats = if quick { 20 } else { 200 };
    let mut dense = bytemuck::zeroed_box::<DenseF32<N>>();
    dense.fill(&f).expect("valid");
    let mut dense_q = bytemuck::zeroed_box::<DenseQ15<N>>();
    dense_q.fill(&q).expect("valid");
    let rows = [
        ("dense_f32", time_module::<I, N, _>(module(kind, &f, &*dense), repeats)),
        (
            "seeded_f32",
            time_module::<I, N, _>(module(kind, &f, SeededF32::<N>::from_definition(&f).expect("valid")), 3),
        ),
        ("dense_q15", time_module::<I, N, _>(module(kind, &q, &*dense_q), repeats)),
        (
            "seeded_q15",
            time_module::<I, N, _>(module(kind, &q, SeededQ15::<N>::from_definition(&q).expect("valid")), 10),
        ),
    ];
    for (form, us) in rows {
        println!("| {}_{N}x{I} | {form} | {us:.1} |", kind.short_name());
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    println!("| preset | form | µs/step (min) |\n|---|---|---|");
    preset::<8, 300>(ModuleKind::ObstacleAvoidance, quick);
    preset::<8, 800>(ModuleKind::GoalSeeking, quick);
    preset::<20, 1200>(ModuleKind::SwitchCombination, quick);

    use ModuleKind::{GoalSeeking as Gs, ObstacleAvoidance as Oa, SwitchCombination as Scm};
    let f = [Oa, Gs, Scm].map(|k| definition(k, WeightScheme::NormalF32));
    let mut oa = bytemuck::zeroed_box::<DenseF32<300>>();
    let mut gs = bytemuck::zeroed_box::<DenseF32<800>>();
    let mut scm = bytemuck::zeroed_box::<DenseF32<1200>>();
    oa.fill(&f[0]).expect("valid");
    gs.fill(&f[1]).expect("valid");
    scm.fill(&f[2]).expect("valid");
    let mut h = Hierarchy::new(module(Oa, &f[0], &*oa), module(Gs, &f[1], &*gs), module(Scm, &f[2], &*scm));
    let mut rng = SplitMix64::new(11);
    let obs: Vec<Observation> = (0..64)
        .map(|_| Observation {
            distances: core::array::from_fn(|_| (rng.next_unit() * 255.0).floor()),
            camera: core::array::from_fn(|_| (rng.next_unit() < 0.2) as u8 as f32),
        })
        .collect();
    let mut k = 0;
    let us = min_time(if quick { 20 } else { 200 }, 4000.0, || {
        k = (k + 1) % obs.len();
        black_box(h.step(black_box(&obs[k])).expect("finite"));
    });
    println!("| hierarchy | dense_f32 | {us:.1} |");
}
