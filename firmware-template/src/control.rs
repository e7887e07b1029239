//! One control period (Fig. 6): sense → camera preprocessing → hierarchy → wheels.
//!
//! [`sense`], [`decide`] and [`act`] are the three stages (the QEMU program times them one by one);
//! [`period`] runs all three and [`run`] repeats it every [`PERIOD_NS`]. On a
//! [`ControlError`] (a non-finite sensor value) the wheels stop and the networks keep their state.

use embedded_hal::delay::DelayNs;
use modrc_core::camera::{self, CameraImage, RedThreshold};
use modrc_core::hierarchy::HierarchyOutputs;
use modrc_core::recurrent::Recurrent;
use modrc_core::{ControlError, Hierarchy, Observation, WheelSpeeds};

use crate::board::{Board, Monotonic};

/// The control period: the simulator's 64 ms (Webots' e-puck2 step), in nanoseconds.
pub const PERIOD_NS: u64 = 64_000_000;

/// Reads the senses and preprocesses the camera crop (§III) into an observation.
pub fn sense<B: Board>(board: &mut B, image: &mut CameraImage, red: &RedThreshold) -> Result<Observation, B::Error> {
    let distances = board.read_distances()?;
    board.read_crop(image)?;
    Ok(Observation { distances, camera: camera::preprocess(image, red) })
}

/// Steps the hierarchy and turns its S&CM output into wheel speeds (stop on error).
pub fn decide<const NO: usize, const NG: usize, const NS: usize, WO, WG, WS>(
    hierarchy: &mut Hierarchy<NO, NG, NS, WO, WG, WS>,
    observation: &Observation,
) -> (Result<HierarchyOutputs, ControlError>, WheelSpeeds)
where
    WO: Recurrent<NO>,
    WG: Recurrent<NG>,
    WS: Recurrent<NS>,
{
    let outcome = hierarchy.step(observation);
    let wheels = match &outcome {
        Ok(out) => out.wheel_speeds(),
        Err(_) => WheelSpeeds::STOP,
    };
    (outcome, wheels)
}

/// Commands the wheels.
pub fn act<B: Board>(board: &mut B, wheels: WheelSpeeds) -> Result<(), B::Error> {
    board.set_speeds(wheels)
}

/// What one period did.
#[derive(Clone, Copy, Debug)]
pub struct PeriodReport {
    /// The hierarchy's outputs, or why the step was rejected.
    pub outcome: Result<HierarchyOutputs, ControlError>,
    /// The speeds commanded.
    pub wheels: WheelSpeeds,
}

/// One whole period: sense, decide, act.
pub fn period<B: Board, const NO: usize, const NG: usize, const NS: usize, WO, WG, WS>(
    hierarchy: &mut Hierarchy<NO, NG, NS, WO, WG, WS>,
    board: &mut B,
    image: &mut CameraImage,
    red: &RedThreshold,
) -> Result<PeriodReport, B::Error>
where
    WO: Recurrent<NO>,
    WG: Recurrent<NG>,
    WS: Recurrent<NS>,
{
    let observation = sense(board, image, red)?;
    let (outcome, wheels) = decide(hierarchy, &observation);
    act(board, wheels)?;
    Ok(PeriodReport { outcome, wheels })
}

/// The robot's main loop: a [`period`] every [`PERIOD_NS`], waiting out the rest of each period
/// on `timer`. `on_period` sees every report (logging, telemetry) and stops the loop by returning
/// `false`. A driver error stops the wheels (best effort) and is returned. An overrun (a period
/// longer than [`PERIOD_NS`]) starts the next period at once.
pub fn run<B, T, const NO: usize, const NG: usize, const NS: usize, WO, WG, WS>(
    hierarchy: &mut Hierarchy<NO, NG, NS, WO, WG, WS>,
    board: &mut B,
    timer: &mut T,
    mut on_period: impl FnMut(&PeriodReport) -> bool,
) -> Result<(), B::Error>
where
    B: Board,
    T: DelayNs + Monotonic,
    WO: Recurrent<NO>,
    WG: Recurrent<NG>,
    WS: Recurrent<NS>,
{
    let mut image = CameraImage::default();
    let red = RedThreshold::DEFAULT;
    let period_us = PERIOD_NS / 1000;
    let mut deadline = timer.now_us() + period_us;
    loop {
        let report = match period(hierarchy, board, &mut image, &red) {
            Ok(report) => report,
            Err(e) => {
                let _ = board.set_speeds(WheelSpeeds::STOP);
                return Err(e);
            }
        };
        if !on_period(&report) {
            return Ok(());
        }
        let now = timer.now_us();
        if now < deadline {
            timer.delay_us((deadline - now) as u32);
            deadline += period_us;
        } else {
            deadline = now + period_us;
        }
    }
}
