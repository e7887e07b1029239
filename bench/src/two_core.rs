//! The hierarchy of Fig. 6 stepped on two cores, bit-identical to the one-core
//! [`Hierarchy`](modrc_core::Hierarchy).
//!
//! The S&CM's recurrent term `W·x(t−1)` does not depend on this step's OA and GS outputs, so a
//! second core multiplies the lower rows of the S&CM matrix while the first core steps OA and GS
//! (unchanged [`Esn`] modules). The first core then hands the S&CM input `u(t)` to the worker,
//! which finishes its rows (input term, leaky update), while it multiplies and finishes the upper
//! rows itself; it reads out once both halves are done. Each neuron's sum is formed by the same
//! kernel in the same order whichever core computes it, so no bit changes (tested against the
//! one-core hierarchy).
//!
//! The second core is a persistent worker thread that spins briefly on an atomic between steps
//! (then parks), so a hand-off costs well under a microsecond when the core is free. If the worker
//! has not claimed the job by the time the first core has finished its own rows (its core is busy
//! with other work), the first core takes the job back and computes those rows itself, so a busy
//! machine costs about a one-core step rather than a wait for the scheduler. Only the S&CM's
//! UniformQ15 scheme is split (its row-major rows are what [`kernel::dense_q15_product`] takes for
//! any range of rows). Built from safe Rust only: the worker owns its rows' weights, and the
//! quantised state, its rows of the state and the input travel through a mutex (a few KB of
//! copies per step).

use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use modrc_core::controller::{ControlError, Controller, Observation, WheelSpeeds, CAMERA_BLOCKS, DISTANCE_SENSORS};
use modrc_core::hierarchy::{scm_input, HierarchyOutputs, SCM_INPUTS};
use modrc_core::normalise::{InputError, ZScore};
use modrc_core::recurrent::Recurrent;
use modrc_core::{kernel, Esn, ReservoirDef};

use crate::split::SplitModule;

/// States of the worker's job: none posted, posted, claimed by the worker, taken back by the
/// first core (the worker had not started: its core is busy), or shutting down.
const NO_JOB: u8 = 0;
const POSTED: u8 = 1;
const CLAIMED: u8 = 2;
const TAKEN_BACK: u8 = 3;
const QUIT: u8 = 4;

/// Spins (with `spin_loop` hints) before a waiting worker parks (a few milliseconds).
const SPINS_BEFORE_PARKING: u32 = 1 << 16;

/// What the two threads exchange each step.
struct Io {
    /// Quantised S&CM state `q(t−1)` (all rows).
    q: Vec<i16>,
    /// The worker's rows of the S&CM state: `x(t−1)` in, `x(t)` out.
    state: Vec<f32>,
    /// The normalised input `u(t)`, or `None` if the step was rejected.
    u: Option<Vec<f32>>,
}

struct Shared {
    job: AtomicU8,
    input_ready: AtomicBool,
    done: AtomicBool,
    io: Mutex<Io>,
}

/// The lower share of a Q15 reservoir: rows `split .. n` (the worker's, unless taken back).
pub(crate) struct Rows {
    /// The reservoir's definition (scale, input magnitude, leak rate).
    pub(crate) def: ReservoirDef,
    /// The rows' Q15 weights, row-major.
    pub(crate) weights: Vec<i16>,
    /// The rows' input codes, row-major.
    pub(crate) codes: Vec<i8>,
    /// The rows' bias weights.
    pub(crate) bias: Vec<f32>,
}

impl Rows {
    /// The rows' product, then (if the step goes ahead) their input term and leaky update.
    fn step(&self, q: &[i16], u: Option<&[f32]>, pre: &mut [f32], state: &mut [f32]) {
        kernel::dense_q15_product(&self.weights, self.def.scale, q, pre);
        if let Some(u) = u {
            kernel::add_input_and_bias(&self.codes, self.def.input_magnitude, &self.bias, u, pre);
            kernel::leaky_update(self.def.leak_rate, pre, state);
        }
    }
}

/// The second core: runs the lower rows of a reservoir step when it claims the posted job.
pub(crate) struct Worker {
    shared: Arc<Shared>,
    rows: Arc<Rows>,
    /// Scratch for the lower rows' pre-activations when the first core takes the job back.
    pre: Vec<f32>,
    /// Steps whose lower rows the first core took back.
    pub(crate) taken_back: u64,
    thread: Option<JoinHandle<()>>,
}

