//! The frame codec: a hand-built frame from the documented layout, round trips and corruption
//! detection (property tests), and the replay files' headers.

use proptest::prelude::*;
use ringtire::reduced::{Flags, FlatRoad, Output, Spin};
use ringtire_frame::replay::{InputsHeader, ReplayError, TraceHeader, TraceRecord};
use ringtire_frame::{Field, FrameError, I16F16, I32F32, InputFrame, OutputFrame, SpinMode, crc32};

/// An input frame written byte by byte from the table in the crate docs.
#[test]
fn input_frame_matches_the_documented_layout() {
    let f = InputFrame::from_f32(
        0x0102_0304,
        [1.5, -0.25],
        [8.5, -1.0],
        Spin::Torque(-2.0),
        1.0,
    )
    .unwrap();
    let mut want = vec![b'I', 1, 1, 0, 0x04, 0x03, 0x02, 0x01];
    // x = 1.5 m: 1.5·2^32 = 0x1_8000_0000.
    want.extend_from_slice(&[0, 0, 0, 0x80, 1, 0, 0, 0]);
    // z = -0.25 m: -2^30 as i64.
    want.extend_from_slice(&(-(1i64 << 30)).to_le_bytes());
    // ẋ = 8.5 m/s: 8.5·2^16 = 0x0008_8000; ż = -1: -65536.
    want.extend_from_slice(&[0, 0x80, 0x08, 0]);
    want.extend_from_slice(&(-65536i32).to_le_bytes());
    // Torque -2 N·m; friction 1.
    want.extend_from_slice(&(-131_072i32).to_le_bytes());
    want.extend_from_slice(&65536i32.to_le_bytes());
    let crc = crc32(&want);
    want.extend_from_slice(&crc.to_le_bytes());
    assert_eq!(f.encode().to_vec(), want);
    let i = f.model_input(&FlatRoad);
    // Exactly representable values convert exactly.
    assert_eq!(
        i.spindle_position.map(f32::to_bits),
        [1.5f32, -0.25].map(f32::to_bits)
    );
    assert_eq!(
        i.spindle_velocity.map(f32::to_bits),
        [8.5f32, -1.0].map(f32::to_bits)
    );
    assert_eq!(i.spin, Spin::Torque(-2.0));
    assert_eq!(i.friction.to_bits(), 1.0f32.to_bits());
}

#[test]
fn output_frame_matches_the_documented_layout() {
    let o = Output {
        fx: -100.25,
        fz: 4000.0,
        my: 0.5,
        contact_length: 0.1,
        rolling_radius: 0.37,
        spin: 22.5,
        flags: Flags(Flags::CONTACT | Flags::SLIDING),
    };
    let f = OutputFrame::from_output(7, &o);
    let mut want = vec![b'O', 1, 20, 0, 7, 0, 0, 0];
    want.extend_from_slice(&(-401i64 << 30).to_le_bytes()); // -100.25 = -401/4
    want.extend_from_slice(&(4000i64 << 32).to_le_bytes());
    want.extend_from_slice(&(1i64 << 31).to_le_bytes());
    want.extend_from_slice(&(45i32 << 15).to_le_bytes()); // 22.5 = 45/2
    let crc = crc32(&want);
    want.extend_from_slice(&crc.to_le_bytes());
    assert_eq!(f.encode().to_vec(), want);
    assert_eq!(OutputFrame::decode(&f.encode()), Ok(f));
}

#[test]
fn nan_and_out_of_range_outputs_saturate_and_say_so() {
    let mut o = Output::<f32> {
        fz: f32::NAN,
        ..Output::default()
    };
    let f = OutputFrame::from_output(1, &o);
    assert_eq!(f.force[1], I32F32::ZERO);
    assert_eq!(f.status, OutputFrame::SATURATED);
    o.fz = 1e12;
    o.fx = -1e12;
    let f = OutputFrame::from_output(1, &o);
    assert_eq!(f.force, [I32F32::MIN, I32F32::MAX]);
    assert_eq!(f.status, OutputFrame::SATURATED);
    o = Output {
        spin: 1e6,
        ..Output::default()
    };
    assert_eq!(OutputFrame::from_output(1, &o).spin, I16F16::MAX);
    assert_eq!(OutputFrame::from_output(1, &Output::default()).status, 0);
}

