//! The simulation loop: observe at the start of a step, hold the commanded wheel speeds for one
//! 64 ms control step along the exact arc, resolve contacts, then let the supervisor act.
//!
//! A run is a pure function of (arena, configuration, seed, the controller's commands): the same
//! inputs give the same trace, bit for bit.

use modrc_core::camera::{preprocess, CameraImage, RedThreshold};
use modrc_core::rng::{mix64, SplitMix64};
use modrc_core::{ControlError, Controller, Observation, WheelSpeeds};
use rand_core::RngCore;

use crate::arena::Arena;
use crate::robot::{integrate, Pose, RobotSpec};
use crate::sensors::{Beam, CameraRenderer, CameraSpec, DistanceSensorSpec, SENSOR_COUNT};
use crate::supervisor::Supervisor;
use crate::trace::{Collision, StepRecord, Trace};
use crate::world::World;

/// Everything about a run that is not the arena: robot, sensors, camera, thresholds
/// ([`SimConfig::validate`] says which values make sense).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Body and drive.
    pub robot: RobotSpec,
    /// Long-range distance sensors.
    pub sensors: DistanceSensorSpec,
    /// Camera optics.
    pub camera: CameraSpec,
    /// Red threshold of the §III preprocessing.
    pub red: RedThreshold,
    /// Overrides the arena's catch distance (robot centre to target surface, metres).
    pub catch_distance: Option<f64>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            robot: RobotSpec::EPUCK,
            sensors: DistanceSensorSpec::PAPER,
            camera: CameraSpec::PAPER,
            red: RedThreshold::DEFAULT,
            catch_distance: None,
        }
    }
}

/// What is wrong with a [`SimConfig`] (or with an arena's start for it).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ConfigError {
    /// A value that must be a finite positive number is not.
    NotPositive {
        /// Which field.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A value that must be a finite number, zero or more, is not.
    Negative {
        /// Which field.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// The distance sensors' `min_range` is not below their `max_range`.
    SensorRange,
    /// The distance sensors have no rays.
    NoRays,
    /// A lobe's `edge_reach` is not in (0, 1].
    EdgeReach(f64),
    /// A forward strip has fewer than 2 rays.
    StripRays(usize),
    /// The camera's field of view is not below 180°.
    FieldOfView(f64),
    /// A wheel at full speed travels as far as the body radius in one control step, so the body
    /// could pass through a thin wall between two steps.
    TooFast {
        /// Wheel travel per step at `max_speed`, metres.
        travel: f64,
        /// The body radius, metres.
        body_radius: f64,
    },
    /// The arena's start overlaps a wall or object for this body radius (the arena itself is
    /// checked for the e-puck's).
    StartInsideSolid {
        /// The body radius, metres.
        body_radius: f64,
    },
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotPositive { field, value } => {
                write!(f, "`{field}` must be a finite positive number, found {value}")
            }
            Self::Negative { field, value } => write!(f, "`{field}` must be a finite number ≥ 0, found {value}"),
            Self::SensorRange => f.write_str("the distance sensors' `min_range` must be below `max_range`"),
            Self::NoRays => f.write_str("the distance sensors need at least one ray each"),
            Self::EdgeReach(v) => write!(f, "a sensor lobe's `edge_reach` must lie in (0, 1], found {v}"),
            Self::StripRays(n) => write!(f, "the forward strip needs at least 2 rays, found {n}"),
            Self::FieldOfView(v) => write!(f, "the camera's `field_of_view` must be below π rad (180°), found {v}"),
            Self::TooFast { travel, body_radius } => write!(
                f,
                "a wheel at `max_speed` travels {travel} m per control step, not below the body radius \
                 {body_radius} m: lower `max_speed` or `control_step`"
            ),
            Self::StartInsideSolid { body_radius } => {
                write!(f, "the robot's start overlaps a wall or object with a body radius of {body_radius} m")
            }
        }
    }
}

impl std::error::Error for ConfigError {}

