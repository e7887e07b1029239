//! # modrc-core
//!
//! The robot-side half of *Modular Reservoir Computing Networks for Imitation Learning of
//! Multiple Robot Behaviors*: Echo State Networks and everything the e-puck itself runs.
//!
//! ## Promises
//! * `#![no_std]`, no `alloc`, no `unsafe` (but for the opt-in `arm-dsp` loop below): the same
//!   code runs in the host simulator and on a Cortex-M4F, and on the same blob and inputs both
//!   produce the same bits.
//! * Sizes are const generics — neurons `N`, inputs `I`, outputs `O`, sparse in-degree `K` — so a
//!   shape mismatch does not compile. Large dense forms can be filled in place on the host.
//! * No panics on any input: untrusted data (blobs, sensor values) is validated into typed errors;
//!   after validation, stepping a network cannot fail except on a non-finite input, which is
//!   rejected without touching the state.
//! * Determinism: every random choice comes from an explicit seed ([`rng`]); the caller passes
//!   time and randomness in.
//! * Same bits in every form: the dense, sparse and seeded forms of one definition give
//!   bit-identical states ([`kernel`] fixes every summation order), whatever SIMD width the
//!   compiler uses; `-C target-cpu=native` only makes the host faster.
//!
//! ## Non-finite inputs
//! A NaN or infinite sensor value is **rejected, never sanitised**: [`Esn::step`] returns
//! [`normalise::InputError::NonFinite`] naming the channel, and [`Hierarchy::step`] /
//! [`Controller::control`] return [`ControlError::Input`] (distance channels 0–7, camera 8–15,
//! for every controller: [`Observation::check`]) before any module or teacher changes — state,
//! memory, previous output and last input stay exactly as they were, so the next good step
//! continues as if the bad one never happened. The caller decides what the wheels do (the
//! firmware stops them). Below that check a network cannot be poisoned: finite inputs of any size
//! keep every state in `[−1, 1]` (a NaN pre-activation from an overflowing input term counts as
//! `tanh = 0`, see [`kernel::leaky_update`]), and an overflowing readout sum is held finite
//! ([`kernel::finite_output`]), so the fed-back output never turns NaN.
//!
//! ## Features
//! * `fast-tanh` — a faster `tanh` approximation (see [`activation`]).
//! * `arm-dsp` — Cortex-M4/M7 only: the seeded Q15 row loop in audited inline assembly on `SMLALD`,
//!   bit-identical to the portable loop ([`kernel::seeded_q15_row`]); the firmware enables it.
//!
//! ## From the paper to the modules
//! | paper | module |
//! |---|---|
//! | a behaviour: senses in, wheel speeds out | [`controller`] |
//! | §II reservoir definition, presets of §IV–V | [`definition`] |
//! | random weights from `(seed, row, column)` | [`rng`] |
//! | eq. (3) leaky-integrator state update | [`reservoir`], arithmetic in [`kernel`] |
//! | dense / sparse / seeded `W_r^r` | [`recurrent`] |
//! | eq. (2), (4) readout on `[u; x; y_prev; 1]` | [`readout`] |
//! | eq. (5) normalisation, speeds `/ 300` | [`normalise`] |
//! | one trained module (OA, GS or S&CM) | [`esn`] |
//! | Fig. 6 hierarchy OA + GS → S&CM | [`hierarchy`] |
//! | §III camera preprocessing 4×120 → 1×8 | [`camera`] |
//! | §IV teachers: Braitenberg OA, red-target GS; the S&CM's switch teacher (ours) | [`teacher`] |
//! | §V baseline: the vector method | [`vector_method`] |
//! | trained weights on disk and in flash | [`blob`] |
//! | several robots in lockstep (host sweeps) | [`batch`] |
//! | `tanh` | [`activation`] |
#![no_std]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used, clippy::panic))]
#![warn(missing_docs)]

#[cfg(test)]
extern crate std; // cfg(test) only: unit tests may use Vec and vec!; the library never does

pub mod activation;
pub mod batch;
pub mod blob;
pub mod camera;
pub mod controller;
pub mod definition;
pub mod esn;
pub mod hierarchy;
pub mod kernel;
pub mod normalise;
pub mod readout;
pub mod recurrent;
pub mod reservoir;
pub mod rng;
pub mod teacher;
pub mod vector_method;

pub use controller::{ControlError, Controller, Observation, WheelSpeeds};
pub use definition::{ModuleKind, ReservoirDef, WeightScheme};
pub use esn::Esn;
pub use hierarchy::Hierarchy;
