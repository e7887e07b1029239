//! The reservoir *definition*: a seed plus the paper's hyperparameters (§II, §IV, §V).
//!
//! A definition determines every weight of the reservoir, whatever form stores (or does not store)
//! them: [`ReservoirDef::recurrent_raw`], [`ReservoirDef::input_code`] and
//! [`ReservoirDef::bias_weight`] are the single source of truth that the dense, sparse and seeded
//! forms all read. The spectral-radius `scale` is computed on the host with an eigensolver and
//! stored here; the core only applies it.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::rng::{self, Stream};

/// How the recurrent weights are drawn and in which arithmetic the recurrent product runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum WeightScheme {
    /// The paper's choice: N(0, 1) on each kept connection (kept with probability
    /// `connection_fraction`), f32 weights, f32 products summed in column order.
    NormalF32 = 0,
    /// The microcontroller scheme: fully connected, weights uniform on Q15 (`i16 / 32768`) drawn
    /// from a per-row LCG ([`rng::RowLcg`]), states quantised to Q15 for the product, exact integer
    /// accumulation. Integer math is bit-exact everywhere and maps onto the Cortex-M4's dual
    /// 16-bit multiply-accumulate.
    UniformQ15 = 1,
}

/// Which of the paper's three modules a network is (Fig. 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum ModuleKind {
    /// Obstacle avoidance: 8 distance sensors in, 2 wheel speeds out (§IV-A).
    ObstacleAvoidance = 0,
    /// Goal seeking: 8 camera blocks in, 2 wheel speeds out (§IV-B).
    GoalSeeking = 1,
    /// Switch and combination mechanism: 20 inputs, 2 wheel speeds out (§V).
    SwitchCombination = 2,
}

impl ModuleKind {
    /// Short name used on the command line and in files: `oa`, `gs`, `scm`.
    pub const fn short_name(self) -> &'static str {
        match self {
            Self::ObstacleAvoidance => "oa",
            Self::GoalSeeking => "gs",
            Self::SwitchCombination => "scm",
        }
    }

    /// Number of inputs of the module in the paper's topology.
    pub const fn inputs(self) -> usize {
        match self {
            Self::ObstacleAvoidance => crate::controller::DISTANCE_SENSORS,
            Self::GoalSeeking => crate::controller::CAMERA_BLOCKS,
            Self::SwitchCombination => crate::hierarchy::SCM_INPUTS,
        }
    }
}

impl fmt::Display for ModuleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.short_name())
    }
}

/// Everything that determines a reservoir: seed, sizes and the paper's hyperparameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReservoirDef {
    /// Seed of every random weight.
    pub seed: u64,
    /// Number of neurons `N`.
    pub neurons: u32,
    /// Number of inputs `I`.
    pub inputs: u32,
    /// How the recurrent weights are drawn and multiplied.
    pub scheme: WeightScheme,
    /// Target spectral radius of `W_r^r` (the paper: 0.9).
    pub spectral_radius: f32,
    /// Factor that scales the raw recurrent matrix to `spectral_radius` (host-computed; 0 until then).
    pub scale: f32,
    /// Probability that a recurrent connection exists.
    pub connection_fraction: f32,
    /// Probability that an input weight is zero; otherwise it is `±input_magnitude`.
    pub input_zero_probability: f32,
    /// Magnitude `v` of the non-zero input weights.
    pub input_magnitude: f32,
    /// Value of a bias weight.
    pub bias_value: f32,
    /// Probability that a neuron has the bias weight (else 0).
    pub bias_fraction: f32,
    /// Leak rate `λ` of eq. (3).
    pub leak_rate: f32,
}

