//! Learning a module by demonstration (§II eq. 3–5, §IV): reservoir, washout, ridge readout.
//!
//! [`fit`] is the one training routine behind `train oa`, `train gs` and `train scm`:
//!
//! 1. the definition's spectral-radius `scale` comes from a real eigensolver ([`crate::spectral`]);
//! 2. inputs are normalised (eq. 5) with statistics over every sample of the dataset; σ is
//!    floored at [`TrainOptions::deviation_floor`] × the channel's nominal span (255 for distance
//!    values, 1 for camera blocks), so a camera block that is never or rarely red gets σ = 0.05
//!    instead of 0, and `|z| ≤ clip` (5) bounds what an unseen value can do; the S&CM's speed
//!    inputs are already in the normalised unit and keep μ = 0, σ = 1;
//! 3. each [`Sequence`] drives the reservoir from rest (eq. 3; states never depend on the readout,
//!    so they are computed once), and its first `washout` rows are discarded;
//! 4. the readout sees the features of eq. (4), `[u; x; y_prev; 1]` (`u` left out with
//!    `direct_inputs = false`), with `y_prev` the teacher's previous output (teacher forcing),
//!    optionally with seeded Gaussian noise on `y_prev` and on `u`;
//! 5. `MᵀM` and `MᵀT` are accumulated in f64 once (in parallel), then for every candidate ridge
//!    `λ` the system `(MᵀM/n + λ·I) w = MᵀT/n` is solved by Cholesky (the bias is not penalised;
//!    `λ` is per sample, so it does not depend on the dataset's length);
//! 6. the last `validation_fraction` of every sequence is held out; `λ` is chosen by the
//!    **free-run** NRMSE there (the readout fed its own previous outputs from the tail's start, as
//!    in closed loop), and train, teacher-forced validation and free-run figures are reported.
//!
//! NRMSE is the RMSE of each output divided by the standard deviation of its target over **every
//! row after the washout** (training and held-out rows together, so a quiet held-out stretch
//! does not inflate it; the RMSE itself if that deviation is below 1e-9), averaged over the
//! outputs. Every figure
//! is computed with the f32 weights through the core's readout kernel, so `modrc predict` over the
//! same data reproduces it.

use std::sync::Arc;

use indicatif::ProgressBar;
use modrc_core::definition::{DefinitionError, MAX_NEURONS};
use modrc_core::kernel;
use modrc_core::normalise::{InputMap, DEFAULT_CLIP};
use modrc_core::rng::{mix64, normal_f32};
use modrc_core::{ModuleKind, ReservoirDef, WeightScheme};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::dyn_esn::{DynEsn, DynReadout, DynReservoir, DynZScore, RecurrentWeights, TrainingRecord};
use crate::error::ToolError;
use crate::progress::Progress;
use crate::spectral;

/// Number of outputs of every module (left and right wheel).
pub const OUTPUTS: usize = 2;

/// What a channel holds, which decides its normalisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChannelKind {
    /// A raw distance value, nominal span 255.
    Distance,
    /// A camera block, 0 or 1.
    Camera,
    /// A value already in the normalised unit (the S&CM's speed inputs): μ = 0, σ = 1.
    Unit,
}

impl ChannelKind {
    /// The nominal span of the channel's values (what the σ floor is a fraction of).
    pub fn span(self) -> f32 {
        match self {
            Self::Distance => 255.0,
            Self::Camera | Self::Unit => 1.0,
        }
    }
}

/// The channel kinds of a module's inputs, in the order of Fig. 6.
pub fn channel_kinds(kind: ModuleKind) -> Vec<ChannelKind> {
    match kind {
        ModuleKind::ObstacleAvoidance => vec![ChannelKind::Distance; 8],
        ModuleKind::GoalSeeking => vec![ChannelKind::Camera; 8],
        ModuleKind::SwitchCombination => {
            let mut v = vec![ChannelKind::Camera; 8];
            v.extend([ChannelKind::Distance; 8]);
            v.extend([ChannelKind::Unit; 4]);
            v
        }
    }
}

/// The recurrent weight scheme, as named on the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Scheme {
    /// N(0, 1) weights, f32 arithmetic (the paper's).
    #[default]
    NormalF32,
    /// Uniform Q15 weights, fully connected, integer products (the microcontroller's).
    UniformQ15,
}

impl Scheme {
    /// The name used on the command line and in the options record.
    pub fn name(self) -> &'static str {
        match self {
            Self::NormalF32 => "normal-f32",
            Self::UniformQ15 => "uniform-q15",
        }
    }
}

/// Overrides of a module's paper preset ([`ReservoirDef::paper`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReservoirOverrides {
    /// Neurons (paper: 300 / 800 / 1200).
    pub neurons: Option<u32>,
    /// Leak rate λ of eq. (3).
    pub leak_rate: Option<f32>,
    /// Spectral radius (paper: 0.9).
    pub spectral_radius: Option<f32>,
    /// Connection fraction of `W_r^r`.
    pub connection_fraction: Option<f32>,
    /// Bias weight `W_b^r` (paper: 0.05 for the S&CM, none for OA and GS).
    pub bias: Option<f32>,
    /// Fraction of neurons with the bias weight.
    pub bias_fraction: Option<f32>,
    /// Magnitude of the nonzero input weights `W_i^r` (paper: 0.1).
    pub input_magnitude: Option<f32>,
    /// Weight scheme.
    pub scheme: Scheme,
    /// Seed of the reservoir's weights.
    pub seed: u64,
}

