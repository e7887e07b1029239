//! The weight blob: one trained module on disk and in flash.
//!
//! Layout (all little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 0..4 | magic `MRCB` |
//! | 4..6 | format version ([`FORMAT_VERSION`]) |
//! | 6..10 | payload length `L` |
//! | 10..10+L | payload, postcard-serialised: module kind, dimensions, [`ReservoirDef`], normalisation statistics, readout, [`TrainingInfo`]; from version 2 on, then the [`InputMap`] |
//! | 10+L..14+L | CRC-32 (ISO-HDLC) of bytes `0..10+L` |
//!
//! A module whose input map is [`InputMap::Linear`] (the paper's) is written in version 1, which
//! has no map, so such blobs keep their bytes; any other map needs version 2. Both are read.
//!
//! [`BlobView::parse`] checks, in this order, and names the first failure: length, magic,
//! version, CRC, payload structure, the definition's sizes against the payload's, the definition,
//! the output count (1 to [`MAX_OUTPUTS`]), then array by array its length and that every value
//! is finite, the training figures, and last the statistics. Only then can a typed module be built
//! from it ([`crate::Esn::from_blob`]), which also checks the dimensions against the type.
//! Decoding never panics and never allocates.

use core::fmt;

use serde::ser::{SerializeSeq, Serializer};
use serde::{Deserialize, Serialize};

use crate::definition::{DefinitionError, ModuleKind, ReservoirDef};
use crate::esn::Esn;
use crate::normalise::{InputMap, StatisticsError, ZScore};
use crate::readout::Readout;
use crate::recurrent::{FormError, FromDefinition, Recurrent};
use crate::reservoir::Reservoir;

/// The four bytes every blob starts with.
pub const MAGIC: [u8; 4] = *b"MRCB";
/// The newest format version, which this crate writes for a module with an input map.
pub const FORMAT_VERSION: u16 = 2;
/// The oldest format version this crate reads, and writes for a module without an input map.
pub const OLDEST_FORMAT_VERSION: u16 = 1;
/// Bytes before the payload: magic, version, payload length.
pub const HEADER_LEN: usize = 10;
/// Bytes after the payload: the CRC.
pub const TRAILER_LEN: usize = 4;
/// Most outputs a module may have.
pub const MAX_OUTPUTS: u32 = 64;

const CRC: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// Why a blob was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BlobError {
    /// Fewer bytes than the header declares.
    Truncated {
        /// Bytes needed.
        expected: usize,
        /// Bytes present.
        found: usize,
    },
    /// More bytes than the header declares.
    TrailingBytes {
        /// Bytes expected.
        expected: usize,
        /// Bytes present.
        found: usize,
    },
    /// The blob does not start with [`MAGIC`].
    BadMagic,
    /// A format version this crate does not read.
    UnsupportedVersion {
        /// The version in the blob.
        found: u16,
    },
    /// The CRC does not match the content.
    CrcMismatch {
        /// CRC stored in the blob.
        stored: u32,
        /// CRC of the content.
        computed: u32,
    },
    /// The payload is not a valid postcard encoding of a module.
    Malformed,
    /// A dimension disagrees with an array or with the type it is loaded into.
    ShapeMismatch {
        /// Which dimension or array.
        dimension: &'static str,
        /// Expected size.
        expected: u32,
        /// Size found.
        found: u32,
    },
    /// An array holds NaN or an infinity.
    NonFinite {
        /// Which array.
        field: &'static str,
    },
    /// A dimension lies outside the range this crate reads.
    OutOfRange {
        /// Which dimension.
        dimension: &'static str,
        /// The largest value allowed (the smallest is 1).
        max: u32,
        /// The value in the blob.
        found: u32,
    },
    /// The blob holds another module than the one asked for.
    WrongModule {
        /// The module asked for.
        expected: ModuleKind,
        /// The module in the blob.
        found: ModuleKind,
    },
    /// The reservoir definition is invalid or does not fit the form.
    Form(FormError),
    /// The normalisation statistics are unusable.
    Statistics(StatisticsError),
    /// The output buffer is too small to encode into.
    BufferTooSmall,
}

