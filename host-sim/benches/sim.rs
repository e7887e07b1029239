//! Simulator throughput: steps per second with all 8 distance rays, the 120-column camera and
//! its preprocessing, on one core, in the largest built-in arena, driven by the OA teacher.
#![allow(missing_docs)] // criterion_group! generates an undocumented public function

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_core::teacher::BraitenbergAvoidance;
use modrc_core::Controller;
use modrc_sim::{builtin, Simulation};

fn largest_arena() -> modrc_sim::Arena {
    builtin::names()
        .map(|n| builtin::arena(n).expect("built-in arenas parse"))
        .max_by_key(|a| a.initial_world().solid_count())
        .expect("there are built-in arenas")
}

fn bench(c: &mut Criterion) {
    let arena = largest_arena();
    const STEPS: u64 = 1000;
    let mut group = c.benchmark_group("sim");
    group.throughput(Throughput::Elements(STEPS));
    group.bench_function(BenchmarkId::new("step_all_sensors", &arena.name), |b| {
        let mut sim = Simulation::new(&arena, 1);
        let mut teacher = BraitenbergAvoidance::default();
        b.iter(|| {
            for _ in 0..STEPS {
                let obs = sim.observe();
                let speeds = teacher.control(&obs).unwrap_or_default();
                std::hint::black_box(sim.step(speeds));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
