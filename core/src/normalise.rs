//! Normalisation, eq. (5): per-channel z-scores, and wheel speeds scaled by the maximum speed.
//!
//! `z = clamp((D − μ) / σ, −clip, clip)` with the training set's mean and standard deviation.
//! Channels with (near-)zero variance — a camera block that is rarely or never red — are handled
//! when the statistics are computed: the host floors σ (see [`ZScore::from_moments`]), so no
//! division by zero and no huge z-values; `clip` bounds what an unseen value can do.
//! Non-finite inputs are **rejected** ([`InputError::NonFinite`]) and the state is left untouched.
//! An [`InputMap`] may reshape each raw value before eq. (5) (the paper's modules use
//! [`InputMap::Linear`], no map).

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::teacher::WallFollowerParams;

/// The paper's maximum wheel speed, in e-puck steps/s (≈ 3.9 cm/s).
pub const MAX_WHEEL_SPEED: f32 = 300.0;

/// A wheel speed in steps/s to the networks' normalised unit (`/ 300`).
#[inline]
pub fn speed_to_unit(steps_per_second: f32) -> f32 {
    steps_per_second / MAX_WHEEL_SPEED
}

/// A normalised network output back to steps/s (`· 300`), limited to `±300`; NaN (a diverged
/// readout) becomes 0, a stopped wheel.
#[inline]
pub fn unit_to_speed(unit: f32) -> f32 {
    limit(unit * MAX_WHEEL_SPEED, MAX_WHEEL_SPEED)
}

/// `value` limited to `±|bound|`; NaN (in either) becomes 0. Unlike `f32::clamp` it cannot panic,
/// whatever the bound.
#[inline]
pub fn limit(value: f32, bound: f32) -> f32 {
    let bound = bound.abs();
    if value.is_nan() || bound.is_nan() {
        return 0.0;
    }
    value.clamp(-bound, bound)
}

/// An input that cannot be fed to a network.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum InputError {
    /// Channel `channel` is NaN or infinite.
    NonFinite {
        /// Index of the offending channel.
        channel: usize,
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { channel } => write!(f, "input channel {channel} is not finite"),
        }
    }
}

impl core::error::Error for InputError {}

/// Statistics that are not usable for normalisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum StatisticsError {
    /// A mean is not finite.
    Mean {
        /// Index of the channel.
        channel: usize,
    },
    /// A standard deviation is not finite and positive.
    Deviation {
        /// Index of the channel.
        channel: usize,
    },
    /// The clip bound is not finite and positive.
    Clip,
    /// The input map's parameters are not finite, its width not positive or its mix not in 0..=1.
    InputMap,
}

impl fmt::Display for StatisticsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Mean { channel } => write!(f, "normalisation mean of channel {channel} is not finite"),
            Self::Deviation { channel } => {
                write!(f, "normalisation deviation of channel {channel} is not finite and positive")
            }
            Self::Clip => f.write_str("normalisation clip bound is not finite and positive"),
            Self::InputMap => f.write_str(
                "input map is not usable: its centre and width must be finite, the width positive and the mix in 0..=1",
            ),
        }
    }
}

impl core::error::Error for StatisticsError {}

/// Default bound on |z|: beyond 5 σ an input carries no more information the reservoir can use.
pub const DEFAULT_CLIP: f32 = 5.0;

/// The raw scale's full reading, the paper's distance sensors' 255: an [`InputMap::NearBand`]
/// step rises from 0 to this.
pub const RAW_FULL_SCALE: f32 = 255.0;

/// A fixed map of every raw value of a module's inputs, applied before eq. (5), in training and in
/// closed loop alike.
///
/// The paper's distance sensors are linear in distance (255 at 4 cm, 0 at 80 cm), so everything
/// a wall follower decides on, from touching to ≈ 19 cm, lies in a band of ≈ 50 raw units (255 to
/// ≈ 205) that eq. (5) and the input weights of 0.1 squeeze further. [`InputMap::NearBand`] blends the raw
/// value with a logistic step at the teacher's own decision point, which spreads that band out
/// (`docs/oa-teacher.md` measures it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum InputMap {
    /// The raw value itself: eq. (5) alone, as in the paper.
    #[default]
    Linear,
    /// `mix · 255 · σ((raw − centre) / width) + (1 − mix) · raw`, with σ the logistic function.
    NearBand {
        /// Raw value where the step is half way.
        centre: f32,
        /// Raw units per e-fold of the step.
        width: f32,
        /// Share of the step in the blend, 0..=1 (0: the raw value).
        mix: f32,
    },
}

impl InputMap {
    /// A step at the default [`WallFollower`](crate::teacher::WallFollower)'s follow gate (raw 205,
    /// ≈ 19 cm, e-fold 8), blended half and half with the raw value.
    pub const WALL_FOLLOWER_GATE: Self = Self::follow_gate_of(&WallFollowerParams::DEFAULT);

