//! Run-time-sized ESNs on the host: [`DynReservoir`], [`DynEsn`] and the Fig. 6 [`DynHierarchy`].
//!
//! The core's [`modrc_core::Esn`] fixes its sizes at compile time; the tools choose them on the
//! command line. These types own `Vec`s (paper-size matrices are materialised on the heap) and do
//! their arithmetic **only** through [`modrc_core::kernel`] and
//! [`modrc_core::normalise::normalise_into`], in the same order as the core's typed code, so on the
//! same blob and inputs they give the same bits as `Esn<I, N, O, W>` (tested below for both weight
//! schemes and for the hierarchy). Both implement [`Controller`], so a learned module or the
//! learned hierarchy can drive the simulator in closed loop.

use std::sync::Arc;

use modrc_core::blob::{self, BlobError, BlobView, ModuleParts, TrainingInfo};
use modrc_core::controller::{ControlError, Controller, Observation, WheelSpeeds, CAMERA_BLOCKS, DISTANCE_SENSORS};
use modrc_core::hierarchy::{scm_input, HierarchyOutputs, SCM_INPUTS};
use modrc_core::kernel;
use modrc_core::normalise::{self, check_finite, unit_to_speed, InputError, InputMap};
use modrc_core::rng::RowLcg;
use modrc_core::{ModuleKind, ReservoirDef, WeightScheme};
use rayon::prelude::*;

use crate::dispatch;
use crate::error::ToolError;

/// The recurrent weights of one definition, materialised once and shared between clones.
#[derive(Debug)]
pub enum RecurrentWeights {
    /// [`WeightScheme::NormalF32`]: raw weights in the core's panel layout
    /// ([`kernel::panels`], [`kernel::panel_index`]).
    DenseF32 {
        /// The raw weights.
        weights: Vec<f32>,
    },
    /// [`WeightScheme::UniformQ15`]: Q15 weights, row-major (`rows[i·stride + j] = W_ij`), each
    /// row padded with zeros to `stride`, a multiple of [`kernel::Q15_PAIR_CHUNK`], so the pair
    /// kernel takes no scalar tail (the zeros add nothing to the exact sums).
    DenseQ15 {
        /// The raw Q15 weights.
        rows: Vec<i16>,
        /// Entries per stored row (`n` rounded up to [`kernel::Q15_PAIR_CHUNK`]).
        stride: usize,
    },
}

impl RecurrentWeights {
    /// Materialises the recurrent weights of `def` (in parallel over columns / rows).
    pub fn materialise(def: &ReservoirDef) -> Self {
        let n = def.neurons as usize;
        match def.scheme {
            WeightScheme::NormalF32 => {
                let mut weights = vec![0.0f32; n * n];
                let mut panels = Vec::new();
                let mut rest = &mut weights[..];
                for (first, height) in kernel::panels(n) {
                    let (panel, next) = rest.split_at_mut(height * n);
                    panels.push((first, height, panel));
                    rest = next;
                }
                panels.into_par_iter().for_each(|(first, height, panel)| {
                    for (j, column) in panel.chunks_exact_mut(height).enumerate() {
                        for (r, w) in column.iter_mut().enumerate() {
                            *w = def.recurrent_raw((first + r) as u32, j as u32);
                        }
                    }
                });
                Self::DenseF32 { weights }
            }
            WeightScheme::UniformQ15 => {
                let stride = n.next_multiple_of(kernel::Q15_PAIR_CHUNK);
                let mut rows = vec![0i16; n * stride];
                rows.par_chunks_mut(stride.max(1)).enumerate().for_each(|(i, row)| {
                    let mut lcg = RowLcg::for_row(def.seed, i as u32);
                    for pair in row[..n].chunks_mut(2) {
                        let w = lcg.next_pair();
                        for (k, slot) in pair.iter_mut().enumerate() {
                            *slot = (w >> (16 * k)) as u16 as i16;
                        }
                    }
                });
                Self::DenseQ15 { rows, stride }
            }
        }
    }

