//! The MPS2 AN386 board as QEMU models it: SysTick as the period timer (at the coefficients'
//! rate) and the cycle clock, the FPGA I/O LED 0 as the overrun pin, and a file-backed SPI
//! device that plays the rig in the replay.

use super::semihosting::File;
use core::convert::Infallible;
use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{SCB, SYST};
use embedded_hal::digital::{ErrorType as PinErrorType, OutputPin};
use embedded_hal::spi::{self, ErrorKind, ErrorType, Operation, SpiDevice};
use ringtire_firmware_example::Clock;

/// The core clock of the MPS2 boards (QEMU models 25 MHz), Hz.
pub const CORE_HZ: u32 = 25_000_000;
/// The period rate, Hz: the exported coefficients' step rate.
pub const RATE_HZ: u32 = crate::exported::COEFFICIENTS.rate_hz as u32;
// A whole number of SysTick counts per period, at the coefficients' own rate (exactly: the
// rate must be a whole number of Hz).
#[allow(clippy::float_cmp)]
const _: () = assert!(
    RATE_HZ as f64 == crate::exported::COEFFICIENTS.rate_hz && CORE_HZ.is_multiple_of(RATE_HZ),
    "the exported rate must be a whole number of Hz that divides the 25 MHz core clock"
);
/// SysTick counts per period.
pub const RELOAD: u32 = CORE_HZ / RATE_HZ - 1;

/// Periods elapsed: the SysTick interrupt adds one.
pub static TICKS: AtomicU32 = AtomicU32::new(0);

/// Starts SysTick at [`RATE_HZ`] on the core clock, with its interrupt.
pub fn start_period_timer(mut syst: SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
}

/// Core cycles from SysTick: ticks × (RELOAD + 1) plus the count within the tick. (On a real
/// part DWT CYCCNT does this; QEMU's CYCCNT reads 0. QEMU's time is the host's, not a model of
/// the part's: step times measured under QEMU are not real.)
pub struct SysTickClock;

impl Clock for SysTickClock {
    fn now(&mut self) -> u32 {
        loop {
            // A wrap whose interrupt has not run yet shows as a pending SysTick: count it.
            let t = TICKS.load(Ordering::Relaxed);
            let pending = SCB::is_pendst_pending();
            let v = SYST::get_current();
            if TICKS.load(Ordering::Relaxed) == t && SCB::is_pendst_pending() == pending {
                let ticks = t.wrapping_add(u32::from(pending));
                return ticks
                    .wrapping_mul(RELOAD + 1)
                    .wrapping_add(RELOAD.wrapping_sub(v));
            }
        }
    }
}

/// LED 0 of the FPGA I/O block (`FPGAIO->LED0`, 0x4002_8000 bit 0): the overrun pin.
pub struct Led0;

const FPGAIO_LED0: *mut u32 = 0x4002_8000 as *mut u32;

impl PinErrorType for Led0 {
    type Error = Infallible;
}

impl OutputPin for Led0 {
    fn set_low(&mut self) -> Result<(), Infallible> {
        // SAFETY: a device register of this board; single-threaded read-modify-write.
        unsafe { FPGAIO_LED0.write_volatile(FPGAIO_LED0.read_volatile() & !1) };
        Ok(())
    }

    fn set_high(&mut self) -> Result<(), Infallible> {
        // SAFETY: as above.
        unsafe { FPGAIO_LED0.write_volatile(FPGAIO_LED0.read_volatile() | 1) };
        Ok(())
    }
}

/// Why the replay's SPI device stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum ReplayError {
    /// All recorded frames have been read.
    End,
    /// A host file could not be read or written.
    Io,
    /// An SPI operation the node does not use.
    Unsupported,
}

impl spi::Error for ReplayError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Other
    }
}

/// The rig of the replay: reads give the recorded input frames, writes go to the outputs file.
pub struct ReplaySpi {
    /// The recorded input frames, positioned at the first.
    pub inputs: File,
    /// Where the output frames go.
    pub outputs: File,
    /// Frames left to read.
    pub left: u32,
}

impl ErrorType for ReplaySpi {
    type Error = ReplayError;
}

impl SpiDevice for ReplaySpi {
    fn transaction(&mut self, ops: &mut [Operation<'_, u8>]) -> Result<(), ReplayError> {
        for op in ops {
            match op {
                Operation::Read(buf) => {
                    if self.left == 0 {
                        return Err(ReplayError::End);
                    }
                    if !self.inputs.read_exact(buf) {
                        return Err(ReplayError::Io);
                    }
                    self.left -= 1;
                }
                Operation::Write(bytes) => {
                    if !self.outputs.write_all(bytes) {
                        return Err(ReplayError::Io);
                    }
                }
                _ => return Err(ReplayError::Unsupported),
            }
        }
        Ok(())
    }
}