/// A definition that cannot describe a reservoir.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum DefinitionError {
    /// A parameter lies outside its range (named).
    OutOfRange(&'static str),
    /// A size does not match the statically sized type it is loaded into.
    SizeMismatch {
        /// Which size.
        dimension: &'static str,
        /// The size of the type.
        expected: u32,
        /// The size in the definition.
        found: u32,
    },
    /// The scheme does not support this setting (e.g. `UniformQ15` is fully connected).
    Unsupported(&'static str),
}

impl fmt::Display for DefinitionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OutOfRange(what) => write!(f, "reservoir definition: {what} is out of range"),
            Self::SizeMismatch { dimension, expected, found } => {
                write!(f, "reservoir definition: {dimension} is {found}, expected {expected}")
            }
            Self::Unsupported(what) => write!(f, "reservoir definition: {what}"),
        }
    }
}

impl core::error::Error for DefinitionError {}

/// Largest neuron count a definition may have (indices are `u16` in the sparse form).
pub const MAX_NEURONS: u32 = 8192;
/// Largest input count a definition may have.
pub const MAX_INPUTS: u32 = 1024;

impl ReservoirDef {
    /// The paper's obstacle-avoidance reservoir (§IV-A): 300 neurons, 8 inputs, CF 0.9,
    /// `W_in` 0 w.p. 0.4 else ±0.1, leak 0.5, spectral radius 0.9, no bias.
    pub const fn paper_oa(seed: u64) -> Self {
        Self {
            seed,
            neurons: 300,
            inputs: ModuleKind::ObstacleAvoidance.inputs() as u32,
            scheme: WeightScheme::NormalF32,
            spectral_radius: 0.9,
            scale: 0.0,
            connection_fraction: 0.9,
            input_zero_probability: 0.4,
            input_magnitude: 0.1,
            bias_value: 0.0,
            bias_fraction: 0.0,
            leak_rate: 0.5,
        }
    }

    /// The paper's goal-seeking reservoir (§IV-B): 800 neurons, 8 inputs, CF 0.8,
    /// `W_in` 0 w.p. 0.5 else ±0.09, leak 0.9, spectral radius 0.9, no bias.
    pub const fn paper_gs(seed: u64) -> Self {
        Self {
            neurons: 800,
            inputs: ModuleKind::GoalSeeking.inputs() as u32,
            connection_fraction: 0.8,
            input_zero_probability: 0.5,
            input_magnitude: 0.09,
            leak_rate: 0.9,
            ..Self::paper_oa(seed)
        }
    }

    /// The paper's switch-and-combination reservoir (§V): 1200 neurons, 20 inputs, CF 0.8,
    /// `W_in` ±0.1, bias 0.05 on every neuron, leak 0.9, spectral radius 0.9.
    pub const fn paper_scm(seed: u64) -> Self {
        Self {
            neurons: 1200,
            inputs: ModuleKind::SwitchCombination.inputs() as u32,
            connection_fraction: 0.8,
            input_zero_probability: 0.0,
            input_magnitude: 0.1,
            bias_value: 0.05,
            bias_fraction: 1.0,
            leak_rate: 0.9,
            ..Self::paper_oa(seed)
        }
    }

    /// The paper's preset for `kind`.
    pub const fn paper(kind: ModuleKind, seed: u64) -> Self {
        match kind {
            ModuleKind::ObstacleAvoidance => Self::paper_oa(seed),
            ModuleKind::GoalSeeking => Self::paper_gs(seed),
            ModuleKind::SwitchCombination => Self::paper_scm(seed),
        }
    }

    /// The same definition in the microcontroller scheme ([`WeightScheme::UniformQ15`], fully
    /// connected). The scale must be recomputed for the new matrix.
    pub const fn with_q15(self) -> Self {
        Self { scheme: WeightScheme::UniformQ15, connection_fraction: 1.0, scale: 0.0, ..self }
    }

