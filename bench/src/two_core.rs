//! The hierarchy of Fig. 6 stepped on two cores, bit-identical to the one-core
//! [`Hierarchy`](modrc_core::Hierarchy).
//!
//! The S&CM's recurrent term `W·x(t−1)` does not depend on this step's OA and GS outputs, so a
//! second core multiplies the lower rows of the S&CM matrix while the first core steps OA and GS
//! (unchanged [`Esn`] modules) and then multiplies the upper rows; the first core then adds the
//! S&CM's input term (which needs the OA/GS outputs), applies the leaky update and reads out.
//! Each neuron's sum is formed by the same kernel in the same order whichever core computes it,
//! so no bit changes (tested against the one-core hierarchy).
//!
//! The second core is a persistent worker thread that spins briefly on an atomic between steps
//! (then parks), so a hand-off costs well under a microsecond when the core is free; on a machine
//! whose cores are busy with other jobs each hand-off waits for the scheduler. Only the S&CM's
//! UniformQ15 scheme is split (its row-major rows are what [`kernel::dense_q15_product`] takes for
//! any range of rows). Built from safe Rust only: the worker owns its rows, and the state and the
//! products travel through a mutex (2.4 KB + 4 KB copies per step).

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use modrc_core::controller::{ControlError, Controller, Observation, WheelSpeeds, CAMERA_BLOCKS, DISTANCE_SENSORS};
use modrc_core::hierarchy::{scm_input, HierarchyOutputs, SCM_INPUTS};
use modrc_core::normalise::{check_finite, unit_to_speed, InputError, ZScore};
use modrc_core::readout::Readout;
use modrc_core::recurrent::Recurrent;
use modrc_core::{kernel, Esn, ReservoirDef, WeightScheme};

use crate::split::q15_rows;

/// Worker phases.
const IDLE: u8 = 0;
const POSTED: u8 = 1;
const DONE: u8 = 2;
const QUIT: u8 = 3;

/// Spins (with `spin_loop` hints) before the waiting worker parks, ≈ 0.1 ms.
const SPINS_BEFORE_PARKING: u32 = 1 << 16;

/// What the two threads exchange each step.
struct Io {
    /// Quantised S&CM state `q(t−1)` (all rows).
    q: Vec<i16>,
    /// The worker's rows of `W·q`, scaled (rows `split ..`).
    out: Vec<f32>,
}

struct Shared {
    phase: AtomicU8,
    io: Mutex<Io>,
}

/// The second core: multiplies rows `split .. n` of the S&CM matrix on request.
struct Worker {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    fn spawn(rows: Vec<i16>, n: usize, scale: f32) -> std::io::Result<Self> {
        let lower = rows.len() / n.max(1);
        let shared = Arc::new(Shared {
            phase: AtomicU8::new(IDLE),
            io: Mutex::new(Io { q: vec![0; n], out: vec![0.0; lower] }),
        });
        let theirs = Arc::clone(&shared);
        let thread = std::thread::Builder::new().name("modrc-scm-rows".into()).spawn(move || loop {
            let mut spins = 0u32;
            let phase = loop {
                match theirs.phase.load(Ordering::Acquire) {
                    POSTED => break POSTED,
                    QUIT => break QUIT,
                    _ if spins < SPINS_BEFORE_PARKING => {
                        spins += 1;
                        std::hint::spin_loop();
                    }
                    _ => std::thread::park(),
                }
            };
            if phase == QUIT {
                return;
            }
            {
                let mut io = theirs.io.lock().unwrap_or_else(PoisonError::into_inner);
                let Io { q, out } = &mut *io;
                kernel::dense_q15_product(&rows, scale, q, out);
            }
            theirs.phase.store(DONE, Ordering::Release);
        })?;
        Ok(Self { shared, thread: Some(thread) })
    }

    /// Hands `q` to the worker and starts it.
    fn post(&self, q: &[i16]) {
        self.shared.io.lock().unwrap_or_else(PoisonError::into_inner).q.copy_from_slice(q);
        self.shared.phase.store(POSTED, Ordering::Release);
        if let Some(t) = &self.thread {
            t.thread().unpark();
        }
    }

