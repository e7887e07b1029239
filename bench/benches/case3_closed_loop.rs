//! Case 3: the closed loop — `modrc-sim` and the paper-size hierarchy (OA 300 + GS 800 → S&CM
//! 1200), one 64 ms control step per iteration: observe, control, simulate.
//!
//! Ids: `case3/sim-only` (the simulator with fixed wheel speeds, for reference),
//! `case3/sim+hierarchy-f32`, `case3/sim+hierarchy-q15` (one robot, thread CPU time),
//! `case3/sim+2core-hierarchy-q15` (one robot, the S&CM product split over two cores,
//! [`TwoCoreHierarchy`]; wall clock), and
//! `case3-lockstep-f32/<R>` (R robots, each in its own simulation of the same arena, sharing one
//! hierarchy's weights through `modrc_core::batch`; time per group step). The readouts are seeded,
//! not trained: the robot wanders, which costs the simulator the same as purposeful driving.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_bench::cputime::ThreadCpuTime;
use modrc_bench::fixtures::{self, PaperWeights};
use modrc_bench::two_core::TwoCoreHierarchy;
use modrc_core::batch::{LockstepEsn, LockstepHierarchy};
use modrc_core::{Controller, ModuleKind, ReservoirDef, WheelSpeeds};
use modrc_sim::{Arena, Simulation};

const ARENA: &str = "hierarchy";

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args()
}

fn lockstep<const R: usize>(c: &mut Criterion<ThreadCpuTime>, arena: &Arena) {
    let [oa, gs, scm] = fixtures::paper_defs(false);
    let wo = fixtures::dense_f32::<300>(&oa).expect("oa");
    let wg = fixtures::dense_f32::<800>(&gs).expect("gs");
    let ws = fixtures::dense_f32::<1200>(&scm).expect("scm");
    let module_seed = |def: &ReservoirDef, kind: ModuleKind| def.seed ^ kind as u64;
    let mut h = Box::new(LockstepHierarchy::new(
        LockstepEsn::<R, 8, 300, 2, _>::new(
            ModuleKind::ObstacleAvoidance,
            &oa,
            &*wo,
            fixtures::normaliser(ModuleKind::ObstacleAvoidance),
            fixtures::readout(module_seed(&oa, ModuleKind::ObstacleAvoidance)),
        )
        .expect("oa"),
        LockstepEsn::<R, 8, 800, 2, _>::new(
            ModuleKind::GoalSeeking,
            &gs,
            &*wg,
            fixtures::normaliser(ModuleKind::GoalSeeking),
            fixtures::readout(module_seed(&gs, ModuleKind::GoalSeeking)),
        )
        .expect("gs"),
        LockstepEsn::<R, 20, 1200, 2, _>::new(
            ModuleKind::SwitchCombination,
            &scm,
            &*ws,
            fixtures::normaliser(ModuleKind::SwitchCombination),
            fixtures::readout(module_seed(&scm, ModuleKind::SwitchCombination)),
        )
        .expect("scm"),
    ));
    let mut sims: Vec<Simulation> = (0..R as u64).map(|seed| Simulation::new(arena, seed)).collect();
    let mut g = c.benchmark_group("case3-lockstep-f32");
    g.throughput(Throughput::Elements(R as u64));
    g.bench_function(BenchmarkId::from_parameter(R), |b| {
        b.iter(|| {
            let obs = core::array::from_fn(|r| sims[r].observe());
            let speeds = h.control(&obs).unwrap_or([WheelSpeeds::STOP; R]);
            for (sim, s) in sims.iter_mut().zip(speeds) {
                black_box(sim.step(s));
            }
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion<ThreadCpuTime>) {
    let arena = modrc_sim::builtin::arena(ARENA).expect("built-in arena");
    let mut g = c.benchmark_group("case3");
    let mut sim = Simulation::new(&arena, 1);
    g.bench_function("sim-only", |b| b.iter(|| black_box(sim.step(WheelSpeeds::new(200.0, 180.0)))));

    for q15 in [false, true] {
        let mut sim = Simulation::new(&arena, 1);
        let mut run = |g: &mut criterion::BenchmarkGroup<'_, _>, h: &mut dyn Controller, name: &str| {
            g.bench_function(name, |b| {
                b.iter(|| {
                    let obs = sim.observe();
                    let speeds = h.control(&obs).unwrap_or(WheelSpeeds::STOP);
                    black_box(sim.step(speeds))
                })
            });
        };
        if q15 {
            let weights = PaperWeights::dense_q15().expect("paper weights");
            let mut h = weights.hierarchy().expect("hierarchy");
            run(&mut g, &mut h, "sim+hierarchy-q15");
        } else {
            let weights = PaperWeights::dense_f32().expect("paper weights");
            let mut h = weights.hierarchy().expect("hierarchy");
            run(&mut g, &mut h, "sim+hierarchy-f32");
        }
    }
    g.finish();
    lockstep::<4>(c, &arena);
    lockstep::<8>(c, &arena);
}

/// One robot with the two-core hierarchy (Q15), on the wall clock; split row as in case 2.
fn two_core(c: &mut Criterion) {
    let arena = modrc_sim::builtin::arena(ARENA).expect("built-in arena");
    let weights = PaperWeights::dense_q15().expect("paper weights");
    let (oa, gs, scm) = weights.modules().expect("modules");
    let split = std::env::var("MODRC_BENCH_SPLIT").ok().and_then(|s| s.parse().ok()).unwrap_or(250);
    let mut h = TwoCoreHierarchy::new(oa, gs, &scm, split).expect("two-core hierarchy");
    let mut sim = Simulation::new(&arena, 1);
    let mut g = c.benchmark_group("case3");
    g.bench_function("sim+2core-hierarchy-q15", |b| {
        b.iter(|| {
            let obs = sim.observe();
            let out = h.step(&obs);
            let speeds = out.map_or(WheelSpeeds::STOP, |o| o.wheel_speeds());
            black_box(sim.step(speeds))
        })
    });
    g.finish();
}

fn wall_config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args()
}

criterion_group! { name = case3; config = config(); targets = benches }
criterion_group! { name = case3_two_core; config = wall_config(); targets = two_core }
criterion_main!(case3, case3_two_core);
