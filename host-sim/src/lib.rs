//! # modrc-sim
//!
//! A fast, deterministic 2D e-puck world — the stand-in for the paper's Webots setup — in which
//! the robot-side code of `modrc-core` (teachers, networks, hierarchy, vector method) is driven
//! exactly as the firmware drives it: one [`Observation`](modrc_core::Observation) in, one
//! [`WheelSpeeds`](modrc_core::WheelSpeeds) out, every 64 ms.
//!
//! ## Quick start
//!
//! ```
//! use modrc_core::teacher::BraitenbergAvoidance;
//! use modrc_sim::{builtin, metrics, Simulation};
//!
//! let arena = builtin::arena("oa-train").unwrap();
//! let mut sim = Simulation::new(&arena, 7); // a run is a pure function of (arena, seed, controller)
//! let trace = sim.run(&mut BraitenbergAvoidance::default(), 500).unwrap();
//! assert_eq!(metrics::collision_count(&trace), 0);
//! // Row k: the senses at the start of step k and the speeds the teacher chose for it — a dataset.
//! let row = &trace.steps[10];
//! let (_inputs, _targets) = (row.distances, [row.speeds.left, row.speeds.right]);
//! ```
//!
//! Step by step, e.g. to feed a network or record something custom:
//!
//! ```
//! # use modrc_sim::{builtin, Simulation};
//! # use modrc_core::WheelSpeeds;
//! let mut sim = Simulation::new(&builtin::arena("gs-test").unwrap(), 1);
//! let obs = sim.observe();               // 8 distances 0..255, 8 camera blocks 0/1
//! let pixels = sim.camera_image();       // the 4×120 RGB crop behind obs.camera
//! let record = sim.step(WheelSpeeds::new(100.0, 120.0)); // one 64 ms step, returns its trace row
//! assert_eq!(record.distances, obs.distances);
//! ```
//!
//! ## Units and conventions
//! SI throughout: metres, seconds, radians (heading 0 along +x, counter-clockwise positive);
//! wheel speeds in e-puck steps/s, limited to ±300. Distance sensor 0 faces forward, the others
//! follow counter-clockwise every 45°; their range (4–80 cm → 255..0) is measured from the **body
//! surface**. Camera column 0 and block 0 are on the robot's left.
//!
//! ## Modules
//! | module | what |
//! |---|---|
//! | [`sim`] | [`Simulation`]: `observe`, `step`, `run`, `camera_image`; [`SimConfig`] |
//! | [`arena`] | the TOML arena format, validation with line-numbered errors, [`Arena`] |
//! | [`builtin`] | the paper's arenas: `oa-train`, `gs-train`, `oa-test`, `gs-test`, `hierarchy`, `scenario1`, `scenario2`, `risky` |
//! | [`supervisor`] | scripted events, catches, random moves |
//! | [`trace`] | per-step records, events, collisions |
//! | [`metrics`] | distance, collisions, catches, stall vs spin |
//! | [`rooms`] | seeded random rooms (`room-<seed>`): unseen arenas for generalisation tests |
//! | [`robot`] | e-puck body and exact differential-drive arcs |
//! | [`sensors`] | distance rays and the camera renderer |
//! | [`world`] | solids, ray casts, contact resolution (never penetrates) |
//! | [`geometry`] | vectors, segments, circles |
//!
//! ## Promises
//! * **Deterministic**: no clocks, no global RNG; sensor noise and random object moves come from
//!   the run's seed. Two runs with the same inputs give bit-identical traces.
//!   Its trigonometry, logarithm and `hypot` are the `libm` crate's, never the platform's C
//!   library's, so a trace's bits are the same on every platform.
//! * **No penetration**: the body is pushed out of contacts along the surface normal (sliding),
//!   and where that cannot work (a gap narrower than the robot) it stays put.
//! * **No allocation per step** in sensing and motion (a step allocates only when the supervisor
//!   reports an event).
#![warn(missing_docs)]

pub mod arena;
pub mod builtin;
pub mod geometry;
pub mod metrics;
pub mod robot;
pub mod rooms;
pub mod sensors;
pub mod sim;
pub mod supervisor;
pub mod trace;
pub mod world;

pub use arena::{Arena, ArenaError};
pub use robot::{Pose, RobotSpec};
pub use sim::{ConfigError, RunError, SimConfig, Simulation};
pub use trace::{StepRecord, Trace};