/// Spins, then parks, until `ready()`; false if the worker is shutting down first.
fn wait_until(shared: &Shared, ready: impl Fn() -> bool) -> bool {
    let mut spins = 0u32;
    loop {
        if shared.job.load(Ordering::Acquire) == QUIT {
            return false;
        }
        if ready() {
            return true;
        }
        if spins < SPINS_BEFORE_PARKING {
            spins += 1;
            std::hint::spin_loop();
        } else {
            std::thread::park();
        }
    }
}

impl Worker {
    /// Starts the worker thread for `rows` of a reservoir of `n` neurons.
    pub(crate) fn spawn(rows: Rows, n: usize) -> std::io::Result<Self> {
        let lower = rows.bias.len();
        let shared = Arc::new(Shared {
            job: AtomicU8::new(NO_JOB),
            input_ready: AtomicBool::new(false),
            done: AtomicBool::new(false),
            io: Mutex::new(Io { q: vec![0; n], state: vec![0.0; lower], u: None }),
        });
        let rows = Arc::new(rows);
        let (theirs, their_rows) = (Arc::clone(&shared), Arc::clone(&rows));
        let thread = std::thread::Builder::new().name("modrc-scm-rows".into()).spawn(move || {
            let (mut q, mut state, mut pre) = (vec![0i16; n], vec![0.0f32; lower], vec![0.0f32; lower]);
            let lock = || theirs.io.lock().unwrap_or_else(PoisonError::into_inner);
            while wait_until(&theirs, || theirs.job.load(Ordering::Acquire) == POSTED) {
                if theirs.job.compare_exchange(POSTED, CLAIMED, Ordering::AcqRel, Ordering::Acquire).is_err() {
                    continue; // the first core took it back
                }
                {
                    let io = lock();
                    q.copy_from_slice(&io.q);
                    state.copy_from_slice(&io.state);
                }
                kernel::dense_q15_product(&their_rows.weights, their_rows.def.scale, &q, &mut pre);
                if !wait_until(&theirs, || theirs.input_ready.load(Ordering::Acquire)) {
                    return;
                }
                let u = lock().u.clone();
                if let Some(u) = &u {
                    let r = &their_rows;
                    kernel::add_input_and_bias(&r.codes, r.def.input_magnitude, &r.bias, u, &mut pre);
                    kernel::leaky_update(r.def.leak_rate, &pre, &mut state);
                    lock().state.copy_from_slice(&state);
                }
                theirs.done.store(true, Ordering::Release);
            }
        })?;
        Ok(Self { shared, rows, pre: vec![0.0; lower], taken_back: 0, thread: Some(thread) })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Io> {
        self.shared.io.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn unpark(&self) {
        if let Some(t) = &self.thread {
            t.thread().unpark();
        }
    }

    /// Posts the lower rows' job: `q(t−1)` and their rows of `x(t−1)`.
    pub(crate) fn post(&self, q: &[i16], state: &[f32]) {
        {
            let mut io = self.lock();
            io.q.copy_from_slice(q);
            io.state.copy_from_slice(state);
        }
        self.shared.input_ready.store(false, Ordering::Release);
        self.shared.done.store(false, Ordering::Release);
        self.shared.job.store(POSTED, Ordering::Release);
        self.unpark();
    }

    /// Hands `u(t)` over (`None`: the step is rejected and the lower rows stay as they were).
    pub(crate) fn post_input(&self, u: Option<&[f32]>) {
        {
            let mut io = self.lock();
            match (&mut io.u, u) {
                (Some(slot), Some(u)) if slot.len() == u.len() => slot.copy_from_slice(u),
                (slot, u) => *slot = u.map(<[f32]>::to_vec),
            }
        }
        self.shared.input_ready.store(true, Ordering::Release);
        self.unpark();
    }

    /// The lower rows of `x(t)` into `state` (unless the step was rejected): the worker's, or, if it
    /// has not claimed the job yet, computed here on the calling core.
    pub(crate) fn finish(&mut self, q: &[i16], u: Option<&[f32]>, state: &mut [f32]) {
        let taken = self.shared.job.compare_exchange(POSTED, TAKEN_BACK, Ordering::AcqRel, Ordering::Acquire);
        if taken.is_ok() {
            self.taken_back += 1;
            self.rows.step(q, u, &mut self.pre, state);
        } else {
            let mut spins = 0u32;
            while !self.shared.done.load(Ordering::Acquire) {
                spins = spins.wrapping_add(1);
                if spins % 256 == 0 {
                    std::thread::yield_now();
                } else {
                    std::hint::spin_loop();
                }
            }
            let io = self.lock();
            if io.u.is_some() {
                state.copy_from_slice(&io.state);
            }
        }
        self.shared.job.store(NO_JOB, Ordering::Release);
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.shared.job.store(QUIT, Ordering::Release);
        self.unpark();
        if let Some(t) = self.thread.take() {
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
    normaliser: ZScore<SCM_INPUTS>,
    scm: SplitModule,
    #[cfg(test)]
    test_pause: std::time::Duration,
}

impl<const NO: usize, const NG: usize, WO: Recurrent<NO>, WG: Recurrent<NG>> TwoCoreHierarchy<NO, NG, WO, WG> {
    /// OA and GS as given; the S&CM rebuilt from `scm`'s definition (UniformQ15), normalisation and
    /// readout, at rest. The worker thread computes rows `split ..`, the first core rows `.. split`
    /// after stepping OA and GS (which also take time: a split below the middle balances the cores).
    pub fn new<const NS: usize, WS: Recurrent<NS>>(
        oa: Esn<DISTANCE_SENSORS, NO, 2, WO>,
        gs: Esn<CAMERA_BLOCKS, NG, 2, WG>,
        scm: &Esn<SCM_INPUTS, NS, 2, WS>,
        split: usize,
    ) -> Result<Self, TwoCoreError> {
        Ok(Self {
            oa,
            gs,
            normaliser: *scm.normaliser(),
            scm: SplitModule::with_split(scm.definition(), scm.readout(), split)?,
            #[cfg(test)]
            test_pause: std::time::Duration::ZERO,
        })
    }

    /// The S&CM state `x[k]`.
    pub fn scm_state(&self) -> &[f32] {
        self.scm.state()
    }

    /// How many steps so far ran the lower rows on the first core because the worker had not
    /// claimed them in time (its core busy); the others ran them on the worker.
    pub fn steps_taken_back(&self) -> u64 {
        self.scm.steps_taken_back()
    }

    /// One step of all three modules, as [`Hierarchy::step`](modrc_core::Hierarchy::step) (same
    /// outputs, same errors; a non-finite sense is rejected before any module changes).
    pub fn step(&mut self, observation: &Observation) -> Result<HierarchyOutputs, ControlError> {
        observation.check()?;
        self.scm.begin();
        #[cfg(test)]
        std::thread::sleep(self.test_pause); // lets the worker claim the job (both paths are tested)
                                             // First core: OA and GS, then the S&CM's upper rows, while the worker does the lower ones.
        let first = (|| {
            let oa = self.oa.step(&observation.distances)?;
            let gs = self.gs.step(&observation.camera)?;
            let u = self.normaliser.apply(&scm_input(observation, &oa, &gs))?;
            Ok::<_, InputError>((oa, gs, u))
        })();
        match first {
            Ok((oa, gs, u)) => Ok(HierarchyOutputs { oa, gs, scm: self.scm.complete(&u) }),
            Err(e) => {
                self.scm.cancel();
                Err(e.into())
            }
        }
    }
}

impl<const NO: usize, const NG: usize, WO: Recurrent<NO>, WG: Recurrent<NG>> Controller
    for TwoCoreHierarchy<NO, NG, WO, WG>
{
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
        for (split, pause_ms) in [(1, 0), (13, 5), (35, 0), (35, 5), (69, 5)] {
            let mut one = Hierarchy::new(oa.clone(), gs.clone(), scm.clone());
            let mut two = TwoCoreHierarchy::new(oa.clone(), gs.clone(), &scm, split).unwrap();
            two.test_pause = std::time::Duration::from_millis(pause_ms);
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
            if pause_ms > 0 {
                // The worker had milliseconds to claim each job: it ran some (on an idle machine, all).
                assert!(two.steps_taken_back() < 42, "the worker never ran");
            }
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
