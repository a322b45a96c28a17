//! Semihosting file operations (QEMU `-semihosting-config enable=on,target=native`): the
//! replay's files and stdout live on the host. Panic-free: lengths come from slices.

use cortex_m_semihosting::{nr, syscall};

/// An open host file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct File(usize);

/// Opens `path` (NUL-terminated) with a semihosting mode (`nr::open::*`).
pub fn open(path: &[u8], mode: usize) -> Option<File> {
    if path.last() != Some(&0) {
        return None;
    }
    let args = [path.as_ptr() as usize, mode, path.len() - 1];
    // SAFETY: SYS_OPEN reads `len` bytes of the NUL-terminated name at the pointer.
    let fd = unsafe { syscall(nr::OPEN, &args) };
    (fd != usize::MAX).then_some(File(fd))
}

/// The host's stdout.
pub fn stdout() -> Option<File> {
    open(b":tt\0", nr::open::W_TRUNC)
}

impl File {
    /// Reads up to `buf.len()` bytes; returns how many were read (fewer at the end).
    pub fn read(self, buf: &mut [u8]) -> usize {
        let args = [self.0, buf.as_mut_ptr() as usize, buf.len()];
        // SAFETY: SYS_READ writes at most `len` bytes into the buffer.
        let not_read = unsafe { syscall(nr::READ, &args) };
        buf.len().saturating_sub(not_read)
    }

    /// Reads exactly `buf.len()` bytes, or reports failure.
    pub fn read_exact(self, buf: &mut [u8]) -> bool {
        self.read(buf) == buf.len()
    }

    /// Writes all of `bytes`; returns whether it did.
    pub fn write_all(self, bytes: &[u8]) -> bool {
        let args = [self.0, bytes.as_ptr() as usize, bytes.len()];
        // SAFETY: SYS_WRITE reads `len` bytes from the buffer.
        unsafe { syscall(nr::WRITE, &args) == 0 }
    }

    /// Closes the file.
    pub fn close(self) -> bool {
        let args = [self.0];
        // SAFETY: SYS_CLOSE takes the handle only.
        unsafe { syscall(nr::CLOSE, &args) == 0 }
    }
}
