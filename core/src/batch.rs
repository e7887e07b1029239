//! Lockstep stepping of several robots through one pass over the weights (matrix × several states).
//!
//! Evaluating one trained network many times — Table I's five runs per scenario, parameter sweeps,
//! many seeds of noise — steps `R` independent robots that share every weight. Stepping them one
//! after the other streams the recurrent matrix once per robot (the 1200-neuron S&CM matrix is
//! 5.76 MB in f32, beyond a core's L2 cache). The lockstep types here read each weight once per
//! step and apply it to all `R` states. That pays where a step is bound by reading the weights;
//! where the arithmetic is the bound (the default x86-64 target, see `BENCHMARKS.md`) it does not.
//!
//! ## Promises
//! * **Bit-identical per robot**: robot `r` of a lockstep type produces exactly the bits the
//!   single-robot type ([`Reservoir`](crate::reservoir::Reservoir), [`Esn`],
//!   [`Hierarchy`](crate::Hierarchy)) produces on the same inputs. Every element is computed with
//!   the summation order of [`crate::kernel`]; only the order in which *different* elements are
//!   computed changes. Tests compare bits.
//! * `no_std`, no allocation, no `unsafe`; after construction a step cannot panic. A non-finite
//!   input of any robot is rejected ([`LockstepError`] names the robot) before any state changes.
//! * `R` is a const generic: states live in `[[f32; N]; R]`, so memory is `2·R·N·4` bytes per
//!   reservoir plus the shared weights (pass large weights by reference: `W = &DenseF32<N>`).
//!
//! ## Use
//! ```
//! use modrc_core::batch::LockstepEsn;
//! use modrc_core::normalise::ZScore;
//! use modrc_core::readout::Readout;
//! use modrc_core::recurrent::{DenseF32, FromDefinition};
//! use modrc_core::{ModuleKind, ReservoirDef};
//!
//! let def = ReservoirDef { neurons: 16, scale: 0.2, ..ReservoirDef::paper_oa(7) };
//! let weights = DenseF32::<16>::from_definition(&def).unwrap();
//! // Four robots share the weights of one trained module.
//! let mut robots = LockstepEsn::<4, 8, 16, 2, _>::new(
//!     ModuleKind::ObstacleAvoidance, &def, &weights, ZScore::identity(), Readout::zero(),
//! ).unwrap();
//! let senses = [[0.0f32; 8], [1.0; 8], [2.0; 8], [3.0; 8]];
//! let outputs: [[f32; 2]; 4] = robots.step(&senses).unwrap();
//! # let _ = outputs;
//! ```
//! [`LockstepHierarchy`] does the same for Fig. 6 (OA + GS → S&CM); it implements no
//! [`Controller`](crate::Controller) itself but [`LockstepHierarchy::control`] returns one
//! [`WheelSpeeds`] per robot.
//!
//! ## Run-time sizes (the CLI)
//! Host code whose sizes are chosen at run time (e.g. `modrc reproduce` running Table I's five
//! runs per scenario) calls the slice kernels on the weights it already holds — the dense f32
//! panel layout of [`kernel::dense_f32_product`] or the row-major Q15 rows of
//! [`kernel::dense_q15_product`] — with the robots' states one after the other:
//! [`dense_f32_product_lockstep`] / [`dense_q15_product_lockstep`], then per robot
//! [`kernel::add_input_and_bias`], [`kernel::leaky_update`] and [`kernel::readout`] exactly as a
//! single-robot step does. Robot `r` then matches its own single-robot run bit for bit.
//!
//! ## What it buys
//! One pass over the weights serves `R` robots, so where a step is bound by reading the weights
//! the cost per robot-step falls until the arithmetic becomes the bound; `BENCHMARKS.md` reports
//! robot-steps per second for `R` = 1…16 (on the benchmark machine the f32 kernel of this module
//! did not beat the single-robot kernel per robot-step: both are bound by arithmetic there).

use core::fmt;

use crate::controller::{ControlError, Observation, WheelSpeeds, CAMERA_BLOCKS, DISTANCE_SENSORS};
use crate::definition::{ModuleKind, ReservoirDef};
use crate::esn::Esn;
use crate::hierarchy::{scm_input, HierarchyOutputs, SCM_INPUTS};
use crate::kernel;
use crate::normalise::{InputError, ZScore};
use crate::readout::Readout;
use crate::recurrent::{DenseF32, DenseQ15, FormError, FromDefinition, Recurrent, SeededF32, SeededQ15, SparseF32};

