//! Writes the firmware's weight blobs and its bit-exactness test vector.
//!
//! The firmware (`firmware-template/`) embeds three blobs and a vector file, runs the hierarchy on
//! the vector's observations and compares its outputs with the ones recorded here, bit for bit.
//!
//! ```text
//! cargo run --release -p modrc-core --example firmware_vectors               # fixed demo modules
//! cargo run --release -p modrc-core --example firmware_vectors -- --blobs DIR # trained blobs
//! ```
//!
//! Without `--blobs` it builds paper-size modules (300 + 800 + 1200 neurons) in the
//! [`WeightScheme::UniformQ15`] scheme with random but fixed readouts and statistics. With
//! `--blobs DIR` it reads `DIR/oa.blob`, `DIR/gs.blob` and `DIR/scm.blob` (e.g. from `modrc train`),
//! checks they load as the firmware's types, and copies them. Either way it then writes
//! `hierarchy.vec` for those blobs. `--out DIR` changes the output folder (default
//! `firmware-template/vectors`). Files are written atomically (temp file + rename).
//!
//! # Vector file format (`hierarchy.vec`, little-endian)
//!
//! | bytes | content |
//! |---|---|
//! | 0..4 | magic `MRCV` |
//! | 4..6 | format version, 1 |
//! | 6..8 | camera columns `C` (120) |
//! | 8..12 | number of steps `S` |
//! | then `S` records | `8 × f32` distances (raw 0..255, may be NaN), `C × [u8; 3]` colour of each camera column (every row of the crop), `u32` status (0 = ok, 1 = the step must fail with a `ControlError`), `6 × f32` expected OA, GS, S&CM outputs (normalised unit), `2 × f32` expected wheel speeds (steps/s) |
//! | last 4 | FNV-1a 32 of everything before |

use std::error::Error;
use std::path::{Path, PathBuf};
use std::{env, fs};

use modrc_core::blob::{self, BlobView, ModuleParts, TrainingInfo};
use modrc_core::camera::{self, CameraImage, RedThreshold, Rgb, CAMERA_COLUMNS};
use modrc_core::normalise::unit_to_speed;
use modrc_core::recurrent::SeededQ15;
use modrc_core::rng::SplitMix64;
use modrc_core::{Esn, Hierarchy, ModuleKind, Observation, ReservoirDef};

/// The firmware's hierarchy type (paper sizes, seeded Q15 form).
pub type Firmware = Hierarchy<300, 800, 1200, SeededQ15<300>, SeededQ15<800>, SeededQ15<1200>>;

/// Seeds of the demo modules.
const SEEDS: [u64; 3] = [0x0A_2024, 0x65_2024, 0x5C_2024];
/// Steps in the vector.
const STEPS: usize = 40;
/// Step whose distance reading is NaN (the firmware must stop the wheels and keep its state).
const FAULT_STEP: usize = 17;

fn main() -> Result<(), Box<dyn Error>> {
    let mut blobs_in: Option<PathBuf> = None;
    let mut out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware-template/vectors");
    let mut args = env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--blobs" => blobs_in = Some(args.next().ok_or("--blobs needs a folder")?.into()),
            "--out" => out = args.next().ok_or("--out needs a folder")?.into(),
            other => return Err(format!("unknown argument {other:?} (use --blobs DIR, --out DIR)").into()),
        }
    }
    fs::create_dir_all(&out)?;
    let blobs: [Vec<u8>; 3] = match &blobs_in {
        Some(dir) => {
            let read = |name: &str| fs::read(dir.join(name)).map_err(|e| format!("{}: {e}", dir.join(name).display()));
            [read("oa.blob")?, read("gs.blob")?, read("scm.blob")?]
        }
        None => [
            demo_blob(ModuleKind::ObstacleAvoidance)?,
            demo_blob(ModuleKind::GoalSeeking)?,
            demo_blob(ModuleKind::SwitchCombination)?,
        ],
    };
    let mut hierarchy = load(&blobs)?;
    for (name, bytes) in ["oa.blob", "gs.blob", "scm.blob"].iter().zip(&blobs) {
        write_atomically(&out.join(name), bytes)?;
    }
    let vector = vector_file(&mut hierarchy);
    write_atomically(&out.join("hierarchy.vec"), &vector)?;
    let out = out.canonicalize().unwrap_or(out);
    println!(
        "wrote {} (blobs {} + {} + {} bytes, vector {} bytes, {STEPS} steps)",
        out.display(),
        blobs[0].len(),
        blobs[1].len(),
        blobs[2].len(),
        vector.len()
    );
    Ok(())
}