    /// The raw weight `W_ij` as a plain number (Q15 weights divided by 32768), as
    /// [`ReservoirDef::recurrent_value`] defines it.
    pub fn value(&self, n: usize, row: usize, column: usize) -> f32 {
        match self {
            Self::DenseF32 { weights } => kernel::panel_index(n, row, column).map_or(0.0, |k| weights[k]),
            Self::DenseQ15 { rows, stride } => f32::from(rows[row * stride + column]) / 32_768.0,
        }
    }
}

/// A reservoir of run-time size: eq. (3) through the core's kernels.
#[derive(Clone, Debug)]
pub struct DynReservoir {
    def: ReservoirDef,
    weights: Arc<RecurrentWeights>,
    /// `c_ij·v` in the panel layout of [`kernel::add_input_panels_and_bias`].
    input_weights: Vec<f32>,
    bias: Vec<f32>,
    state: Vec<f32>,
    pre: Vec<f32>,
    quantised: Vec<i16>,
}

impl DynReservoir {
    /// A reservoir at rest built from a validated definition (weights materialised here).
    pub fn new(def: &ReservoirDef) -> Result<Self, ToolError> {
        def.validate()?;
        Ok(Self::with_weights(def, Arc::new(RecurrentWeights::materialise(def))))
    }

    /// A reservoir at rest sharing already-materialised weights of `def`.
    pub fn with_weights(def: &ReservoirDef, weights: Arc<RecurrentWeights>) -> Self {
        let n = def.neurons as usize;
        let input_weights = kernel::input_weight_panels(def).collect();
        let bias = (0..n).map(|i| def.bias_weight(i as u32)).collect();
        // The Q15 product reads the quantised states over a whole padded row (the tail stays 0).
        let quantised = vec![0; if let RecurrentWeights::DenseQ15 { stride, .. } = &*weights { *stride } else { 0 }];
        Self { def: *def, weights, input_weights, bias, state: vec![0.0; n], pre: vec![0.0; n], quantised }
    }

    /// The definition.
    pub fn definition(&self) -> &ReservoirDef {
        &self.def
    }

    /// The shared recurrent weights.
    pub fn weights(&self) -> &Arc<RecurrentWeights> {
        &self.weights
    }

    /// The bias weights.
    pub fn bias(&self) -> &[f32] {
        &self.bias
    }

    /// The state `x[k]`.
    pub fn state(&self) -> &[f32] {
        &self.state
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.state.fill(0.0);
    }

    /// One step of eq. (3) with normalised input `u` (length `I`, finite).
    pub fn update(&mut self, u: &[f32]) {
        debug_assert_eq!(u.len(), self.def.inputs as usize);
        match &*self.weights {
            RecurrentWeights::DenseF32 { weights } => {
                dispatch::dense_f32_product(weights, self.def.scale, &self.state, &mut self.pre)
            }
            RecurrentWeights::DenseQ15 { rows, .. } => {
                dispatch::dense_q15_product(rows, self.def.scale, &self.state, &mut self.quantised, &mut self.pre)
            }
        }
        dispatch::add_input_panels_and_bias(&self.input_weights, &self.bias, u, &mut self.pre);
        dispatch::leaky_update(self.def.leak_rate, &self.pre, &mut self.state);
    }
}

/// Readout weights of run-time size, each block row-major per output (eq. 2, features of eq. 4).
#[derive(Clone, Debug, PartialEq)]
pub struct DynReadout {
    /// Weights on the inputs, `O × I`.
    pub w_u: Vec<f32>,
    /// Weights on the states, `O × N`.
    pub w_x: Vec<f32>,
    /// Weights on the previous outputs, `O × O`.
    pub w_y: Vec<f32>,
    /// Bias, `O`.
    pub w_b: Vec<f32>,
}

impl DynReadout {
    /// The all-zero readout for the given sizes.
    pub fn zero(inputs: usize, neurons: usize, outputs: usize) -> Self {
        Self {
            w_u: vec![0.0; outputs * inputs],
            w_x: vec![0.0; outputs * neurons],
            w_y: vec![0.0; outputs * outputs],
            w_b: vec![0.0; outputs],
        }
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.w_b.len()
    }

