//! The paper's modular topology (Fig. 6): OA and GS in the first layer, S&CM in the second.
//!
//! Each step: OA sees the 8 distance values, GS the 8 camera blocks; the S&CM sees camera (8),
//! distances (8), the OA outputs / 300 (2) and the GS outputs / 300 (2) — the modules' outputs are
//! already in that unit, bounded to ±1 by [`speed_input`] — and its output times 300 drives the
//! wheels (Fig. 6, A–C).

use crate::controller::{ControlError, Controller, Observation, WheelSpeeds, CAMERA_BLOCKS, DISTANCE_SENSORS};
use crate::esn::Esn;
use crate::normalise::{limit, unit_to_speed};
use crate::recurrent::Recurrent;

/// Number of S&CM inputs.
pub const SCM_INPUTS: usize = 20;

/// A first-layer module's output as the S&CM reads it: the wheel command it stands for, in the
/// normalised unit, so clamped to ±1 as [`unit_to_speed`] clamps the wheels (NaN reads as 0).
///
/// A module started from rest can output ten times that for its first few steps (a bias-driven
/// transient); unbounded, the S&CM would read it as a speed no teacher ever commanded.
pub fn speed_input(output: &[f32; 2]) -> [f32; 2] {
    output.map(|v| limit(v, 1.0))
}

/// Builds the S&CM's raw input vector from the senses and the first layer's outputs (normalised,
/// bounded by [`speed_input`]).
pub fn scm_input(observation: &Observation, oa: &[f32; 2], gs: &[f32; 2]) -> [f32; SCM_INPUTS] {
    let mut u = [0.0; SCM_INPUTS];
    let (oa, gs) = (speed_input(oa), speed_input(gs));
    let parts = observation.camera.iter().chain(&observation.distances).chain(&oa).chain(&gs);
    for (slot, &v) in u.iter_mut().zip(parts) {
        *slot = v;
    }
    u
}

/// The trained hierarchy with `NO`, `NG`, `NS` neurons in the OA, GS and S&CM reservoirs.
#[derive(Clone)]
pub struct Hierarchy<const NO: usize, const NG: usize, const NS: usize, WO, WG, WS> {
    /// Obstacle avoidance (first layer).
    pub oa: Esn<DISTANCE_SENSORS, NO, 2, WO>,
    /// Goal seeking (first layer).
    pub gs: Esn<CAMERA_BLOCKS, NG, 2, WG>,
    /// Switch and combination mechanism (second layer).
    pub scm: Esn<SCM_INPUTS, NS, 2, WS>,
}

/// All three modules' outputs of one step, normalised unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HierarchyOutputs {
    /// OA output `[left, right] / 300`.
    pub oa: [f32; 2],
    /// GS output.
    pub gs: [f32; 2],
    /// S&CM output (what drives the wheels, times 300).
    pub scm: [f32; 2],
}

impl HierarchyOutputs {
    /// The wheel speeds (steps/s) the S&CM output commands (Fig. 6, C).
    pub fn wheel_speeds(&self) -> WheelSpeeds {
        WheelSpeeds::new(unit_to_speed(self.scm[0]), unit_to_speed(self.scm[1]))
    }
}

impl<const NO: usize, const NG: usize, const NS: usize, WO, WG, WS> Hierarchy<NO, NG, NS, WO, WG, WS>
where
    WO: Recurrent<NO>,
    WG: Recurrent<NG>,
    WS: Recurrent<NS>,
{
    /// The three modules assembled into Fig. 6.
    pub fn new(
        oa: Esn<DISTANCE_SENSORS, NO, 2, WO>,
        gs: Esn<CAMERA_BLOCKS, NG, 2, WG>,
        scm: Esn<SCM_INPUTS, NS, 2, WS>,
    ) -> Self {
        Self { oa, gs, scm }
    }

    /// One step of all three modules. A non-finite sense is rejected before any module changes.
    pub fn step(&mut self, observation: &Observation) -> Result<HierarchyOutputs, ControlError> {
        observation.check()?;
        let oa = self.oa.step(&observation.distances)?;
        let gs = self.gs.step(&observation.camera)?;
        let scm = self.scm.step(&scm_input(observation, &oa, &gs))?;
        Ok(HierarchyOutputs { oa, gs, scm })
    }
}

impl<const NO: usize, const NG: usize, const NS: usize, WO, WG, WS> Controller for Hierarchy<NO, NG, NS, WO, WG, WS>
where
    WO: Recurrent<NO>,
    WG: Recurrent<NG>,
    WS: Recurrent<NS>,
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

/// A single learned module used alone as a controller (Fig. 5): OA reads the distances, GS the camera.
pub struct ModuleController<const I: usize, const N: usize, W> {
    /// The module.
    pub esn: Esn<I, N, 2, W>,
}

impl<const N: usize, W: Recurrent<N>> Controller for ModuleController<8, N, W> {
    /// A non-finite value of the sense the module reads is rejected (channels as
    /// [`Observation::check`] numbers them); the other sense is not read.
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        let input = match self.esn.kind() {
            crate::definition::ModuleKind::GoalSeeking => {
                observation.check_camera()?;
                &observation.camera
            }
            _ => &observation.distances,
        };
        let y = self.esn.step(input)?;
        Ok(WheelSpeeds::new(unit_to_speed(y[0]), unit_to_speed(y[1])))
    }

    fn reset(&mut self) {
        self.esn.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normalise::MAX_WHEEL_SPEED;

    #[test]
    fn the_scm_output_drives_the_wheels_times_300() {
        let out = HierarchyOutputs { oa: [1.0, 1.0], gs: [-1.0, -1.0], scm: [0.5, -0.25] };
        assert_eq!(out.wheel_speeds(), WheelSpeeds::new(150.0, -75.0));
    }

    #[test]
    fn scm_input_follows_fig_6_order() {
        let obs = Observation {
            distances: core::array::from_fn(|i| 10.0 + i as f32),
            camera: core::array::from_fn(|i| i as f32),
        };
        let u = scm_input(&obs, &[0.1, 0.2], &[0.3, 0.4]);
        assert_eq!(&u[..8], &obs.camera);
        assert_eq!(&u[8..16], &obs.distances);
        assert_eq!(&u[16..], &[0.1, 0.2, 0.3, 0.4]);
        let u = scm_input(&obs, &[10.5, -6.7], &[f32::NAN, -1.0]);
        assert_eq!(&u[16..], &[1.0, -1.0, 0.0, -1.0], "speed inputs are bounded like the wheels");
    }

    #[test]
    fn speed_inputs_are_the_commands_the_wheels_would_take() {
        for v in [-3.0f32, -1.0, -0.37, 0.0, 0.5, 1.0, 10.5, f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
            let [bounded, _] = speed_input(&[v, 0.0]);
            assert_eq!(bounded * MAX_WHEEL_SPEED, unit_to_speed(v), "{v}");
        }
        assert_eq!(speed_input(&[0.25, -0.75]), [0.25, -0.75], "in range: unchanged, bit for bit");
    }
}
