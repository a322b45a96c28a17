//! A `defmt` global logger that writes the encoded frames to the host's stdout through
//! semihosting (decode them with `defmt-print -e ELF`). Unlike `defmt-semihosting`, it has no
//! panic path (a re-entered logger drops the inner message instead of panicking), so that the
//! whole application passes the `panic-free` link check.

use super::semihosting::{self, File};
use core::cell::UnsafeCell;
use core::sync::atomic::{AtomicBool, Ordering};

#[defmt::global_logger]
struct Logger;

const BUF: usize = 256;

struct Shared {
    encoder: UnsafeCell<defmt::Encoder>,
    restore: UnsafeCell<critical_section::RestoreState>,
    buf: UnsafeCell<([u8; BUF], usize)>,
    out: UnsafeCell<Option<File>>,
}

// SAFETY: every access happens between `acquire` and `release`, inside a critical section on
// this single-core part.
unsafe impl Sync for Shared {}

static TAKEN: AtomicBool = AtomicBool::new(false);
static NESTED: AtomicBool = AtomicBool::new(false);
static SHARED: Shared = Shared {
    encoder: UnsafeCell::new(defmt::Encoder::new()),
    restore: UnsafeCell::new(critical_section::RestoreState::invalid()),
    buf: UnsafeCell::new(([0; BUF], 0)),
    out: UnsafeCell::new(None),
};

/// Sends the buffered bytes.
///
/// # Safety
/// Inside `acquire`..`release`.
unsafe fn flush_buf() {
    // SAFETY: the caller holds the logger.
    let (buf, len) = unsafe { &mut *SHARED.buf.get() };
    // SAFETY: as above.
    let out = unsafe { &mut *SHARED.out.get() };
    if out.is_none() {
        *out = semihosting::stdout();
    }
    if let (Some(f), Some(bytes)) = (*out, buf.get(..*len)) {
        let _ = f.write_all(bytes);
    }
    *len = 0;
}

/// Appends encoded bytes to the buffer.
fn push(bytes: &[u8]) {
    for &b in bytes {
        // SAFETY: called from the encoder only, inside `acquire`..`release`.
        let (buf, len) = unsafe { &mut *SHARED.buf.get() };
        if let Some(slot) = buf.get_mut(*len) {
            *slot = b;
            *len += 1;
        }
        if *len >= BUF {
            // SAFETY: as above.
            unsafe { flush_buf() };
        }
    }
}

// SAFETY: acquire/release bracket a critical section; nothing else touches `SHARED`.
unsafe impl defmt::Logger for Logger {
    fn acquire() {
        // SAFETY: paired with the release in `release` (or just below when re-entered).
        let restore = unsafe { critical_section::acquire() };
        if TAKEN.load(Ordering::Relaxed) {
            // Re-entered (a log inside a log): drop the inner message.
            NESTED.store(true, Ordering::Relaxed);
            // SAFETY: releases the nested acquire just made.
            unsafe { critical_section::release(restore) };
            return;
        }
        TAKEN.store(true, Ordering::Relaxed);
        // SAFETY: we hold the logger now.
        unsafe {
            *SHARED.restore.get() = restore;
            (*SHARED.encoder.get()).start_frame(push);
        }
    }

    unsafe fn flush() {
        // SAFETY: the caller holds the logger.
        unsafe { flush_buf() };
    }

    unsafe fn release() {
        if NESTED.swap(false, Ordering::Relaxed) {
            return;
        }
        // SAFETY: we hold the logger until the end of this function.
        unsafe {
            (*SHARED.encoder.get()).end_frame(push);
            flush_buf();
            TAKEN.store(false, Ordering::Relaxed);
            critical_section::release(*SHARED.restore.get());
        }
    }

    unsafe fn write(bytes: &[u8]) {
        if NESTED.load(Ordering::Relaxed) {
            return;
        }
        // SAFETY: the caller holds the logger.
        unsafe { (*SHARED.encoder.get()).write(bytes, push) };
    }
}