impl ReservoirOverrides {
    /// The preset of `kind` with these overrides applied, validated.
    pub fn definition(&self, kind: ModuleKind) -> Result<ReservoirDef, ToolError> {
        let mut def = ReservoirDef::paper(kind, self.seed);
        if self.scheme == Scheme::UniformQ15 {
            if let Some(cf) = self.connection_fraction.filter(|&cf| cf != 1.0) {
                return Err(ToolError::Options(format!(
                    "--scheme uniform-q15 is fully connected; --connection-fraction {cf} contradicts it"
                )));
            }
            def = def.with_q15();
        }
        if let Some(n) = self.neurons {
            def.neurons = n;
        }
        if let Some(v) = self.leak_rate {
            def.leak_rate = v;
        }
        if let Some(v) = self.spectral_radius {
            def.spectral_radius = v;
        }
        if let Some(v) = self.connection_fraction {
            def.connection_fraction = v;
        }
        if let Some(v) = self.bias {
            def.bias_value = v;
        }
        if let Some(v) = self.bias_fraction {
            def.bias_fraction = v;
        }
        if let Some(v) = self.input_magnitude {
            def.input_magnitude = v;
        }
        def.validate().map_err(|e| flag_error(e, &def))?;
        Ok(def)
    }
}

/// A definition's range error in terms of the flag that set the value (`--neurons 100000 is out
/// of range: 1 to 8192`); errors no flag sets keep the definition's wording.
fn flag_error(e: DefinitionError, def: &ReservoirDef) -> ToolError {
    let DefinitionError::OutOfRange(field) = e else {
        return ToolError::Options(e.to_string());
    };
    let (flag, value, range) = match field {
        "neurons" => ("--neurons", def.neurons.to_string(), format!("1 to {MAX_NEURONS}")),
        "spectral_radius" => ("--spectral-radius", def.spectral_radius.to_string(), "finite and ≥ 0".into()),
        "connection_fraction" => ("--connection-fraction", def.connection_fraction.to_string(), "0 to 1".into()),
        "input_magnitude" => ("--input-magnitude", def.input_magnitude.to_string(), "finite".into()),
        "bias_value" => ("--bias", def.bias_value.to_string(), "finite".into()),
        "bias_fraction" => ("--bias-fraction", def.bias_fraction.to_string(), "0 to 1".into()),
        "leak_rate" => ("--leak", def.leak_rate.to_string(), "above 0, at most 1".into()),
        _ => return ToolError::Options(e.to_string()),
    };
    ToolError::Options(format!("{flag} {value} is out of range: it must be {range}"))
}

/// How the readout is fitted and judged.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainOptions {
    /// Rows discarded at the start of every sequence.
    pub washout: usize,
    /// Fraction of every sequence held out at its end for validation.
    pub validation_fraction: f64,
    /// Candidate ridge values (per sample), tried in order.
    pub ridges: Vec<f64>,
    /// Whether the readout sees the inputs directly (`W_u`); `false` fixes `W_u = 0`.
    pub direct_inputs: bool,
    /// Standard deviation of Gaussian noise on the teacher-forced `y_prev` (normalised unit).
    pub feedback_noise: f32,
    /// Standard deviation of Gaussian noise on the normalised inputs (z units).
    pub input_noise: f32,
    /// Seed of both noises.
    pub noise_seed: u64,
    /// σ floor as a fraction of each channel's nominal span.
    pub deviation_floor: f32,
    /// Bound on `|z|`.
    pub clip: f32,
    /// The map of each raw input before eq. (5) ([`InputMap::Linear`]: the paper's, none).
    pub input_map: InputMap,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            washout: 100,
            validation_fraction: 0.2,
            ridges: log_grid(1e-8, 1.0, 9),
            direct_inputs: true,
            feedback_noise: 0.0,
            input_noise: 0.0,
            noise_seed: 0,
            deviation_floor: 0.05,
            clip: DEFAULT_CLIP,
            input_map: InputMap::Linear,
        }
    }
}

/// `count` values from `low` to `high`, evenly spaced in log scale.
pub fn log_grid(low: f64, high: f64, count: usize) -> Vec<f64> {
    if count <= 1 {
        return vec![low];
    }
    let (a, b) = (libm::log(low), libm::log(high));
    (0..count).map(|k| libm::exp(a + (b - a) * k as f64 / (count - 1) as f64)).collect()
}

impl TrainOptions {
    /// The options as `key=value` text for the blob.
    pub fn describe(&self) -> String {
        let grid = match (self.ridges.first(), self.ridges.last()) {
            (Some(a), Some(b)) => format!("{a:e}..{b:e}x{}", self.ridges.len()),
            _ => "none".into(),
        };
        let map = match self.input_map {
            InputMap::Linear => String::new(),
            InputMap::NearBand { centre, width, mix } => format!(" input_map=near-band:{centre}:{width}:{mix}"),
        };
        format!(
            "washout={} validation={} ridge_grid={grid} select=free-run direct_inputs={} feedback_noise={} \
             input_noise={} noise_seed={} deviation_floor={}*span clip={}{map}",
            self.washout,
            self.validation_fraction,
            yes_no(self.direct_inputs),
            self.feedback_noise,
            self.input_noise,
            self.noise_seed,
            self.deviation_floor,
            self.clip
        )
    }

