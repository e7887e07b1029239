//! The robot's I/O as traits: what the control loop needs from a board, and nothing more.
//!
//! Three traits in the style of embedded-hal 1.0 (an associated error type via [`ErrorType`],
//! fallible `&mut self` methods): [`DistanceSensors`], [`CameraCrop`] and [`Wheels`]. The control
//! period itself is timed with [`embedded_hal::delay::DelayNs`] and a [`Monotonic`] clock.
//!
//! # Where a real board plugs in
//!
//! Implement the traits for your board's drivers — typically built on embedded-hal 1.0
//! `I2c`/`SpiDevice`/`OutputPin` implementations from the chip's HAL crate (e.g. `stm32f4xx-hal`
//! for the e-puck2's STM32F407):
//!
//! * [`DistanceSensors`]: the eight distance values on the paper's 0..=255 scale (0 = nothing within
//!   80 cm, 255 = 4 cm or closer), sensor 0 forward, counter-clockwise every 45°. On an e-puck2 map
//!   the IR proximity readings (ADC) or ToF ranges (VL53L0X over I2C) onto that scale.
//! * [`CameraCrop`]: the 4×120 RGB crop of §III (the e-puck2's PO8030 camera over DCMI, cropped
//!   and converted from RGB565). The control loop does the preprocessing to eight blocks.
//! * [`Wheels`]: speeds in steps/s (±300 is the paper's range); the e-puck2's stepper motors take a
//!   step rate per wheel.
//! * [`embedded_hal::delay::DelayNs`] + [`Monotonic`]: any hardware timer (e.g. a TIMx of the
//!   STM32F407 at 1 MHz).
//!
//! [`crate::emulated`] is the implementation used under QEMU.

use modrc_core::camera::CameraImage;
use modrc_core::controller::DISTANCE_SENSORS;
use modrc_core::WheelSpeeds;

/// The error type of a board's drivers.
pub trait ErrorType {
    /// What can go wrong talking to the hardware.
    type Error: core::fmt::Debug;
}

/// The eight long-range distance sensors.
pub trait DistanceSensors: ErrorType {
    /// Reads all eight values (raw, 0..=255).
    fn read_distances(&mut self) -> Result<[f32; DISTANCE_SENSORS], Self::Error>;
}

/// The camera, delivering the 4×120 crop that §III preprocesses.
pub trait CameraCrop: ErrorType {
    /// Fills `image` with the current crop.
    fn read_crop(&mut self, image: &mut CameraImage) -> Result<(), Self::Error>;
}

/// The two wheel motors.
pub trait Wheels: ErrorType {
    /// Commands both wheels (steps/s).
    fn set_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), Self::Error>;
}

/// Everything the control loop needs from a board.
pub trait Board: DistanceSensors + CameraCrop + Wheels {}

impl<T: DistanceSensors + CameraCrop + Wheels> Board for T {}

/// A clock that only moves forward, in microseconds since boot.
pub trait Monotonic {
    /// Now, µs since boot.
    fn now_us(&mut self) -> u64;
}