impl fmt::Display for BlobError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Truncated { expected, found } => write!(f, "blob truncated: {found} bytes, expected {expected}"),
            Self::TrailingBytes { expected, found } => {
                write!(f, "blob has trailing bytes: {found} bytes, expected {expected}")
            }
            Self::BadMagic => f.write_str("not a modrc weight blob (bad magic)"),
            Self::UnsupportedVersion { found } => {
                write!(f, "unsupported blob format version {found} (this build reads {OLDEST_FORMAT_VERSION} to {FORMAT_VERSION})")
            }
            Self::CrcMismatch { stored, computed } => {
                write!(f, "blob is corrupt: CRC {stored:#010x} stored, {computed:#010x} computed")
            }
            Self::Malformed => f.write_str("blob payload is malformed"),
            Self::ShapeMismatch { dimension, expected, found } => {
                write!(f, "blob shape mismatch: {dimension} is {found}, expected {expected}")
            }
            Self::OutOfRange { dimension, max, found } => {
                write!(f, "blob {dimension} is {found}, must be 1 to {max}")
            }
            Self::NonFinite { field } => write!(f, "blob field {field} holds a non-finite value"),
            Self::WrongModule { expected, found } => write!(f, "blob holds module {found}, expected {expected}"),
            Self::Form(e) => write!(f, "blob reservoir: {e}"),
            Self::Statistics(e) => write!(f, "blob statistics: {e}"),
            Self::BufferTooSmall => f.write_str("buffer too small for the blob"),
        }
    }
}

impl core::error::Error for BlobError {}

impl From<FormError> for BlobError {
    fn from(e: FormError) -> Self {
        Self::Form(e)
    }
}

impl From<DefinitionError> for BlobError {
    fn from(e: DefinitionError) -> Self {
        Self::Form(FormError::Definition(e))
    }
}

/// How a module was trained: recorded for `modrc inspect`, not used when running.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TrainingInfo<'a> {
    /// Training samples after the washout.
    pub samples: u32,
    /// Samples discarded at the start of each sequence.
    pub washout: u32,
    /// The ridge (Tikhonov) regularisation chosen.
    pub ridge: f32,
    /// Teacher-forced NRMSE on the training data.
    pub nrmse_train: f32,
    /// Teacher-forced NRMSE on held-out data.
    pub nrmse_validation: f32,
    /// Free-run NRMSE on held-out data (the readout fed its own outputs).
    pub nrmse_free_run: f32,
    /// The training options, human-readable (`key=value` pairs).
    pub options: &'a str,
}

/// A module's parameters as slices: what [`encode`] writes and [`BlobView`] reads back.
#[derive(Clone, Copy, Debug)]
pub struct ModuleParts<'a> {
    /// Which module.
    pub kind: ModuleKind,
    /// Outputs `O`.
    pub outputs: u32,
    /// The reservoir definition (gives `N` and `I`).
    pub definition: ReservoirDef,
    /// Normalisation means, `I` values.
    pub mean: &'a [f32],
    /// Normalisation deviations, `I` values.
    pub deviation: &'a [f32],
    /// Normalisation clip bound.
    pub clip: f32,
    /// The map of each raw input before the normalisation.
    pub input_map: InputMap,
    /// Readout weights on the inputs, `O × I` row-major.
    pub w_u: &'a [f32],
    /// Readout weights on the states, `O × N`.
    pub w_x: &'a [f32],
    /// Readout weights on the previous outputs, `O × O`.
    pub w_y: &'a [f32],
    /// Readout bias, `O`.
    pub w_b: &'a [f32],
    /// Training record.
    pub training: TrainingInfo<'a>,
}

/// f32 values serialised as their little-endian bytes, wire-compatible with `&[u8]`.
struct F32Le<'a>(&'a [f32]);

impl Serialize for F32Le<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.0.len() * 4))?;
        for v in self.0 {
            for b in v.to_le_bytes() {
                seq.serialize_element(&b)?;
            }
        }
        seq.end()
    }
}

