//! What every behaviour is: one observation of the robot's senses in, wheel speeds out.
//!
//! Teachers, learned networks, the vector method and the hierarchy all implement [`Controller`],
//! so the simulator and the firmware drive any of them the same way.

use core::fmt;

use crate::normalise::{check_finite, limit, InputError};

/// Number of long-range distance sensors (an octagon, the first facing forward).
pub const DISTANCE_SENSORS: usize = 8;
/// Number of camera blocks after preprocessing (§III: eight 4×15 blocks of a 4×120 crop).
pub const CAMERA_BLOCKS: usize = 8;

/// One control step's senses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Raw distance values, 0 (nothing within 80 cm) … 255 (4 cm or closer), sensor 0 forward,
    /// counter-clockwise every 45°.
    pub distances: [f32; DISTANCE_SENSORS],
    /// Preprocessed camera blocks, left to right: 1 where the block is red, else 0.
    pub camera: [f32; CAMERA_BLOCKS],
}

impl Observation {
    /// Checks both senses for finiteness. Every controller numbers the channels of its
    /// [`ControlError::Input`] this way: distances 0–7, camera blocks 8–15.
    pub fn check(&self) -> Result<(), InputError> {
        self.check_distances()?;
        self.check_camera()
    }

    /// Checks the distance values (channels 0–7), for a behaviour that reads only those.
    pub fn check_distances(&self) -> Result<(), InputError> {
        check_finite(&self.distances)
    }

    /// Checks the camera blocks (channels 8–15), for a behaviour that reads only those.
    pub fn check_camera(&self) -> Result<(), InputError> {
        check_finite(&self.camera)
            .map_err(|InputError::NonFinite { channel }| InputError::NonFinite { channel: channel + DISTANCE_SENSORS })
    }
}

/// Commanded wheel speeds in e-puck steps/s (the paper's range is ±300).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelSpeeds {
    /// Left wheel, steps/s.
    pub left: f32,
    /// Right wheel, steps/s.
    pub right: f32,
}

impl WheelSpeeds {
    /// Both wheels stopped.
    pub const STOP: Self = Self { left: 0.0, right: 0.0 };

    /// Speeds from a pair.
    pub const fn new(left: f32, right: f32) -> Self {
        Self { left, right }
    }

    /// Each wheel limited to `±|max|`; NaN becomes 0 (a NaN `max` stops both wheels).
    pub fn limited(self, max: f32) -> Self {
        Self { left: limit(self.left, max), right: limit(self.right, max) }
    }
}

/// Why a controller could not produce speeds this step. Its state is left as it was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ControlError {
    /// A sensor value is NaN or infinite.
    Input(InputError),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(e) => write!(f, "controller input rejected: {e}"),
        }
    }
}

impl core::error::Error for ControlError {}

impl From<InputError> for ControlError {
    fn from(e: InputError) -> Self {
        Self::Input(e)
    }
}

/// A behaviour: observation → wheel speeds, once per control step.
pub trait Controller {
    /// The speeds for this step. On error the caller should stop the wheels.
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError>;

    /// Returns to the initial state (networks at rest, teachers' memories cleared).
    fn reset(&mut self) {}
}

impl<T: Controller + ?Sized> Controller for &mut T {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        (**self).control(observation)
    }

    fn reset(&mut self) {
        (**self).reset()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_sense_is_named_by_its_channel_distances_first() {
        let mut obs = Observation { distances: [0.0; 8], camera: [0.0; 8] };
        assert_eq!(obs.check(), Ok(()));
        obs.camera[2] = f32::NAN;
        assert_eq!(obs.check(), Err(InputError::NonFinite { channel: 10 }));
        assert_eq!(obs.check_camera(), Err(InputError::NonFinite { channel: 10 }));
        assert_eq!(obs.check_distances(), Ok(()));
        obs.distances[5] = f32::INFINITY;
        assert_eq!(obs.check(), Err(InputError::NonFinite { channel: 5 }));
    }

    #[test]
    fn limiting_the_wheels_cannot_panic_whatever_the_bound() {
        let speeds = WheelSpeeds::new(400.0, -50.0);
        assert_eq!(speeds.limited(300.0), WheelSpeeds::new(300.0, -50.0));
        assert_eq!(speeds.limited(-300.0), WheelSpeeds::new(300.0, -50.0), "a teacher's max_speed of −300");
        assert_eq!(speeds.limited(f32::NAN), WheelSpeeds::new(0.0, 0.0), "no bound: stopped");
        assert_eq!(WheelSpeeds::new(f32::NAN, 1.0).limited(300.0), WheelSpeeds::new(0.0, 1.0));
    }
}