    /// Eq. (2) into `y` (length `O`).
    pub fn output(&self, u: &[f32], x: &[f32], y_prev: &[f32], y: &mut [f32]) {
        let blocks =
            kernel::ReadoutBlocks { inputs: &self.w_u, state: &self.w_x, feedback: &self.w_y, bias: &self.w_b };
        kernel::readout(blocks, u, x, y_prev, y);
    }
}

/// Normalisation statistics of run-time size (eq. 5).
#[derive(Clone, Debug, PartialEq)]
pub struct DynZScore {
    /// Mean per channel.
    pub mean: Vec<f32>,
    /// Standard deviation per channel (floored, positive).
    pub deviation: Vec<f32>,
    /// Bound on `|z|`.
    pub clip: f32,
    /// The map of each raw value before eq. (5).
    pub map: InputMap,
}

impl DynZScore {
    /// Validated statistics.
    pub fn new(mean: Vec<f32>, deviation: Vec<f32>, clip: f32) -> Result<Self, ToolError> {
        if mean.len() != deviation.len() {
            return Err(ToolError::Options(format!(
                "normalisation: {} means but {} deviations",
                mean.len(),
                deviation.len()
            )));
        }
        normalise::validate(&mean, &deviation, clip).map_err(|e| ToolError::Options(format!("normalisation: {e}")))?;
        Ok(Self { mean, deviation, clip, map: InputMap::Linear })
    }

    /// The same statistics of values mapped by `map` first.
    pub fn with_map(self, map: InputMap) -> Result<Self, ToolError> {
        map.validate().map_err(|e| ToolError::Options(format!("normalisation: {e}")))?;
        Ok(Self { map, ..self })
    }

    /// The map, then eq. (5), into `z`; rejects non-finite input.
    pub fn apply(&self, raw: &[f32], z: &mut [f32]) -> Result<(), InputError> {
        normalise::normalise_into(&self.mean, &self.deviation, self.clip, self.map, raw, z)
    }
}

/// How a module was trained, owned (the blob's [`TrainingInfo`] borrows).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrainingRecord {
    /// Training samples after the washout.
    pub samples: u32,
    /// Samples discarded at the start of each sequence.
    pub washout: u32,
    /// The ridge regularisation chosen.
    pub ridge: f32,
    /// Teacher-forced NRMSE on the training rows.
    pub nrmse_train: f32,
    /// Teacher-forced NRMSE on the held-out rows.
    pub nrmse_validation: f32,
    /// Free-run NRMSE on the held-out rows.
    pub nrmse_free_run: f32,
    /// The training options, `key=value` pairs separated by spaces.
    pub options: String,
}

impl TrainingRecord {
    /// The borrowed form the blob stores.
    pub fn info(&self) -> TrainingInfo<'_> {
        TrainingInfo {
            samples: self.samples,
            washout: self.washout,
            ridge: self.ridge,
            nrmse_train: self.nrmse_train,
            nrmse_validation: self.nrmse_validation,
            nrmse_free_run: self.nrmse_free_run,
            options: &self.options,
        }
    }

    /// The value of option `key` in [`Self::options`], if present.
    pub fn option(&self, key: &str) -> Option<&str> {
        option_value(&self.options, key)
    }
}

/// The value of `key` in a space-separated `key=value` list.
pub fn option_value<'a>(options: &'a str, key: &str) -> Option<&'a str> {
    options.split_whitespace().find_map(|kv| kv.strip_prefix(key)?.strip_prefix('='))
}

/// One trained module of run-time size: normalisation → reservoir → readout, bit-identical to
/// the core's [`modrc_core::Esn`] on the same blob.
#[derive(Clone, Debug)]
pub struct DynEsn {
    kind: ModuleKind,
    normaliser: DynZScore,
    reservoir: DynReservoir,
    readout: DynReadout,
    previous: Vec<f32>,
    input: Vec<f32>,
    output: Vec<f32>,
    training: TrainingRecord,
}

