//! The operation counter: it counts what it is given, and the step run on it gives the bits of
//! the plain float's step, so its counts are the step's.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use ringtire::float::Float;
use ringtire::reduced::Output;
use ringtire_benches::flops::{Counted, Narrow, OpCounts, count_steps, counts};
use ringtire_benches::rolling::Rolling;

fn c(v: f64) -> Counted<f64> {
    Counted(v)
}

#[test]
fn it_counts_each_kind_of_operation_once() {
    // Horner's rule for a degree-5 polynomial: 5 multiplications and 5 additions.
    let coeffs = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25].map(c);
    let x = c(0.7);
    let before = counts();
    let mut p = coeffs[0];
    for &k in &coeffs[1..] {
        p = p * x + k;
    }
    let horner = counts().since(&before);
    assert_eq!(
        horner,
        OpCounts {
            add: 5,
            mul: 5,
            ..OpCounts::default()
        }
    );
    let plain = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25]
        .iter()
        .skip(1)
        .fold(1.0_f64, |p, &k| p * 0.7 + k);
    assert_eq!(p.0.to_bits(), plain.to_bits());

    let before = counts();
    let mut y = c(2.0) - c(0.5);
    y -= c(0.25);
    y *= c(3.0);
    y += c(1.0);
    let q = (y / c(7.0)).sqrt();
    let m = (-q).abs().max(c(0.1)).min(c(10.0));
    let s = c(2.0).copysign(c(-1.0));
    let n = Counted::<f64>::from_u32(3).trunc_u32();
    let done = counts().since(&before);
    assert_eq!(
        done,
        OpCounts {
            add: 1,
            sub: 2,
            mul: 1,
            div: 1,
            sqrt: 1,
            // negation, abs, and copysign's abs and negation
            sign: 4,
            // max, min, copysign's test
            compare: 3,
            convert: 2,
        }
    );
    assert_eq!(done.flops(), 6);
    let plain_q = (((2.0_f64 - 0.5 - 0.25) * 3.0 + 1.0) / 7.0).sqrt();
    assert_eq!(q.0.to_bits(), plain_q.to_bits());
    assert_eq!(m.0, plain_q.abs().clamp(0.1, 10.0));
    assert_eq!(s.0, -2.0);
    assert_eq!(n, 3);
}

fn bits<T: Float>(o: &Output<T>) -> [u64; 7] {
    [
        o.fx.bits(),
        o.fz.bits(),
        o.my.bits(),
        o.contact_length.bits(),
        o.rolling_radius.bits(),
        o.spin.bits(),
        u64::from(o.flags.0),
    ]
}

fn same_bits<F: Float, C: Float, const N: usize, const M: usize>() {
    let mut plain = Rolling::<F, N, M>::new().unwrap();
    let mut counted = Rolling::<C, N, M>::new().unwrap();
    for i in 0..500 {
        plain.advance();
        counted.advance();
        let a = plain.step();
        let b = counted.step();
        assert_eq!(bits(&a), bits(&b), "step {i} after settling, ({N}, {M})");
        assert!(a.fz.to_f64() > 3_000.0, "in contact: Fz {:?}", a.fz);
    }
}

#[test]
fn the_counted_step_gives_the_plain_steps_bits() {
    same_bits::<f32, Counted<f32>, 16, 64>();
    same_bits::<f64, Counted<f64>, 16, 64>();
    same_bits::<f32, Counted<f32>, 8, 16>();
}

#[test]
fn the_narrow_f32_path_gives_the_same_bits_and_counts_no_padding() {
    // `Narrow<f32>` takes the step's Arm path on this host (blocks of 8, rays element by
    // element); its bits are the f32 step's, as the firmware's are.
    assert_eq!(core::mem::size_of::<Narrow<f32>>(), 8);
    assert_eq!(core::mem::size_of::<Counted<f32>>(), 4);
    same_bits::<f32, Narrow<f32>, 16, 64>();
    same_bits::<f32, Narrow<f32>, 12, 24>();
    // Without the padded elements' rays it does fewer operations than the x86_64 f32 path,
    // and the same kinds as f64, whose path it is.
    let wide = count_steps::<Counted<f32>, 16, 64>(200).unwrap();
    let narrow = count_steps::<Narrow<f32>, 16, 64>(200).unwrap();
    assert!(
        narrow.flops_per_step() < wide.flops_per_step(),
        "{narrow:?} {wide:?}"
    );
    assert_eq!(narrow.total.sqrt, wide.total.sqrt);
}

#[test]
fn the_step_count_grows_with_the_size_and_is_steady_when_rolling() {
    let small = count_steps::<Counted<f64>, 8, 16>(200).unwrap();
    let default = count_steps::<Counted<f64>, 16, 64>(200).unwrap();
    let large = count_steps::<Counted<f64>, 32, 64>(200).unwrap();
    assert!(small.flops_per_step() < default.flops_per_step());
    assert!(default.flops_per_step() < large.flops_per_step());
    // Rolling steadily, the elements in contact change by about one, so no step's count is
    // far from the mean.
    for o in [small, default, large] {
        #[allow(clippy::cast_precision_loss)]
        let (lo, hi) = (o.least_flops as f64, o.most_flops as f64);
        assert!(
            lo > 0.9 * o.flops_per_step() && hi < 1.1 * o.flops_per_step(),
            "{o:?}"
        );
    }
}