    fn check(&self) -> Result<(), ToolError> {
        if !(self.validation_fraction > 0.0 && self.validation_fraction < 1.0) {
            return Err(ToolError::Options(format!("--validation {} must lie in (0, 1)", self.validation_fraction)));
        }
        if self.ridges.is_empty() || self.ridges.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
            return Err(ToolError::Options("ridge candidates must be finite and non-negative".into()));
        }
        for (name, v) in [("--feedback-noise", self.feedback_noise), ("--input-noise", self.input_noise)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ToolError::Options(format!("{name} {v} must be finite and non-negative")));
            }
        }
        if !(self.deviation_floor.is_finite() && self.deviation_floor > 0.0) {
            return Err(ToolError::Options("the deviation floor must be positive".into()));
        }
        if !(self.clip.is_finite() && self.clip > 0.0) {
            return Err(ToolError::Options("the clip bound must be positive".into()));
        }
        self.input_map.validate().map_err(|e| ToolError::Options(format!("--input-map: {e}")))?;
        Ok(())
    }
}

/// `yes` or `no`.
pub fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// One training sequence: raw inputs and the teacher's outputs (normalised unit), row by row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sequence {
    /// Raw inputs, `rows × I`, row-major.
    pub inputs: Vec<f32>,
    /// Targets per row (`speed / 300`).
    pub targets: Vec<[f32; OUTPUTS]>,
}

impl Sequence {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Whether the sequence has no rows.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }
}

/// Where a sequence's validation tail starts.
pub fn split_point(rows: usize, validation_fraction: f64) -> usize {
    rows - ((rows as f64 * validation_fraction).round() as usize).min(rows)
}

/// A linear fit of the targets on a subset of the (normalised) inputs alone, `[u_S; 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct InputBaseline {
    /// What the subset is.
    pub name: String,
    /// The input channels used.
    pub channels: Vec<usize>,
    /// Validation NRMSE of the fit (no reservoir, no feedback).
    pub nrmse_validation: f64,
    /// Coefficients per output: one per channel, then the constant.
    pub coefficients: Vec<Vec<f64>>,
}

/// The figures of one ridge candidate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RidgeCandidate {
    /// λ per sample.
    pub ridge: f64,
    /// Teacher-forced NRMSE on the held-out rows.
    pub nrmse_validation: f64,
    /// Free-run NRMSE on the held-out rows.
    pub nrmse_free_run: f64,
}

/// What training measured.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainReport {
    /// Spectral radius of the raw recurrent matrix.
    pub raw_spectral_radius: f64,
    /// The scale stored in the definition.
    pub scale: f32,
    /// Training rows (after washout).
    pub samples_train: usize,
    /// Held-out rows.
    pub samples_validation: usize,
    /// Standard deviation of each target over every row after the washout (the NRMSE's unit).
    pub target_deviation: [f64; OUTPUTS],
    /// Every ridge candidate's figures.
    pub candidates: Vec<RidgeCandidate>,
    /// The chosen ridge.
    pub ridge: f64,
    /// Teacher-forced NRMSE on the training rows.
    pub nrmse_train: f64,
    /// Teacher-forced NRMSE on the held-out rows.
    pub nrmse_validation: f64,
    /// Free-run NRMSE on the held-out rows.
    pub nrmse_free_run: f64,
    /// Linear fits on inputs alone, for comparison (the first uses every input).
    pub baselines: Vec<InputBaseline>,
    /// Wall-clock seconds of each stage (eigensolver, reservoir, accumulation, solves).
    pub timings: Vec<(&'static str, f64)>,
}

/// A trained module and how it was judged.
#[derive(Clone, Debug)]
pub struct Trained {
    /// The module, ready to run or to save as a blob.
    pub esn: DynEsn,
    /// The figures.
    pub report: TrainReport,
}

/// Statistics of eq. (5) over every row of every sequence, each value mapped by `map` first, σ
/// floored per channel kind.
pub fn statistics(
    sequences: &[Sequence],
    kinds: &[ChannelKind],
    deviation_floor: f32,
    clip: f32,
    map: InputMap,
) -> Result<DynZScore, ToolError> {
    let m = kinds.len();
    let (mut sum, mut sum_sq, mut count) = (vec![0.0f64; m], vec![0.0f64; m], 0usize);
    for s in sequences {
        for row in s.inputs.chunks_exact(m) {
            for ((a, b), &v) in sum.iter_mut().zip(sum_sq.iter_mut()).zip(row) {
                let v = map.apply(v);
                *a += f64::from(v);
                *b += f64::from(v) * f64::from(v);
            }
            count += 1;
        }
    }
    let n = count.max(1) as f64;
    let mut mean = Vec::with_capacity(m);
    let mut deviation = Vec::with_capacity(m);
    for (c, kind) in kinds.iter().enumerate() {
        if *kind == ChannelKind::Unit {
            mean.push(0.0);
            deviation.push(1.0);
            continue;
        }
        let mu = sum[c] / n;
        let var = (sum_sq[c] / n - mu * mu).max(0.0);
        mean.push(mu as f32);
        deviation.push((var.sqrt() as f32).max(deviation_floor * kind.span()));
    }
    DynZScore::new(mean, deviation, clip)?.with_map(map)
}

