//! Arithmetic on several legs at once: the condensation kernels (`vjm`) are written once over a
//! [`Lane`] and compiled at width 1 (`f64`, one leg) and width 4 ([`Lanes4`], four legs of the
//! same structure in the four `f64` slots of an AVX2 register).
//!
//! Every lane operation is the IEEE operation of its scalar, so lane `i` of a width-4 result is
//! bit for bit the width-1 result of leg `i` (tested in `vjm::condense`). The fused
//! multiply-adds ([`Lane::mul_add`] and its two signed forms) are IEEE operations too, rounded
//! once: `vfmadd` in the lanes, [`f64::mul_add`] at width 1 (one instruction where the kernel
//! is compiled for x86-64-v3, the C library's exact `fma` on baseline x86-64). Rust never
//! contracts `a * b + c` on its own; the kernels ask for the fused form where they mean it.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// `WIDTH` independent `f64`s with the arithmetic of one.
pub(crate) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// Number of lanes.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // only the AVX2 kernels ask
    const WIDTH: usize;
    /// One boolean per lane.
    type Mask: Copy;
    /// The proof that this CPU can run the lanes' instructions (`()` for `f64`).
    type Token: Copy;

    /// `x` in every lane.
    fn splat(token: Self::Token, x: f64) -> Self;
    /// The token this value was made with.
    fn token(self) -> Self::Token;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// The lanes as an array (the first `WIDTH` meaningful).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // only the AVX2 kernels ask
    fn to_lanes(self) -> [f64; 4];
    /// The first `WIDTH` of `x`, one per lane. Built in registers: writing lanes one by one
    /// through memory and reading the vector back stalls the store forwarding (measured:
    /// a third of the kernel's time went there).
    fn from_lanes(token: Self::Token, x: [f64; 4]) -> Self;
    /// `self·a + b` per lane, rounded once.
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `self·a − b` per lane, rounded once.
    fn mul_sub(self, a: Self, b: Self) -> Self;
    /// `b − self·a` per lane, rounded once.
    fn neg_mul_add(self, a: Self, b: Self) -> Self;
    /// `√x` per lane.
    fn sqrt(self) -> Self;
    /// `|x|` per lane (the sign bit cleared, as [`f64::abs`]).
    fn abs(self) -> Self;
    /// [`f64::max`] per lane (a NaN operand yields the other).
    fn max(self, other: Self) -> Self;
    /// `self > other` per lane (false if either is NaN).
    fn gt(self, other: Self) -> Self::Mask;
    /// Per-lane `a && b`.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Per-lane `a || b`.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Per-lane `!a`.
    fn not(a: Self::Mask) -> Self::Mask;
    /// Per lane, `yes` where `mask` holds, else `no`.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Whether `mask` holds in some lane.
    fn any(mask: Self::Mask) -> bool;
    /// Whether `mask` holds in every lane.
    fn all(mask: Self::Mask) -> bool;
    /// The first lane where `mask` holds.
    fn first(mask: Self::Mask) -> Option<usize>;
    /// Whether `mask` holds in lane `i`.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // only the AVX2 paths ask (checks, planar solves)
    fn holds(mask: Self::Mask, i: usize) -> bool;
}

impl Lane for f64 {
    const WIDTH: usize = 1;
    type Mask = bool;
    type Token = ();

