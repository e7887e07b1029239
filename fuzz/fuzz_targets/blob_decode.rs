//! Fuzzes the weight-blob decoder: `BlobView::parse`, then `Esn::from_blob` into a few typed
//! shapes and a few steps of every module that decodes.
//!
//! The first input byte picks the mode: even — the rest is the blob as is; odd — the rest is a
//! payload that gets a valid header and CRC, so the fuzzer explores the structural checks behind
//! the checksum instead of failing at it. Panics, and values a validated blob yields that are not
//! finite, are failures.
#![no_main]

use libfuzzer_sys::fuzz_target;
use modrc_core::blob::{BlobView, FORMAT_VERSION, MAGIC};
use modrc_core::recurrent::{Recurrent, SeededF32, SeededQ15};
use modrc_core::Esn;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 0 {
        check(rest);
    } else {
        check(&seal(rest));
    }
});

fn seal(payload: &[u8]) -> Vec<u8> {
    let mut blob = Vec::with_capacity(payload.len() + 14);
    blob.extend_from_slice(&MAGIC);
    blob.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    blob.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    blob.extend_from_slice(payload);
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&blob);
    blob.extend_from_slice(&crc.to_le_bytes());
    blob
}

fn check(bytes: &[u8]) {
    let Ok(view) = BlobView::parse(bytes) else {
        return;
    };
    let values = view.mean().chain(view.deviation()).chain(view.w_u()).chain(view.w_x()).chain(view.w_y());
    assert!(values.chain(view.w_b()).all(f32::is_finite), "validated blob yields a non-finite value");
    assert!(view.clip() > 0.0);
    run::<8, 16, SeededF32<16>>(bytes, &view);
    run::<8, 16, SeededQ15<16>>(bytes, &view);
    run::<3, 6, SeededF32<6>>(bytes, &view);
    run::<3, 6, SeededQ15<6>>(bytes, &view);
}

fn run<const I: usize, const N: usize, W: Recurrent<N> + modrc_core::recurrent::FromDefinition<N>>(
    bytes: &[u8],
    view: &BlobView<'_>,
) {
    let Ok(mut esn) = Esn::<I, N, 2, W>::from_blob(bytes, view.kind()) else {
        return;
    };
    for k in 0..4 {
        let raw: [f32; I] = core::array::from_fn(|i| (k * 50 + i * 7) as f32);
        esn.step(&raw).expect("finite input is accepted");
        assert!(esn.reservoir().state().iter().all(|x| (-1.0..=1.0).contains(x)), "state left [-1, 1]");
    }
}