/// Deterministic standard normal noise for `(seed, stream, sequence, row, channel)`.
fn noise(seed: u64, stream: u64, sequence: usize, row: usize, channel: usize) -> f32 {
    let key = mix64(seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let key = mix64(key ^ (sequence as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    normal_f32(mix64(key ^ ((row as u64) << 8 | channel as u64)))
}

const INPUT_NOISE: u64 = 1;
const FEEDBACK_NOISE: u64 = 2;

/// One sequence, normalised and run through the reservoir.
struct Driven {
    /// Clean normalised inputs, `rows × I`.
    z: Vec<f32>,
    /// Noisy normalised inputs (only with input noise).
    z_noisy: Option<Vec<f32>>,
    /// Clean states of rows `washout..`, `(rows − washout) × N`.
    states: Vec<f32>,
    /// States under noisy inputs, rows `washout..split`.
    states_noisy: Option<Vec<f32>>,
    targets: Vec<[f32; OUTPUTS]>,
    split: usize,
}

fn drive(
    reservoir: &mut DynReservoir,
    z: &[f32],
    inputs: usize,
    washout: usize,
    until: usize,
    bar: &ProgressBar,
) -> Vec<f32> {
    let n = reservoir.definition().neurons as usize;
    let rows = z.len() / inputs.max(1);
    let mut states = Vec::with_capacity(until.saturating_sub(washout) * n);
    reservoir.reset();
    for (r, u) in z.chunks_exact(inputs).enumerate().take(until.min(rows)) {
        reservoir.update(u);
        if r >= washout {
            states.extend_from_slice(reservoir.state());
        }
        if r % 256 == 255 {
            bar.inc(256);
        }
    }
    bar.inc((until.min(rows) % 256) as u64);
    states
}

/// Feature layout of the readout: `[u (if direct); x; y_prev; 1]`.
#[derive(Clone, Copy)]
struct Layout {
    inputs: usize,
    neurons: usize,
    direct: bool,
}

impl Layout {
    fn width(self) -> usize {
        (if self.direct { self.inputs } else { 0 }) + self.neurons + OUTPUTS + 1
    }

    fn write(self, u: &[f32], x: &[f32], y_prev: [f32; OUTPUTS], out: &mut [f64]) {
        let mut k = 0;
        if self.direct {
            for &v in u {
                out[k] = f64::from(v);
                k += 1;
            }
        }
        for &v in x {
            out[k] = f64::from(v);
            k += 1;
        }
        for v in y_prev {
            out[k] = f64::from(v);
            k += 1;
        }
        out[k] = 1.0;
    }

    fn readout(self, w: &DMatrix<f64>) -> DynReadout {
        let mut r = DynReadout::zero(self.inputs, self.neurons, OUTPUTS);
        for o in 0..OUTPUTS {
            let mut k = 0;
            if self.direct {
                for j in 0..self.inputs {
                    r.w_u[o * self.inputs + j] = w[(k, o)] as f32;
                    k += 1;
                }
            }
            for j in 0..self.neurons {
                r.w_x[o * self.neurons + j] = w[(k, o)] as f32;
                k += 1;
            }
            for j in 0..OUTPUTS {
                r.w_y[o * OUTPUTS + j] = w[(k, o)] as f32;
                k += 1;
            }
            r.w_b[o] = w[(k, o)] as f32;
        }
        r
    }
}

fn previous_target(targets: &[[f32; OUTPUTS]], r: usize) -> [f32; OUTPUTS] {
    if r == 0 {
        [0.0; OUTPUTS]
    } else {
        targets[r - 1]
    }
}

/// Accumulates `MᵀM` and `MᵀT` over the training rows of every sequence, in f64.
///
/// Floating-point sums depend on their order, so the rows are split into [`GROUPS`] fixed,
/// contiguous groups whatever the number of threads: each group is summed in row order (the
/// groups in parallel), then the groups in order. With [`add_products`] the same data give the
/// same bits on any machine.
fn accumulate(
    driven: &[Driven],
    layout: Layout,
    options: &TrainOptions,
    bar: &ProgressBar,
) -> (DMatrix<f64>, DMatrix<f64>, usize) {
    let f = layout.width();
    let (m, n) = (layout.inputs, layout.neurons);
    let washout = options.washout;
    // Work items: (sequence, first row, end row) chunks of training rows.
    let items: Vec<(usize, usize, usize)> = driven
        .iter()
        .enumerate()
        .flat_map(|(s, d)| (washout..d.split).step_by(CHUNK).map(move |start| (s, start, (start + CHUNK).min(d.split))))
        .collect();
    let rows: usize = items.iter().map(|&(_, a, b)| b - a).sum();
    let zero = || (DMatrix::<f64>::zeros(f, f), DMatrix::<f64>::zeros(f, OUTPUTS));
    let add_chunk = |(mut a, mut b): (DMatrix<f64>, DMatrix<f64>), &(s, start, end): &(usize, usize, usize)| {
        let d = &driven[s];
        let count = end - start;
        let mut chunk = DMatrix::<f64>::zeros(count, f);
        let mut target = DMatrix::<f64>::zeros(count, OUTPUTS);
        let mut row = vec![0.0f64; f];
        for (k, r) in (start..end).enumerate() {
            let z = d.z_noisy.as_deref().unwrap_or(&d.z);
            let u = &z[r * m..(r + 1) * m];
            let states = d.states_noisy.as_deref().unwrap_or(&d.states);
            let x = &states[(r - washout) * n..(r - washout + 1) * n];
            let mut y_prev = previous_target(&d.targets, r);
            if options.feedback_noise > 0.0 {
                for (c, y) in y_prev.iter_mut().enumerate() {
                    *y += options.feedback_noise * noise(options.noise_seed, FEEDBACK_NOISE, s, r, c);
                }
            }
            layout.write(u, x, y_prev, &mut row);
            for (j, &v) in row.iter().enumerate() {
                chunk[(k, j)] = v;
            }
            for o in 0..OUTPUTS {
                target[(k, o)] = f64::from(d.targets[r][o]);
            }
        }
        add_products(&mut a, &mut b, &chunk, &target);
        bar.inc(count as u64);
        (a, b)
    };
    let group = items.len().div_ceil(GROUPS).max(1);
    let partial: Vec<(DMatrix<f64>, DMatrix<f64>)> =
        items.par_chunks(group).map(|g| g.iter().fold(zero(), add_chunk)).collect();
    let (a, b) = partial.into_iter().fold(zero(), |(a1, b1), (a2, b2)| (a1 + a2, b1 + b2));
    (a, b, rows)
}

/// Adds `chunkᵀ·chunk` to `a` and `chunkᵀ·target` to `b`, for at most [`CHUNK`] rows.
///
/// `MᵀM`'s products go through `matrixmultiply`, which picks its kernel (AVX-512, FMA, AVX,
/// NEON or portable) at run time, yet the bits do not depend on that choice:
/// - every entry is an f32 value widened to f64, so each product of two is exact (48 of 53
///   bits), and a fused multiply-add rounds exactly as a multiply and an add do;
/// - every kernel sums an entry's products in row order into one accumulator, then adds it to
///   the entry, and a chunk of at most [`CHUNK`] rows (its `KC`) is a single block of that sum.
///
/// `MᵀT` has two columns, too few for `matrixmultiply`, and a chunk of at most 5 rows is too short
/// for it: `nalgebra` sums those in its own loop, whose order depends on the sizes only. The test below
/// compares both products with an in-order sum written out, with and without fused multiply-adds.
fn add_products(a: &mut DMatrix<f64>, b: &mut DMatrix<f64>, chunk: &DMatrix<f64>, target: &DMatrix<f64>) {
    debug_assert!(chunk.nrows() <= CHUNK);
    let chunk_t = chunk.transpose();
    a.gemm(1.0, &chunk_t, chunk, 1.0);
    b.gemm(1.0, &chunk_t, target, 1.0);
}

/// Rows per [`add_products`]: `matrixmultiply`'s f64 block depth `KC`, so a chunk is one block.
const CHUNK: usize = 256;

/// Fixed groups of [`accumulate`]: enough to keep a few cores busy, few enough that their partial
/// `MᵀM` (f² f64 each, 12 MB at 1200 neurons) stay small.
const GROUPS: usize = 8;

/// Solves `(A/n + λ·I') w = B/n` by Cholesky, `I'` the identity without the bias entry.
fn solve(a: &DMatrix<f64>, b: &DMatrix<f64>, rows: usize, ridge: f64) -> Result<DMatrix<f64>, ToolError> {
    let f = a.nrows();
    let n = rows.max(1) as f64;
    let mut system = a / n;
    for k in 0..f - 1 {
        system[(k, k)] += ridge;
    }
    // A vanishing pivot (e.g. λ = 0 with a constant feature) gets a tiny jitter instead of failing.
    let jitter = 1e-12 * (0..f).map(|k| system[(k, k)].abs()).fold(0.0, f64::max).max(1e-300);
    let chol = nalgebra::Cholesky::new(system.clone())
        .or_else(|| {
            let mut s = system;
            for k in 0..f {
                s[(k, k)] += jitter;
            }
            nalgebra::Cholesky::new(s)
        })
        .ok_or_else(|| ToolError::Solve(format!("the normal equations are not positive definite (λ = {ridge:e})")))?;
    Ok(chol.solve(&(b / n)))
}

/// Accumulated squared errors and target moments per output, for NRMSE.
#[derive(Clone, Copy, Default)]
struct ErrorSums {
    sq_err: [f64; OUTPUTS],
    sum: [f64; OUTPUTS],
    sum_sq: [f64; OUTPUTS],
    count: usize,
}

impl ErrorSums {
    fn add(&mut self, y: &[f32], t: &[f32; OUTPUTS]) {
        for o in 0..OUTPUTS {
            let e = f64::from(y[o]) - f64::from(t[o]);
            self.sq_err[o] += e * e;
            self.sum[o] += f64::from(t[o]);
            self.sum_sq[o] += f64::from(t[o]) * f64::from(t[o]);
        }
        self.count += 1;
    }

    fn deviation(&self) -> [f64; OUTPUTS] {
        let n = self.count.max(1) as f64;
        core::array::from_fn(|o| {
            let mean = self.sum[o] / n;
            (self.sum_sq[o] / n - mean * mean).max(0.0).sqrt()
        })
    }

    fn nrmse(&self, deviation: [f64; OUTPUTS]) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        let n = self.count as f64;
        let mut total = 0.0;
        for (o, sd) in deviation.into_iter().enumerate() {
            let rmse = (self.sq_err[o] / n).sqrt();
            total += if sd < 1e-9 { rmse } else { rmse / sd };
        }
        let v = total / OUTPUTS as f64;
        if v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    }
}

/// Standard deviation of each target over `targets`.
pub fn target_deviation(targets: &[[f32; OUTPUTS]]) -> [f64; OUTPUTS] {
    let mut e = ErrorSums::default();
    for t in targets {
        e.add(t, t);
    }
    e.deviation()
}

/// NRMSE of `[y_o]` against `[t_o]` rows, each output's RMSE divided by `deviation[o]`.
pub fn nrmse(outputs: &[[f32; OUTPUTS]], targets: &[[f32; OUTPUTS]], deviation: [f64; OUTPUTS]) -> f64 {
    let mut e = ErrorSums::default();
    for (y, t) in outputs.iter().zip(targets) {
        e.add(y, t);
    }
    e.nrmse(deviation)
}

/// Teacher-forced NRMSE, with the f32 readout, over every sequence's training rows
/// (`washout..split`, `train`) or its held-out tail (`split..`, not `train`).
fn forced_nrmse(
    driven: &[Driven],
    readout: &DynReadout,
    layout: Layout,
    washout: usize,
    train: bool,
    sd: [f64; OUTPUTS],
) -> f64 {
    let (m, n) = (layout.inputs, layout.neurons);
    let mut e = ErrorSums::default();
    let mut y = [0.0f32; OUTPUTS];
    for d in driven {
        let range = if train { washout..d.split } else { d.split..d.targets.len() };
        for r in range {
            let x = &d.states[(r - washout) * n..(r - washout + 1) * n];
            readout.output(&d.z[r * m..(r + 1) * m], x, &previous_target(&d.targets, r), &mut y);
            e.add(&y, &d.targets[r]);
        }
    }
    e.nrmse(sd)
}

/// Free-run NRMSE over every validation tail: `y_prev` starts at the teacher's value before the
/// tail, then the readout is fed its own outputs (unclamped, exactly as the ESN feeds them back).
fn free_run_nrmse(driven: &[Driven], readout: &DynReadout, layout: Layout, washout: usize, sd: [f64; OUTPUTS]) -> f64 {
    let (m, n) = (layout.inputs, layout.neurons);
    let mut e = ErrorSums::default();
    for d in driven {
        let mut y_prev = previous_target(&d.targets, d.split);
        let mut y = [0.0f32; OUTPUTS];
        for r in d.split..d.targets.len() {
            let x = &d.states[(r - washout) * n..(r - washout + 1) * n];
            kernel::readout(
                kernel::ReadoutBlocks {
                    inputs: &readout.w_u,
                    state: &readout.w_x,
                    feedback: &readout.w_y,
                    bias: &readout.w_b,
                },
                &d.z[r * m..(r + 1) * m],
                x,
                &y_prev,
                &mut y,
            );
            e.add(&y, &d.targets[r]);
            y_prev = y;
        }
    }
    e.nrmse(sd)
}

/// Least-squares fit of the targets on `[u_channels; 1]` over the training rows (tiny ridge),
/// judged on the validation rows.
fn input_baseline(
    driven: &[Driven],
    inputs: usize,
    washout: usize,
    name: &str,
    channels: &[usize],
    sd: [f64; OUTPUTS],
) -> InputBaseline {
    let f = channels.len() + 1;
    let mut a = DMatrix::<f64>::zeros(f, f);
    let mut b = DMatrix::<f64>::zeros(f, OUTPUTS);
    let mut rows = 0usize;
    let feature = |z: &[f32], r: usize| -> DVector<f64> {
        DVector::from_iterator(f, channels.iter().map(|&c| f64::from(z[r * inputs + c])).chain([1.0]))
    };
    for d in driven {
        for r in washout..d.split {
            let v = feature(&d.z, r);
            a.ger(1.0, &v, &v, 1.0);
            for o in 0..OUTPUTS {
                for (k, &vk) in v.iter().enumerate() {
                    b[(k, o)] += vk * f64::from(d.targets[r][o]);
                }
            }
            rows += 1;
        }
    }
    let w = solve(&a, &b, rows, 1e-6).unwrap_or_else(|_| DMatrix::zeros(f, OUTPUTS));
    let mut e = ErrorSums::default();
    for d in driven {
        for r in d.split..d.targets.len() {
            let v = feature(&d.z, r);
            let y: Vec<f32> = (0..OUTPUTS).map(|o| v.dot(&w.column(o)) as f32).collect();
            e.add(&y, &d.targets[r]);
        }
    }
    InputBaseline {
        name: name.to_owned(),
        channels: channels.to_vec(),
        nrmse_validation: e.nrmse(sd),
        coefficients: (0..OUTPUTS).map(|o| w.column(o).iter().copied().collect()).collect(),
    }
}

/// Trains module `kind` on `sequences` (see the module docs for every step).
///
/// `def` is the reservoir definition without its scale; `options_text` is prepended to the
/// options recorded in the blob; `extra_baselines` are further input subsets to fit linearly
/// for comparison (e.g. the S&CM's speed inputs).
pub fn fit(
    kind: ModuleKind,
    def: &ReservoirDef,
    sequences: &[Sequence],
    options: &TrainOptions,
    options_text: &str,
    extra_baselines: &[(&str, Vec<usize>)],
    progress: &Progress,
) -> Result<Trained, ToolError> {
    options.check()?;
    let kinds = channel_kinds(kind);
    if options.input_map != InputMap::Linear && kinds.iter().any(|k| *k != ChannelKind::Distance) {
        return Err(ToolError::Options(format!(
            "--input-map maps distance readings; module {kind} reads other inputs"
        )));
    }
    let m = kinds.len();
    if def.inputs as usize != m {
        return Err(ToolError::Options(format!("module {kind} has {m} inputs, the definition {}", def.inputs)));
    }
    for (k, s) in sequences.iter().enumerate() {
        if s.inputs.len() != s.len() * m {
            return Err(ToolError::Options(format!(
                "sequence {k}: {} input values for {} rows",
                s.inputs.len(),
                s.len()
            )));
        }
        let split = split_point(s.len(), options.validation_fraction);
        // Saturating: a washout near usize::MAX is "too few rows", not an overflow.
        if split < options.washout.saturating_add(10) || split == s.len() {
            return Err(ToolError::DatasetContent {
                what: format!("{kind} sequence {k}"),
                message: format!(
                    "{} rows are too few for a washout of {} and a validation fraction of {} \
                     (need ≥ 10 training rows after the washout and ≥ 1 held-out row)",
                    s.len(),
                    options.washout,
                    options.validation_fraction
                ),
            });
        }
    }
    if sequences.is_empty() {
        return Err(ToolError::DatasetContent { what: kind.to_string(), message: "no sequences".into() });
    }

    let mut timings = Vec::new();
    let mut clock = std::time::Instant::now();
    let mut lap = |name: &'static str, timings: &mut Vec<(&'static str, f64)>| {
        timings.push((name, clock.elapsed().as_secs_f64()));
        clock = std::time::Instant::now();
    };
    let spinner = progress.spinner(&format!("{kind}: spectral radius of {} neurons", def.neurons));
    let (def, rho) = spectral::with_scale(def)?;
    spinner.finish_and_clear();
    lap("eigensolver", &mut timings);
    let normaliser = statistics(sequences, &kinds, options.deviation_floor, options.clip, options.input_map)?;
    let weights = Arc::new(RecurrentWeights::materialise(&def));
    let n = def.neurons as usize;
    let noisy = options.input_noise > 0.0;

    let total_rows: usize = sequences
        .iter()
        .map(|s| s.len() + if noisy { split_point(s.len(), options.validation_fraction) } else { 0 })
        .sum();
    let bar = progress.bar(total_rows as u64, &format!("{kind}: driving the reservoir"));
    let driven: Vec<Driven> = sequences
        .par_iter()
        .enumerate()
        .map(|(s_idx, s)| {
            let mut reservoir = DynReservoir::with_weights(&def, weights.clone());
            let mut z = vec![0.0f32; s.inputs.len()];
            for (raw, out) in s.inputs.chunks_exact(m).zip(z.chunks_exact_mut(m)) {
                // Raw values were validated finite when the dataset was read.
                let _ = normaliser.apply(raw, out);
            }
            let split = split_point(s.len(), options.validation_fraction);
            let states = drive(&mut reservoir, &z, m, options.washout, s.len(), &bar);
            let (z_noisy, states_noisy) = if noisy {
                let mut zn = z.clone();
                for (r, row) in zn.chunks_exact_mut(m).enumerate() {
                    for (c, v) in row.iter_mut().enumerate() {
                        *v += options.input_noise * noise(options.noise_seed, INPUT_NOISE, s_idx, r, c);
                    }
                }
                let st = drive(&mut reservoir, &zn, m, options.washout, split, &bar);
                (Some(zn), Some(st))
            } else {
                (None, None)
            };
            Driven { z, z_noisy, states, states_noisy, targets: s.targets.clone(), split }
        })
        .collect();
    bar.finish_and_clear();
    lap("reservoir", &mut timings);

    let layout = Layout { inputs: m, neurons: n, direct: options.direct_inputs };
    let after_washout: Vec<[f32; OUTPUTS]> =
        driven.iter().flat_map(|d| d.targets[options.washout..].iter().copied()).collect();
    let sd = target_deviation(&after_washout);
    let train_rows: usize = driven.iter().map(|d| d.split - options.washout).sum();
    let bar = progress.bar(train_rows as u64, &format!("{kind}: accumulating MᵀM ({} features)", layout.width()));
    let (a, b, rows) = accumulate(&driven, layout, options, &bar);
    bar.finish_and_clear();
    lap("accumulation", &mut timings);

    let bar = progress.bar(options.ridges.len() as u64, &format!("{kind}: ridge candidates"));
    let solved: Vec<Result<(RidgeCandidate, DynReadout), ToolError>> = options
        .ridges
        .par_iter()
        .map(|&ridge| {
            let w = solve(&a, &b, rows, ridge)?;
            let readout = layout.readout(&w);
            let candidate = RidgeCandidate {
                ridge,
                nrmse_validation: forced_nrmse(&driven, &readout, layout, options.washout, false, sd),
                nrmse_free_run: free_run_nrmse(&driven, &readout, layout, options.washout, sd),
            };
            bar.inc(1);
            Ok((candidate, readout))
        })
        .collect();
    bar.finish_and_clear();
    let solved: Vec<(RidgeCandidate, DynReadout)> = solved.into_iter().collect::<Result<_, _>>()?;
    let best = solved
        .iter()
        .enumerate()
        .min_by(|(_, (x, _)), (_, (y, _))| x.nrmse_free_run.total_cmp(&y.nrmse_free_run))
        .map(|(k, _)| k)
        .unwrap_or(0);
    let candidates: Vec<RidgeCandidate> = solved.iter().map(|(c, _)| *c).collect();
    let (chosen, readout) =
        solved.into_iter().nth(best).ok_or_else(|| ToolError::Solve("no ridge candidate".into()))?;
    lap("solves", &mut timings);
    let nrmse_train = forced_nrmse(&driven, &readout, layout, options.washout, true, sd);

    let all: Vec<usize> = (0..m).collect();
    let mut baselines = vec![input_baseline(&driven, m, options.washout, "inputs", &all, sd)];
    for (name, channels) in extra_baselines {
        baselines.push(input_baseline(&driven, m, options.washout, name, channels, sd));
    }

    let report = TrainReport {
        raw_spectral_radius: rho,
        scale: def.scale,
        samples_train: rows,
        samples_validation: driven.iter().map(|d| d.targets.len() - d.split).sum(),
        target_deviation: sd,
        candidates,
        ridge: chosen.ridge,
        nrmse_train,
        nrmse_validation: chosen.nrmse_validation,
        nrmse_free_run: chosen.nrmse_free_run,
        baselines,
        timings,
    };
    let mut text = String::new();
    for part in [options_text.trim(), &describe_reservoir(&def, rho), &options.describe()] {
        if !part.is_empty() {
            if !text.is_empty() {
                text.push(' ');
            }
            text.push_str(part);
        }
    }
    text.push_str(&format!(" target_sd={:.6},{:.6}", sd[0], sd[1]));
    for bl in &report.baselines {
        text.push_str(&format!(" baseline_{}_nrmse={:.4}", bl.name, bl.nrmse_validation));
    }
    let record = TrainingRecord {
        samples: rows as u32,
        washout: options.washout as u32,
        ridge: chosen.ridge as f32,
        nrmse_train: finite_f32(nrmse_train),
        nrmse_validation: finite_f32(chosen.nrmse_validation),
        nrmse_free_run: finite_f32(chosen.nrmse_free_run),
        options: text,
    };
    let esn = DynEsn::from_parts(kind, normaliser, DynReservoir::with_weights(&def, weights), readout, record)?;
    Ok(Trained { esn, report })
}

/// A figure as f32 for the blob (which must hold finite values): infinities become `f32::MAX`.
fn finite_f32(v: f64) -> f32 {
    if v.is_finite() {
        v as f32
    } else {
        f32::MAX
    }
}

fn describe_reservoir(def: &ReservoirDef, rho: f64) -> String {
    let scheme = match def.scheme {
        WeightScheme::NormalF32 => Scheme::NormalF32.name(),
        WeightScheme::UniformQ15 => Scheme::UniformQ15.name(),
    };
    format!(
        "neurons={} leak={} spectral_radius={} connection_fraction={} scheme={scheme} seed={} raw_radius={rho:.6}",
        def.neurons, def.leak_rate, def.spectral_radius, def.connection_fraction, def.seed
    )
}

/// The sequence of a single-module dataset: OA reads the distances, GS the camera; targets are
/// the teacher's speeds / 300.
pub fn module_sequence(kind: ModuleKind, data: &crate::dataset::Dataset) -> Result<Sequence, ToolError> {
    let mut s = Sequence::default();
    for sample in &data.samples {
        match kind {
            ModuleKind::ObstacleAvoidance => s.inputs.extend_from_slice(&sample.distances),
            ModuleKind::GoalSeeking => s.inputs.extend_from_slice(&sample.camera),
            ModuleKind::SwitchCombination => {
                return Err(ToolError::Options("the S&CM is trained on the Fig. 7 construction (train scm)".into()))
            }
        }
        s.targets.push(sample.speeds_unit());
    }
    Ok(s)
}

/// Trains an OA or GS module on one demonstration.
pub fn train_module(
    kind: ModuleKind,
    data: &crate::dataset::Dataset,
    reservoir: &ReservoirOverrides,
    options: &TrainOptions,
    progress: &Progress,
) -> Result<Trained, ToolError> {
    let def = reservoir.definition(kind)?;
    let sequence = module_sequence(kind, data)?;
    fit(kind, &def, &[sequence], options, &format!("module={kind}"), &[], progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `rows × cols` f32 values widened to f64, of mixed signs and magnitudes (1e-3 to 1e3).
    fn widened_f32(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |r, c| {
            let scale = 10f32.powi((mix64(seed ^ (r * 131 + c) as u64) % 7) as i32 - 3);
            f64::from(normal_f32(mix64(seed.wrapping_mul(7919) ^ (r * 977 + c) as u64)) * scale)
        })
    }

    /// [`add_products`] written out: `MᵀM`'s products summed in row order from 0, then added to
    /// the entry; `MᵀT`'s summed in row order onto the entry. `fused` sums with `mul_add`.
    fn in_order(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        chunk: &DMatrix<f64>,
        target: &DMatrix<f64>,
        fused: bool,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let step = |s: f64, x: f64, y: f64| if fused { x.mul_add(y, s) } else { s + x * y };
        let rows = chunk.nrows();
        let a = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
            a[(i, j)] + (0..rows).fold(0.0, |s, k| step(s, chunk[(k, i)], chunk[(k, j)]))
        });
        let b = DMatrix::from_fn(b.nrows(), b.ncols(), |i, o| {
            (0..rows).fold(b[(i, o)], |s, k| step(s, chunk[(k, i)], target[(k, o)]))
        });
        (a, b)
    }

    fn bits(m: &DMatrix<f64>) -> Vec<u64> {
        m.iter().map(|v| v.to_bits()).collect()
    }

    /// The Gram sums are the in-order sums bit for bit, whichever kernel `matrixmultiply` picked
    /// on this machine, and fused multiply-adds would not change them. A chunk longer than
    /// `matrixmultiply`'s block, or inputs that are not widened f32, would break this.
    #[test]
    fn gram_products_are_the_in_order_sums_on_any_kernel() {
        let features = 41;
        for (rows, seed) in [(CHUNK, 1), (100, 2), (CHUNK - 1, 3), (7, 4)] {
            // A previous chunk's sums, so the entries are not round numbers.
            let mut a = DMatrix::zeros(features, features);
            let mut b = DMatrix::zeros(features, OUTPUTS);
            add_products(
                &mut a,
                &mut b,
                &widened_f32(CHUNK, features, seed + 100),
                &widened_f32(CHUNK, OUTPUTS, seed + 200),
            );
            let (chunk, target) = (widened_f32(rows, features, seed), widened_f32(rows, OUTPUTS, seed + 300));
            let (plain_a, plain_b) = in_order(&a, &b, &chunk, &target, false);
            let (fused_a, fused_b) = in_order(&a, &b, &chunk, &target, true);
            add_products(&mut a, &mut b, &chunk, &target);
            assert_eq!(bits(&plain_a), bits(&fused_a), "{rows} rows: fused and plain sums differ");
            assert_eq!(bits(&plain_b), bits(&fused_b), "{rows} rows: fused and plain sums differ");
            assert_eq!(bits(&a), bits(&plain_a), "{rows} rows: MᵀM is not the in-order sum");
            assert_eq!(bits(&b), bits(&plain_b), "{rows} rows: MᵀT is not the in-order sum");
        }
    }
}
