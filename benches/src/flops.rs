//! Floating-point operation counts of the reduced model's step, measured: [`Counted`] wraps an
//! `f32` or `f64`, implements [`Float`] with the same arithmetic, and counts every operation it
//! carries out on the calling thread. The step is generic over [`Float`], so running it on
//! `Counted<f32>` executes the f32 step's source operation by operation (`Counted<f32>` is
//! 4 bytes, so it takes the f32 code path, blocks and padding included) and gives the same
//! bits: the counts are those of the algorithm as written, not of the machine code, which the
//! compiler may vectorise or reorder but never fuses or drops (IEEE-754 semantics).
//!
//! A FLOP here is one IEEE-754 add, subtract, multiply, divide or square root. Sign operations
//! (negation, absolute value, `copysign`), comparisons and conversions are counted apart.

use core::cell::Cell;
use core::cmp::Ordering;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};
use ringtire::float::Float;

/// Operation counts, by kind. Every field counts operations on [`Counted`] and [`Narrow`]
/// values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions (`+`, `+=`).
    pub add: u64,
    /// Subtractions (`-`, `-=`).
    pub sub: u64,
    /// Multiplications (`*`, `*=`).
    pub mul: u64,
    /// Divisions.
    pub div: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Negations, absolute values (sign-bit operations; `copysign` is an absolute value and
    /// possibly a negation).
    pub sign: u64,
    /// Comparisons (`<`, `<=`, `>`, `>=`, `partial_cmp`, and those inside `min` and `max`),
    /// `is_finite` tests included.
    pub compare: u64,
    /// Conversions: `from_u32`, `trunc_u32`, `from_f64` and `to_f64`.
    pub convert: u64,
}

impl OpCounts {
    /// The floating-point operations: additions, subtractions, multiplications, divisions and
    /// square roots.
    #[must_use]
    pub const fn flops(&self) -> u64 {
        self.add + self.sub + self.mul + self.div + self.sqrt
    }

    /// The sum of two counts, field by field.
    #[must_use]
    pub const fn plus(&self, o: &Self) -> Self {
        Self {
            add: self.add + o.add,
            sub: self.sub + o.sub,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            sqrt: self.sqrt + o.sqrt,
            sign: self.sign + o.sign,
            compare: self.compare + o.compare,
            convert: self.convert + o.convert,
        }
    }

    /// The counts from `earlier` to `self`, field by field.
    #[must_use]
    pub const fn since(&self, earlier: &Self) -> Self {
        Self {
            add: self.add - earlier.add,
            sub: self.sub - earlier.sub,
            mul: self.mul - earlier.mul,
            div: self.div - earlier.div,
            sqrt: self.sqrt - earlier.sqrt,
            sign: self.sign - earlier.sign,
            compare: self.compare - earlier.compare,
            convert: self.convert - earlier.convert,
        }
    }
}

thread_local! {
    static COUNTS: Cell<OpCounts> = const { Cell::new(OpCounts {
        add: 0, sub: 0, mul: 0, div: 0, sqrt: 0, sign: 0, compare: 0, convert: 0,
    }) };
}

/// The kinds [`OpCounts`] counts.
#[derive(Clone, Copy)]
enum Kind {
    Add,
    Sub,
    Mul,
    Div,
    Sqrt,
    Sign,
    Compare,
    Convert,
}

fn bump(kind: Kind) {
    COUNTS.with(|c| {
        let mut v = c.get();
        let field = match kind {
            Kind::Add => &mut v.add,
            Kind::Sub => &mut v.sub,
            Kind::Mul => &mut v.mul,
            Kind::Div => &mut v.div,
            Kind::Sqrt => &mut v.sqrt,
            Kind::Sign => &mut v.sign,
            Kind::Compare => &mut v.compare,
            Kind::Convert => &mut v.convert,
        };
        *field = field.wrapping_add(1);
        c.set(v);
    });
}

/// The counts of this thread's operations on [`Counted`] and [`Narrow`] values since it started; take the
/// difference of two readings ([`OpCounts::since`]) for a stretch of code.
#[must_use]
pub fn counts() -> OpCounts {
    COUNTS.with(Cell::get)
}