#[test]
fn unencodable_inputs_name_the_field() {
    let ok = |x: f32| InputFrame::from_f32(0, [0.0, 0.0], [x, 0.0], Spin::Speed(0.0), 1.0);
    assert_eq!(ok(f32::NAN), Err(FrameError::OutOfRange(Field::Vx)));
    assert_eq!(ok(40_000.0), Err(FrameError::OutOfRange(Field::Vx)));
    assert!(ok(32_000.0).is_ok());
    let e = InputFrame::from_f32(0, [0.0, f32::INFINITY], [0.0; 2], Spin::Speed(0.0), 1.0);
    assert_eq!(e, Err(FrameError::OutOfRange(Field::Z)));
    let e = InputFrame::from_f32(0, [0.0; 2], [0.0; 2], Spin::Speed(1e9), 1.0);
    assert_eq!(e, Err(FrameError::OutOfRange(Field::Spin)));
}

#[test]
fn bad_header_bytes_with_a_good_crc_are_refused() {
    let f = InputFrame::from_f32(3, [1.0, 0.4], [8.0, 0.0], Spin::Speed(20.0), 1.0).unwrap();
    let reseal = |mut b: [u8; 44]| {
        let crc = crc32(&b[..40]);
        b[40..].copy_from_slice(&crc.to_le_bytes());
        b
    };
    let mut b = f.encode();
    b[0] = b'O';
    assert_eq!(InputFrame::decode(&reseal(b)), Err(FrameError::Kind(b'O')));
    let mut b = f.encode();
    b[1] = 2;
    assert_eq!(InputFrame::decode(&reseal(b)), Err(FrameError::Version(2)));
    let mut b = f.encode();
    b[2] = 2;
    assert_eq!(InputFrame::decode(&reseal(b)), Err(FrameError::SpinMode(2)));
    let mut b = f.encode();
    b[3] = 1;
    assert_eq!(InputFrame::decode(&reseal(b)), Err(FrameError::Reserved));
    // An output frame is not an input frame, and the other way round.
    let o = OutputFrame::from_output(3, &Output::default()).encode();
    let mut as_input = [0u8; 44];
    as_input[..40].copy_from_slice(&o);
    assert!(InputFrame::decode(&reseal(as_input)).is_err());
}

fn any_input() -> impl Strategy<Value = InputFrame> {
    (
        any::<u32>(),
        any::<[i64; 2]>(),
        any::<[i32; 2]>(),
        any::<bool>(),
        any::<i32>(),
        any::<i32>(),
    )
        .prop_map(|(seq, p, v, torque, s, mu)| InputFrame {
            seq,
            position: p.map(I32F32::from_bits),
            velocity: v.map(I16F16::from_bits),
            spin_mode: if torque {
                SpinMode::Torque
            } else {
                SpinMode::Speed
            },
            spin: I16F16::from_bits(s),
            friction: I16F16::from_bits(mu),
        })
}