impl DynEsn {
    /// Assembles a module, checking that the sizes of the parts agree.
    pub fn from_parts(
        kind: ModuleKind,
        normaliser: DynZScore,
        reservoir: DynReservoir,
        readout: DynReadout,
        training: TrainingRecord,
    ) -> Result<Self, ToolError> {
        let (i, n) = (reservoir.def.inputs as usize, reservoir.def.neurons as usize);
        let o = readout.outputs();
        let shapes = [
            ("mean", normaliser.mean.len(), i),
            ("w_u", readout.w_u.len(), o * i),
            ("w_x", readout.w_x.len(), o * n),
            ("w_y", readout.w_y.len(), o * o),
        ];
        for (what, found, expected) in shapes {
            if found != expected {
                return Err(ToolError::Options(format!(
                    "module parts: {what} has {found} values, expected {expected}"
                )));
            }
        }
        if o == 0 {
            return Err(ToolError::Options("module parts: no outputs".into()));
        }
        Ok(Self {
            kind,
            normaliser,
            reservoir,
            readout,
            previous: vec![0.0; o],
            input: vec![0.0; i],
            output: vec![0.0; o],
            training,
        })
    }

    /// Decodes and validates a blob (any module).
    pub fn from_blob(bytes: &[u8]) -> Result<Self, BlobError> {
        let view = BlobView::parse(bytes)?;
        Ok(Self::from_view(&view))
    }

    /// Decodes a blob that must hold module `kind`.
    pub fn from_blob_kind(bytes: &[u8], kind: ModuleKind) -> Result<Self, BlobError> {
        let view = BlobView::parse(bytes)?;
        if view.kind() != kind {
            return Err(BlobError::WrongModule { expected: kind, found: view.kind() });
        }
        Ok(Self::from_view(&view))
    }

    /// A module from a validated blob view.
    pub fn from_view(view: &BlobView<'_>) -> Self {
        let def = *view.definition();
        let t = view.training();
        let training = TrainingRecord {
            samples: t.samples,
            washout: t.washout,
            ridge: t.ridge,
            nrmse_train: t.nrmse_train,
            nrmse_validation: t.nrmse_validation,
            nrmse_free_run: t.nrmse_free_run,
            options: t.options.to_owned(),
        };
        let normaliser = DynZScore {
            mean: view.mean().collect(),
            deviation: view.deviation().collect(),
            clip: view.clip(),
            map: view.input_map(),
        };
        let readout = DynReadout {
            w_u: view.w_u().collect(),
            w_x: view.w_x().collect(),
            w_y: view.w_y().collect(),
            w_b: view.w_b().collect(),
        };
        let o = view.outputs();
        Self {
            kind: view.kind(),
            normaliser,
            reservoir: DynReservoir::with_weights(&def, Arc::new(RecurrentWeights::materialise(&def))),
            readout,
            previous: vec![0.0; o],
            input: vec![0.0; def.inputs as usize],
            output: vec![0.0; o],
            training,
        }
    }

    /// Encodes the module as the core's postcard weight blob.
    pub fn to_blob(&self) -> Vec<u8> {
        let d = self.reservoir.def;
        let parts = ModuleParts {
            kind: self.kind,
            outputs: self.readout.outputs() as u32,
            definition: d,
            mean: &self.normaliser.mean,
            deviation: &self.normaliser.deviation,
            clip: self.normaliser.clip,
            input_map: self.normaliser.map,
            w_u: &self.readout.w_u,
            w_x: &self.readout.w_x,
            w_y: &self.readout.w_y,
            w_b: &self.readout.w_b,
            training: self.training.info(),
        };
        let mut buf = vec![
            0u8;
            blob::encoded_len_bound(
                d.inputs as usize,
                d.neurons as usize,
                self.readout.outputs(),
                self.training.options.len()
            )
        ];
        // The bound covers every field, so encoding cannot run out of room.
        let len = blob::encode(&parts, &mut buf).unwrap_or(0);
        buf.truncate(len);
        buf
    }

    /// Which module this is.
    pub fn kind(&self) -> ModuleKind {
        self.kind
    }

    /// The same module with its recorded training options replaced.
    pub fn with_options(mut self, options: String) -> Self {
        self.training.options = options;
        self
    }