/// The firmware's hierarchy from its three blobs (OA, GS, S&CM), as the firmware loads it.
pub fn load(blobs: &[Vec<u8>; 3]) -> Result<Box<Firmware>, Box<dyn Error>> {
    Ok(Box::new(Firmware::new(
        Esn::from_blob(&blobs[0], ModuleKind::ObstacleAvoidance).map_err(|e| format!("oa.blob: {e}"))?,
        Esn::from_blob(&blobs[1], ModuleKind::GoalSeeking).map_err(|e| format!("gs.blob: {e}"))?,
        Esn::from_blob(&blobs[2], ModuleKind::SwitchCombination).map_err(|e| format!("scm.blob: {e}"))?,
    )))
}

/// A paper-size module in the Q15 scheme with fixed pseudo-random readout and statistics.
pub fn demo_blob(kind: ModuleKind) -> Result<Vec<u8>, Box<dyn Error>> {
    let index = kind as usize;
    let mut def = ReservoirDef::paper(kind, SEEDS[index]).with_q15();
    // Weights uniform on [−1, 1) have variance 1/3, so the circular law puts the spectral radius
    // of the N×N matrix near √(N/3); this scale brings it near the paper's 0.9.
    def.scale = def.spectral_radius / (def.neurons as f32 / 3.0).sqrt();
    let (inputs, neurons) = (def.inputs as usize, def.neurons as usize);
    let mut rng = SplitMix64::new(SEEDS[index] ^ 0xB10B);
    let mut uniform = |n: usize, half_width: f32| -> Vec<f32> {
        (0..n).map(|_| (rng.next_unit() * 2.0 - 1.0) * half_width).collect()
    };
    // Distances: mean ≈ 60, σ ≈ 70; camera blocks: mean ≈ 0.15, σ ≈ 0.35; first-layer outputs ≈ 0 ± 0.5.
    let channel_stats = |c: usize| -> (f32, f32) {
        let camera = (0.15, 0.35);
        let distance = (60.0, 70.0);
        match kind {
            ModuleKind::ObstacleAvoidance => distance,
            ModuleKind::GoalSeeking => camera,
            ModuleKind::SwitchCombination => match c {
                0..8 => camera,
                8..16 => distance,
                _ => (0.0, 0.5),
            },
        }
    };
    let jitter = uniform(2 * inputs, 0.1);
    let mean: Vec<f32> = (0..inputs).map(|c| channel_stats(c).0 * (1.0 + jitter[c])).collect();
    let deviation: Vec<f32> = (0..inputs).map(|c| channel_stats(c).1 * (1.0 + jitter[inputs + c])).collect();
    let w_u = uniform(2 * inputs, 0.05);
    let w_x = uniform(2 * neurons, 1.5 / (neurons as f32).sqrt());
    let w_y = vec![0.5, 0.05, 0.05, 0.5];
    let w_b = uniform(2, 0.1);
    let parts = ModuleParts {
        kind,
        outputs: 2,
        definition: def,
        mean: &mean,
        deviation: &deviation,
        clip: modrc_core::normalise::DEFAULT_CLIP,
        input_map: modrc_core::normalise::InputMap::Linear,
        w_u: &w_u,
        w_x: &w_x,
        w_y: &w_y,
        w_b: &w_b,
        training: TrainingInfo {
            options: "firmware_vectors demo: untrained, fixed random readout",
            ..Default::default()
        },
    };
    let mut buf = vec![0u8; blob::encoded_len_bound(inputs, neurons, 2, parts.training.options.len())];
    let len = blob::encode(&parts, &mut buf)?;
    buf.truncate(len);
    BlobView::parse(&buf)?;
    Ok(buf)
}

