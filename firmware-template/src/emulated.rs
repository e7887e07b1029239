//! The emulated board: replays a recorded observation sequence under QEMU.
//!
//! Each distance reading moves to the next record of a [`TestVector`] (a period starts by reading
//! the distances); the camera then renders that record's column colours into the 4×120 crop, and
//! the wheels remember what they were told. After the last record the sensors read
//! "nothing seen" (all zero) and [`EmulatedBoard::finished`] is true. Time is virtual: [`EmulatedTimer`] accounts for the
//! requested delays instead of waiting, on a clock of executed instructions at 168 MHz, so a run
//! is as fast as QEMU and its instruction counts do not depend on the host.

use core::convert::Infallible;

use embedded_hal::delay::DelayNs;
use modrc_core::camera::{CameraImage, CAMERA_COLUMNS};
use modrc_core::controller::DISTANCE_SENSORS;
use modrc_core::WheelSpeeds;

use crate::board::{CameraCrop, DistanceSensors, ErrorType, Monotonic, Wheels};
use crate::clock::InstructionCounter;
use crate::vectors::{Record, TestVector};

/// A board whose senses replay a test vector.
pub struct EmulatedBoard<'a> {
    vector: TestVector<'a>,
    next: usize,
    current: Option<Record<'a>>,
    wheels: WheelSpeeds,
}

impl<'a> EmulatedBoard<'a> {
    /// A board replaying `vector` from its first step.
    pub fn new(vector: TestVector<'a>) -> Self {
        Self { vector, next: 0, current: None, wheels: WheelSpeeds::STOP }
    }

    /// The record of the current period (`None` before the first reading and after the last).
    pub fn current(&self) -> Option<Record<'a>> {
        self.current
    }

    /// Whether every record has been replayed.
    pub fn finished(&self) -> bool {
        self.next >= self.vector.len()
    }

    /// Starts the recording again from its first step.
    pub fn rewind(&mut self) {
        self.next = 0;
        self.current = None;
    }

    /// The speeds the wheels were last set to.
    pub fn wheels(&self) -> WheelSpeeds {
        self.wheels
    }
}

impl ErrorType for EmulatedBoard<'_> {
    type Error = Infallible;
}

impl DistanceSensors for EmulatedBoard<'_> {
    fn read_distances(&mut self) -> Result<[f32; DISTANCE_SENSORS], Infallible> {
        self.current = self.vector.record(self.next);
        self.next = self.next.saturating_add(1);
        Ok(self.current.map_or([0.0; DISTANCE_SENSORS], |r| r.distances))
    }
}

impl CameraCrop for EmulatedBoard<'_> {
    fn read_crop(&mut self, image: &mut CameraImage) -> Result<(), Infallible> {
        for c in 0..CAMERA_COLUMNS {
            image.set_column(c, self.current.map_or([0, 0, 0], |r| r.column(c)));
        }
        Ok(())
    }
}

impl Wheels for EmulatedBoard<'_> {
    fn set_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), Infallible> {
        self.wheels = speeds;
        Ok(())
    }
}

/// Virtual time: executed instructions at 168 MHz plus the delays requested so far.
pub struct EmulatedTimer<'c> {
    counter: &'c InstructionCounter,
    slept_ns: u64,
}

impl<'c> EmulatedTimer<'c> {
    /// A timer on `counter`'s instruction count.
    pub fn new(counter: &'c InstructionCounter) -> Self {
        Self { counter, slept_ns: 0 }
    }

    /// Total time spent waiting, ns.
    pub fn slept_ns(&self) -> u64 {
        self.slept_ns
    }
}

impl DelayNs for EmulatedTimer<'_> {
    fn delay_ns(&mut self, ns: u32) {
        self.slept_ns += u64::from(ns);
    }
}

impl Monotonic for EmulatedTimer<'_> {
    fn now_us(&mut self) -> u64 {
        // One instruction per cycle at 168 MHz.
        self.counter.instructions() / 168 + self.slept_ns / 1000
    }
}
