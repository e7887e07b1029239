//! Lockstep groups: `R` robots sharing one trained module or hierarchy, one pass over the
//! weights per step (`modrc_core::batch`). Criterion's time is per *group* step; the report
//! divides by `R` for robot-steps.
//!
//! Ids: `lockstep-scm-<form>/<R>` (S&CM 1200/20 alone) and `lockstep-hierarchy-<form>/<R>`.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use modrc_bench::cputime::ThreadCpuTime;
use modrc_bench::fixtures::{self, paper_def, paper_def_q15};
use modrc_core::batch::{LockstepEsn, LockstepHierarchy, LockstepRecurrent};
use modrc_core::{ModuleKind, Observation, ReservoirDef};

const STEPS: usize = 1024;

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args()
}

fn scm_group<const R: usize, W: LockstepRecurrent<1200> + Copy>(
    c: &mut Criterion<ThreadCpuTime>,
    name: &str,
    def: &ReservoirDef,
    w: W,
    raw: &[[f32; 20]],
) {
    let kind = ModuleKind::SwitchCombination;
    let mut group = Box::new(
        LockstepEsn::<R, 20, 1200, 2, W>::new(
            kind,
            def,
            w,
            fixtures::normaliser(kind),
            fixtures::readout(def.seed ^ kind as u64),
        )
        .expect("lockstep module"),
    );
    let inputs: Vec<[[f32; 20]; R]> =
        (0..STEPS).map(|k| core::array::from_fn(|r| raw[(k + 97 * r) % raw.len()])).collect();
    let mut g = c.benchmark_group(format!("lockstep-scm-{name}"));
    g.throughput(Throughput::Elements(R as u64));
    let mut k = 0;
    g.bench_function(BenchmarkId::from_parameter(R), |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(group.step(&inputs[k]))
        })
    });
    g.finish();
}

#[allow(clippy::type_complexity)]
fn hierarchy_group<const R: usize, WO, WG, WS>(
    c: &mut Criterion<ThreadCpuTime>,
    name: &str,
    defs: [ReservoirDef; 3],
    w: (WO, WG, WS),
) where
    WO: LockstepRecurrent<300>,
    WG: LockstepRecurrent<800>,
    WS: LockstepRecurrent<1200>,
{
    let [oa, gs, scm] = defs;
    let n_oa = fixtures::normaliser(ModuleKind::ObstacleAvoidance);
    let n_gs = fixtures::normaliser(ModuleKind::GoalSeeking);
    let n_scm = fixtures::normaliser(ModuleKind::SwitchCombination);
    let s_oa = oa.seed ^ ModuleKind::ObstacleAvoidance as u64;
    let s_gs = gs.seed ^ ModuleKind::GoalSeeking as u64;
    let s_scm = scm.seed ^ ModuleKind::SwitchCombination as u64;
    let mut h = Box::new(LockstepHierarchy::new(
        LockstepEsn::<R, 8, 300, 2, WO>::new(ModuleKind::ObstacleAvoidance, &oa, w.0, n_oa, fixtures::readout(s_oa))
            .expect("oa"),
        LockstepEsn::<R, 8, 800, 2, WG>::new(ModuleKind::GoalSeeking, &gs, w.1, n_gs, fixtures::readout(s_gs))
            .expect("gs"),
        LockstepEsn::<R, 20, 1200, 2, WS>::new(
            ModuleKind::SwitchCombination,
            &scm,
            w.2,
            n_scm,
            fixtures::readout(s_scm),
        )
        .expect("scm"),
    ));
    let obs = fixtures::observations(STEPS + 97 * R, 13);
    let inputs: Vec<[Observation; R]> = (0..STEPS).map(|k| core::array::from_fn(|r| obs[k + 97 * r])).collect();
    let mut g = c.benchmark_group(format!("lockstep-hierarchy-{name}"));
    g.throughput(Throughput::Elements(R as u64));
    let mut k = 0;
    g.bench_function(BenchmarkId::from_parameter(R), |b| {
        b.iter(|| {
            k = (k + 1) % STEPS;
            black_box(h.step(&inputs[k]))
        })
    });
    g.finish();
}

macro_rules! for_groups {
    ($f:ident, $($args:expr),*) => {
        $f::<1, _>($($args),*);
        $f::<2, _>($($args),*);
        $f::<4, _>($($args),*);
        $f::<8, _>($($args),*);
        $f::<16, _>($($args),*);
    };
}

macro_rules! for_hierarchies {
    ($($args:expr),*) => {
        hierarchy_group::<1, _, _, _>($($args),*);
        hierarchy_group::<4, _, _, _>($($args),*);
        hierarchy_group::<8, _, _, _>($($args),*);
        hierarchy_group::<16, _, _, _>($($args),*);
    };
}

fn benches(c: &mut Criterion<ThreadCpuTime>) {
    let kind = ModuleKind::SwitchCombination;
    let raw = fixtures::raw_inputs::<20>(kind, STEPS, 5);
    let def = paper_def(kind);
    let dense = fixtures::dense_f32::<1200>(&def).expect("scm");
    for_groups!(scm_group, c, "f32", &def, &*dense, &raw);
    let def_q = paper_def_q15(kind);
    let dense_q = fixtures::dense_q15::<1200>(&def_q).expect("scm");
    for_groups!(scm_group, c, "q15", &def_q, &*dense_q, &raw);

    let defs = fixtures::paper_defs(false);
    let wo = fixtures::dense_f32::<300>(&defs[0]).expect("oa");
    let wg = fixtures::dense_f32::<800>(&defs[1]).expect("gs");
    for_hierarchies!(c, "f32", defs, (&*wo, &*wg, &*dense));
    let defs_q = fixtures::paper_defs(true);
    let wo = fixtures::dense_q15::<300>(&defs_q[0]).expect("oa");
    let wg = fixtures::dense_q15::<800>(&defs_q[1]).expect("gs");
    for_hierarchies!(c, "q15", defs_q, (&*wo, &*wg, &*dense_q));
}

criterion_group! { name = lockstep; config = config(); targets = benches }
criterion_main!(lockstep);