    /// A step at a wall follower's follow gate (its centre and e-fold), blended half and half with
    /// the raw value: the module sees the band where its teacher starts to follow a wall spread out.
    pub const fn follow_gate_of(teacher: &WallFollowerParams) -> Self {
        Self::NearBand { centre: teacher.follow_gate, width: teacher.follow_gate_width, mix: 0.5 }
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), StatisticsError> {
        match *self {
            Self::Linear => Ok(()),
            Self::NearBand { centre, width, mix } => {
                if centre.is_finite() && width.is_finite() && width > 0.0 && (0.0..=1.0).contains(&mix) {
                    Ok(())
                } else {
                    Err(StatisticsError::InputMap)
                }
            }
        }
    }

    /// The mapped value (finite for a finite `raw` and validated parameters).
    #[inline]
    pub fn apply(&self, raw: f32) -> f32 {
        match *self {
            Self::Linear => raw,
            Self::NearBand { centre, width, mix } => {
                let step = RAW_FULL_SCALE / (1.0 + libm::expf(-(raw - centre) / width));
                mix * step + (1.0 - mix) * raw
            }
        }
    }
}

/// Checks raw input values before they reach a network.
pub fn check_finite(values: &[f32]) -> Result<(), InputError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(channel) => Err(InputError::NonFinite { channel }),
        None => Ok(()),
    }
}

/// Per-channel z-score normalisation of `C` channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZScore<const C: usize> {
    mean: [f32; C],
    deviation: [f32; C],
    clip: f32,
    map: InputMap,
}

impl<const C: usize> ZScore<C> {
    /// Statistics as given, with no input map; each σ must be finite and positive.
    pub fn new(mean: [f32; C], deviation: [f32; C], clip: f32) -> Result<Self, StatisticsError> {
        validate(&mean, &deviation, clip)?;
        Ok(Self { mean, deviation, clip, map: InputMap::Linear })
    }

    /// The same statistics of values mapped by `map` first.
    pub fn with_map(self, map: InputMap) -> Result<Self, StatisticsError> {
        map.validate()?;
        Ok(Self { map, ..self })
    }

    /// The identity (μ = 0, σ = 1): for inputs that are already normalised.
    pub fn identity() -> Self {
        Self { mean: [0.0; C], deviation: [1.0; C], clip: f32::MAX, map: InputMap::Linear }
    }

    /// Statistics from a sample mean and standard deviation, with σ floored at `deviation_floor`
    /// (the host passes a floor per channel kind; a never-red camera block gets σ = floor).
    pub fn from_moments(
        mean: [f32; C],
        deviation: [f32; C],
        deviation_floor: f32,
        clip: f32,
    ) -> Result<Self, StatisticsError> {
        let deviation = deviation.map(|s| if s.is_finite() { s.max(deviation_floor) } else { s });
        Self::new(mean, deviation, clip)
    }

    /// Means per channel.
    pub fn mean(&self) -> &[f32; C] {
        &self.mean
    }

    /// Standard deviations per channel.
    pub fn deviation(&self) -> &[f32; C] {
        &self.deviation
    }

    /// The clip bound on |z|.
    pub fn clip(&self) -> f32 {
        self.clip
    }

    /// The map applied to each raw value before eq. (5).
    pub fn map(&self) -> InputMap {
        self.map
    }

    /// The map, then eq. (5), on every channel; rejects a non-finite value.
    pub fn apply(&self, raw: &[f32; C]) -> Result<[f32; C], InputError> {
        let mut z = [0.0; C];
        normalise_into(&self.mean, &self.deviation, self.clip, self.map, raw, &mut z)?;
        Ok(z)
    }
}

/// Validates statistics given as slices (shared by the typed and the host code).
pub fn validate(mean: &[f32], deviation: &[f32], clip: f32) -> Result<(), StatisticsError> {
    if let Some(channel) = mean.iter().position(|m| !m.is_finite()) {
        return Err(StatisticsError::Mean { channel });
    }
    if let Some(channel) = deviation.iter().position(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(StatisticsError::Deviation { channel });
    }
    if !(clip.is_finite() && clip > 0.0) {
        return Err(StatisticsError::Clip);
    }
    Ok(())
}

