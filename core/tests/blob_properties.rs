//! Property tests of the weight blob: round trips of random modules, every truncation and every
//! single-byte corruption rejected with the right error, and a bounded random-bytes test of the
//! decoder (the CI-sized sibling of the `blob_decode` fuzz target).

use modrc_core::blob::{
    encode, encoded_len_bound, BlobError, BlobView, ModuleParts, TrainingInfo, FORMAT_VERSION, HEADER_LEN, MAGIC,
    OLDEST_FORMAT_VERSION, TRAILER_LEN,
};
use modrc_core::normalise::InputMap;
use modrc_core::recurrent::{SeededF32, SeededQ15};
use modrc_core::{Esn, ModuleKind, ReservoirDef, WeightScheme};
use proptest::prelude::*;

/// An owned module with run-time dimensions, as the host tools hold one.
#[derive(Clone, Debug)]
struct Module {
    kind: ModuleKind,
    outputs: u32,
    definition: ReservoirDef,
    mean: Vec<f32>,
    deviation: Vec<f32>,
    clip: f32,
    input_map: InputMap,
    w_u: Vec<f32>,
    w_x: Vec<f32>,
    w_y: Vec<f32>,
    w_b: Vec<f32>,
    samples: u32,
    washout: u32,
    ridge: f32,
    nrmse: [f32; 3],
    options: String,
}

impl Module {
    fn parts(&self) -> ModuleParts<'_> {
        ModuleParts {
            kind: self.kind,
            outputs: self.outputs,
            definition: self.definition,
            mean: &self.mean,
            deviation: &self.deviation,
            clip: self.clip,
            input_map: self.input_map,
            w_u: &self.w_u,
            w_x: &self.w_x,
            w_y: &self.w_y,
            w_b: &self.w_b,
            training: TrainingInfo {
                samples: self.samples,
                washout: self.washout,
                ridge: self.ridge,
                nrmse_train: self.nrmse[0],
                nrmse_validation: self.nrmse[1],
                nrmse_free_run: self.nrmse[2],
                options: &self.options,
            },
        }
    }

    fn encode(&self) -> Vec<u8> {
        let bound =
            encoded_len_bound(self.mean.len(), self.w_x.len() / self.w_b.len(), self.w_b.len(), self.options.len());
        let mut buf = vec![0u8; bound];
        let len = encode(&self.parts(), &mut buf).expect("the bound is large enough");
        buf.truncate(len);
        buf
    }
}

/// Finite weights, including the extremes, subnormals and −0.
fn weight() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -2.0f32..2.0,
        1 => prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO,
    ]
}

fn kind() -> impl Strategy<Value = ModuleKind> {
    prop_oneof![Just(ModuleKind::ObstacleAvoidance), Just(ModuleKind::GoalSeeking), Just(ModuleKind::SwitchCombination)]
}

fn module_with(inputs: u32, neurons: u32, outputs: u32) -> impl Strategy<Value = Module> {
    let (i, n, o) = (inputs as usize, neurons as usize, outputs as usize);
    let def = (any::<u64>(), any::<bool>(), 0.0f32..2.0, 0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..1.0, 0.01f32..=1.0)
        .prop_map(move |(seed, q15, scale, fraction, zero_p, magnitude, leak_rate)| {
            let def = ReservoirDef {
                seed,
                neurons,
                inputs,
                scale,
                connection_fraction: fraction,
                input_zero_probability: zero_p,
                input_magnitude: magnitude,
                leak_rate,
                ..ReservoirDef::paper_scm(0)
            };
            if q15 {
                ReservoirDef { scale, ..def.with_q15() }
            } else {
                def
            }
        });
    let stats = (prop::collection::vec(-300.0f32..300.0, i), prop::collection::vec(1e-3f32..100.0, i), 0.1f32..10.0);
    // Half without a map (version 1), half with one (version 2).
    let input_map = prop_oneof![
        Just(InputMap::Linear),
        (-300.0f32..300.0, 1e-3f32..100.0, 0.0f32..=1.0).prop_map(|(centre, width, mix)| InputMap::NearBand {
            centre,
            width,
            mix
        }),
    ];
    let readout = (
        prop::collection::vec(weight(), o * i),
        prop::collection::vec(weight(), o * n),
        prop::collection::vec(weight(), o * o),
        prop::collection::vec(weight(), o),
    );
    let training = (any::<u32>(), any::<u32>(), 0.0f32..1.0, prop::array::uniform3(0.0f32..10.0), "[ -~]{0,40}");
    (kind(), def, (stats, input_map), readout, training).prop_map(
        move |(
            kind,
            definition,
            ((mean, deviation, clip), input_map),
            (w_u, w_x, w_y, w_b),
            (samples, washout, ridge, nrmse, options),
        )| {
            Module {
                kind,
                outputs,
                definition,
                mean,
                deviation,
                clip,
                input_map,
                w_u,
                w_x,
                w_y,
                w_b,
                samples,
                washout,
                ridge,
                nrmse,
                options,
            }
        },
    )
}

