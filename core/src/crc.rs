//! CRC-32 (IEEE 802.3, as zlib and PNG: reflected, polynomial 0xEDB88320, initial value and
//! final xor 0xFFFFFFFF), byte-wise with a 1 KiB table built at compile time. The one
//! implementation of the project: the coefficient blob's checksum and the tire node's frames
//! (`ringtire-frame`) both use it.

/// The table: the CRC of each byte value.
const TABLE: [u32; 256] = {
    let mut t = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
};

/// Incremental CRC-32: [`Crc32::update`] with the bytes in order, then [`Crc32::finish`].
#[derive(Clone, Copy, Debug)]
pub struct Crc32(u32);

impl Default for Crc32 {
    fn default() -> Self {
        Self::new()
    }
}

impl Crc32 {
    /// A CRC over no bytes yet.
    #[must_use]
    pub const fn new() -> Self {
        Crc32(0xFFFF_FFFF)
    }

    /// Goes on over `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        self.0 = advance(self.0, bytes);
    }

    /// The CRC of all the bytes so far.
    #[must_use]
    pub const fn finish(self) -> u32 {
        !self.0
    }
}

/// The running (not yet inverted) CRC after `bytes`.
#[inline]
fn advance(mut crc: u32, bytes: &[u8]) -> u32 {
    for &b in bytes {
        crc = TABLE[((crc ^ u32::from(b)) & 0xFF) as usize] ^ (crc >> 8);
    }
    crc
}

/// CRC-32 of `bytes`.
#[must_use]
pub fn crc32(bytes: &[u8]) -> u32 {
    !advance(0xFFFF_FFFF, bytes)
}

#[cfg(test)]
mod tests {
    use super::{Crc32, crc32};

    #[test]
    fn check_values() {
        // The catalogue check value of CRC-32/ISO-HDLC, and two more known vectors.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
        assert_eq!(
            crc32(b"The quick brown fox jumps over the lazy dog"),
            0x414F_A339
        );
    }

    /// An independent implementation: bitwise, table-free.
    fn bitwise(bytes: &[u8]) -> u32 {
        let mut crc = 0xFFFF_FFFFu32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                let mask = (crc & 1).wrapping_neg();
                crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
            }
        }
        !crc
    }

    #[test]
    fn agrees_with_the_bitwise_crc_and_in_pieces() {
        let mut x = 0x1234_5678u32;
        for len in 0..300 {
            let bytes: [u8; 300] = core::array::from_fn(|_| {
                x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (x >> 24) as u8
            });
            assert_eq!(crc32(&bytes[..len]), bitwise(&bytes[..len]), "length {len}");
            let mut c = Crc32::new();
            let (a, b) = bytes[..len].split_at(len / 3);
            c.update(a);
            c.update(b);
            assert_eq!(
                c.finish(),
                bitwise(&bytes[..len]),
                "length {len} in two pieces"
            );
        }
    }
}