/// The map and eq. (5) on slices: `z_c = clamp((map(raw_c) − μ_c) / σ_c, −clip, clip)`; rejects
/// non-finite input.
pub fn normalise_into(
    mean: &[f32],
    deviation: &[f32],
    clip: f32,
    map: InputMap,
    raw: &[f32],
    z: &mut [f32],
) -> Result<(), InputError> {
    check_finite(raw)?;
    for (((z, &x), &m), &s) in z.iter_mut().zip(raw).zip(mean).zip(deviation) {
        *z = limit((map.apply(x) - m) / s, clip);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_score_by_hand() {
        let n = ZScore::new([10.0, 0.0], [2.0, 0.5], 3.0).unwrap();
        assert_eq!(n.apply(&[14.0, -0.25]).unwrap(), [2.0, -0.5]);
        assert_eq!(n.apply(&[100.0, 0.0]).unwrap(), [3.0, 0.0]);
        assert_eq!(n.apply(&[f32::NAN, 0.0]), Err(InputError::NonFinite { channel: 0 }));
        assert_eq!(n.apply(&[0.0, f32::INFINITY]), Err(InputError::NonFinite { channel: 1 }));
    }

    #[test]
    fn zero_variance_channels_are_floored() {
        let n = ZScore::from_moments([0.0, 0.5], [0.0, 0.5], 0.1, DEFAULT_CLIP).unwrap();
        assert_eq!(n.deviation(), &[0.1, 0.5]);
        assert_eq!(n.apply(&[1.0, 1.0]).unwrap(), [5.0, 1.0]);
        assert_eq!(ZScore::new([0.0], [0.0], 1.0), Err(StatisticsError::Deviation { channel: 0 }));
        assert_eq!(ZScore::new([f32::NAN], [1.0], 1.0), Err(StatisticsError::Mean { channel: 0 }));
        assert_eq!(ZScore::new([0.0], [1.0], f32::NAN), Err(StatisticsError::Clip));
        assert_eq!(ZScore::new([0.0], [1.0], f32::INFINITY), Err(StatisticsError::Clip));
    }

    #[test]
    fn speeds_round_trip() {
        assert_eq!(speed_to_unit(150.0), 0.5);
        assert_eq!(unit_to_speed(0.5), 150.0);
        assert_eq!(unit_to_speed(2.0), 300.0);
        assert_eq!(unit_to_speed(-2.0), -300.0);
        assert_eq!(unit_to_speed(f32::NAN), 0.0);
        assert_eq!(unit_to_speed(f32::INFINITY), 300.0);
    }

    #[test]
    fn limit_is_clamp_where_clamp_is_defined_and_total_elsewhere() {
        let values = [-f32::INFINITY, -301.0, -1.0, -0.0, 0.0, 0.25, 1.0, 7.5, f32::INFINITY, f32::NAN];
        for bound in [0.0, 1.0, 300.0, f32::INFINITY] {
            for v in values {
                let want = if v.is_nan() { 0.0 } else { v.clamp(-bound, bound) };
                assert_eq!(limit(v, bound).to_bits(), want.to_bits(), "{v} within ±{bound}");
                assert_eq!(limit(v, -bound).to_bits(), want.to_bits(), "a negative bound is its magnitude");
            }
        }
        assert!(values.iter().all(|&v| limit(v, f32::NAN) == 0.0), "a NaN bound gives 0");
    }

    #[test]
    fn slice_normalisation_cannot_panic_on_an_unchecked_clip() {
        for (clip, want) in [(-2.0, [2.0, -0.5]), (f32::NAN, [0.0, 0.0])] {
            let mut z = [9.0; 2];
            normalise_into(&[0.0, 0.0], &[1.0, 1.0], clip, InputMap::Linear, &[5.0, -0.5], &mut z).unwrap();
            assert_eq!(z, want, "clip {clip}");
        }
    }

    #[test]
    fn near_band_map_by_hand() {
        let map = InputMap::NearBand { centre: 200.0, width: 10.0, mix: 0.5 };
        assert_eq!(map.apply(200.0), 0.5 * 127.5 + 100.0, "half way at the centre");
        assert!((map.apply(255.0) - (0.5 * 255.0 / (1.0 + libm::expf(-5.5)) + 127.5)).abs() < 1e-4);
        assert!(map.apply(0.0) < 1e-6, "nothing in range stays 0");
        let (lo, hi) = (map.apply(190.0), map.apply(210.0));
        assert!(hi - lo > 2.0 * (210.0 - 190.0), "the band round the centre is spread to over twice: {lo} → {hi}");
        assert_eq!(InputMap::Linear.apply(123.0), 123.0);
        let z = ZScore::new([0.0], [1.0], 1e9).unwrap().with_map(map).unwrap();
        assert_eq!(z.apply(&[200.0]).unwrap(), [map.apply(200.0)]);
        assert_eq!(z.apply(&[f32::NAN]), Err(InputError::NonFinite { channel: 0 }));
    }

    #[test]
    fn unusable_maps_are_refused() {
        let z = ZScore::new([0.0], [1.0], 1.0).unwrap();
        for (centre, width, mix) in [
            (f32::NAN, 1.0, 0.5),
            (0.0, 0.0, 0.5),
            (0.0, -1.0, 0.5),
            (0.0, f32::INFINITY, 0.5),
            (0.0, 1.0, 1.5),
            (0.0, 1.0, -0.1),
            (0.0, 1.0, f32::NAN),
        ] {
            let map = InputMap::NearBand { centre, width, mix };
            assert_eq!(z.with_map(map), Err(StatisticsError::InputMap), "{map:?}");
        }
        assert!(z.with_map(InputMap::WALL_FOLLOWER_GATE).is_ok());
    }
}