    /// Waits for the worker's rows and copies them into `out`.
    fn collect(&self, out: &mut [f32]) {
        let mut spins = 0u32;
        while self.shared.phase.load(Ordering::Acquire) != DONE {
            spins = spins.wrapping_add(1);
            if spins % 1024 == 0 {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
        out.copy_from_slice(&self.shared.io.lock().unwrap_or_else(PoisonError::into_inner).out);
        self.shared.phase.store(IDLE, Ordering::Release);
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.shared.phase.store(QUIT, Ordering::Release);
        if let Some(t) = self.thread.take() {
            t.thread().unpark();
            let _ = t.join();
        }
    }
}

/// Why a [`TwoCoreHierarchy`] could not be built.
#[derive(Debug)]
pub enum TwoCoreError {
    /// The S&CM definition is not in the UniformQ15 scheme.
    NotQ15,
    /// The split row is not inside `1 .. neurons`.
    BadSplit {
        /// The requested first row of the worker.
        split: usize,
        /// The S&CM's neurons.
        neurons: usize,
    },
    /// The worker thread could not be started.
    Spawn(std::io::Error),
}

impl std::fmt::Display for TwoCoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotQ15 => write!(f, "the two-core S&CM needs the UniformQ15 scheme"),
            Self::BadSplit { split, neurons } => write!(f, "split row {split} is not in 1..{neurons}"),
            Self::Spawn(e) => write!(f, "cannot start the worker thread: {e}"),
        }
    }
}

impl std::error::Error for TwoCoreError {}

/// The hierarchy with its S&CM product split over two cores (see the module documentation).
pub struct TwoCoreHierarchy<const NO: usize, const NG: usize, WO, WG> {
    /// Obstacle avoidance, stepped on the first core.
    pub oa: Esn<DISTANCE_SENSORS, NO, 2, WO>,
    /// Goal seeking, stepped on the first core.
    pub gs: Esn<CAMERA_BLOCKS, NG, 2, WG>,
    def: ReservoirDef,
    normaliser: ZScore<SCM_INPUTS>,
    n: usize,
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

impl<const NO: usize, const NG: usize, WO: Recurrent<NO>, WG: Recurrent<NG>> TwoCoreHierarchy<NO, NG, WO, WG> {
    /// OA and GS as given; the S&CM rebuilt from `scm`'s definition (UniformQ15), normalisation and
    /// readout, at rest. The worker thread multiplies rows `split ..`, the first core rows `.. split`
    /// after stepping OA and GS (which also take time: a split below the middle balances the cores).
    pub fn new<const NS: usize, WS: Recurrent<NS>>(
        oa: Esn<DISTANCE_SENSORS, NO, 2, WO>,
        gs: Esn<CAMERA_BLOCKS, NG, 2, WG>,
        scm: &Esn<SCM_INPUTS, NS, 2, WS>,
        split: usize,
    ) -> Result<Self, TwoCoreError> {
        let def = *scm.definition();
        if def.scheme != WeightScheme::UniformQ15 {
            return Err(TwoCoreError::NotQ15);
        }
        let n = NS;
        if split == 0 || split >= n {
            return Err(TwoCoreError::BadSplit { split, neurons: n });
        }
        let mut rows = q15_rows(&def, n);
        let lower_rows = rows.split_off(split * n);
        let worker = Worker::spawn(lower_rows, n, def.scale).map_err(TwoCoreError::Spawn)?;
        let readout: &Readout<SCM_INPUTS, NS, 2> = scm.readout();
        let codes = (0..n).flat_map(|i| (0..SCM_INPUTS).map(move |j| (i, j)));
        Ok(Self {
            oa,
            gs,
            def,
            normaliser: *scm.normaliser(),
            n,
            split,
            upper_rows: rows,
            codes: codes.map(|(i, j)| def.input_code(i as u32, j as u32)).collect(),
            bias: (0..n).map(|i| def.bias_weight(i as u32)).collect(),
            state: vec![0.0; n],
            pre: vec![0.0; n],
            q: vec![0; n],
            w_u: readout.w_u.as_flattened().to_vec(),
            w_x: readout.w_x.as_flattened().to_vec(),
            w_y: readout.w_y.as_flattened().to_vec(),
            w_b: readout.w_b.to_vec(),
            previous: [0.0; 2],
            worker,
        })
    }

    /// The S&CM state `x[k]`.
    pub fn scm_state(&self) -> &[f32] {
        &self.state
    }

    /// One step of all three modules, as [`Hierarchy::step`](modrc_core::Hierarchy::step) (same
    /// outputs, same errors; a non-finite sense is rejected before any module changes).
    pub fn step(&mut self, observation: &Observation) -> Result<HierarchyOutputs, ControlError> {
        check_finite(&observation.distances)?;
        check_finite(&observation.camera).map_err(|e| match e {
            InputError::NonFinite { channel } => InputError::NonFinite { channel: channel + DISTANCE_SENSORS },
            other => other,
        })?;
        kernel::quantise_states(&self.state, &mut self.q);
        self.worker.post(&self.q);
        // First core: OA, GS and the upper rows of the S&CM product, while the worker does the rest.
        let first = (|| {
            let oa = self.oa.step(&observation.distances)?;
            let gs = self.gs.step(&observation.camera)?;
            let u = self.normaliser.apply(&scm_input(observation, &oa, &gs))?;
            Ok::<_, InputError>((oa, gs, u))
        })();
        let (upper, lower) = self.pre.split_at_mut(self.split);
        kernel::dense_q15_product(&self.upper_rows, self.def.scale, &self.q, upper);
        self.worker.collect(lower);
        let (oa, gs, u) = first?;
        kernel::add_input_and_bias(&self.codes, self.def.input_magnitude, &self.bias, &u, &mut self.pre);
        kernel::leaky_update(self.def.leak_rate, &self.pre, &mut self.state);
        let mut scm = [0.0f32; 2];
        kernel::readout(&self.w_u, &self.w_x, &self.w_y, &self.w_b, &u, &self.state, &self.previous, &mut scm);
        self.previous = scm;
        debug_assert_eq!(self.state.len(), self.n);
        Ok(HierarchyOutputs { oa, gs, scm })
    }
}

impl<const NO: usize, const NG: usize, WO: Recurrent<NO>, WG: Recurrent<NG>> Controller
    for TwoCoreHierarchy<NO, NG, WO, WG>
{
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        let out = self.step(observation)?;
        Ok(WheelSpeeds::new(unit_to_speed(out.scm[0]), unit_to_speed(out.scm[1])))
    }