/// The colour of each camera column at step `k`: grey walls, a red target drifting across.
fn camera_columns(k: usize) -> [Rgb; CAMERA_COLUMNS] {
    let centre = (k * 7 + 10) % (CAMERA_COLUMNS + 30);
    let half = 4 + (k % 5);
    core::array::from_fn(|c| {
        let shade = (90 + (c * 3 + k * 11) % 60) as u8;
        if c + half >= centre && c < centre + half {
            [200 + (k % 40) as u8, 15 + (c % 20) as u8, 25]
        } else {
            [shade, shade, shade.saturating_add(10)]
        }
    })
}

/// Raw distance readings at step `k` (0..255): walls coming closer and receding, some sensors clear.
fn distances(k: usize) -> [f32; 8] {
    core::array::from_fn(|i| {
        let phase = k as f32 * 0.37 + i as f32 * 0.9;
        let v = 130.0 + 125.0 * phase.sin();
        if (i + k) % 6 == 0 {
            0.0
        } else if k == FAULT_STEP && i == 3 {
            f32::NAN
        } else {
            v.round()
        }
    })
}

/// The camera crop the firmware's emulated board renders from the columns.
pub fn camera_image(columns: &[Rgb; CAMERA_COLUMNS]) -> CameraImage {
    let mut image = CameraImage::filled([0, 0, 0]);
    for (c, &colour) in columns.iter().enumerate() {
        image.set_column(c, colour);
    }
    image
}

/// The vector file (format in the module docs) of the hierarchy's run on the fixed sequence.
pub fn vector_file(hierarchy: &mut Firmware) -> Vec<u8> {
    let mut v = Vec::new();
    v.extend_from_slice(b"MRCV");
    v.extend_from_slice(&1u16.to_le_bytes());
    v.extend_from_slice(&(CAMERA_COLUMNS as u16).to_le_bytes());
    v.extend_from_slice(&(STEPS as u32).to_le_bytes());
    let floats = |v: &mut Vec<u8>, values: &[f32]| values.iter().for_each(|x| v.extend_from_slice(&x.to_le_bytes()));
    for k in 0..STEPS {
        let raw = distances(k);
        let columns = camera_columns(k);
        let observation =
            Observation { distances: raw, camera: camera::preprocess(&camera_image(&columns), &RedThreshold::DEFAULT) };
        floats(&mut v, &raw);
        columns.iter().for_each(|rgb| v.extend_from_slice(rgb));
        match hierarchy.step(&observation) {
            Ok(out) => {
                v.extend_from_slice(&0u32.to_le_bytes());
                floats(&mut v, &[out.oa[0], out.oa[1], out.gs[0], out.gs[1], out.scm[0], out.scm[1]]);
                floats(&mut v, &[unit_to_speed(out.scm[0]), unit_to_speed(out.scm[1])]);
            }
            Err(_) => {
                v.extend_from_slice(&1u32.to_le_bytes());
                floats(&mut v, &[0.0; 8]);
            }
        }
    }
    let hash = fnv1a(&v);
    v.extend_from_slice(&hash.to_le_bytes());
    v
}

/// FNV-1a, 32 bit: the vector file's checksum (the firmware computes the same).
fn fnv1a(bytes: &[u8]) -> u32 {
    bytes.iter().fold(0x811C_9DC5u32, |h, &b| (h ^ u32::from(b)).wrapping_mul(0x0100_0193))
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Box<dyn Error>> {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, bytes)?;
    fs::rename(&tmp, path)?;
    Ok(())
}