fn module() -> impl Strategy<Value = Module> {
    (1u32..=6, 1u32..=24, 1u32..=3).prop_flat_map(|(i, n, o)| module_with(i, n, o))
}

fn bits(values: impl Iterator<Item = f32>) -> Vec<u32> {
    values.map(f32::to_bits).collect()
}

fn slice_bits(values: &[f32]) -> Vec<u32> {
    bits(values.iter().copied())
}

/// Wraps `payload` in a valid header and CRC, so a decoder test gets past the checksum.
fn seal(payload: &[u8]) -> Vec<u8> {
    let mut blob = Vec::with_capacity(payload.len() + HEADER_LEN + TRAILER_LEN);
    blob.extend_from_slice(&MAGIC);
    blob.extend_from_slice(&OLDEST_FORMAT_VERSION.to_le_bytes());
    blob.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    blob.extend_from_slice(payload);
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&blob);
    blob.extend_from_slice(&crc.to_le_bytes());
    blob
}

fn crc_of(bytes: &[u8]) -> u32 {
    crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(bytes)
}

/// The error a blob with byte `at` replaced must give.
fn expected_corruption_error(original: &[u8], corrupted: &[u8], at: usize) -> BlobError {
    let len = corrupted.len();
    let crc_mismatch = || {
        let body = len - TRAILER_LEN;
        let stored =
            u32::from_le_bytes([corrupted[body], corrupted[body + 1], corrupted[body + 2], corrupted[body + 3]]);
        BlobError::CrcMismatch { stored, computed: crc_of(&corrupted[..body]) }
    };
    match at {
        0..4 => BlobError::BadMagic,
        4..6 => {
            let found = u16::from_le_bytes([corrupted[4], corrupted[5]]);
            if (OLDEST_FORMAT_VERSION..=FORMAT_VERSION).contains(&found) {
                // Another version this crate reads: the CRC, which covers the header, catches it.
                crc_mismatch()
            } else {
                BlobError::UnsupportedVersion { found }
            }
        }
        6..10 => {
            let payload = u32::from_le_bytes([corrupted[6], corrupted[7], corrupted[8], corrupted[9]]) as usize;
            let total = HEADER_LEN + payload + TRAILER_LEN;
            if total > len {
                BlobError::Truncated { expected: total, found: len }
            } else {
                BlobError::TrailingBytes { expected: total, found: len }
            }
        }
        _ => {
            assert_eq!(&original[..HEADER_LEN], &corrupted[..HEADER_LEN]);
            crc_mismatch()
        }
    }
}

