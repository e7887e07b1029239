//! Case 4: training the S&CM readout (1200 neurons, 20 inputs, 2 outputs) on 20,000 samples end
//! to end — reservoir states, then the ridge fit — for modrc (dense f32, and dense Q15 in the
//! UniformQ15 scheme) and the `reservoir-train` peer.
//!
//! A single run takes seconds, so this is a plain timing harness (`harness = false`, no
//! criterion), in thread CPU time (everything here runs on one thread; see
//! `modrc_bench::cputime`): each figure is repeated `MODRC_BENCH_REPEATS` times (default 3; the peer
//! `MODRC_BENCH_PEER_REPEATS`, default 2) and every repeat is written to the JSON file named by
//! `MODRC_BENCH_OUT` (default `target/modrc-bench/case4.json`) for `bench/report.py`.

use cpu_time::ThreadTime;

use modrc_bench::fixtures::{self, paper_def};
use modrc_bench::train;
use modrc_core::recurrent::Recurrent;
use modrc_core::reservoir::Reservoir;
use modrc_core::rng::SplitMix64;
use modrc_core::{ModuleKind, ReservoirDef};
use nalgebra::{DMatrix, DVector};
use reservoir_core::trainer::Trainer as _;
use reservoir_train::{DenseReservoir, RidgeReadout, RidgeTrainer};

const SAMPLES: usize = 20_000;
const RIDGE: f64 = 1e-6;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Thread CPU seconds of each repeat of one modrc weight form's fit.
#[derive(Default)]
struct FitTimes {
    harvest: Vec<f64>,
    fit: Vec<f64>,
    total: Vec<f64>,
}

/// Harvests and fits the S&CM readout `repeats` times with `weights`, from a fresh reservoir each.
fn time_modrc_fits<W: Recurrent<1200> + Copy>(
    label: &str,
    def: &ReservoirDef,
    weights: W,
    repeats: usize,
    inputs: &[[f32; 20]],
    targets: &[[f32; 2]],
) -> FitTimes {
    let mut times = FitTimes::default();
    for rep in 0..repeats {
        let mut reservoir = Reservoir::<20, 1200, _>::with_weights(def, weights).expect("reservoir");
        let t0 = ThreadTime::now();
        let (w, timings) = train::train(&mut reservoir, inputs, targets, RIDGE).expect("fit");
        let elapsed = t0.elapsed().as_secs_f64();
        assert_eq!(w.shape(), (20 + 1200 + 2 + 1, 2));
        times.harvest.push(timings.harvest.as_secs_f64());
        times.fit.push(timings.fit.as_secs_f64());
        times.total.push(elapsed);
        eprintln!(
            "case4 {label} #{rep}: harvest {:.3} s, fit {:.3} s",
            timings.harvest.as_secs_f64(),
            timings.fit.as_secs_f64()
        );
    }
    times
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument selects nothing here.
    if std::env::args().any(|a| a == "--list") {
        println!("case4/modrc: bench\ncase4/reservoir-train: bench");
        return;
    }
    let repeats = env_usize("MODRC_BENCH_REPEATS", 3);
    let peer_repeats = env_usize("MODRC_BENCH_PEER_REPEATS", 2);
    let out = std::env::var("MODRC_BENCH_OUT").unwrap_or_else(|_| "target/modrc-bench/case4.json".into());

    let def = paper_def(ModuleKind::SwitchCombination);
    let mut rng = SplitMix64::new(99);
    let inputs: Vec<[f32; 20]> = (0..SAMPLES).map(|_| core::array::from_fn(|_| rng.next_normal())).collect();
    let targets: Vec<[f32; 2]> = (0..SAMPLES).map(|_| core::array::from_fn(|_| 0.3 * rng.next_normal())).collect();
    let weights = fixtures::dense_f32::<1200>(&def).expect("scm weights");

    // The same S&CM in the UniformQ15 scheme (i16 weights: half the bytes per step).
    let def_q = fixtures::paper_def_q15(ModuleKind::SwitchCombination);
    let weights_q = fixtures::dense_q15::<1200>(&def_q).expect("scm weights");
    let q15 = time_modrc_fits("modrc-q15", &def_q, &*weights_q, repeats, &inputs, &targets);
    let f32 = time_modrc_fits("modrc", &def, &*weights, repeats, &inputs, &targets);

    // The peer: reservoir-train's RidgeTrainer over reservoir-infer's DenseReservoir (f64; it
    // accumulates XᵀX with one rank-1 update per sample, then solves by LU).
    let w = DMatrix::<f64>::from_fn(1200, 1200, |i, j| f64::from(def.recurrent_raw(i as u32, j as u32) * def.scale));
    let w_in = DMatrix::<f64>::from_fn(1200, 20, |i, j| {
        f64::from(f32::from(def.input_code(i as u32, j as u32)) * def.input_magnitude)
    });
    let peer_inputs: Vec<DVector<f64>> =
        inputs.iter().map(|u| DVector::from_iterator(20, u.iter().map(|&v| f64::from(v)))).collect();
    let peer_targets: Vec<DVector<f64>> =
        targets.iter().map(|y| DVector::from_iterator(2, y.iter().map(|&v| f64::from(v)))).collect();
    let mut peer_total = vec![];
    for rep in 0..peer_repeats {
        let mut reservoir = DenseReservoir::create(w_in.clone(), w.clone(), f64::from(def.leak_rate), 20, 1200);
        let mut readout = RidgeReadout::create(DMatrix::zeros(2, 1 + 20 + 1200));
        let mut trainer = RidgeTrainer { ridge: RIDGE };
        let t0 = ThreadTime::now();
        trainer.fit(&mut reservoir, &mut readout, &peer_inputs, &peer_targets, 0).expect("peer fit");
        let elapsed = t0.elapsed().as_secs_f64();
        peer_total.push(elapsed);
        eprintln!("case4 reservoir-train #{rep}: end to end {elapsed:.3} s");
    }

    let entry =
        |name: &str, samples: &[f64]| serde_json::json!({ "case": 4, "name": name, "unit": "s", "samples": samples });
    let doc = serde_json::json!({
        "meta": { "samples": SAMPLES, "features": 1223, "ridge": RIDGE },
        "results": [
            entry("modrc/harvest/f32-states-f64-gram", &f32.harvest),
            entry("modrc/fit/f64-cholesky", &f32.fit),
            entry("modrc/end-to-end", &f32.total),
            entry("modrc-q15/harvest/q15-weights-f32-states-f64-gram", &q15.harvest),
            entry("modrc-q15/fit/f64-cholesky", &q15.fit),
            entry("modrc-q15/end-to-end", &q15.total),
            entry("reservoir-train/end-to-end/f64", &peer_total),
        ],
    });
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir).expect("output directory");
    }
    let tmp = format!("{out}.tmp");
    std::fs::write(&tmp, serde_json::to_vec_pretty(&doc).expect("json")).expect("write");
    std::fs::rename(&tmp, &out).expect("rename");
    eprintln!("wrote {out}");
}