/// Rows of a register block of [`dense_f32_product_lockstep`].
pub const BLOCK_ROWS: usize = 8;
/// Robots of a register block of [`dense_f32_product_lockstep`].
pub const BLOCK_ROBOTS: usize = 4;

/// Dense f32 product for several robots on the panel layout of [`kernel::dense_f32_product`]
/// (`weights.len() = n²`); `xs` and `outs` hold the robots' vectors one after the other
/// (`xs[r·n + j]`).
///
/// Each panel is swept in register blocks of [`BLOCK_ROWS`] rows × [`BLOCK_ROBOTS`] robots: the
/// block's accumulators stay in registers while its slice of every column is applied to its
/// robots' states. A panel (at most `32·n` weights, 150 KB at 1200 neurons) is read from memory
/// once and re-read from L2 by its other blocks. Every element gets the single-robot kernel's
/// operations in its order (`acc = +0; acc += W_ij·x_j` for `j = 0, 1, …`, then `· scale`).
pub fn dense_f32_product_lockstep(weights: &[f32], n: usize, scale: f32, xs: &[f32], outs: &mut [f32]) {
    if n == 0 {
        return;
    }
    let robots = (xs.len() / n).min(outs.len() / n);
    let mut rest = weights;
    for (first, height) in kernel::panels(n) {
        let Some((panel, next)) = rest.split_at_checked(height * n) else {
            return;
        };
        rest = next;
        let mut row = 0;
        while row < height {
            let rows = (height - row).min(BLOCK_ROWS);
            let at = Block { panel, height, row, first, n, scale };
            match rows {
                BLOCK_ROWS => at.robots::<BLOCK_ROWS>(robots, xs, outs),
                4 => at.robots::<4>(robots, xs, outs),
                2 => at.robots::<2>(robots, xs, outs),
                _ => at.robots::<1>(robots, xs, outs),
            }
            row += rows;
        }
    }
}

/// Where a register block sits: rows `first + row ..` of the panel starting at row `first`.
struct Block<'a> {
    panel: &'a [f32],
    height: usize,
    row: usize,
    first: usize,
    n: usize,
    scale: f32,
}

impl Block<'_> {
    #[inline(always)]
    fn robots<const B: usize>(&self, robots: usize, xs: &[f32], outs: &mut [f32]) {
        let mut r = 0;
        while r + BLOCK_ROBOTS <= robots {
            self.apply::<B, BLOCK_ROBOTS>(r, xs, outs);
            r += BLOCK_ROBOTS;
        }
        while r < robots {
            self.apply::<B, 1>(r, xs, outs);
            r += 1;
        }
    }

    /// `B` rows for robots `r0 .. r0 + G`.
    #[inline(always)]
    fn apply<const B: usize, const G: usize>(&self, r0: usize, xs: &[f32], outs: &mut [f32]) {
        let n = self.n;
        let states: [&[f32]; G] = core::array::from_fn(|g| xs.get((r0 + g) * n..(r0 + g + 1) * n).unwrap_or(&[]));
        let mut acc = [[0.0f32; B]; G];
        for (j, column) in self.panel.chunks_exact(self.height).enumerate() {
            let Some(w) = column.get(self.row..self.row + B) else {
                return;
            };
            for (acc, state) in acc.iter_mut().zip(&states) {
                let xj = state.get(j).copied().unwrap_or(0.0);
                for (a, &w) in acc.iter_mut().zip(w) {
                    *a += w * xj;
                }
            }
        }
        for (g, acc) in acc.iter().enumerate() {
            let start = (r0 + g) * n + self.first + self.row;
            if let Some(out) = outs.get_mut(start..start + B) {
                for (o, &a) in out.iter_mut().zip(acc) {
                    *o = a * self.scale;
                }
            }
        }
    }
}

