//! The committed golden weight blob, `tests/vectors/golden_oa_small.blob`: a small
//! obstacle-avoidance module (16 neurons, 8 inputs, 2 outputs) with a fixed seed, scale and readout.
//!
//! The test re-encodes the same parts and demands the same bytes (so any change of the blob
//! format, the postcard encoding or the definition's fields shows up here), decodes the file, and
//! checks the first outputs of the decoded module bit for bit against committed values (so any
//! change of the generator, the kernels or `tanh` shows up here too).
//!
//! To regenerate after an intended format or arithmetic change (bump `FORMAT_VERSION` for a
//! format change!):
//!
//! ```text
//! cargo test -p modrc-core --test golden -- --ignored regenerate_golden_vector --nocapture
//! ```
//!
//! which rewrites the file and prints the new `EXPECTED_OUTPUT_BITS` to paste below.

use modrc_core::blob::{encode, encoded_len_bound, BlobView, ModuleParts, TrainingInfo, OLDEST_FORMAT_VERSION};
use modrc_core::normalise::InputMap;
use modrc_core::recurrent::{DenseF32, SeededF32};
use modrc_core::{Esn, ModuleKind, ReservoirDef};

const GOLDEN: &[u8] = include_bytes!("vectors/golden_oa_small.blob");
const GOLDEN_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vectors/golden_oa_small.blob");

const I: usize = 8;
const N: usize = 16;
const O: usize = 2;
const STEPS: usize = 12;

/// `y[1..=12]` of the golden module on [`raw_input`], as `f32::to_bits` (left, right per step).
const EXPECTED_OUTPUT_BITS: [[u32; O]; STEPS] = [
    [0x3e39a2de, 0xbd8844df],
    [0x3e4bfa28, 0xbda70705],
    [0x3e208f52, 0xbda7cf6b],
    [0x3d988e9e, 0xbdb18b86],
    [0xbd1a38d3, 0xbdca1c66],
    [0xbe79a4eb, 0x3d088888],
    [0xbe764a4d, 0x3e08e918],
    [0xbcf96437, 0xbd2cf3f0],
    [0xbc9765d9, 0xbd85d5a4],
    [0xbd6bbbb9, 0xbcf15bc1],
    [0xbddbd0ae, 0x3b272bd6],
    [0xbe2bbc98, 0x3c2459bd],
];

/// The golden module's parameters; every value is exactly representable (dyadic) except `ridge`.
struct Golden {
    definition: ReservoirDef,
    mean: [f32; I],
    deviation: [f32; I],
    w_u: [f32; O * I],
    w_x: [f32; O * N],
    w_y: [f32; O * O],
    w_b: [f32; O],
}

fn pattern(k: usize) -> f32 {
    ((k * 7) % 13) as f32 / 64.0 - 6.0 / 64.0
}

fn golden() -> Golden {
    Golden {
        // A fixed, plausible scale (the host's eigensolver would give ≈ 0.9 / ρ of this matrix).
        definition: ReservoirDef { neurons: N as u32, scale: 0.25, ..ReservoirDef::paper_oa(0x00C0_FFEE) },
        mean: core::array::from_fn(|k| 40.0 + 10.0 * k as f32),
        deviation: core::array::from_fn(|k| 30.0 + 5.0 * k as f32),
        w_u: core::array::from_fn(|k| pattern(k) / 4.0),
        w_x: core::array::from_fn(|k| pattern(k + 3)),
        w_y: [0.25, 0.0, 0.0, 0.25],
        w_b: [0.125, -0.0625],
    }
}