/// Decoding a view into a few typed shapes must never panic, and every value it yields is finite.
fn exercise(view: &BlobView<'_>, bytes: &[u8]) {
    assert!(view
        .mean()
        .chain(view.deviation())
        .chain(view.w_u())
        .chain(view.w_x())
        .chain(view.w_y())
        .chain(view.w_b())
        .all(f32::is_finite));
    let _ = Esn::<3, 6, 2, SeededF32<6>>::from_blob(bytes, view.kind());
    let _ = Esn::<3, 6, 2, SeededQ15<6>>::from_blob(bytes, view.kind());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Every field comes back bit for bit, and the encoded size respects the advertised bound.
    #[test]
    fn random_modules_round_trip(m in module()) {
        let blob = m.encode();
        let view = BlobView::parse(&blob).unwrap();
        prop_assert_eq!(view.kind(), m.kind);
        prop_assert_eq!(view.outputs(), m.outputs as usize);
        prop_assert_eq!(view.definition(), &m.definition);
        prop_assert_eq!(view.clip().to_bits(), m.clip.to_bits());
        prop_assert_eq!(view.input_map(), m.input_map);
        let version = if m.input_map == InputMap::Linear { OLDEST_FORMAT_VERSION } else { FORMAT_VERSION };
        prop_assert_eq!(view.version(), version);
        prop_assert_eq!(bits(view.mean()), slice_bits(&m.mean));
        prop_assert_eq!(bits(view.deviation()), slice_bits(&m.deviation));
        prop_assert_eq!(bits(view.w_u()), slice_bits(&m.w_u));
        prop_assert_eq!(bits(view.w_x()), slice_bits(&m.w_x));
        prop_assert_eq!(bits(view.w_y()), slice_bits(&m.w_y));
        prop_assert_eq!(bits(view.w_b()), slice_bits(&m.w_b));
        prop_assert_eq!(view.training(), &m.parts().training);
        // Re-encoding what was decoded gives the same bytes.
        let again = Module {
            mean: view.mean().collect(), deviation: view.deviation().collect(), w_u: view.w_u().collect(),
            w_x: view.w_x().collect(), w_y: view.w_y().collect(), w_b: view.w_b().collect(), ..m.clone()
        };
        prop_assert_eq!(again.encode(), blob);
    }

    /// The typed decoder rebuilds the exact readout and statistics of a module of its shape.
    #[test]
    fn typed_decode_round_trips(m in module_with(3, 6, 2)) {
        let blob = m.encode();
        match m.definition.scheme {
            WeightScheme::NormalF32 => {
                let esn = Esn::<3, 6, 2, SeededF32<6>>::from_blob(&blob, m.kind).unwrap();
                prop_assert_eq!(slice_bits(esn.readout().w_x.as_flattened()), slice_bits(&m.w_x));
                prop_assert_eq!(slice_bits(esn.readout().w_u.as_flattened()), slice_bits(&m.w_u));
                prop_assert_eq!(slice_bits(esn.normaliser().deviation()), slice_bits(&m.deviation));
                prop_assert!(matches!(
                    Esn::<3, 6, 2, SeededQ15<6>>::from_blob(&blob, m.kind),
                    Err(BlobError::Form(_))
                ));
            }
            WeightScheme::UniformQ15 => {
                let esn = Esn::<3, 6, 2, SeededQ15<6>>::from_blob(&blob, m.kind).unwrap();
                prop_assert_eq!(slice_bits(esn.readout().w_y.as_flattened()), slice_bits(&m.w_y));
                prop_assert_eq!(slice_bits(&esn.readout().w_b), slice_bits(&m.w_b));
            }
        }
        prop_assert_eq!(
            Esn::<3, 7, 2, SeededF32<7>>::from_blob(&blob, m.kind).err(),
            Some(BlobError::ShapeMismatch { dimension: "neurons", expected: 7, found: 6 })
        );
        prop_assert_eq!(
            Esn::<4, 6, 2, SeededF32<6>>::from_blob(&blob, m.kind).err(),
            Some(BlobError::ShapeMismatch { dimension: "inputs", expected: 4, found: 3 })
        );
        prop_assert_eq!(
            Esn::<3, 6, 1, SeededF32<6>>::from_blob(&blob, m.kind).err(),
            Some(BlobError::ShapeMismatch { dimension: "outputs", expected: 1, found: 2 })
        );
    }

    /// Every truncation is `Truncated` with the right lengths.
    #[test]
    fn every_truncation_is_rejected(m in module()) {
        let blob = m.encode();
        for len in 0..blob.len() {
            let expected = if len < HEADER_LEN { HEADER_LEN + TRAILER_LEN } else { blob.len() };
            prop_assert_eq!(
                BlobView::parse(&blob[..len]).err(),
                Some(BlobError::Truncated { expected, found: len }),
                "truncated to {} of {}", len, blob.len()
            );
        }
    }

    /// Every single-byte corruption, with three different changes per byte, is rejected with the
    /// error its position calls for (header fields by name, anything else by the CRC).
    #[test]
    fn every_single_byte_corruption_is_rejected(m in module(), mask in 1u8..=255) {
        let blob = m.encode();
        for at in 0..blob.len() {
            for flip in [0x01u8, 0x80, mask] {
                let mut bad = blob.clone();
                bad[at] ^= flip;
                let expected = expected_corruption_error(&blob, &bad, at);
                prop_assert_eq!(BlobView::parse(&bad).err(), Some(expected), "byte {} ^ {:#x}", at, flip);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Arbitrary bytes never panic the decoder.
    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        if let Ok(view) = BlobView::parse(&bytes) {
            exercise(&view, &bytes);
        }
    }

    /// Arbitrary payloads behind a valid header and CRC reach the structural checks; they never
    /// panic and fail (if at all) with a structural error, not a framing one.
    #[test]
    fn random_sealed_payloads_never_panic(payload in prop::collection::vec(any::<u8>(), 0..400)) {
        let blob = seal(&payload);
        match BlobView::parse(&blob) {
            Ok(view) => exercise(&view, &blob),
            Err(e) => prop_assert!(!matches!(
                e,
                BlobError::Truncated { .. } | BlobError::TrailingBytes { .. } | BlobError::BadMagic
                    | BlobError::UnsupportedVersion { .. } | BlobError::CrcMismatch { .. }
            ), "{:?}", e),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// A valid payload with a few bytes changed and the CRC recomputed: deep in the decoder's
    /// checks (dimensions, finiteness, definition ranges). Never panics.
    #[test]
    fn mutated_sealed_payloads_never_panic(
        m in module(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
    ) {
        let blob = m.encode();
        let mut payload = blob[HEADER_LEN..blob.len() - TRAILER_LEN].to_vec();
        for (at, value) in &edits {
            let i = at.index(payload.len());
            payload[i] = *value;
        }
        let blob = seal(&payload);
        if let Ok(view) = BlobView::parse(&blob) {
            exercise(&view, &blob);
        }
    }
}

#[test]
fn non_finite_weights_and_bad_statistics_are_named() {
    let m = Module {
        kind: ModuleKind::GoalSeeking,
        outputs: 2,
        definition: ReservoirDef { neurons: 4, inputs: 2, scale: 0.5, ..ReservoirDef::paper_gs(1) },
        mean: vec![0.0, 1.0],
        deviation: vec![1.0, 1.0],
        clip: 5.0,
        input_map: InputMap::Linear,
        w_u: vec![0.0; 4],
        w_x: vec![0.0; 8],
        w_y: vec![0.0; 4],
        w_b: vec![0.0; 2],
        samples: 1,
        washout: 0,
        ridge: 0.0,
        nrmse: [0.0; 3],
        options: String::new(),
    };
    let cases: [(Module, BlobError); 8] = [
        (Module { outputs: 0, ..m.clone() }, BlobError::OutOfRange { dimension: "outputs", max: 64, found: 0 }),
        (Module { outputs: 65, ..m.clone() }, BlobError::OutOfRange { dimension: "outputs", max: 64, found: 65 }),
        (
            Module {
                w_x: {
                    let mut w = vec![0.0; 8];
                    w[5] = f32::NAN;
                    w
                },
                ..m.clone()
            },
            BlobError::NonFinite { field: "w_x" },
        ),
        (Module { w_b: vec![0.0, f32::INFINITY], ..m.clone() }, BlobError::NonFinite { field: "w_b" }),
        (Module { mean: vec![f32::NEG_INFINITY, 0.0], ..m.clone() }, BlobError::NonFinite { field: "mean" }),
        (Module { ridge: f32::NAN, ..m.clone() }, BlobError::NonFinite { field: "training" }),
        (
            Module { w_y: vec![0.0; 3], ..m.clone() },
            BlobError::ShapeMismatch { dimension: "w_y", expected: 4, found: 3 },
        ),
        (
            Module { deviation: vec![1.0, 0.0], ..m.clone() },
            BlobError::Statistics(modrc_core::normalise::StatisticsError::Deviation { channel: 1 }),
        ),
    ];
    for (bad, expected) in cases {
        let mut buf = vec![0u8; 1024];
        let len = encode(&bad.parts(), &mut buf).unwrap();
        assert_eq!(BlobView::parse(&buf[..len]).err(), Some(expected));
    }
    let mut small = [0u8; 16];
    assert_eq!(encode(&m.parts(), &mut small), Err(BlobError::BufferTooSmall));
}