impl SimConfig {
    /// Checks every value: lengths, times and speeds finite and positive, noise, ranges and angles
    /// finite and not negative, and a wheel's travel per control step at `max_speed` below the
    /// body radius (the contact resolution assumes that a step cannot jump past a thin wall).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let positive = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ConfigError::NotPositive { field, value })
            }
        };
        let not_negative = |field, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(ConfigError::Negative { field, value })
            }
        };
        let r = &self.robot;
        positive("body_radius", r.body_radius)?;
        positive("wheel_radius", r.wheel_radius)?;
        positive("axle", r.axle)?;
        positive("steps_per_revolution", r.steps_per_revolution)?;
        positive("max_speed", r.max_speed)?;
        positive("control_step", r.control_step)?;
        let travel = r.max_speed * std::f64::consts::TAU / r.steps_per_revolution * r.wheel_radius * r.control_step;
        if travel >= r.body_radius {
            return Err(ConfigError::TooFast { travel, body_radius: r.body_radius });
        }
        let s = &self.sensors;
        not_negative("min_range", s.min_range)?;
        positive("max_range", s.max_range)?;
        if s.min_range >= s.max_range {
            return Err(ConfigError::SensorRange);
        }
        not_negative("noise_std", s.noise_std)?;
        not_negative("cone_half_angle", s.cone_half_angle)?;
        if s.rays == 0 {
            return Err(ConfigError::NoRays);
        }
        if let Beam::Lobe { edge_reach } = s.beam {
            if !(edge_reach > 0.0 && edge_reach <= 1.0) {
                return Err(ConfigError::EdgeReach(edge_reach));
            }
        }
        if let Some(strip) = s.forward_strip {
            positive("half_width", strip.half_width)?;
            if strip.rays < 2 {
                return Err(ConfigError::StripRays(strip.rays));
            }
        }
        positive("field_of_view", self.camera.field_of_view)?;
        if self.camera.field_of_view >= std::f64::consts::PI {
            return Err(ConfigError::FieldOfView(self.camera.field_of_view));
        }
        not_negative("offset", self.camera.offset)?;
        not_negative("min_red", f64::from(self.red.min_red))?;
        not_negative("min_excess", f64::from(self.red.min_excess))?;
        if let Some(c) = self.catch_distance {
            positive("catch_distance", c)?;
        }
        Ok(())
    }
}

/// A controller failed during [`Simulation::run`].
#[derive(Clone, Debug, PartialEq)]
pub struct RunError {
    /// Step at which it failed.
    pub step: u64,
    /// The controller's error.
    pub error: ControlError,
    /// The trace up to (not including) the failed step.
    pub partial: Trace,
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "controller failed at step {}: {}", self.step, self.error)
    }
}

impl std::error::Error for RunError {}

/// One robot in one arena.
#[derive(Clone, Debug)]
pub struct Simulation {
    arena_name: String,
    seed: u64,
    config: SimConfig,
    world: World,
    supervisor: Supervisor,
    renderer: CameraRenderer,
    noise: SplitMix64,
    pose: Pose,
    step: u64,
    in_contact: bool,
    /// The senses at the start of the current step, once computed; `image` is rendered with them.
    senses: Option<Observation>,
    image: CameraImage,
}

impl Simulation {
    /// A simulation of `arena` with the default configuration, seeded with `seed`. (The default is
    /// valid, and a parsed arena's start is checked for its body radius.)
    pub fn new(arena: &Arena, seed: u64) -> Self {
        Self::build(arena, seed, SimConfig::default())
    }

    /// A simulation of `arena` with `config`, seeded with `seed`, once [`SimConfig::validate`]
    /// accepts `config` and the arena's start is clear of every solid for its body radius.
    pub fn with_config(arena: &Arena, seed: u64, config: SimConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let body_radius = config.robot.body_radius;
        if !arena.start_is_clear(body_radius) {
            return Err(ConfigError::StartInsideSolid { body_radius });
        }
        Ok(Self::build(arena, seed, config))
    }

