//! `train scm` at the paper's size: 1200 neurons, 20 inputs, ≈ 20 000 samples (10 000 OA + 10 000
//! GS rows of the synthetic demonstrations), 1223 readout features, 9 ridge candidates — the
//! whole pipeline (eigensolver, reservoir run, MᵀM accumulation, Cholesky solves, free-run
//! validation). The eigensolver alone is benchmarked separately.
#![allow(missing_docs)] // `criterion_group!` generates an undocumented `pub fn`.

use criterion::{criterion_group, criterion_main, Criterion};
use modrc_core::ReservoirDef;
use modrc_tools::progress::Progress;
use modrc_tools::scm::{train_scm, ScmData, ScmOptions};
use modrc_tools::synthetic;
use modrc_tools::train::{ReservoirOverrides, TrainOptions};

fn train_scm_paper_size(c: &mut Criterion) {
    let oa = synthetic::obstacle_avoidance(10_000, 1);
    let gs = synthetic::goal_seeking(10_000, 2);
    let reservoir = ReservoirOverrides { seed: 1, ..Default::default() };
    let options = TrainOptions::default();
    let mut group = c.benchmark_group("train");
    group.sample_size(10);
    group.bench_function("scm_1200_neurons_20k_samples", |b| {
        b.iter(|| {
            train_scm(
                ScmData::Primitives { oa: &oa, gs: &gs },
                &reservoir,
                &options,
                &ScmOptions::default(),
                None,
                &Progress::hidden(),
            )
            .map(|t| t.trained.report.nrmse_free_run)
        })
    });
    group.bench_function("spectral_radius_1200", |b| {
        b.iter(|| modrc_tools::spectral::with_scale(&ReservoirDef::paper_scm(1)).map(|(d, _)| d.scale))
    });
    group.finish();
}

criterion_group!(benches, train_scm_paper_size);
criterion_main!(benches);