/// Dense Q15 product for several robots; `rows` is row-major as in [`kernel::dense_q15_product`],
/// `qs` and `outs` hold the robots' quantised states and products one after the other.
pub fn dense_q15_product_lockstep(rows: &[i16], n: usize, scale: f32, qs: &[i16], outs: &mut [f32]) {
    if n == 0 {
        outs.fill(0.0);
        return;
    }
    // The pair kernel where every robot's states allow it (always, for states in [−1, 1]); both
    // sums are exact, so the choice changes no bit.
    let dot = kernel::exact_dot_against(qs);
    for (i, row) in rows.chunks_exact(n).take(n).enumerate() {
        for (q, out) in qs.chunks_exact(n).zip(outs.chunks_exact_mut(n)) {
            out[i] = kernel::q15_to_pre(dot(row, q), scale);
        }
    }
}

/// A recurrent form that can multiply several robots' states in one pass over its weights.
pub trait LockstepRecurrent<const N: usize>: Recurrent<N> {
    /// `outs[r] = product(xs[r])` for every robot `r`, bit for bit as [`Recurrent::product`].
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]);
}

impl<const N: usize, T: LockstepRecurrent<N> + ?Sized> LockstepRecurrent<N> for &T {
    #[inline]
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        (**self).product_lockstep(xs, outs)
    }
}

impl<const N: usize> LockstepRecurrent<N> for DenseF32<N> {
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        dense_f32_product_lockstep(
            self.weights.as_flattened(),
            N,
            self.scale,
            xs.as_flattened(),
            outs.as_flattened_mut(),
        );
    }
}

impl<const N: usize> LockstepRecurrent<N> for DenseQ15<N> {
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        let mut qs = [[0i16; N]; R];
        for (q, x) in qs.iter_mut().zip(xs) {
            kernel::quantise_states(x, q);
        }
        dense_q15_product_lockstep(self.rows.as_flattened(), N, self.scale, qs.as_flattened(), outs.as_flattened_mut());
    }
}

impl<const N: usize> LockstepRecurrent<N> for SeededQ15<N> {
    /// Each row's weights are generated once into a stack buffer and applied to every robot.
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        let mut qs = [[0i16; N]; R];
        for (q, x) in qs.iter_mut().zip(xs) {
            kernel::quantise_states(x, q);
        }
        let dot = kernel::exact_dot_against(qs.as_flattened());
        let mut row = [0i16; N];
        for i in 0..N {
            crate::rng::RowLcg::for_row(self.def.seed, i as u32).fill(&mut row);
            for (q, out) in qs.iter().zip(outs.iter_mut()) {
                out[i] = kernel::q15_to_pre(dot(&row, q), self.def.scale);
            }
        }
    }
}

impl<const N: usize> LockstepRecurrent<N> for SeededF32<N> {
    /// Each weight is generated once and applied to every robot.
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        for i in 0..N {
            let mut sums = [0.0f32; R];
            for j in 0..N {
                let w = self.def.recurrent_raw(i as u32, j as u32);
                if w != 0.0 {
                    for (sum, x) in sums.iter_mut().zip(xs) {
                        *sum += w * x[j];
                    }
                }
            }
            for (out, &sum) in outs.iter_mut().zip(&sums) {
                out[i] = sum * self.def.scale;
            }
        }
    }
}

impl<const N: usize, const K: usize> LockstepRecurrent<N> for SparseF32<N, K> {
    fn product_lockstep<const R: usize>(&self, xs: &[[f32; N]; R], outs: &mut [[f32; N]; R]) {
        for (i, (row_idx, row_w)) in self.indices.iter().zip(&self.weights).enumerate() {
            for (x, out) in xs.iter().zip(outs.iter_mut()) {
                let mut sum = 0.0f32;
                for (&j, &w) in row_idx.iter().zip(row_w) {
                    sum += w * x.get(usize::from(j)).copied().unwrap_or(0.0);
                }
                out[i] = if K == 0 { 0.0 } else { sum * self.scale };
            }
        }
    }
}

/// A step of one robot of a lockstep group was rejected; no robot's state changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LockstepError<E> {
    /// Index of the robot whose input was rejected (the first such robot).
    pub robot: usize,
    /// Why.
    pub error: E,
}

impl<E: fmt::Display> fmt::Display for LockstepError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "robot {}: {}", self.robot, self.error)
    }
}

impl<E: fmt::Debug + fmt::Display> core::error::Error for LockstepError<E> {}