    /// The reservoir definition.
    pub fn definition(&self) -> &ReservoirDef {
        &self.reservoir.def
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.reservoir.def.inputs as usize
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.readout.outputs()
    }

    /// The reservoir (its state is what Fig. 9a plots).
    pub fn reservoir(&self) -> &DynReservoir {
        &self.reservoir
    }

    /// The normalisation statistics.
    pub fn normaliser(&self) -> &DynZScore {
        &self.normaliser
    }

    /// The readout.
    pub fn readout(&self) -> &DynReadout {
        &self.readout
    }

    /// How the module was trained.
    pub fn training(&self) -> &TrainingRecord {
        &self.training
    }

    /// The last output `y[k]` (normalised unit).
    pub fn previous_output(&self) -> &[f32] {
        &self.previous
    }

    /// The last normalised input.
    pub fn last_input(&self) -> &[f32] {
        &self.input
    }

    /// Back to rest: `x = 0`, `y = 0`.
    pub fn reset(&mut self) {
        self.reservoir.reset();
        self.previous.fill(0.0);
        self.input.fill(0.0);
    }

    /// One closed-loop step on raw inputs (length `I`): eq. (5), (3), (2); the output is fed back.
    pub fn step(&mut self, raw: &[f32]) -> Result<&[f32], InputError> {
        check_finite(raw)?;
        let mut u = std::mem::take(&mut self.input);
        let result = self.normaliser.apply(raw, &mut u);
        self.input = u;
        result?;
        self.reservoir.update(&self.input);
        self.readout.output(&self.input, &self.reservoir.state, &self.previous, &mut self.output);
        self.previous.copy_from_slice(&self.output);
        Ok(&self.output)
    }

    /// One step on raw inputs with the previous output forced to `y_prev` (teacher forcing).
    pub fn step_forced(&mut self, raw: &[f32], y_prev: &[f32]) -> Result<&[f32], InputError> {
        check_finite(raw)?;
        let o = self.previous.len();
        self.previous.copy_from_slice(&y_prev[..o]);
        self.step(raw)
    }
}

impl DynEsn {
    fn step_observation(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        let input: &[f32] = match self.kind {
            ModuleKind::GoalSeeking => {
                observation.check_camera()?;
                &observation.camera
            }
            _ => &observation.distances,
        };
        let y = self.step(input)?;
        Ok(WheelSpeeds::new(unit_to_speed(y[0]), unit_to_speed(y.get(1).copied().unwrap_or(0.0))))
    }
}

/// A single learned OA or GS module used alone as a controller (Fig. 5): OA reads the
/// distances, GS the camera; outputs × 300 drive the wheels.
#[derive(Clone, Debug)]
pub struct DynModuleController {
    esn: DynEsn,
}

impl DynModuleController {
    /// Wraps an OA or GS module with 8 inputs and 2 outputs.
    pub fn new(esn: DynEsn) -> Result<Self, ToolError> {
        if esn.kind() == ModuleKind::SwitchCombination || esn.inputs() != esn.kind().inputs() || esn.outputs() != 2 {
            return Err(ToolError::Options(format!(
                "a module controller needs an OA or GS module with 8 inputs and 2 outputs, got {} with {} inputs",
                esn.kind(),
                esn.inputs()
            )));
        }
        Ok(Self { esn })
    }

    /// The module.
    pub fn esn(&self) -> &DynEsn {
        &self.esn
    }
}

impl Controller for DynModuleController {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        self.esn.step_observation(observation)
    }

    fn reset(&mut self) {
        self.esn.reset();
    }
}

/// The learned hierarchy of Fig. 6 with run-time sizes: OA and GS in the first layer, the S&CM
/// in the second, stepped exactly like the core's [`modrc_core::Hierarchy`].
#[derive(Clone, Debug)]
pub struct DynHierarchy {
    /// Obstacle avoidance (first layer).
    pub oa: DynEsn,
    /// Goal seeking (first layer).
    pub gs: DynEsn,
    /// Switch and combination mechanism (second layer).
    pub scm: DynEsn,
}