    fn build(arena: &Arena, seed: u64, config: SimConfig) -> Self {
        let mut world = arena.initial_world();
        let catch = config.catch_distance.unwrap_or(arena.catch_distance);
        let mut supervisor = Supervisor::new(arena, seed, catch);
        supervisor.start(&mut world, arena.start.position, config.robot.body_radius);
        Self {
            arena_name: arena.name.clone(),
            seed,
            config,
            world,
            supervisor,
            renderer: CameraRenderer::new(config.camera),
            noise: SplitMix64::new(mix64(seed ^ 0x4E4F_4953_4530_0001)),
            pose: arena.start,
            step: 0,
            in_contact: false,
            senses: None,
            image: CameraImage::default(),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The world as it is now.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The robot's pose now.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Index of the current step (number of steps simulated so far).
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// Simulated time at the start of the current step, seconds.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.config.robot.control_step
    }

    /// Catches so far.
    pub fn catches(&self) -> u64 {
        self.supervisor.catches()
    }

    /// The catch distance in use, metres (robot centre to target surface).
    pub fn catch_distance(&self) -> f64 {
        self.supervisor.catch_distance()
    }

    fn gaussian(&mut self) -> f64 {
        // Box–Muller on two uniforms in (0, 1].
        let u = |r: &mut SplitMix64| ((r.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64);
        let (u1, u2) = (u(&mut self.noise), u(&mut self.noise));
        (-2.0 * libm::log(u1)).sqrt() * libm::cos(std::f64::consts::TAU * u2)
    }

    fn compute_senses(&mut self) -> Observation {
        let spec = self.config.sensors;
        let values = spec.values(&self.world, self.pose, self.config.robot.body_radius);
        let mut distances = [0.0f32; SENSOR_COUNT];
        for (out, mut v) in distances.iter_mut().zip(values) {
            if spec.noise_std > 0.0 {
                v = (v + spec.noise_std * self.gaussian()).clamp(0.0, 255.0);
            }
            *out = v as f32;
        }
        self.renderer.render(&self.world, self.pose, &mut self.image);
        let camera = preprocess(&self.image, &self.config.red);
        Observation { distances, camera }
    }

    /// The senses at the start of the current step: 8 distance values (0..255) and 8 camera blocks.
    /// Computed once per step; calling it again returns the same values.
    pub fn observe(&mut self) -> Observation {
        match self.senses {
            Some(o) => o,
            None => {
                let o = self.compute_senses();
                self.senses = Some(o);
                o
            }
        }
    }

    /// The rendered 4×120 camera crop at the start of the current step (what the firmware would
    /// preprocess itself with `modrc_core::camera::preprocess`).
    pub fn camera_image(&mut self) -> &CameraImage {
        self.observe();
        &self.image
    }

    /// Simulates one control step with `speeds` (limited to ±`max_speed`) and returns its record.
    pub fn step(&mut self, speeds: WheelSpeeds) -> StepRecord {
        let observation = self.observe();
        let spec = self.config.robot;
        let (left, right) = spec.limit(speeds);
        let (v, omega) = spec.body_velocity(left, right);
        let start = self.pose;
        let time = self.time();
        let proposed = integrate(start, v, omega, spec.control_step);
        let (position, touched) = self.world.resolve_motion(start.position, proposed.position, spec.body_radius);
        self.pose = Pose { position, heading: proposed.heading };
        let contact = touched.is_some();
        let collision = match touched {
            Some(solid) if !self.in_contact => Some(Collision { step: self.step, time, position, solid }),
            _ => None,
        };
        self.in_contact = contact;
        let end_time = time + spec.control_step;
        let events = self.supervisor.after_step(self.step, end_time, &mut self.world, position, spec.body_radius);
        let record = StepRecord {
            step: self.step,
            time,
            pose: start,
            distances: observation.distances,
            camera: observation.camera,
            speeds: WheelSpeeds::new(left as f32, right as f32),
            contact,
            collision,
            events,
        };
        self.step += 1;
        self.senses = None;
        record
    }

    /// Drives the simulation with `controller` for `steps` steps and returns the trace.
    /// On a controller error the run stops; the error carries the trace so far.
    pub fn run<C: Controller + ?Sized>(&mut self, controller: &mut C, steps: usize) -> Result<Trace, RunError> {
        let mut trace = Trace {
            arena: self.arena_name.clone(),
            seed: self.seed,
            steps: Vec::with_capacity(steps),
            final_pose: self.pose,
        };
        for _ in 0..steps {
            let observation = self.observe();
            match controller.control(&observation) {
                Ok(speeds) => trace.steps.push(self.step(speeds)),
                Err(error) => {
                    trace.final_pose = self.pose;
                    return Err(RunError { step: self.step, error, partial: trace });
                }
            }
        }
        trace.final_pose = self.pose;
        Ok(trace)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;
    use crate::sensors::ForwardStrip;

    #[test]
    fn the_default_config_is_valid() {
        assert_eq!(SimConfig::default().validate(), Ok(()));
        let cone = SimConfig { sensors: DistanceSensorSpec::CONE, catch_distance: Some(0.1), ..SimConfig::default() };
        assert_eq!(cone.validate(), Ok(()));
        let lobe = SimConfig { sensors: DistanceSensorSpec::LOBE, ..SimConfig::default() };
        assert_eq!(lobe.validate(), Ok(()));
    }

    #[test]
    fn bad_configs_are_errors_that_name_the_value() {
        let d = SimConfig::default();
        let cases = [
            (SimConfig { catch_distance: Some(f64::NAN), ..d }, "`catch_distance` must be a finite positive number"),
            (
                SimConfig { catch_distance: Some(-0.1), ..d },
                "`catch_distance` must be a finite positive number, found -0.1",
            ),
            (SimConfig { robot: RobotSpec { body_radius: 0.0, ..d.robot }, ..d }, "`body_radius`"),
            (SimConfig { robot: RobotSpec { max_speed: f64::INFINITY, ..d.robot }, ..d }, "`max_speed`"),
            (SimConfig { robot: RobotSpec { control_step: 2.0, ..d.robot }, ..d }, "travels 0.0772"),
            (
                SimConfig { sensors: DistanceSensorSpec { min_range: 0.9, ..d.sensors }, ..d },
                "`min_range` must be below",
            ),
            (SimConfig { sensors: DistanceSensorSpec { noise_std: -1.0, ..d.sensors }, ..d }, "`noise_std`"),
            (SimConfig { sensors: DistanceSensorSpec { rays: 0, ..d.sensors }, ..d }, "at least one ray"),
            (
                SimConfig { sensors: DistanceSensorSpec { beam: Beam::Lobe { edge_reach: 0.0 }, ..d.sensors }, ..d },
                "(0, 1]",
            ),
            (
                SimConfig {
                    sensors: DistanceSensorSpec { beam: Beam::Lobe { edge_reach: f64::NAN }, ..d.sensors },
                    ..d
                },
                "(0, 1]",
            ),
            (
                SimConfig {
                    sensors: DistanceSensorSpec {
                        forward_strip: Some(ForwardStrip { half_width: -0.01, rays: 9 }),
                        ..d.sensors
                    },
                    ..d
                },
                "`half_width` must be a finite positive number",
            ),
            (
                SimConfig {
                    sensors: DistanceSensorSpec {
                        forward_strip: Some(ForwardStrip { half_width: 0.03, rays: 1 }),
                        ..d.sensors
                    },
                    ..d
                },
                "at least 2 rays, found 1",
            ),
            (SimConfig { camera: CameraSpec { field_of_view: 4.0, ..d.camera }, ..d }, "`field_of_view` must be below"),
        ];
        for (config, needle) in cases {
            let e = config.validate().unwrap_err();
            assert!(e.to_string().contains(needle), "{e}");
        }
    }

    #[test]
    fn a_simulation_is_built_only_from_a_valid_config_and_a_clear_start() {
        let arena = builtin::arena("oa-train").unwrap();
        let nan = SimConfig { catch_distance: Some(f64::NAN), ..SimConfig::default() };
        assert!(matches!(Simulation::with_config(&arena, 0, nan), Err(ConfigError::NotPositive { .. })));
        // The start is 0.35 m from the border's bottom wall: clear for the e-puck, not for a 0.4 m body.
        let big = SimConfig { robot: RobotSpec { body_radius: 0.4, ..RobotSpec::EPUCK }, ..SimConfig::default() };
        assert_eq!(
            Simulation::with_config(&arena, 0, big).unwrap_err(),
            ConfigError::StartInsideSolid { body_radius: 0.4 }
        );
        assert!(Simulation::with_config(&arena, 0, SimConfig::default()).is_ok());
    }
}