/// `R` reservoirs sharing one definition and one set of weights, each with its own state (eq. 3).
#[derive(Clone)]
pub struct LockstepReservoir<const R: usize, const I: usize, const N: usize, W> {
    def: ReservoirDef,
    weights: W,
    input_codes: [[i8; I]; N],
    bias: [f32; N],
    states: [[f32; N]; R],
    pre: [[f32; N]; R],
}

impl<const R: usize, const I: usize, const N: usize, W: LockstepRecurrent<N>> LockstepReservoir<R, I, N, W> {
    /// `R` reservoirs at rest sharing `weights`, which must have been built from `def` (checked
    /// as in [`Reservoir::with_weights`](crate::reservoir::Reservoir::with_weights)).
    pub fn with_weights(def: &ReservoirDef, weights: W) -> Result<Self, FormError> {
        crate::reservoir::check_definition::<I, N>(def, W::SCHEME)?;
        let input_codes = core::array::from_fn(|i| core::array::from_fn(|j| def.input_code(i as u32, j as u32)));
        let bias = core::array::from_fn(|i| def.bias_weight(i as u32));
        Ok(Self { def: *def, weights, input_codes, bias, states: [[0.0; N]; R], pre: [[0.0; N]; R] })
    }

    /// The shared definition.
    pub fn definition(&self) -> &ReservoirDef {
        &self.def
    }

    /// Every robot's state `x[k]`.
    pub fn states(&self) -> &[[f32; N]; R] {
        &self.states
    }

    /// All robots back to rest.
    pub fn reset(&mut self) {
        self.states = [[0.0; N]; R];
    }

    /// One step of eq. (3) for every robot, `us[r]` normalised and finite (the caller checks).
    pub fn update(&mut self, us: &[[f32; I]; R]) {
        self.weights.product_lockstep(&self.states, &mut self.pre);
        for ((pre, state), u) in self.pre.iter_mut().zip(self.states.iter_mut()).zip(us) {
            kernel::add_input_and_bias(self.input_codes.as_flattened(), self.def.input_magnitude, &self.bias, u, pre);
            kernel::leaky_update(self.def.leak_rate, pre, state);
        }
    }
}

impl<const R: usize, const I: usize, const N: usize, W: LockstepRecurrent<N> + FromDefinition<N>>
    LockstepReservoir<R, I, N, W>
{
    /// `R` reservoirs at rest whose shared weights are built from `def`.
    pub fn new(def: &ReservoirDef) -> Result<Self, FormError> {
        Self::with_weights(def, W::from_definition(def)?)
    }
}

/// `R` copies of one trained module (normalisation → reservoir → readout) stepped in lockstep;
/// robot `r` behaves exactly like its own [`Esn`].
#[derive(Clone)]
pub struct LockstepEsn<const R: usize, const I: usize, const N: usize, const O: usize, W> {
    kind: ModuleKind,
    normaliser: ZScore<I>,
    reservoir: LockstepReservoir<R, I, N, W>,
    readout: Readout<I, N, O>,
    previous: [[f32; O]; R],
}

impl<const R: usize, const I: usize, const N: usize, const O: usize, W: LockstepRecurrent<N>>
    LockstepEsn<R, I, N, O, W>
{
    /// `R` robots at rest (`x = 0`, `y = 0`) sharing `weights` (built from `def`).
    pub fn new(
        kind: ModuleKind,
        def: &ReservoirDef,
        weights: W,
        normaliser: ZScore<I>,
        readout: Readout<I, N, O>,
    ) -> Result<Self, FormError> {
        let reservoir = LockstepReservoir::with_weights(def, weights)?;
        Ok(Self { kind, normaliser, reservoir, readout, previous: [[0.0; O]; R] })
    }

    /// `R` robots at rest running the trained module `esn` (its definition, normalisation and
    /// readout); `weights` must be built from `esn.definition()` — pass `esn`'s own if shared.
    pub fn from_esn<V>(esn: &Esn<I, N, O, V>, weights: W) -> Result<Self, FormError>
    where
        V: Recurrent<N>,
    {
        Self::new(esn.kind(), esn.definition(), weights, *esn.normaliser(), *esn.readout())
    }

    /// Which module this is.
    pub fn kind(&self) -> ModuleKind {
        self.kind
    }

    /// The shared reservoir weights and every robot's state.
    pub fn reservoir(&self) -> &LockstepReservoir<R, I, N, W> {
        &self.reservoir
    }

    /// Every robot's last output `y[k]`.
    pub fn previous_outputs(&self) -> &[[f32; O]; R] {
        &self.previous
    }

    /// All robots back to rest.
    pub fn reset(&mut self) {
        self.reservoir.reset();
        self.previous = [[0.0; O]; R];
    }

    /// One step of every robot on raw inputs (eq. 5, 3, 2); `y[k+1]` per robot, normalised unit.
    /// A non-finite input of any robot is rejected before any robot changes.
    pub fn step(&mut self, raw: &[[f32; I]; R]) -> Result<[[f32; O]; R], LockstepError<InputError>> {
        let mut us = [[0.0f32; I]; R];
        for (robot, (u, raw)) in us.iter_mut().zip(raw).enumerate() {
            *u = self.normaliser.apply(raw).map_err(|error| LockstepError { robot, error })?;
        }
        Ok(self.step_normalised(&us))
    }

    /// One step of every robot on already-normalised (finite) inputs.
    pub fn step_normalised(&mut self, us: &[[f32; I]; R]) -> [[f32; O]; R] {
        self.reservoir.update(us);
        for ((y, u), x) in self.previous.iter_mut().zip(us).zip(&self.reservoir.states) {
            *y = self.readout.output(u, x, y);
        }
        self.previous
    }
}