fn encode_golden() -> Vec<u8> {
    let g = golden();
    let parts = ModuleParts {
        kind: ModuleKind::ObstacleAvoidance,
        outputs: O as u32,
        definition: g.definition,
        mean: &g.mean,
        deviation: &g.deviation,
        clip: 5.0,
        input_map: InputMap::Linear,
        w_u: &g.w_u,
        w_x: &g.w_x,
        w_y: &g.w_y,
        w_b: &g.w_b,
        training: TrainingInfo {
            samples: 1000,
            washout: 100,
            ridge: 1e-4,
            nrmse_train: 0.125,
            nrmse_validation: 0.25,
            nrmse_free_run: 0.5,
            options: "golden=1",
        },
    };
    let mut buf = vec![0u8; encoded_len_bound(I, N, O, parts.training.options.len())];
    let len = encode(&parts, &mut buf).expect("the bound is large enough");
    buf.truncate(len);
    buf
}

/// Raw distance readings 0..255, varying every step.
fn raw_input(step: usize) -> [f32; I] {
    core::array::from_fn(|i| ((step * 37 + i * 11) % 256) as f32)
}

fn outputs_of<W: modrc_core::recurrent::Recurrent<N>>(mut esn: Esn<I, N, O, W>) -> [[u32; O]; STEPS] {
    core::array::from_fn(|k| esn.step(&raw_input(k)).expect("finite input").map(f32::to_bits))
}

#[test]
fn golden_blob_bytes_are_reproduced_exactly() {
    let fresh = encode_golden();
    assert_eq!(fresh.len(), GOLDEN.len(), "encoded length changed");
    assert!(fresh == GOLDEN, "encoding changed; see the module docs to regenerate (and bump FORMAT_VERSION)");
    assert_eq!(u16::from_le_bytes([GOLDEN[4], GOLDEN[5]]), OLDEST_FORMAT_VERSION, "no input map: version 1");
}

#[test]
fn golden_blob_decodes_to_its_parts() {
    let g = golden();
    let view = BlobView::parse(GOLDEN).expect("golden blob is valid");
    assert_eq!(view.kind(), ModuleKind::ObstacleAvoidance);
    assert_eq!(view.definition(), &g.definition);
    assert_eq!(view.w_x().collect::<Vec<_>>(), g.w_x);
    assert_eq!(view.training().options, "golden=1");
    let esn = Esn::<I, N, O, SeededF32<N>>::from_blob(GOLDEN, ModuleKind::ObstacleAvoidance).expect("decodes");
    assert_eq!(esn.normaliser().mean(), &g.mean);
    assert_eq!(esn.readout().w_b, g.w_b);
}

#[test]
fn golden_module_outputs_match_committed_bits() {
    let seeded = Esn::<I, N, O, SeededF32<N>>::from_blob(GOLDEN, ModuleKind::ObstacleAvoidance).expect("decodes");
    let dense = Esn::<I, N, O, DenseF32<N>>::from_blob(GOLDEN, ModuleKind::ObstacleAvoidance).expect("decodes");
    let (seeded, dense) = (outputs_of(seeded), outputs_of(dense));
    assert_eq!(dense, seeded, "dense and seeded forms disagree");
    // The committed bits are those of the default `libm::tanhf`; `fast-tanh` changes them.
    if cfg!(not(feature = "fast-tanh")) {
        assert_eq!(seeded, EXPECTED_OUTPUT_BITS);
    }
}

/// Rewrites the golden file (atomically) and prints the expected output bits.
#[test]
#[ignore = "regenerates the committed test vector"]
fn regenerate_golden_vector() {
    let bytes = encode_golden();
    let tmp = format!("{GOLDEN_PATH}.tmp");
    std::fs::write(&tmp, &bytes).expect("write temp file");
    std::fs::rename(&tmp, GOLDEN_PATH).expect("rename into place");
    let esn = Esn::<I, N, O, SeededF32<N>>::from_blob(&bytes, ModuleKind::ObstacleAvoidance).expect("decodes");
    println!("wrote {} bytes to {GOLDEN_PATH}", bytes.len());
    println!("const EXPECTED_OUTPUT_BITS: [[u32; O]; STEPS] = [");
    for [l, r] in outputs_of(esn) {
        println!("    [{l:#010x}, {r:#010x}],");
    }
    println!("];");
}
