//! The committed test vector: an observation sequence and the host core's outputs for it.
//!
//! Written by `core/examples/firmware_vectors.rs` (which documents the format) for the blobs in
//! `vectors/`. [`TestVector::parse`] checks the magic, version, camera width, length and checksum
//! before any record is read; after that, reading records cannot fail.

use core::fmt;

use modrc_core::camera::{Rgb, CAMERA_COLUMNS};
use modrc_core::controller::DISTANCE_SENSORS;

/// The committed vector file.
pub static HIERARCHY_VECTOR: &[u8] = include_bytes!("../vectors/hierarchy.vec");

const MAGIC: &[u8; 4] = b"MRCV";
const VERSION: u16 = 1;
const HEADER: usize = 12;
const RECORD: usize = 4 * DISTANCE_SENSORS + 3 * CAMERA_COLUMNS + 4 + 4 * 8;

/// Why a vector file was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorError {
    /// Not a vector file.
    BadMagic,
    /// A version this firmware does not read.
    Version(u16),
    /// The camera width differs from the core's crop.
    CameraColumns(u16),
    /// The length does not match the declared number of steps.
    Length {
        /// Bytes expected.
        expected: usize,
        /// Bytes present.
        found: usize,
    },
    /// The FNV-1a checksum does not match.
    Checksum,
}

impl fmt::Display for VectorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadMagic => f.write_str("test vector: bad magic"),
            Self::Version(v) => write!(f, "test vector: unsupported version {v}"),
            Self::CameraColumns(c) => write!(f, "test vector: {c} camera columns, expected {CAMERA_COLUMNS}"),
            Self::Length { expected, found } => write!(f, "test vector: {found} bytes, expected {expected}"),
            Self::Checksum => f.write_str("test vector: checksum mismatch"),
        }
    }
}

/// What the host computed for one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expected {
    /// The step succeeds with these OA, GS, S&CM outputs (normalised) and wheel speeds (steps/s).
    Outputs {
        /// `[oa0, oa1, gs0, gs1, scm0, scm1]`.
        modules: [f32; 6],
        /// `[left, right]`.
        wheels: [f32; 2],
    },
    /// The step is rejected with a `ControlError`; the wheels must stop.
    ControlError,
}

/// One step of the vector.
#[derive(Clone, Copy, Debug)]
pub struct Record<'a> {
    /// Raw distance readings.
    pub distances: [f32; DISTANCE_SENSORS],
    /// Colour of each camera column (every row of the crop), `CAMERA_COLUMNS × 3` bytes.
    columns: &'a [u8],
    /// The host's result.
    pub expected: Expected,
}

impl Record<'_> {
    /// The colour of camera column `c` (black if out of range).
    pub fn column(&self, c: usize) -> Rgb {
        match self.columns.get(3 * c..3 * c + 3) {
            Some(&[r, g, b]) => [r, g, b],
            _ => [0, 0, 0],
        }
    }
}

/// A validated vector file.
#[derive(Clone, Copy, Debug)]
pub struct TestVector<'a> {
    records: &'a [u8],
}

fn fnv1a(bytes: &[u8]) -> u32 {
    bytes.iter().fold(0x811C_9DC5u32, |h, &b| (h ^ u32::from(b)).wrapping_mul(0x0100_0193))
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    let mut b = [0u8; 4];
    if let Some(s) = bytes.get(at..at + 4) {
        b.copy_from_slice(s);
    }
    u32::from_le_bytes(b)
}

fn f32s<const K: usize>(bytes: &[u8], at: usize) -> [f32; K] {
    core::array::from_fn(|i| f32::from_bits(u32_at(bytes, at + 4 * i)))
}

impl<'a> TestVector<'a> {
    /// Validates `bytes`.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, VectorError> {
        if bytes.len() < HEADER + 4 || &bytes[..4] != MAGIC {
            return Err(VectorError::BadMagic);
        }
        let version = u16::from_le_bytes([bytes[4], bytes[5]]);
        if version != VERSION {
            return Err(VectorError::Version(version));
        }
        let columns = u16::from_le_bytes([bytes[6], bytes[7]]);
        if usize::from(columns) != CAMERA_COLUMNS {
            return Err(VectorError::CameraColumns(columns));
        }
        let steps = u32_at(bytes, 8) as usize;
        let expected = steps.saturating_mul(RECORD).saturating_add(HEADER + 4);
        if bytes.len() != expected {
            return Err(VectorError::Length { expected, found: bytes.len() });
        }
        let body = &bytes[..bytes.len() - 4];
        if fnv1a(body) != u32_at(bytes, bytes.len() - 4) {
            return Err(VectorError::Checksum);
        }
        Ok(Self { records: &body[HEADER..] })
    }

    /// Number of steps.
    pub fn len(&self) -> usize {
        self.records.len() / RECORD
    }

    /// Whether the vector has no steps.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Step `k`, if there is one.
    pub fn record(&self, k: usize) -> Option<Record<'a>> {
        let r = self.records.get(k * RECORD..(k + 1) * RECORD)?;
        let camera_at = 4 * DISTANCE_SENSORS;
        let status_at = camera_at + 3 * CAMERA_COLUMNS;
        let expected = if u32_at(r, status_at) == 0 {
            Expected::Outputs { modules: f32s(r, status_at + 4), wheels: f32s(r, status_at + 28) }
        } else {
            Expected::ControlError
        };
        Some(Record { distances: f32s(r, 0), columns: r.get(camera_at..status_at)?, expected })
    }
}