    #[inline(always)]
    fn splat(_token: (), x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn token(self) {}
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn to_lanes(self) -> [f64; 4] {
        [self, 0.0, 0.0, 0.0]
    }
    #[inline(always)]
    fn from_lanes(_token: (), x: [f64; 4]) -> Self {
        x[0]
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn mul_sub(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, -b)
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        f64::mul_add(-self, a, b)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn not(a: bool) -> bool {
        !a
    }
    #[inline(always)]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask { yes } else { no }
    }
    #[inline(always)]
    fn any(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn first(mask: bool) -> Option<usize> {
        mask.then_some(0)
    }
    #[inline(always)]
    fn holds(mask: bool, _i: usize) -> bool {
        mask
    }
}

/// Four `f64` lanes in one AVX register, with the [`pulp::x86::V3`] token that proves the CPU
/// has AVX2 + FMA (a zero-sized value: it makes every operation a safe call).
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lanes4 {
    simd: pulp::x86::V3,
    v: std::arch::x86_64::__m256d,
}

/// A per-lane mask of [`Lanes4`]: all ones where it holds.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mask4 {
    simd: pulp::x86::V3,
    m: std::arch::x86_64::__m256d,
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::{__m256d, _CMP_GT_OQ, _CMP_UNORD_Q};
    use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

    use pulp::bytemuck::cast;
    use pulp::x86::V3;

    use super::{Lane, Lanes4, Mask4};

    /// Implements a binary operator by one AVX instruction.
    macro_rules! binary {
        ($trait:ident, $method:ident, $assign:ident, $assign_method:ident, $intrinsic:ident) => {
            impl $trait for Lanes4 {
                type Output = Lanes4;
                #[inline(always)]
                fn $method(self, o: Lanes4) -> Lanes4 {
                    self.with(self.simd.avx.$intrinsic(self.v, o.v))
                }
            }
            impl $assign for Lanes4 {
                #[inline(always)]
                fn $assign_method(&mut self, o: Lanes4) {
                    *self = $trait::$method(*self, o);
                }
            }
        };
    }
    binary!(Add, add, AddAssign, add_assign, _mm256_add_pd);
    binary!(Sub, sub, SubAssign, sub_assign, _mm256_sub_pd);
    binary!(Mul, mul, MulAssign, mul_assign, _mm256_mul_pd);
    binary!(Div, div, DivAssign, div_assign, _mm256_div_pd);

    impl Neg for Lanes4 {
        type Output = Lanes4;
        #[inline(always)]
        fn neg(self) -> Lanes4 {
            let sign = self.simd.avx._mm256_set1_pd(-0.0);
            self.with(self.simd.avx._mm256_xor_pd(self.v, sign))
        }
    }

    impl Lanes4 {
        /// `v` with this value's token.
        #[inline(always)]
        fn with(self, v: __m256d) -> Lanes4 {
            Lanes4 { simd: self.simd, v }
        }

        /// `f64::max`/`f64::min` from `maxpd`/`minpd`: `op(b, a)` gives `a` when either is
        /// NaN, and the `f64` functions give the other operand when one is NaN, so a NaN `a`
        /// is replaced by `b`.
        #[inline(always)]
        fn nan_aware(self, other: Lanes4, op: __m256d) -> Lanes4 {
            let avx = self.simd.avx;
            let a_nan = avx._mm256_cmp_pd::<_CMP_UNORD_Q>(self.v, self.v);
            self.with(avx._mm256_blendv_pd(op, other.v, a_nan))
        }

        /// The bits of a mask, lane `i` in bit `i`.
        #[inline(always)]
        fn bits(mask: Mask4) -> i32 {
            mask.simd.avx._mm256_movemask_pd(mask.m)
        }
    }

    impl Lane for Lanes4 {
        const WIDTH: usize = 4;
        type Mask = Mask4;
        type Token = V3;

        #[inline(always)]
        fn splat(simd: V3, x: f64) -> Self {
            Lanes4 {
                simd,
                v: simd.avx._mm256_set1_pd(x),
            }
        }
        #[inline(always)]
        fn token(self) -> V3 {
            self.simd
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            cast::<__m256d, [f64; 4]>(self.v)[i]
        }
        #[inline(always)]
        fn to_lanes(self) -> [f64; 4] {
            cast::<__m256d, [f64; 4]>(self.v)
        }
        #[inline(always)]
        fn from_lanes(simd: V3, x: [f64; 4]) -> Self {
            Lanes4 {
                simd,
                v: simd.avx._mm256_set_pd(x[3], x[2], x[1], x[0]),
            }
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            self.with(self.simd.fma._mm256_fmadd_pd(self.v, a.v, b.v))
        }
        #[inline(always)]
        fn mul_sub(self, a: Self, b: Self) -> Self {
            self.with(self.simd.fma._mm256_fmsub_pd(self.v, a.v, b.v))
        }
        #[inline(always)]
        fn neg_mul_add(self, a: Self, b: Self) -> Self {
            self.with(self.simd.fma._mm256_fnmadd_pd(self.v, a.v, b.v))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            self.with(self.simd.avx._mm256_sqrt_pd(self.v))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            let sign = self.simd.avx._mm256_set1_pd(-0.0);
            self.with(self.simd.avx._mm256_andnot_pd(sign, self.v))
        }
        #[inline(always)]
        fn max(self, other: Self) -> Self {
            self.nan_aware(other, self.simd.avx._mm256_max_pd(other.v, self.v))
        }
        #[inline(always)]
        fn gt(self, other: Self) -> Mask4 {
            let m = self.simd.avx._mm256_cmp_pd::<_CMP_GT_OQ>(self.v, other.v);
            Mask4 { simd: self.simd, m }
        }
        #[inline(always)]
        fn and(a: Mask4, b: Mask4) -> Mask4 {
            let m = a.simd.avx._mm256_and_pd(a.m, b.m);
            Mask4 { simd: a.simd, m }
        }
        #[inline(always)]
        fn or(a: Mask4, b: Mask4) -> Mask4 {
            let m = a.simd.avx._mm256_or_pd(a.m, b.m);
            Mask4 { simd: a.simd, m }
        }
        #[inline(always)]
        fn not(a: Mask4) -> Mask4 {
            let ones = cast::<[u64; 4], __m256d>([u64::MAX; 4]);
            let m = a.simd.avx._mm256_xor_pd(a.m, ones);
            Mask4 { simd: a.simd, m }
        }
        #[inline(always)]
        fn select(mask: Mask4, yes: Self, no: Self) -> Self {
            yes.with(yes.simd.avx._mm256_blendv_pd(no.v, yes.v, mask.m))
        }
        #[inline(always)]
        fn any(mask: Mask4) -> bool {
            Lanes4::bits(mask) != 0
        }
        #[inline(always)]
        fn all(mask: Mask4) -> bool {
            Lanes4::bits(mask) == 0b1111
        }
        #[inline(always)]
        fn first(mask: Mask4) -> Option<usize> {
            let bits = Lanes4::bits(mask);
            (bits != 0).then(|| bits.trailing_zeros() as usize)
        }
        #[inline(always)]
        fn holds(mask: Mask4, i: usize) -> bool {
            Lanes4::bits(mask) >> i & 1 == 1
        }
    }
}
