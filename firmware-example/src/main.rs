//! The tire node on the MPS2 AN386 (Cortex-M4F) under QEMU, replaying a recorded rig session.
//!
//! Start-up: log the model and the coefficients' CRC, open the replay's files (semihosting,
//! relative to QEMU's working directory), read the road, start SysTick at the coefficients'
//! rate (10 kHz as CI exports them; another with `RINGTIRE_EXPORTED`). Then one
//! period per tick: the node reads an input frame from `replay-inputs.bin` (through
//! [`app::board::ReplaySpi`], an `embedded_hal::spi::SpiDevice`), steps the model and writes
//! the output frame to `replay-outputs.bin`; this binary adds the raw f32 bits of each output
//! to `replay-trace.bin`. Once a second of ticks it logs the step statistics; at the end a
//! summary, and it exits through semihosting: success if every recorded frame was stepped or,
//! bad, counted and ignored.
//!
//! With `--features panic-free` the panic handler calls a symbol that nothing defines: the
//! firmware links only if no panic is reachable (see the README's "panic-free link check").
#![no_std]
#![no_main]

mod app {
    pub mod board;
    pub mod logger;
    pub mod semihosting;
    pub mod stack;
}

/// The coefficients `ringtire export --rust src/exported.rs` writes (generated, not in git), or
/// the file that `RINGTIRE_EXPORTED` names at build time (see `build.rs`).
mod exported {
    include!(concat!(env!("OUT_DIR"), "/exported.rs"));
}

/// The exported model's size `(N, M)`, read from its type.
const fn size<const N: usize, const M: usize>(
    _: &ringtire::reduced::Coefficients<f32, N, M>,
) -> (usize, usize) {
    (N, M)
}
/// Ring modes of the exported model.
const N: usize = size(&COEFFICIENTS).0;
/// Contact elements of the exported model.
const M: usize = size(&COEFFICIENTS).1;

use app::board::{self, Led0, RATE_HZ, ReplayError, ReplaySpi, SysTickClock, TICKS};
use app::semihosting::{self as sh, File};
use core::sync::atomic::Ordering;
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::debug::{self, EXIT_FAILURE, EXIT_SUCCESS};
use cortex_m_semihosting::nr::open;
use exported::COEFFICIENTS;
use ringtire::reduced::SampledRoad;
use ringtire_firmware_example::schedule::Start;
use ringtire_firmware_example::{Node, NodeError, Period, Reject, Schedule};
use ringtire_frame::crc32;
use ringtire_frame::replay::{InputsHeader, MAX_ROAD_SAMPLES, TraceHeader, TraceRecord};

#[exception]
fn SysTick() {
    TICKS.fetch_add(1, Ordering::Relaxed);
}

#[entry]
fn main() -> ! {
    app::stack::paint();
    let ok = run();
    let (used, size) = app::stack::high_water();
    defmt::info!(
        "stack: {=usize} bytes used at most, of {=usize}",
        used,
        size
    );
    debug::exit(if ok { EXIT_SUCCESS } else { EXIT_FAILURE });
    loop {
        cortex_m::asm::wfi();
    }
}

/// Overruns logged one by one before only the per-second statistics count them.
const OVERRUNS_LOGGED: u32 = 5;