#[derive(Serialize)]
struct EncodePayload<'a> {
    kind: ModuleKind,
    inputs: u32,
    neurons: u32,
    outputs: u32,
    definition: ReservoirDef,
    clip: f32,
    mean: F32Le<'a>,
    deviation: F32Le<'a>,
    w_u: F32Le<'a>,
    w_x: F32Le<'a>,
    w_y: F32Le<'a>,
    w_b: F32Le<'a>,
    training: TrainingInfo<'a>,
}

#[derive(Deserialize)]
struct DecodePayload<'a> {
    kind: ModuleKind,
    inputs: u32,
    neurons: u32,
    outputs: u32,
    definition: ReservoirDef,
    clip: f32,
    mean: &'a [u8],
    deviation: &'a [u8],
    w_u: &'a [u8],
    w_x: &'a [u8],
    w_y: &'a [u8],
    w_b: &'a [u8],
    #[serde(borrow)]
    training: TrainingInfo<'a>,
}

/// Encodes a module into `buf`; returns the blob's length.
pub fn encode(parts: &ModuleParts<'_>, buf: &mut [u8]) -> Result<usize, BlobError> {
    let payload = EncodePayload {
        kind: parts.kind,
        inputs: parts.definition.inputs,
        neurons: parts.definition.neurons,
        outputs: parts.outputs,
        definition: parts.definition,
        clip: parts.clip,
        mean: F32Le(parts.mean),
        deviation: F32Le(parts.deviation),
        w_u: F32Le(parts.w_u),
        w_x: F32Le(parts.w_x),
        w_y: F32Le(parts.w_y),
        w_b: F32Le(parts.w_b),
        training: parts.training,
    };
    parts.input_map.validate().map_err(BlobError::Statistics)?;
    let body = buf.get_mut(HEADER_LEN..).ok_or(BlobError::BufferTooSmall)?;
    let mut len = postcard::to_slice(&payload, body).map_err(|_| BlobError::BufferTooSmall)?.len();
    let version = if parts.input_map == InputMap::Linear {
        OLDEST_FORMAT_VERSION
    } else {
        let rest = body.get_mut(len..).ok_or(BlobError::BufferTooSmall)?;
        len += postcard::to_slice(&parts.input_map, rest).map_err(|_| BlobError::BufferTooSmall)?.len();
        FORMAT_VERSION
    };
    let total = HEADER_LEN + len + TRAILER_LEN;
    let header = buf.get_mut(..HEADER_LEN).ok_or(BlobError::BufferTooSmall)?;
    header[..4].copy_from_slice(&MAGIC);
    header[4..6].copy_from_slice(&version.to_le_bytes());
    header[6..10].copy_from_slice(&(len as u32).to_le_bytes());
    let crc = CRC.checksum(buf.get(..HEADER_LEN + len).ok_or(BlobError::BufferTooSmall)?);
    buf.get_mut(HEADER_LEN + len..total).ok_or(BlobError::BufferTooSmall)?.copy_from_slice(&crc.to_le_bytes());
    Ok(total)
}

/// An upper bound on the encoded size of a module with these dimensions and options text.
pub fn encoded_len_bound(inputs: usize, neurons: usize, outputs: usize, options_len: usize) -> usize {
    let floats = 2 * inputs + outputs * (inputs + neurons + outputs + 1);
    HEADER_LEN + TRAILER_LEN + 4 * floats + options_len + 256
}

/// A validated blob, borrowing its bytes.
#[derive(Clone, Copy, Debug)]
pub struct BlobView<'a> {
    version: u16,
    kind: ModuleKind,
    outputs: u32,
    definition: ReservoirDef,
    clip: f32,
    input_map: InputMap,
    mean: &'a [u8],
    deviation: &'a [u8],
    w_u: &'a [u8],
    w_x: &'a [u8],
    w_y: &'a [u8],
    w_b: &'a [u8],
    training: TrainingInfo<'a>,
}

fn read_u32(bytes: &[u8], at: usize) -> u32 {
    let mut b = [0u8; 4];
    if let Some(s) = bytes.get(at..at + 4) {
        b.copy_from_slice(s);
    }
    u32::from_le_bytes(b)
}

