//! # modrc-firmware
//!
//! The template for putting a trained modrc hierarchy (Fig. 6: OA + GS → S&CM) on an
//! e-puck2-class board (STM32F407: Cortex-M4F, 168 MHz, 192 KB RAM, 1 MB flash), and the
//! measurements that show it fits: instruction counts per control step, flash/RAM footprint and a
//! bit-exactness check against the host core.
//!
//! ## Promises
//! * The weights are the blobs in [`blobs`], embedded at build time and validated at boot with the
//!   core's decoder ([`modrc_core::Esn::from_blob`]); a bad blob halts with its error, it never runs.
//! * The robot is reached only through the traits of [`board`] (sensors, camera, wheels) and
//!   [`embedded_hal::delay::DelayNs`] (the 64 ms period); [`emulated`] implements them for QEMU,
//!   and a real board's drivers implement them the same way (see [`board`]).
//! * [`control`] is the whole control loop, generic over the board: on a
//!   [`modrc_core::ControlError`] the wheels stop.
//!
//! ## Modules
//! | module | what |
//! |---|---|
//! | [`board`] | the robot I/O traits; where a real board plugs in |
//! | [`emulated`] | an emulated board that replays the committed observation sequence |
//! | [`vectors`] | parser of the committed test vector (`vectors/hierarchy.vec`) |
//! | [`blobs`] | the embedded weight blobs and the shipped hierarchy type |
//! | [`control`] | one control period: sense → camera preprocessing → hierarchy → wheels |
//! | [`clock`] | SysTick as an exact instruction counter under `qemu -icount shift=0` |
//! | [`stack`] | peak stack use by stack painting |
#![no_std]

pub mod blobs;
pub mod board;
pub mod clock;
pub mod control;
pub mod emulated;
pub mod stack;
pub mod vectors;

/// Prints a line over semihosting (to the host's stdout under QEMU or a debug probe).
#[macro_export]
macro_rules! println {
    ($($arg:tt)*) => { cortex_m_semihosting::hprintln!($($arg)*) };
}

/// Ends the program: exit status 0 under QEMU if `ok`, else 1. On a real board without a debugger
/// attached semihosting is unavailable, so the real firmware must not call this (see README).
pub fn exit(ok: bool) -> ! {
    cortex_m_semihosting::debug::exit(if ok {
        cortex_m_semihosting::debug::EXIT_SUCCESS
    } else {
        cortex_m_semihosting::debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

/// The panic handler: prints the panic over semihosting and exits with status 1.
/// (The core promises no panics; this catches bugs in board code.)
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    println!("PANIC: {}", info);
    exit(false)
}