fn run() -> bool {
    defmt::info!(
        "ringtire tire node: mps2-an386 QEMU replay; reduced model f32, N = {=usize} ring modes, M = {=usize} contact elements, {=u32} Hz",
        N,
        M,
        RATE_HZ
    );
    let crc = COEFFICIENTS.payload_crc();
    defmt::info!(
        "coefficients: payload CRC-32 {=u32:#010x}, {=usize} bytes, dt {=f32} s",
        crc,
        core::mem::size_of_val(&COEFFICIENTS),
        COEFFICIENTS.dt()
    );
    let Some(inputs) = sh::open(b"replay-inputs.bin\0", open::R_BINARY) else {
        defmt::error!(
            "cannot open replay-inputs.bin (run QEMU where `ringtire replay export` wrote it)"
        );
        return false;
    };
    let mut head = [0u8; InputsHeader::LEN];
    let header = match inputs
        .read_exact(&mut head)
        .then(|| InputsHeader::decode(&head))
    {
        Some(Ok(h)) => h,
        Some(Err(e)) => {
            defmt::error!("replay-inputs.bin: {}", e);
            return false;
        }
        None => {
            defmt::error!("replay-inputs.bin: too short for the header");
            return false;
        }
    };
    let mut road_bytes = [0u8; 4 * MAX_ROAD_SAMPLES as usize];
    let samples = header.road_samples as usize;
    let Some(road_bytes) = road_bytes.get_mut(..4 * samples) else {
        return false;
    };
    if !inputs.read_exact(road_bytes) || crc32(road_bytes) != header.road_crc {
        defmt::error!("replay-inputs.bin: the road samples are short or fail their CRC");
        return false;
    }
    let mut heights = [0f32; MAX_ROAD_SAMPLES as usize];
    for (h, b) in heights.iter_mut().zip(road_bytes.chunks_exact(4)) {
        *h = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    }
    let Some(road) = heights
        .get(..samples)
        .and_then(|h| SampledRoad::new(header.road_x0, header.road_dx, h))
    else {
        defmt::error!("replay-inputs.bin: the road is not valid");
        return false;
    };
    defmt::info!(
        "replay: {=u32} input frames; road of {=u32} samples from x = {=f32} m every {=f32} m",
        header.steps,
        header.road_samples,
        header.road_x0,
        header.road_dx
    );
    let (Some(outputs), Some(trace)) = (
        sh::open(b"replay-outputs.bin\0", open::W_TRUNC_BINARY),
        sh::open(b"replay-trace.bin\0", open::W_TRUNC_BINARY),
    ) else {
        defmt::error!("cannot create replay-outputs.bin or replay-trace.bin");
        return false;
    };
    let trace_header = TraceHeader {
        n: N as u16,
        m: M as u16,
        coefficients_crc: crc,
    };
    if !trace.write_all(&trace_header.encode()) {
        return false;
    }
    let Some(p) = cortex_m::Peripherals::take() else {
        return false;
    };
    let spi = ReplaySpi {
        inputs,
        outputs,
        left: header.steps,
    };
    let mut node = Node::new(spi, Led0, SysTickClock, &COEFFICIENTS, &road);
    board::start_period_timer(p.SYST);
    let ok = periods(&mut node, trace);
    let n = node.counters();
    let (spi, _, _) = node.release();
    let closed = spi.inputs.close() & spi.outputs.close() & trace.close();
    // Every recorded frame was either stepped or counted and ignored.
    let handled = n
        .steps
        .saturating_add(n.bad_crc)
        .saturating_add(n.bad_frame)
        .saturating_add(n.seq_gaps);
    let complete = ok && closed && handled == header.steps;
    if complete {
        defmt::info!(
            "replay done: {=u32} of {=u32} frames stepped, the others counted and ignored: bad CRC {=u32}, bad frames {=u32}, sequence gaps {=u32}",
            n.steps,
            header.steps,
            n.bad_crc,
            n.bad_frame,
            n.seq_gaps
        );
    } else {
        defmt::error!(
            "replay failed: {=u32} of {=u32} frames stepped; bad CRC {=u32}, bad frames {=u32}, sequence gaps {=u32}",
            n.steps,
            header.steps,
            n.bad_crc,
            n.bad_frame,
            n.seq_gaps
        );
    }
    complete
}

type ReplayNode<'a> = Node<'a, ReplaySpi, Led0, SysTickClock, SampledRoad<'a, f32>, N, M>;

/// The period loop, until the recorded frames run out (true) or an I/O error (false).
fn periods(node: &mut ReplayNode<'_>, trace: File) -> bool {
    let mut schedule = Schedule::new();
    let mut last_stats = TICKS.load(Ordering::Relaxed);
    loop {
        let now = TICKS.load(Ordering::Relaxed);
        if schedule.start(now) == Start::Wait {
            cortex_m::asm::wfi();
            continue;
        }
        match node.period() {
            Ok(Period::Stepped { output, frame, .. }) => {
                if !trace.write_all(&TraceRecord::new(frame.seq, &output).encode()) {
                    defmt::error!("cannot write replay-trace.bin");
                    return false;
                }
            }
            Ok(Period::Rejected(Reject::Frame(e))) => defmt::warn!("bad frame ignored: {}", e),
            Ok(Period::Rejected(Reject::Gap { expected, got })) => defmt::warn!(
                "sequence gap: expected {=u32}, got {=u32}; frame ignored",
                expected,
                got
            ),
            Err(NodeError::Read(ReplayError::End)) => return true,
            Err(NodeError::Read(e) | NodeError::Write(e)) => {
                defmt::error!("replay I/O failed: {}", e);
                return false;
            }
        }
        let end = TICKS.load(Ordering::Relaxed);
        if schedule.finish(end) && schedule.overruns <= OVERRUNS_LOGGED {
            defmt::warn!(
                "overrun: period {=u32} ended {=u32} tick(s) late (QEMU time is the host's)",
                schedule.periods,
                end.wrapping_sub(now)
            );
        }
        if end.wrapping_sub(last_stats) >= RATE_HZ {
            last_stats = end;
            let s = node.take_stats();
            let n = node.counters();
            defmt::info!(
                "1 s: {=u32} steps, step cycles min {=u32} mean {=u32} max {=u32} (SysTick, 25 MHz); overruns {=u32}, missed ticks {=u32}, bad CRC {=u32}, bad frames {=u32}, gaps {=u32}",
                s.steps,
                s.min_cycles,
                s.mean_cycles(),
                s.max_cycles,
                schedule.overruns,
                schedule.missed_ticks,
                n.bad_crc,
                n.bad_frame,
                n.seq_gaps
            );
        }
    }
}

#[cfg(not(feature = "panic-free"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    defmt::error!("panic");
    debug::exit(EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

#[cfg(feature = "panic-free")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        /// Defined nowhere: referencing it fails the link.
        fn ringtire_panic_is_reachable() -> !;
    }
    // SAFETY: never runs; the link fails if this handler is reachable.
    unsafe { ringtire_panic_is_reachable() }
}