fn f32s(bytes: &[u8]) -> impl Iterator<Item = f32> + '_ {
    bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
}

fn check_array(bytes: &[u8], dimension: &'static str, expected: u64) -> Result<(), BlobError> {
    let found = bytes.len() as u64;
    if found != expected * 4 {
        return Err(BlobError::ShapeMismatch { dimension, expected: expected as u32, found: (found / 4) as u32 });
    }
    if f32s(bytes).any(|v| !v.is_finite()) {
        return Err(BlobError::NonFinite { field: dimension });
    }
    Ok(())
}

impl<'a> BlobView<'a> {
    /// Validates `bytes` completely (see the module docs for the order of checks).
    pub fn parse(bytes: &'a [u8]) -> Result<Self, BlobError> {
        if bytes.len() < HEADER_LEN {
            return Err(BlobError::Truncated { expected: HEADER_LEN + TRAILER_LEN, found: bytes.len() });
        }
        if bytes[..4] != MAGIC {
            return Err(BlobError::BadMagic);
        }
        let version = u16::from_le_bytes([bytes[4], bytes[5]]);
        if !(OLDEST_FORMAT_VERSION..=FORMAT_VERSION).contains(&version) {
            return Err(BlobError::UnsupportedVersion { found: version });
        }
        let len = read_u32(bytes, 6) as usize;
        let total = HEADER_LEN.saturating_add(len).saturating_add(TRAILER_LEN);
        if bytes.len() < total {
            return Err(BlobError::Truncated { expected: total, found: bytes.len() });
        }
        if bytes.len() > total {
            return Err(BlobError::TrailingBytes { expected: total, found: bytes.len() });
        }
        let stored = read_u32(bytes, HEADER_LEN + len);
        let computed = CRC.checksum(&bytes[..HEADER_LEN + len]);
        if stored != computed {
            return Err(BlobError::CrcMismatch { stored, computed });
        }
        let body = &bytes[HEADER_LEN..HEADER_LEN + len];
        let (p, mut rest) = postcard::take_from_bytes::<DecodePayload<'a>>(body).map_err(|_| BlobError::Malformed)?;
        let mut input_map = InputMap::Linear;
        if version >= 2 {
            (input_map, rest) = postcard::take_from_bytes::<InputMap>(rest).map_err(|_| BlobError::Malformed)?;
        }
        if !rest.is_empty() {
            return Err(BlobError::Malformed);
        }
        let d = p.definition;
        let dims = [("inputs", d.inputs, p.inputs), ("neurons", d.neurons, p.neurons)];
        for (dimension, expected, found) in dims {
            if expected != found {
                return Err(BlobError::ShapeMismatch { dimension, expected, found });
            }
        }
        d.validate()?;
        if p.outputs == 0 || p.outputs > MAX_OUTPUTS {
            return Err(BlobError::OutOfRange { dimension: "outputs", max: MAX_OUTPUTS, found: p.outputs });
        }
        let (i, n, o) = (u64::from(d.inputs), u64::from(d.neurons), u64::from(p.outputs));
        check_array(p.mean, "mean", i)?;
        check_array(p.deviation, "deviation", i)?;
        check_array(p.w_u, "w_u", o * i)?;
        check_array(p.w_x, "w_x", o * n)?;
        check_array(p.w_y, "w_y", o * o)?;
        check_array(p.w_b, "w_b", o)?;
        let t = p.training;
        if ![t.ridge, t.nrmse_train, t.nrmse_validation, t.nrmse_free_run].iter().all(|v| v.is_finite()) {
            return Err(BlobError::NonFinite { field: "training" });
        }
        let view = Self {
            version,
            kind: p.kind,
            outputs: p.outputs,
            definition: d,
            clip: p.clip,
            input_map,
            mean: p.mean,
            deviation: p.deviation,
            w_u: p.w_u,
            w_x: p.w_x,
            w_y: p.w_y,
            w_b: p.w_b,
            training: p.training,
        };
        view.check_statistics()?;
        Ok(view)
    }