    fn reset(&mut self) {
        self.oa.reset();
        self.gs.reset();
        self.state.fill(0.0);
        self.previous = [0.0; 2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{module, normaliser, readout, with_circular_scale};
    use modrc_core::recurrent::{DenseF32, DenseQ15, FromDefinition};
    use modrc_core::{Controller, Hierarchy, ModuleKind};

    #[test]
    fn two_core_hierarchy_is_bit_identical_to_one_core() {
        let oa_def = with_circular_scale(ReservoirDef { neurons: 30, ..ReservoirDef::paper_oa(5) });
        let gs_def = with_circular_scale(ReservoirDef { neurons: 44, ..ReservoirDef::paper_gs(6) }.with_q15());
        let scm_def = with_circular_scale(ReservoirDef { neurons: 70, ..ReservoirDef::paper_scm(7) }.with_q15());
        let wo = DenseF32::<30>::from_definition(&oa_def).unwrap();
        let wg = DenseQ15::<44>::from_definition(&gs_def).unwrap();
        let ws = DenseQ15::<70>::from_definition(&scm_def).unwrap();
        let oa = module::<8, 30, _>(ModuleKind::ObstacleAvoidance, &oa_def, &wo).unwrap();
        let gs = module::<8, 44, _>(ModuleKind::GoalSeeking, &gs_def, &wg).unwrap();
        let scm = module::<20, 70, _>(ModuleKind::SwitchCombination, &scm_def, &ws).unwrap();
        for split in [1, 13, 35, 69] {
            let mut one = Hierarchy::new(oa.clone(), gs.clone(), scm.clone());
            let mut two = TwoCoreHierarchy::new(oa.clone(), gs.clone(), &scm, split).unwrap();
            for k in 0..40 {
                let obs = Observation {
                    distances: core::array::from_fn(|i| ((k * 8 + i) as f32 * 0.71).sin().abs() * 255.0),
                    camera: core::array::from_fn(|i| f32::from((k + i) % 5 == 0)),
                };
                let (a, b) = (one.step(&obs).unwrap(), two.step(&obs).unwrap());
                let bits = |o: HierarchyOutputs| [o.oa, o.gs, o.scm].map(|v| v.map(f32::to_bits));
                assert_eq!(bits(a), bits(b), "split {split}, step {k}");
                let same =
                    one.scm.reservoir().state().iter().zip(two.scm_state()).all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(same, "split {split}, step {k}");
            }
            let obs = Observation { distances: [30.0; 8], camera: [1.0; 8] };
            let (a, b) = (one.control(&obs).unwrap(), two.control(&obs).unwrap());
            assert_eq!((a.left.to_bits(), a.right.to_bits()), (b.left.to_bits(), b.right.to_bits()));
            one.reset();
            two.reset();
            assert!(two.scm_state().iter().all(|&x| x == 0.0));
            assert_eq!(one.step(&obs).unwrap(), two.step(&obs).unwrap());
            let mut bad = Observation { distances: [0.0; 8], camera: [0.0; 8] };
            bad.camera[3] = f32::NAN;
            assert_eq!(two.step(&bad).unwrap_err(), one.step(&bad).unwrap_err());
        }
        assert!(matches!(TwoCoreHierarchy::new(oa.clone(), gs.clone(), &scm, 70), Err(TwoCoreError::BadSplit { .. })));
        let f32_scm: Esn<20, 70, 2, DenseF32<70>> = Esn::new(
            ModuleKind::SwitchCombination,
            &ReservoirDef { neurons: 70, ..ReservoirDef::paper_scm(7) },
            normaliser(ModuleKind::SwitchCombination),
            readout(3),
        )
        .unwrap();
        assert!(matches!(TwoCoreHierarchy::new(oa, gs, &f32_scm, 10), Err(TwoCoreError::NotQ15)));
    }
}