impl DynHierarchy {
    /// Assembles the hierarchy, checking each module's kind and shape.
    pub fn new(oa: DynEsn, gs: DynEsn, scm: DynEsn) -> Result<Self, ToolError> {
        let checks = [
            (&oa, ModuleKind::ObstacleAvoidance, DISTANCE_SENSORS),
            (&gs, ModuleKind::GoalSeeking, CAMERA_BLOCKS),
            (&scm, ModuleKind::SwitchCombination, SCM_INPUTS),
        ];
        for (esn, kind, inputs) in checks {
            if esn.kind() != kind {
                return Err(ToolError::Options(format!("hierarchy: the {kind} slot holds module {}", esn.kind())));
            }
            if esn.inputs() != inputs || esn.outputs() != 2 {
                return Err(ToolError::Options(format!(
                    "hierarchy: module {kind} has {} inputs and {} outputs, expected {inputs} and 2",
                    esn.inputs(),
                    esn.outputs()
                )));
            }
        }
        Ok(Self { oa, gs, scm })
    }

    /// One step of all three modules. A non-finite sense is rejected before any module changes.
    pub fn step(&mut self, observation: &Observation) -> Result<HierarchyOutputs, ControlError> {
        observation.check()?;
        let pair = |y: &[f32]| [y[0], y[1]];
        let oa = pair(self.oa.step(&observation.distances)?);
        let gs = pair(self.gs.step(&observation.camera)?);
        let scm = pair(self.scm.step(&scm_input(observation, &oa, &gs))?);
        Ok(HierarchyOutputs { oa, gs, scm })
    }
}