    fn check_statistics(&self) -> Result<(), BlobError> {
        if !(self.clip.is_finite() && self.clip > 0.0) {
            return Err(BlobError::Statistics(StatisticsError::Clip));
        }
        self.input_map.validate().map_err(BlobError::Statistics)?;
        if let Some(channel) = f32s(self.deviation).position(|s| s.is_nan() || s <= 0.0) {
            return Err(BlobError::Statistics(StatisticsError::Deviation { channel }));
        }
        Ok(())
    }

    /// Which module the blob holds.
    pub fn kind(&self) -> ModuleKind {
        self.kind
    }

    /// The reservoir definition.
    pub fn definition(&self) -> &ReservoirDef {
        &self.definition
    }

    /// Number of outputs `O`.
    pub fn outputs(&self) -> usize {
        self.outputs as usize
    }

    /// The training record.
    pub fn training(&self) -> &TrainingInfo<'a> {
        &self.training
    }

    /// The normalisation clip bound.
    pub fn clip(&self) -> f32 {
        self.clip
    }

    /// The blob's format version (the encoder writes 1 without an input map, 2 with one).
    pub fn version(&self) -> u16 {
        self.version
    }

    /// The map of each raw input before the normalisation ([`InputMap::Linear`] in version 1).
    pub fn input_map(&self) -> InputMap {
        self.input_map
    }

    /// Normalisation means.
    pub fn mean(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.mean)
    }

    /// Normalisation deviations.
    pub fn deviation(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.deviation)
    }

    /// Readout weights on the inputs, row-major per output.
    pub fn w_u(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.w_u)
    }

    /// Readout weights on the states.
    pub fn w_x(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.w_x)
    }

    /// Readout weights on the previous outputs.
    pub fn w_y(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.w_y)
    }

    /// Readout bias.
    pub fn w_b(&self) -> impl Iterator<Item = f32> + 'a {
        f32s(self.w_b)
    }

    /// Checks that the blob holds module `kind` with sizes `I`, `N`, `O`.
    pub fn check_shape(
        &self,
        kind: ModuleKind,
        inputs: usize,
        neurons: usize,
        outputs: usize,
    ) -> Result<(), BlobError> {
        if self.kind != kind {
            return Err(BlobError::WrongModule { expected: kind, found: self.kind });
        }
        let dims = [
            ("inputs", inputs, self.definition.inputs),
            ("neurons", neurons, self.definition.neurons),
            ("outputs", outputs, self.outputs),
        ];
        for (dimension, expected, found) in dims {
            if expected as u64 != u64::from(found) {
                return Err(BlobError::ShapeMismatch { dimension, expected: expected as u32, found });
            }
        }
        Ok(())
    }

    /// The normalisation statistics as a typed value.
    pub fn normaliser<const I: usize>(&self) -> Result<ZScore<I>, BlobError> {
        let (mut mean, mut dev) = ([0.0; I], [0.0; I]);
        fill(&mut mean, self.mean, "mean")?;
        fill(&mut dev, self.deviation, "deviation")?;
        ZScore::new(mean, dev, self.clip).and_then(|z| z.with_map(self.input_map)).map_err(BlobError::Statistics)
    }

    /// The readout as a typed value.
    pub fn readout<const I: usize, const N: usize, const O: usize>(&self) -> Result<Readout<I, N, O>, BlobError> {
        let mut r = Readout::<I, N, O>::zero();
        fill(r.w_u.as_flattened_mut(), self.w_u, "w_u")?;
        fill(r.w_x.as_flattened_mut(), self.w_x, "w_x")?;
        fill(r.w_y.as_flattened_mut(), self.w_y, "w_y")?;
        fill(&mut r.w_b, self.w_b, "w_b")?;
        Ok(r)
    }
}

fn fill(dst: &mut [f32], bytes: &[u8], dimension: &'static str) -> Result<(), BlobError> {
    if bytes.len() != dst.len() * 4 {
        return Err(BlobError::ShapeMismatch {
            dimension,
            expected: dst.len() as u32,
            found: (bytes.len() / 4) as u32,
        });
    }
    for (d, v) in dst.iter_mut().zip(f32s(bytes)) {
        *d = v;
    }
    Ok(())
}