fn any_output() -> impl Strategy<Value = OutputFrame> {
    (
        any::<u32>(),
        any::<u8>(),
        any::<bool>(),
        any::<[i64; 3]>(),
        any::<i32>(),
    )
        .prop_map(|(seq, flags, sat, f, s)| OutputFrame {
            seq,
            model_flags: flags,
            status: u8::from(sat),
            force: [I32F32::from_bits(f[0]), I32F32::from_bits(f[1])],
            moment: I32F32::from_bits(f[2]),
            spin: I16F16::from_bits(s),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn input_round_trip(f in any_input()) {
        prop_assert_eq!(InputFrame::decode(&f.encode()), Ok(f));
    }

    #[test]
    fn output_round_trip(f in any_output()) {
        prop_assert_eq!(OutputFrame::decode(&f.encode()), Ok(f));
    }

    /// CRC-32 detects every error burst of up to 32 bits: flip 1 to 32 consecutive bits
    /// anywhere in the frame, CRC field included.
    #[test]
    fn input_bursts_are_detected(f in any_input(), start in 0usize..(44 * 8), len in 1usize..=32, pattern in any::<u32>()) {
        let mut b = f.encode();
        let mut flipped = false;
        for k in 0..len {
            // First and last bit of the burst always flip; the rest follow the pattern.
            if k == 0 || k == len - 1 || (pattern >> k) & 1 == 1 {
                let bit = start + k;
                if bit < 44 * 8 {
                    b[bit / 8] ^= 1 << (bit % 8);
                    flipped = true;
                }
            }
        }
        prop_assume!(flipped);
        let crc_error = matches!(InputFrame::decode(&b), Err(FrameError::Crc { .. }));
        prop_assert!(crc_error, "burst not detected");
    }

    #[test]
    fn output_bit_flips_are_detected(f in any_output(), bit in 0usize..(40 * 8)) {
        let mut b = f.encode();
        b[bit / 8] ^= 1 << (bit % 8);
        let crc_error = matches!(OutputFrame::decode(&b), Err(FrameError::Crc { .. }));
        prop_assert!(crc_error, "flip not detected");
    }

    /// Values within range survive the f32 -> frame -> f32 path to the frame's resolution
    /// (half a step for the fixed-point rounding, plus the f32 rounding of the result).
    #[test]
    fn f32_values_keep_the_frame_resolution(
        x in -1.0e3f32..1.0e3, z in -1.0f32..1.0, vx in -300.0f32..300.0, vz in -30.0f32..30.0,
        w in -3000.0f32..3000.0, mu in 0.0f32..3.0, speed in any::<bool>(),
    ) {
        let spin = if speed { Spin::Speed(w) } else { Spin::Torque(w) };
        let f = InputFrame::from_f32(9, [x, z], [vx, vz], spin, mu).unwrap();
        let i = f.model_input(&FlatRoad);
        let close = |got: f32, want: f32, step: f64| {
            let tol = step / 2.0 + f64::from(want.abs()) * f64::from(f32::EPSILON);
            (f64::from(got) - f64::from(want)).abs() <= tol
        };
        prop_assert!(close(i.spindle_position[0], x, 2f64.powi(-32)));
        prop_assert!(close(i.spindle_position[1], z, 2f64.powi(-32)));
        prop_assert!(close(i.spindle_velocity[0], vx, 2f64.powi(-16)));
        prop_assert!(close(i.spindle_velocity[1], vz, 2f64.powi(-16)));
        prop_assert!(close(i.friction, mu, 2f64.powi(-16)));
        let got = match (i.spin, speed) {
            (Spin::Speed(g), true) | (Spin::Torque(g), false) => g,
            _ => f32::NAN,
        };
        prop_assert!(close(got, w, 2f64.powi(-16)));
    }

    #[test]
    fn forces_keep_the_frame_resolution(fx in -2.0e4f32..2.0e4, fz in -2.0e4f32..2.0e4, my in -3.0e3f32..3.0e3) {
        let o = Output { fx, fz, my, ..Output::default() };
        let f = OutputFrame::from_output(1, &o);
        prop_assert_eq!(f.status, 0);
        let half = 2f64.powi(-33);
        prop_assert!((f.force[0].to_num::<f64>() - f64::from(fx)).abs() <= half);
        prop_assert!((f.force[1].to_num::<f64>() - f64::from(fz)).abs() <= half);
        prop_assert!((f.moment.to_num::<f64>() - f64::from(my)).abs() <= half);
    }

    #[test]
    fn trace_records_round_trip(seq in any::<u32>(), bits in any::<[u32; 6]>(), flags in any::<u8>()) {
        let r = TraceRecord { seq, bits, flags };
        prop_assert_eq!(TraceRecord::decode(&r.encode()), Ok(r));
        let o = r.output();
        let back = TraceRecord::new(seq, &o);
        prop_assert_eq!(back.canonical_bits(), r.canonical_bits());
    }
}

#[test]
fn inputs_header_round_trip_and_refusals() {
    let h = InputsHeader {
        steps: 9000,
        road_x0: 2.99,
        road_dx: 0.000_25,
        road_samples: 81,
        road_crc: 0xDEAD_BEEF,
    };
    let b = h.encode();
    assert_eq!(&b[..4], b"RTRI");
    assert_eq!(InputsHeader::decode(&b), Ok(h));
    let mut bad = b;
    bad[0] = b'X';
    assert_eq!(InputsHeader::decode(&bad), Err(ReplayError::Magic));
    for i in 4..32 {
        let mut bad = b;
        bad[i] ^= 0x10;
        assert_eq!(
            InputsHeader::decode(&bad),
            Err(ReplayError::HeaderCrc),
            "byte {i}"
        );
    }
    for samples in [0, 1, 1025] {
        let h2 = InputsHeader {
            road_samples: samples,
            ..h
        };
        assert_eq!(InputsHeader::decode(&h2.encode()), Err(ReplayError::Road));
    }
    let h3 = InputsHeader { road_dx: 0.0, ..h };
    assert_eq!(InputsHeader::decode(&h3.encode()), Err(ReplayError::Road));
}

#[test]
fn trace_header_round_trip() {
    let h = TraceHeader {
        n: 24,
        m: 48,
        coefficients_crc: 0x1234_5678,
    };
    let b = h.encode();
    assert_eq!(&b[..4], b"RTRT");
    assert_eq!(TraceHeader::decode(&b), Ok(h));
    let mut bad = b;
    bad[4] = 2;
    assert_eq!(TraceHeader::decode(&bad), Err(ReplayError::Version(2)));
}

#[test]
fn canonical_nan() {
    let r = TraceRecord {
        seq: 0,
        bits: [0x7fc0_0001, 0xffc0_0000, 1, 0, 0x7f80_0000, 0x7fc0_0000],
        flags: 0,
    };
    assert_eq!(
        r.canonical_bits(),
        [0x7fc0_0000, 0x7fc0_0000, 1, 0, 0x7f80_0000, 0x7fc0_0000]
    );
}