/// `R` copies of the trained hierarchy of Fig. 6 stepped in lockstep; robot `r` behaves exactly
/// like its own [`Hierarchy`](crate::Hierarchy).
#[derive(Clone)]
pub struct LockstepHierarchy<const R: usize, const NO: usize, const NG: usize, const NS: usize, WO, WG, WS> {
    /// Obstacle avoidance of every robot.
    pub oa: LockstepEsn<R, DISTANCE_SENSORS, NO, 2, WO>,
    /// Goal seeking of every robot.
    pub gs: LockstepEsn<R, CAMERA_BLOCKS, NG, 2, WG>,
    /// Switch and combination of every robot.
    pub scm: LockstepEsn<R, SCM_INPUTS, NS, 2, WS>,
}

impl<const R: usize, const NO: usize, const NG: usize, const NS: usize, WO, WG, WS>
    LockstepHierarchy<R, NO, NG, NS, WO, WG, WS>
where
    WO: LockstepRecurrent<NO>,
    WG: LockstepRecurrent<NG>,
    WS: LockstepRecurrent<NS>,
{
    /// The three lockstep modules assembled into Fig. 6.
    pub fn new(
        oa: LockstepEsn<R, DISTANCE_SENSORS, NO, 2, WO>,
        gs: LockstepEsn<R, CAMERA_BLOCKS, NG, 2, WG>,
        scm: LockstepEsn<R, SCM_INPUTS, NS, 2, WS>,
    ) -> Self {
        Self { oa, gs, scm }
    }

    /// One step of every robot's three modules. A non-finite sense of any robot is rejected (with
    /// the channel numbering of [`Hierarchy::step`](crate::Hierarchy::step)) before any robot changes.
    pub fn step(
        &mut self,
        observations: &[Observation; R],
    ) -> Result<[HierarchyOutputs; R], LockstepError<ControlError>> {
        for (robot, o) in observations.iter().enumerate() {
            o.check().map_err(|error| LockstepError { robot, error: ControlError::Input(error) })?;
        }
        let distances = observations.map(|o| o.distances);
        let camera = observations.map(|o| o.camera);
        let lift = |e: LockstepError<InputError>| LockstepError { robot: e.robot, error: ControlError::Input(e.error) };
        let oa = self.oa.step(&distances).map_err(lift)?;
        let gs = self.gs.step(&camera).map_err(lift)?;
        let scm_raw = core::array::from_fn(|r| scm_input(&observations[r], &oa[r], &gs[r]));
        let scm = self.scm.step(&scm_raw).map_err(lift)?;
        Ok(core::array::from_fn(|r| HierarchyOutputs { oa: oa[r], gs: gs[r], scm: scm[r] }))
    }

    /// Wheel speeds (steps/s) of every robot, as [`Controller::control`](crate::Controller::control)
    /// of [`Hierarchy`](crate::Hierarchy) gives them.
    pub fn control(
        &mut self,
        observations: &[Observation; R],
    ) -> Result<[WheelSpeeds; R], LockstepError<ControlError>> {
        let out = self.step(observations)?;
        Ok(out.map(|o| o.wheel_speeds()))
    }

    /// Every robot back to rest.
    pub fn reset(&mut self) {
        self.oa.reset();
        self.gs.reset();
        self.scm.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Controller;
    use crate::hierarchy::Hierarchy;
    use crate::reservoir::Reservoir;
    use crate::rng::{hash, unit_f32, Stream};
    use bytemuck::Zeroable;

    fn noise(seed: u64, row: u32, col: u32) -> f32 {
        unit_f32(hash(seed, Stream::Bias, row, col) as u32) * 2.0 - 1.0
    }

    fn states<const R: usize, const N: usize>(seed: u64) -> [[f32; N]; R] {
        core::array::from_fn(|r| core::array::from_fn(|i| noise(seed, r as u32, i as u32)))
    }

    fn bits<const N: usize>(v: &[f32; N]) -> [u32; N] {
        v.map(f32::to_bits)
    }

    fn check_products<const N: usize, W: LockstepRecurrent<N>>(w: &W, seed: u64) {
        let xs = states::<5, N>(seed);
        let mut outs = [[7.0f32; N]; 5];
        w.product_lockstep(&xs, &mut outs);
        for (x, out) in xs.iter().zip(&outs) {
            let mut single = [0.0f32; N];
            w.product(x, &mut single);
            assert_eq!(bits(out), bits(&single));
        }
    }

    #[test]
    fn every_form_multiplies_each_robot_bit_for_bit() {
        // 300 neurons: full panels and the 8- and 4-row tail panels of the dense layout.
        let def = ReservoirDef { neurons: 300, scale: 0.05, ..ReservoirDef::paper_oa(11) };
        let mut dense = DenseF32::<300>::zeroed();
        dense.fill(&def).unwrap();
        check_products(&dense, 1);
        // 47 = 32 + 8 + 4 + 2 + 1: every block height.
        let odd_f32 = ReservoirDef { neurons: 47, scale: 0.1, ..ReservoirDef::paper_gs(12) };
        check_products(&DenseF32::<47>::from_definition(&odd_f32).unwrap(), 8);
        let small = ReservoirDef { neurons: 40, scale: 0.13, ..ReservoirDef::paper_gs(3) };
        check_products(&SparseF32::<40, 40>::from_definition(&small).unwrap(), 2);
        check_products(&SeededF32::<40>::from_definition(&small).unwrap(), 3);
        let q = ReservoirDef { scale: 0.2, ..small.with_q15() };
        check_products(&DenseQ15::<40>::from_definition(&q).unwrap(), 4);
        check_products(&SeededQ15::<40>::from_definition(&q).unwrap(), 5);
        let odd = ReservoirDef { neurons: 41, scale: 0.2, ..q };
        check_products(&DenseQ15::<41>::from_definition(&odd).unwrap(), 6);
        check_products(&SeededQ15::<41>::from_definition(&odd).unwrap(), 7);
    }

    #[test]
    fn lockstep_reservoir_follows_single_reservoirs() {
        let def = ReservoirDef { neurons: 24, inputs: 3, scale: 0.3, ..ReservoirDef::paper_scm(8) };
        let weights = DenseF32::<24>::from_definition(&def).unwrap();
        let mut group = LockstepReservoir::<3, 3, 24, _>::with_weights(&def, &weights).unwrap();
        let mut singles: [Reservoir<3, 24, SeededF32<24>>; 3] = core::array::from_fn(|_| Reservoir::new(&def).unwrap());
        for k in 0..40u32 {
            let us: [[f32; 3]; 3] =
                core::array::from_fn(|r| core::array::from_fn(|j| 3.0 * noise(k as u64, r as u32, j as u32)));
            group.update(&us);
            for (r, single) in singles.iter_mut().enumerate() {
                single.update(&us[r]);
                assert_eq!(bits(&group.states()[r]), bits(single.state()), "robot {r}, step {k}");
            }
        }
        assert!(LockstepReservoir::<2, 4, 24, _>::with_weights(&def, &weights).is_err());
    }

    fn trained<const I: usize, const N: usize>(seed: u64) -> (ZScore<I>, Readout<I, N, 2>) {
        let mean = core::array::from_fn(|j| noise(seed, 90, j as u32));
        let deviation = core::array::from_fn(|j| 0.5 + noise(seed, 91, j as u32).abs());
        let readout = Readout::<I, N, 2> {
            w_u: core::array::from_fn(|o| core::array::from_fn(|j| 0.1 * noise(seed, 92 + o as u32, j as u32))),
            w_x: core::array::from_fn(|o| core::array::from_fn(|j| 0.1 * noise(seed, 94 + o as u32, j as u32))),
            w_y: [[0.3, -0.1], [0.05, 0.2]],
            w_b: [0.01, -0.02],
        };
        (ZScore::new(mean, deviation, 4.0).unwrap(), readout)
    }

    #[test]
    fn lockstep_hierarchy_follows_single_hierarchies_and_rejects_bad_senses() {
        let oa_def = ReservoirDef { neurons: 20, scale: 0.1, ..ReservoirDef::paper_oa(1) };
        let gs_def = ReservoirDef { neurons: 28, scale: 0.1, ..ReservoirDef::paper_gs(2) };
        let scm_def = ReservoirDef { neurons: 36, scale: 0.1, ..ReservoirDef::paper_scm(3) }.with_q15();
        let scm_def = ReservoirDef { scale: 0.05, ..scm_def };
        let (n, r) = trained::<8, 20>(1);
        let oa = Esn::<8, 20, 2, SeededF32<20>>::new(ModuleKind::ObstacleAvoidance, &oa_def, n, r).unwrap();
        let (n, r) = trained::<8, 28>(2);
        let gs = Esn::<8, 28, 2, SeededF32<28>>::new(ModuleKind::GoalSeeking, &gs_def, n, r).unwrap();
        let (n, r) = trained::<20, 36>(3);
        let scm = Esn::<20, 36, 2, SeededQ15<36>>::new(ModuleKind::SwitchCombination, &scm_def, n, r).unwrap();
        let wo = DenseF32::<20>::from_definition(&oa_def).unwrap();
        let wg = SeededF32::<28>::from_definition(&gs_def).unwrap();
        let ws = DenseQ15::<36>::from_definition(&scm_def).unwrap();
        let mut group = LockstepHierarchy::new(
            LockstepEsn::<4, 8, 20, 2, _>::from_esn(&oa, &wo).unwrap(),
            LockstepEsn::<4, 8, 28, 2, _>::from_esn(&gs, wg).unwrap(),
            LockstepEsn::<4, 20, 36, 2, _>::from_esn(&scm, &ws).unwrap(),
        );
        let mut singles: [Hierarchy<20, 28, 36, _, _, _>; 4] =
            core::array::from_fn(|_| Hierarchy::new(oa.clone(), gs.clone(), scm.clone()));
        for k in 0..30u32 {
            let obs: [Observation; 4] = core::array::from_fn(|r| Observation {
                distances: core::array::from_fn(|i| 255.0 * noise(k as u64, r as u32, i as u32).abs()),
                camera: core::array::from_fn(|i| f32::from(noise(k as u64 + 99, r as u32, i as u32) > 0.3)),
            });
            let speeds = group.control(&obs).unwrap();
            for r in 0..4 {
                let single = singles[r].control(&obs[r]).unwrap();
                assert_eq!(speeds[r].left.to_bits(), single.left.to_bits(), "robot {r}, step {k}");
                assert_eq!(speeds[r].right.to_bits(), single.right.to_bits(), "robot {r}, step {k}");
                assert_eq!(bits(&group.scm.reservoir().states()[r]), bits(singles[r].scm.reservoir().state()));
            }
        }
        let before = *group.scm.reservoir().states();
        let mut bad = [Observation { distances: [0.0; 8], camera: [0.0; 8] }; 4];
        bad[2].camera[5] = f32::NAN;
        let err = group.step(&bad).unwrap_err();
        assert_eq!(err, LockstepError { robot: 2, error: ControlError::Input(InputError::NonFinite { channel: 13 }) });
        let single_err = singles[2].step(&bad[2]).unwrap_err();
        assert_eq!(err.error, single_err);
        assert_eq!(group.scm.reservoir().states(), &before);
        group.reset();
        assert_eq!(group.oa.previous_outputs(), &[[0.0; 2]; 4]);
    }
}