    /// Checks ranges and scheme constraints.
    pub fn validate(&self) -> Result<(), DefinitionError> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        if self.neurons == 0 || self.neurons > MAX_NEURONS {
            return Err(DefinitionError::OutOfRange("neurons"));
        }
        if self.inputs == 0 || self.inputs > MAX_INPUTS {
            return Err(DefinitionError::OutOfRange("inputs"));
        }
        if !(self.spectral_radius.is_finite() && self.spectral_radius >= 0.0) {
            return Err(DefinitionError::OutOfRange("spectral_radius"));
        }
        if !(self.scale.is_finite() && self.scale >= 0.0) {
            return Err(DefinitionError::OutOfRange("scale"));
        }
        if !unit(self.connection_fraction) {
            return Err(DefinitionError::OutOfRange("connection_fraction"));
        }
        if !unit(self.input_zero_probability) {
            return Err(DefinitionError::OutOfRange("input_zero_probability"));
        }
        if !self.input_magnitude.is_finite() {
            return Err(DefinitionError::OutOfRange("input_magnitude"));
        }
        if !self.bias_value.is_finite() {
            return Err(DefinitionError::OutOfRange("bias_value"));
        }
        if !unit(self.bias_fraction) {
            return Err(DefinitionError::OutOfRange("bias_fraction"));
        }
        if !(self.leak_rate > 0.0 && self.leak_rate <= 1.0) {
            return Err(DefinitionError::OutOfRange("leak_rate"));
        }
        if self.scheme == WeightScheme::UniformQ15 && self.connection_fraction != 1.0 {
            return Err(DefinitionError::Unsupported(
                "the UniformQ15 scheme is fully connected (connection_fraction must be 1)",
            ));
        }
        Ok(())
    }

    /// Checks that the definition has the sizes of a statically sized type.
    pub fn check_sizes(&self, neurons: usize, inputs: usize) -> Result<(), DefinitionError> {
        let check = |dimension, expected: usize, found: u32| {
            if expected as u64 == found as u64 {
                Ok(())
            } else {
                Err(DefinitionError::SizeMismatch { dimension, expected: expected as u32, found })
            }
        };
        check("neurons", neurons, self.neurons)?;
        check("inputs", inputs, self.inputs)
    }

    /// The raw (unscaled) recurrent weight `W_ij` of the [`WeightScheme::NormalF32`] scheme:
    /// N(0, 1) if the connection exists, else 0. The product multiplies the row sum by `scale`.
    #[inline]
    pub fn recurrent_raw(&self, row: u32, column: u32) -> f32 {
        let bits = rng::hash(self.seed, Stream::Recurrent, row, column);
        // The top 16 bits decide the connection; bits 8–55 draw the weight (`rng::normal_f32`).
        let keep = ((bits >> 48) as f32) < self.connection_fraction * 65_536.0;
        if keep {
            rng::normal_f32(bits)
        } else {
            0.0
        }
    }

    /// The raw Q15 recurrent weight of the [`WeightScheme::UniformQ15`] scheme at `(row, column)`.
    ///
    /// This walks the row's stream from its start; forms that need a whole row use
    /// [`rng::RowLcg`] directly.
    pub fn recurrent_q15(&self, row: u32, column: u32) -> i16 {
        let mut lcg = rng::RowLcg::for_row(self.seed, row);
        let mut pair = 0;
        for _ in 0..=column / 2 {
            pair = lcg.next_pair();
        }
        if column % 2 == 0 {
            pair as u16 as i16
        } else {
            (pair >> 16) as u16 as i16
        }
    }

    /// The input weight code `c_ij ∈ {−1, 0, 1}`; the weight is `c_ij · input_magnitude`.
    #[inline]
    pub fn input_code(&self, row: u32, input: u32) -> i8 {
        let bits = rng::hash(self.seed, Stream::Input, row, input);
        if rng::unit_f32(bits as u32) < self.input_zero_probability {
            0
        } else if bits >> 63 == 0 {
            1
        } else {
            -1
        }
    }

    /// The bias weight of neuron `row`: `bias_value` with probability `bias_fraction`, else 0.
    #[inline]
    pub fn bias_weight(&self, row: u32) -> f32 {
        let bits = rng::hash(self.seed, Stream::Bias, row, 0);
        if rng::unit_f32(bits as u32) < self.bias_fraction {
            self.bias_value
        } else {
            0.0
        }
    }

    /// The recurrent weight as a plain number before scaling (f32 for either scheme); used by the
    /// host to materialise the matrix for the eigensolver and for exports.
    pub fn recurrent_value(&self, row: u32, column: u32) -> f32 {
        match self.scheme {
            WeightScheme::NormalF32 => self.recurrent_raw(row, column),
            WeightScheme::UniformQ15 => self.recurrent_q15(row, column) as f32 / 32_768.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_match_the_paper() {
        let oa = ReservoirDef::paper_oa(1);
        assert_eq!((oa.neurons, oa.inputs, oa.leak_rate), (300, 8, 0.5));
        assert_eq!((oa.connection_fraction, oa.input_zero_probability, oa.input_magnitude), (0.9, 0.4, 0.1));
        let gs = ReservoirDef::paper_gs(1);
        assert_eq!((gs.neurons, gs.inputs, gs.leak_rate), (800, 8, 0.9));
        assert_eq!((gs.connection_fraction, gs.input_zero_probability, gs.input_magnitude), (0.8, 0.5, 0.09));
        let scm = ReservoirDef::paper_scm(1);
        assert_eq!((scm.neurons, scm.inputs, scm.leak_rate), (1200, 20, 0.9));
        assert_eq!((scm.bias_value, scm.bias_fraction, scm.input_zero_probability), (0.05, 1.0, 0.0));
        for d in [oa, gs, scm] {
            assert_eq!(d.spectral_radius, 0.9);
            d.validate().unwrap();
            d.with_q15().validate().unwrap();
        }
    }

    #[test]
    fn connection_fraction_and_input_codes_follow_their_probabilities() {
        let d = ReservoirDef::paper_gs(9);
        let n = 200u32;
        let kept =
            (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).filter(|&(i, j)| d.recurrent_raw(i, j) != 0.0).count();
        let frac = kept as f32 / (n * n) as f32;
        assert!((frac - 0.8).abs() < 0.01, "{frac}");
        let zeros = (0..n).flat_map(|i| (0..8).map(move |j| (i, j))).filter(|&(i, j)| d.input_code(i, j) == 0).count();
        let zfrac = zeros as f32 / (n * 8) as f32;
        assert!((zfrac - 0.5).abs() < 0.05, "{zfrac}");
        let scm = ReservoirDef::paper_scm(9);
        assert!((0..n).all(|i| scm.bias_weight(i) == 0.05));
        assert!((0..n).all(|i| (0..20).all(|j| scm.input_code(i, j) != 0)));
        assert!((0..n).all(|i| d.bias_weight(i) == 0.0));
    }

    #[test]
    fn validation_names_the_problem() {
        let mut d = ReservoirDef::paper_oa(0);
        d.leak_rate = 0.0;
        assert_eq!(d.validate(), Err(DefinitionError::OutOfRange("leak_rate")));
        let q = ReservoirDef { scheme: WeightScheme::UniformQ15, ..ReservoirDef::paper_oa(0) };
        assert!(matches!(q.validate(), Err(DefinitionError::Unsupported(_))));
        assert_eq!(
            d.check_sizes(301, 8),
            Err(DefinitionError::SizeMismatch { dimension: "neurons", expected: 301, found: 300 })
        );
    }

    #[test]
    fn q15_single_weight_matches_row_stream() {
        let d = ReservoirDef::paper_oa(3).with_q15();
        let mut lcg = rng::RowLcg::for_row(3, 7);
        for m in 0..10 {
            let p = lcg.next_pair();
            assert_eq!(d.recurrent_q15(7, 2 * m), p as u16 as i16);
            assert_eq!(d.recurrent_q15(7, 2 * m + 1), (p >> 16) as u16 as i16);
        }
    }
}