/// Defines a counting float type: arithmetic of `F`, each operation counted (see the module's
/// text). `$attr` sets its layout.
macro_rules! counting_float {
    ($(#[$doc:meta])* $name:ident, $attr:meta) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default)]
        #[$attr]
        pub struct $name<F>(pub F);

        counting_binary!($name, Add, add, AddAssign, add_assign, Add);
        counting_binary!($name, Sub, sub, SubAssign, sub_assign, Sub);
        counting_binary!($name, Mul, mul, MulAssign, mul_assign, Mul);

        impl<F: Float> Div for $name<F> {
            type Output = Self;
            #[inline]
            fn div(self, o: Self) -> Self {
                bump(Kind::Div);
                Self(self.0 / o.0)
            }
        }

        impl<F: Float> Neg for $name<F> {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                bump(Kind::Sign);
                Self(-self.0)
            }
        }

        impl<F: Float> PartialEq for $name<F> {
            #[inline]
            fn eq(&self, o: &Self) -> bool {
                bump(Kind::Compare);
                self.0.partial_cmp(&o.0) == Some(Ordering::Equal)
            }
        }

        impl<F: Float> PartialOrd for $name<F> {
            #[inline]
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                bump(Kind::Compare);
                self.0.partial_cmp(&o.0)
            }
        }

        impl<F: Float> Float for $name<F> {
            const ZERO: Self = Self(F::ZERO);
            const ONE: Self = Self(F::ONE);
            #[inline]
            fn from_f64(v: f64) -> Self {
                bump(Kind::Convert);
                Self(F::from_f64(v))
            }
            #[inline]
            fn to_f64(self) -> f64 {
                bump(Kind::Convert);
                self.0.to_f64()
            }
            #[inline]
            fn sqrt(self) -> Self {
                bump(Kind::Sqrt);
                Self(self.0.sqrt())
            }
            #[inline]
            fn abs(self) -> Self {
                bump(Kind::Sign);
                Self(self.0.abs())
            }
            #[inline]
            fn is_finite(self) -> bool {
                bump(Kind::Compare);
                self.0.is_finite()
            }
            #[inline]
            fn bits(self) -> u64 {
                self.0.bits()
            }
            #[inline]
            fn from_u32(v: u32) -> Self {
                bump(Kind::Convert);
                Self(F::from_u32(v))
            }
            #[inline]
            fn trunc_u32(self) -> u32 {
                bump(Kind::Convert);
                self.0.trunc_u32()
            }
        }
    };
}

macro_rules! counting_binary {
    ($name:ident, $tr:ident, $f:ident, $atr:ident, $af:ident, $kind:ident) => {
        impl<F: Float> $tr for $name<F> {
            type Output = Self;
            #[inline]
            fn $f(self, o: Self) -> Self {
                bump(Kind::$kind);
                Self($tr::$f(self.0, o.0))
            }
        }
        impl<F: Float> $atr for $name<F> {
            #[inline]
            fn $af(&mut self, o: Self) {
                bump(Kind::$kind);
                $atr::$af(&mut self.0, o.0);
            }
        }
    };
}

counting_float!(
    /// A float that counts its operations (see the module's text), laid out as `F`: the step
    /// takes `F`'s code path on this target (for f32 on x86_64, the SIMD blocks and padded
    /// rays). Arithmetic is that of `F`, so the results are `F`'s bits.
    Counted,
    repr(transparent)
);

counting_float!(
    /// The same, 8 bytes wide whatever `F`: for f32 the step then takes the code path of f64
    /// (blocks of 8 elements, rays element by element, no padded elements), which is the
    /// Cortex-M firmware's but for its velocity sums (6 elements a block on 32-bit Arm; the
    /// blocks overlap at the window's end, so the counts differ by the few elements they
    /// share). The bits are `F`'s as well: the step's paths give the same results.
    Narrow,
    repr(C, align(8))
);

/// The operations of `steps` steps of the [`crate::rolling`] scenario.
#[derive(Clone, Copy, Debug)]
pub struct StepOps {
    /// The steps counted.
    pub steps: u64,
    /// Their operations together.
    pub total: OpCounts,
    /// The fewest FLOPs in one of them.
    pub least_flops: u64,
    /// The most FLOPs in one of them.
    pub most_flops: u64,
}

impl StepOps {
    /// The mean FLOPs per step.
    #[must_use]
    #[allow(clippy::cast_precision_loss)] // counts far below 2^52
    pub fn flops_per_step(&self) -> f64 {
        self.total.flops() as f64 / self.steps.max(1) as f64
    }

    /// The mean count per step of one kind (`total.add` and so on).
    #[must_use]
    #[allow(clippy::cast_precision_loss)]
    pub fn per_step(&self, total: u64) -> f64 {
        total as f64 / self.steps.max(1) as f64
    }
}

/// Counts the operations of `steps` steps of the [`crate::rolling`] scenario at size (N, M) in
/// `C`, a counting float ([`Counted<f32>`], [`Narrow<f32>`], [`Counted<f64>`]), after its
/// settling steps, which are not counted.
///
/// # Errors
/// The scenario's setup ([`crate::rolling::Rolling::new`]).
pub fn count_steps<C: Float, const N: usize, const M: usize>(
    steps: u64,
) -> Result<StepOps, crate::rolling::SetupError> {
    let mut r = crate::rolling::Rolling::<C, N, M>::new()?;
    let mut ops = StepOps {
        steps,
        total: OpCounts::default(),
        least_flops: u64::MAX,
        most_flops: 0,
    };
    for _ in 0..steps {
        r.advance();
        let before = counts();
        let _ = r.step();
        let one = counts().since(&before);
        ops.total = ops.total.plus(&one);
        ops.least_flops = ops.least_flops.min(one.flops());
        ops.most_flops = ops.most_flops.max(one.flops());
    }
    Ok(ops)
}