impl Controller for DynHierarchy {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        Ok(self.step(observation)?.wheel_speeds())
    }

    fn reset(&mut self) {
        self.oa.reset();
        self.gs.reset();
        self.scm.reset();
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use modrc_core::recurrent::{SeededF32, SeededQ15};
    use modrc_core::{Esn, Hierarchy};

    /// A small module with arbitrary but fixed weights, as a blob.
    pub(crate) fn small_blob(kind: ModuleKind, def: ReservoirDef, seed: u32) -> Vec<u8> {
        let (i, n) = (def.inputs as usize, def.neurons as usize);
        let wave = |k: usize, s: f32| ((k as f32 * 0.37 + s + seed as f32).sin()) * 0.3;
        let readout = DynReadout {
            w_u: (0..2 * i).map(|k| wave(k, 0.1)).collect(),
            w_x: (0..2 * n).map(|k| wave(k, 1.3)).collect(),
            w_y: vec![0.5, -0.1, 0.05, 0.4],
            w_b: vec![0.02, -0.03],
        };
        let mean = (0..i).map(|k| k as f32 * 3.0).collect();
        let deviation = (0..i).map(|k| 1.0 + k as f32 * 0.5).collect();
        let esn = DynEsn::from_parts(
            kind,
            DynZScore::new(mean, deviation, 5.0).unwrap(),
            DynReservoir::new(&def).unwrap(),
            readout,
            TrainingRecord { options: "test=yes".into(), ..Default::default() },
        )
        .unwrap();
        esn.to_blob()
    }

    fn inputs(k: usize, i: usize) -> Vec<f32> {
        (0..i).map(|j| ((k * 7 + j * 3) % 11) as f32 * 1.7 - 4.0).collect()
    }

    #[test]
    fn bit_identical_to_the_core_esn_in_both_schemes() {
        let f32_def = ReservoirDef { neurons: 20, inputs: 8, scale: 0.21, ..ReservoirDef::paper_oa(3) };
        let q15_def = ReservoirDef { scale: 0.37, ..f32_def.with_q15() };
        let blob_f = small_blob(ModuleKind::ObstacleAvoidance, f32_def, 1);
        let blob_q = small_blob(ModuleKind::ObstacleAvoidance, q15_def, 2);
        let mut core_f = Esn::<8, 20, 2, SeededF32<20>>::from_blob(&blob_f, ModuleKind::ObstacleAvoidance).unwrap();
        let mut core_q = Esn::<8, 20, 2, SeededQ15<20>>::from_blob(&blob_q, ModuleKind::ObstacleAvoidance).unwrap();
        let mut dyn_f = DynEsn::from_blob(&blob_f).unwrap();
        let mut dyn_q = DynEsn::from_blob(&blob_q).unwrap();
        for k in 0..200 {
            let raw: [f32; 8] = inputs(k, 8).try_into().unwrap();
            let a = core_f.step(&raw).unwrap();
            let b = dyn_f.step(&raw).unwrap();
            assert_eq!(a.map(f32::to_bits).to_vec(), b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "f32 step {k}");
            let a = core_q.step(&raw).unwrap();
            let b = dyn_q.step(&raw).unwrap();
            assert_eq!(a.map(f32::to_bits).to_vec(), b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "q15 step {k}");
        }
        let state_bits = |s: &[f32]| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(state_bits(core_f.reservoir().state()), state_bits(dyn_f.reservoir().state()));
        assert_eq!(state_bits(core_q.reservoir().state()), state_bits(dyn_q.reservoir().state()));
        assert!(dyn_f.reservoir().state().iter().any(|&x| x.abs() > 0.01));
    }

    #[test]
    fn a_module_with_an_input_map_keeps_it_in_its_blob_and_the_core_bits() {
        let def = ReservoirDef { neurons: 20, inputs: 8, scale: 0.21, ..ReservoirDef::paper_oa(3) };
        let plain = DynEsn::from_blob(&small_blob(ModuleKind::ObstacleAvoidance, def, 1)).unwrap();
        let map = InputMap::WALL_FOLLOWER_GATE;
        let normaliser = plain.normaliser().clone().with_map(map).unwrap();
        let mapped = DynEsn::from_parts(
            ModuleKind::ObstacleAvoidance,
            normaliser,
            DynReservoir::new(&def).unwrap(),
            plain.readout().clone(),
            TrainingRecord::default(),
        )
        .unwrap();
        let blob = mapped.to_blob();
        assert_eq!(BlobView::parse(&blob).unwrap().input_map(), map);
        let mut core = Esn::<8, 20, 2, SeededF32<20>>::from_blob(&blob, ModuleKind::ObstacleAvoidance).unwrap();
        let (mut host, mut unmapped) = (DynEsn::from_blob(&blob).unwrap(), plain.clone());
        let mut differs = false;
        for k in 0..200 {
            let raw: [f32; 8] = core::array::from_fn(|j| ((k * 37 + j * 11) % 256) as f32);
            let a = core.step(&raw).unwrap().map(f32::to_bits).to_vec();
            let b: Vec<u32> = host.step(&raw).unwrap().iter().map(|v| v.to_bits()).collect();
            assert_eq!(a, b, "step {k}");
            differs |= unmapped.step(&raw).unwrap().iter().map(|v| v.to_bits()).collect::<Vec<_>>() != b;
        }
        assert!(differs, "the map changes what the module sees");
    }

    #[test]
    fn padded_q15_rows_of_an_odd_size_keep_the_core_bits_and_values() {
        let def = ReservoirDef { neurons: 37, inputs: 8, scale: 0.33, ..ReservoirDef::paper_oa(6).with_q15() };
        let RecurrentWeights::DenseQ15 { rows, stride } = RecurrentWeights::materialise(&def) else {
            panic!("a Q15 definition materialises Q15 rows")
        };
        assert_eq!((stride, rows.len()), (64, 37 * 64));
        assert!(rows.chunks_exact(stride).all(|row| row[37..].iter().all(|&w| w == 0)), "zero padding");
        let weights = RecurrentWeights::DenseQ15 { rows, stride };
        for (i, j) in [(0, 0), (5, 36), (36, 35), (36, 36), (17, 1)] {
            assert_eq!(weights.value(37, i, j), def.recurrent_value(i as u32, j as u32), "W_{i},{j}");
        }
        let blob = small_blob(ModuleKind::ObstacleAvoidance, def, 4);
        let mut core = Esn::<8, 37, 2, SeededQ15<37>>::from_blob(&blob, ModuleKind::ObstacleAvoidance).unwrap();
        let mut dynamic = DynEsn::from_blob(&blob).unwrap();
        for k in 0..100 {
            let raw: [f32; 8] = inputs(k, 8).try_into().unwrap();
            let (a, b) = (core.step(&raw).unwrap(), dynamic.step(&raw).unwrap());
            assert_eq!(a.map(f32::to_bits).to_vec(), b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "step {k}");
        }
        assert!(dynamic.reservoir().state().iter().any(|&x| x.abs() > 0.01));
    }

    #[test]
    fn blob_round_trip_and_non_finite_input() {
        let def = ReservoirDef { neurons: 12, inputs: 8, scale: 0.3, ..ReservoirDef::paper_gs(4) };
        let blob = small_blob(ModuleKind::GoalSeeking, def, 3);
        let esn = DynEsn::from_blob(&blob).unwrap();
        assert_eq!(esn.to_blob(), blob);
        assert_eq!(esn.training().option("test"), Some("yes"));
        assert!(matches!(
            DynEsn::from_blob_kind(&blob, ModuleKind::ObstacleAvoidance),
            Err(BlobError::WrongModule { .. })
        ));
        let mut esn = esn;
        let mut raw = [0.0f32; 8];
        esn.step(&raw).unwrap();
        let before = esn.reservoir().state().to_vec();
        raw[3] = f32::NAN;
        assert_eq!(esn.step(&raw).unwrap_err(), InputError::NonFinite { channel: 3 });
        assert_eq!(esn.reservoir().state(), &before[..]);
        // As a controller, a GS module names camera block 3 channel 11, as every controller does.
        let mut gs = DynModuleController::new(esn).unwrap();
        let bad = Observation { distances: [0.0; 8], camera: raw };
        let expected = ControlError::Input(InputError::NonFinite { channel: 11 });
        assert_eq!(gs.control(&bad).unwrap_err(), expected);
    }

    #[test]
    fn hierarchy_bit_identical_to_the_core_hierarchy() {
        let oa_def = ReservoirDef { neurons: 10, inputs: 8, scale: 0.2, ..ReservoirDef::paper_oa(5) };
        let gs_def = ReservoirDef { neurons: 12, inputs: 8, scale: 0.3, ..ReservoirDef::paper_gs(6) };
        let scm_def = ReservoirDef { neurons: 14, inputs: 20, scale: 0.25, ..ReservoirDef::paper_scm(7) };
        let oa = small_blob(ModuleKind::ObstacleAvoidance, oa_def, 1);
        let gs = small_blob(ModuleKind::GoalSeeking, gs_def, 2);
        let scm = small_blob(ModuleKind::SwitchCombination, scm_def, 3);
        let mut core = Hierarchy::new(
            Esn::<8, 10, 2, SeededF32<10>>::from_blob(&oa, ModuleKind::ObstacleAvoidance).unwrap(),
            Esn::<8, 12, 2, SeededF32<12>>::from_blob(&gs, ModuleKind::GoalSeeking).unwrap(),
            Esn::<20, 14, 2, SeededF32<14>>::from_blob(&scm, ModuleKind::SwitchCombination).unwrap(),
        );
        let mut dynamic = DynHierarchy::new(
            DynEsn::from_blob(&oa).unwrap(),
            DynEsn::from_blob(&gs).unwrap(),
            DynEsn::from_blob(&scm).unwrap(),
        )
        .unwrap();
        for k in 0..100 {
            let obs = Observation {
                distances: inputs(k, 8).try_into().unwrap(),
                camera: core::array::from_fn(|j| ((k / 5 + j) % 3 == 0) as u8 as f32),
            };
            let a = core.control(&obs).unwrap();
            let b = dynamic.control(&obs).unwrap();
            assert_eq!((a.left.to_bits(), a.right.to_bits()), (b.left.to_bits(), b.right.to_bits()), "step {k}");
        }
        assert!(DynHierarchy::new(
            DynEsn::from_blob(&gs).unwrap(),
            DynEsn::from_blob(&gs).unwrap(),
            DynEsn::from_blob(&scm).unwrap()
        )
        .is_err());
    }
}
