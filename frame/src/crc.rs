//! CRC-32 (IEEE 802.3, as zlib and PNG: reflected, polynomial 0xEDB88320, initial value and
//! final xor 0xFFFFFFFF), byte-wise with a 1 KiB table built at compile time.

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

/// CRC-32 of `bytes`.
#[must_use]
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc = TABLE[((crc ^ u32::from(b)) & 0xFF) as usize] ^ (crc >> 8);
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::crc32;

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

    #[test]
    fn agrees_with_the_bitwise_crc_of_the_coefficient_blob() {
        // An independent implementation: the core's bitwise, table-free CRC.
        let mut x = 0x1234_5678u32;
        for len in 0..300 {
            let bytes: [u8; 300] = core::array::from_fn(|_| {
                x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (x >> 24) as u8
            });
            assert_eq!(
                crc32(&bytes[..len]),
                ringtire::reduced::blob::crc32(&bytes[..len]),
                "length {len}"
            );
        }
    }
}
