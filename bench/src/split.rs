//! One module step on two cores: the neurons split into two row halves, the second core (a
//! persistent worker thread, [`crate::two_core`]'s) computing the lower half — its rows of the
//! recurrent product, input term and leaky update — while the calling core computes the upper
//! half; bit-identical to the one-core [`Esn::step_normalised`](modrc_core::Esn::step_normalised).
//!
//! Each neuron's sum runs in the kernel's order whatever core computes it, so splitting rows
//! changes no bit. Only the UniformQ15 scheme is split: its row-major rows are what
//! [`kernel::dense_q15_product`] takes for any subset of rows, and each half of the 1200-neuron
//! matrix (1.44 MB) fits its core's L2 cache. (The dense f32 kernel takes a square panel-layout
//! matrix; splitting it needs a kernel over a range of panels, which `modrc-core` does not offer.)
//! If the worker has not claimed the lower half when the calling core is done with the upper one
//! (its core busy with other jobs), the calling core computes it too.

use modrc_core::kernel;
use modrc_core::readout::Readout;
use modrc_core::{ReservoirDef, WeightScheme};

use crate::two_core::{Rows, TwoCoreError, Worker};

/// The `n × n` UniformQ15 weights of `def`, row-major: the row streams of `DenseQ15::fill`
/// (one LCG step per two weights).
pub fn q15_rows(def: &ReservoirDef, n: usize) -> Vec<i16> {
    let mut rows = vec![0i16; n * n];
    for (i, row) in rows.chunks_exact_mut(n).enumerate() {
        let mut lcg = modrc_core::rng::RowLcg::for_row(def.seed, i as u32);
        for pair in row.chunks_mut(2) {
            let w = lcg.next_pair();
            for (k, slot) in pair.iter_mut().enumerate() {
                *slot = (w >> (16 * k)) as u16 as i16;
            }
        }
    }
    rows
}

/// A module (reservoir + readout, 2 outputs) whose reservoir step runs on two cores: rows
/// `.. split` on the calling core, rows `split ..` on the worker.
///
/// A step is two phases, so a caller can do other work while the worker multiplies: [`begin`]
/// posts `q(t−1)` (the product does not need this step's input), then [`complete`] hands `u(t)`
/// over, finishes the upper rows here and reads out once both halves are done ([`cancel`] instead
/// when the step is rejected: the state stays as it was).
///
/// [`begin`]: Self::begin
/// [`complete`]: Self::complete
/// [`cancel`]: Self::cancel
pub struct SplitModule {
    def: ReservoirDef,
    split: usize,
    upper_rows: Vec<i16>,
    codes: Vec<i8>,
    bias: Vec<f32>,
    state: Vec<f32>,
    pre: Vec<f32>,
    q: Vec<i16>,
    w_u: Vec<f32>,
    w_x: Vec<f32>,
    w_y: Vec<f32>,
    w_b: Vec<f32>,
    previous: [f32; 2],
    worker: Worker,
}

impl SplitModule {
    /// Split at the middle; `None` unless `def` is UniformQ15 (or if the worker cannot start).
    pub fn new<const I: usize, const N: usize>(def: &ReservoirDef, readout: &Readout<I, N, 2>) -> Option<Self> {
        Self::with_split(def, readout, N / 2).ok()
    }

    /// Builds the Q15 rows of `def` and copies `readout`; the worker takes rows `split ..`.
    pub fn with_split<const I: usize, const N: usize>(
        def: &ReservoirDef,
        readout: &Readout<I, N, 2>,
        split: usize,
    ) -> Result<Self, TwoCoreError> {
        if def.scheme != WeightScheme::UniformQ15 {
            return Err(TwoCoreError::NotQ15);
        }
        if split == 0 || split >= N {
            return Err(TwoCoreError::BadSplit { split, neurons: N });
        }
        let mut upper_rows = q15_rows(def, N);
        let mut codes: Vec<i8> =
            (0..N).flat_map(|i| (0..I).map(move |j| (i, j))).map(|(i, j)| def.input_code(i as u32, j as u32)).collect();
        let mut bias: Vec<f32> = (0..N).map(|i| def.bias_weight(i as u32)).collect();
        let rows = Rows {
            def: *def,
            weights: upper_rows.split_off(split * N),
            codes: codes.split_off(split * I),
            bias: bias.split_off(split),
        };
        let worker = Worker::spawn(rows, N).map_err(TwoCoreError::Spawn)?;
        Ok(Self {
            def: *def,
            split,
            upper_rows,
            codes,
            bias,
            state: vec![0.0; N],
            pre: vec![0.0; split],
            q: vec![0; N],
            w_u: readout.w_u.as_flattened().to_vec(),
            w_x: readout.w_x.as_flattened().to_vec(),
            w_y: readout.w_y.as_flattened().to_vec(),
            w_b: readout.w_b.to_vec(),
            previous: [0.0; 2],
            worker,
        })
    }