impl<const I: usize, const N: usize, const O: usize, W: Recurrent<N>> Esn<I, N, O, W> {
    /// A module from a validated blob, with recurrent weights built by the caller (e.g. a large
    /// dense form filled in place on the heap). The weights must come from the blob's definition:
    /// as in [`Reservoir::with_weights`], only their scheme and size are checked.
    pub fn from_blob_with(view: &BlobView<'_>, kind: ModuleKind, weights: W) -> Result<Self, BlobError> {
        view.check_shape(kind, I, N, O)?;
        let reservoir = Reservoir::with_weights(view.definition(), weights)?;
        Ok(Self::from_parts(kind, view.normaliser()?, reservoir, view.readout()?))
    }
}

impl<const I: usize, const N: usize, const O: usize, W: FromDefinition<N>> Esn<I, N, O, W> {
    /// Decodes and validates `bytes` into module `kind` of this exact shape and form.
    pub fn from_blob(bytes: &[u8], kind: ModuleKind) -> Result<Self, BlobError> {
        let view = BlobView::parse(bytes)?;
        view.check_shape(kind, I, N, O)?;
        let weights = W::from_definition(view.definition())?;
        Self::from_blob_with(&view, kind, weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recurrent::SeededF32;
    use std::vec; // test-only: the crate root links std under cfg(test)
    use std::vec::Vec; // test-only

    pub(crate) fn sample_blob() -> Vec<u8> {
        sample_blob_with(InputMap::Linear)
    }

    fn sample_blob_with(input_map: InputMap) -> Vec<u8> {
        encode_sample(input_map).unwrap()
    }

    fn encode_sample(input_map: InputMap) -> Result<Vec<u8>, BlobError> {
        let def = ReservoirDef { neurons: 6, inputs: 3, scale: 0.7, ..ReservoirDef::paper_oa(11) };
        let w_x: Vec<f32> = (0..12).map(|k| k as f32 * 0.01 - 0.05).collect();
        let parts = ModuleParts {
            kind: ModuleKind::ObstacleAvoidance,
            outputs: 2,
            definition: def,
            mean: &[1.0, 2.0, 3.0],
            deviation: &[0.5, 1.0, 2.0],
            clip: 5.0,
            input_map,
            w_u: &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
            w_x: &w_x,
            w_y: &[0.9, 0.0, 0.0, 0.9],
            w_b: &[0.01, -0.01],
            training: TrainingInfo { samples: 100, washout: 10, ridge: 1e-4, options: "fill=0", ..Default::default() },
        };
        let mut buf = vec![0u8; encoded_len_bound(3, 6, 2, 6)];
        let len = encode(&parts, &mut buf)?;
        buf.truncate(len);
        Ok(buf)
    }

    #[test]
    fn round_trip() {
        let blob = sample_blob();
        let view = BlobView::parse(&blob).unwrap();
        assert_eq!(view.kind(), ModuleKind::ObstacleAvoidance);
        assert_eq!(view.training().options, "fill=0");
        assert_eq!(view.w_b().collect::<Vec<_>>(), vec![0.01, -0.01]);
        let esn = Esn::<3, 6, 2, SeededF32<6>>::from_blob(&blob, ModuleKind::ObstacleAvoidance).unwrap();
        assert_eq!(esn.readout().w_u, [[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]]);
        assert_eq!(esn.normaliser().mean(), &[1.0, 2.0, 3.0]);
    }

    #[test]
    fn type_checks_name_the_dimension() {
        let blob = sample_blob();
        assert_eq!(
            Esn::<3, 7, 2, SeededF32<7>>::from_blob(&blob, ModuleKind::ObstacleAvoidance).err(),
            Some(BlobError::ShapeMismatch { dimension: "neurons", expected: 7, found: 6 })
        );
        assert_eq!(
            Esn::<3, 6, 2, SeededF32<6>>::from_blob(&blob, ModuleKind::GoalSeeking).err(),
            Some(BlobError::WrongModule { expected: ModuleKind::GoalSeeking, found: ModuleKind::ObstacleAvoidance })
        );
    }

    #[test]
    fn every_truncation_and_single_byte_corruption_is_rejected() {
        let blob = sample_blob();
        for len in 0..blob.len() {
            let err = BlobView::parse(&blob[..len]).unwrap_err();
            let ok = match err {
                BlobError::Truncated { found, .. } => found == len,
                // Cutting inside the header can leave a prefix whose own fields are checked first.
                BlobError::BadMagic | BlobError::UnsupportedVersion { .. } => len < HEADER_LEN,
                _ => false,
            };
            assert!(ok, "truncation to {len}: {err:?}");
        }
        for at in 0..blob.len() {
            for flip in [0x01u8, 0x80, 0xFF] {
                let mut bad = blob.clone();
                bad[at] ^= flip;
                let err = BlobView::parse(&bad).unwrap_err();
                let ok = match at {
                    0..4 => err == BlobError::BadMagic,
                    4..6 => matches!(err, BlobError::UnsupportedVersion { .. }),
                    6..10 => matches!(err, BlobError::Truncated { .. } | BlobError::TrailingBytes { .. }),
                    _ => matches!(err, BlobError::CrcMismatch { .. }),
                };
                assert!(ok, "byte {at} ^ {flip:#x}: {err:?}");
            }
        }
        let mut long = blob.clone();
        long.push(0);
        assert!(matches!(BlobView::parse(&long), Err(BlobError::TrailingBytes { .. })));
    }

    #[test]
    fn an_input_map_needs_version_2_and_reaches_the_normaliser() {
        let linear = sample_blob();
        assert_eq!(u16::from_le_bytes([linear[4], linear[5]]), OLDEST_FORMAT_VERSION, "no map: version 1");
        let map = InputMap::NearBand { centre: 2.0, width: 0.5, mix: 0.25 };
        let mapped = sample_blob_with(map);
        assert_eq!(u16::from_le_bytes([mapped[4], mapped[5]]), FORMAT_VERSION);
        assert_eq!(BlobView::parse(&linear).unwrap().input_map(), InputMap::Linear);
        assert_eq!(BlobView::parse(&mapped).unwrap().input_map(), map);
        assert_eq!(BlobView::parse(&mapped).unwrap().version(), FORMAT_VERSION);
        let esn = Esn::<3, 6, 2, SeededF32<6>>::from_blob(&mapped, ModuleKind::ObstacleAvoidance).unwrap();
        assert_eq!(esn.normaliser().map(), map);
        let raw = [1.0, 2.0, 3.0];
        let by_hand = raw.map(|x| map.apply(x));
        let plain = ZScore::new([1.0, 2.0, 3.0], [0.5, 1.0, 2.0], 5.0).unwrap();
        assert_eq!(esn.normaliser().apply(&raw).unwrap(), plain.apply(&by_hand).unwrap());
    }

    #[test]
    fn an_unusable_input_map_is_neither_written_nor_read() {
        let bad = InputMap::NearBand { centre: 0.0, width: 0.0, mix: 0.5 };
        assert_eq!(encode_sample(bad), Err(BlobError::Statistics(StatisticsError::InputMap)));
        // The same bytes written by hand: a version 2 blob whose map has a zero width.
        let good = sample_blob_with(InputMap::NearBand { centre: 0.0, width: 1.0, mix: 0.5 });
        let body_len = u32::from_le_bytes([good[6], good[7], good[8], good[9]]) as usize;
        let mut forged = good[..HEADER_LEN + body_len].to_vec();
        let width_at = HEADER_LEN + body_len - 8; // centre, width, mix: three f32 at the end
        forged[width_at..width_at + 4].copy_from_slice(&0.0f32.to_le_bytes());
        let crc = CRC.checksum(&forged);
        forged.extend_from_slice(&crc.to_le_bytes());
        assert_eq!(BlobView::parse(&forged).err(), Some(BlobError::Statistics(StatisticsError::InputMap)));
    }
}