    /// The state `x[k]`.
    pub fn state(&self) -> &[f32] {
        &self.state
    }

    /// Steps whose worker rows the calling core took back (the worker's core was busy).
    pub fn steps_taken_back(&self) -> u64 {
        self.worker.taken_back
    }

    /// Back to rest: `x = 0`, `y_prev = 0`.
    pub fn reset(&mut self) {
        self.state.fill(0.0);
        self.previous = [0.0; 2];
    }

    /// Phase 1: quantises `x(t−1)` and posts the worker's rows of the product.
    pub fn begin(&mut self) {
        kernel::quantise_states(&self.state, &mut self.q);
        self.worker.post(&self.q, &self.state[self.split..]);
    }

    /// Phase 2 on normalised input `u(t)` (length `I`): eq. (3) on both cores, then eq. (2).
    pub fn complete(&mut self, u: &[f32]) -> [f32; 2] {
        self.worker.post_input(Some(u));
        kernel::dense_q15_product(&self.upper_rows, self.def.scale, &self.q, &mut self.pre);
        kernel::add_input_and_bias(&self.codes, self.def.input_magnitude, &self.bias, u, &mut self.pre);
        let (upper, lower) = self.state.split_at_mut(self.split);
        kernel::leaky_update(self.def.leak_rate, &self.pre, upper);
        self.worker.finish(&self.q, Some(u), lower);
        let mut y = [0.0f32; 2];
        let blocks =
            kernel::ReadoutBlocks { inputs: &self.w_u, state: &self.w_x, feedback: &self.w_y, bias: &self.w_b };
        kernel::readout(blocks, u, &self.state, &self.previous, &mut y);
        self.previous = y;
        y
    }

    /// Phase 2 of a rejected step: releases the worker; the state and `y_prev` stay as they were.
    pub fn cancel(&mut self) {
        self.worker.post_input(None);
        self.worker.finish(&self.q, None, &mut self.state[self.split..]);
    }

    /// One step on normalised input `u` (length `I`): [`begin`](Self::begin), then
    /// [`complete`](Self::complete).
    pub fn step_normalised(&mut self, u: &[f32]) -> [f32; 2] {
        self.begin();
        self.complete(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{readout, with_circular_scale};
    use modrc_core::normalise::ZScore;
    use modrc_core::recurrent::{DenseQ15, FromDefinition};
    use modrc_core::reservoir::Reservoir;
    use modrc_core::{Esn, ModuleKind};

    fn compare<const N: usize, W: modrc_core::recurrent::Recurrent<N>>(def: &ReservoirDef, w: W) {
        let ro = readout::<20, N>(9);
        let mut one = Esn::from_parts(
            ModuleKind::SwitchCombination,
            ZScore::identity(),
            Reservoir::with_weights(def, w).unwrap(),
            ro,
        );
        let mut two = SplitModule::new(def, &ro).unwrap();
        for k in 0..25 {
            let u: [f32; 20] = core::array::from_fn(|j| ((k * 20 + j) as f32 * 0.37).sin() * 2.0);
            if k % 7 == 3 {
                // A rejected step in between changes nothing.
                two.begin();
                two.cancel();
            }
            let y1 = one.step_normalised(&u);
            let y2 = two.step_normalised(&u);
            assert_eq!(y1.map(f32::to_bits), y2.map(f32::to_bits), "step {k}");
            assert!(one.reservoir().state().iter().zip(two.state()).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn two_core_step_is_bit_identical_to_one_core() {
        let def = with_circular_scale(ReservoirDef { neurons: 65, ..ReservoirDef::paper_scm(4) });
        assert!(SplitModule::new(&def, &readout::<20, 65>(1)).is_none());
        let q = with_circular_scale(ReservoirDef { neurons: 65, ..ReservoirDef::paper_scm(4) }.with_q15());
        compare::<65, _>(&q, DenseQ15::<65>::from_definition(&q).unwrap());
    }
}
