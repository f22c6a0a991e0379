//! Groups of [`LANES`] modes as one value, so that every per-mode loop is written once over
//! whole groups and compiles to SIMD.
//!
//! Why two types: [`Lanes`] is how groups are stored, and computes with the instructions the
//! crate is compiled for (SSE2 on any x86-64, NEON on ARM). A binary built for every x86-64
//! could never use AVX that way, so the per-step kernels are generic over [`Vector`] and the
//! solver also runs them on [`Avx`] (one 256-bit register per group) where the CPU has AVX2 and
//! FMA. Both compute lane by lane with +, −, ×, ÷ and fused multiply-add, each rounded once as
//! IEEE 754 specifies (the portable fused multiply-add is `f64::mul_add`: the CPU's instruction
//! where there is one, exact software otherwise), and sum lanes in one fixed order, so every
//! copy computes the same bits on every CPU.

use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// Modes per group.
pub const LANES: usize = 4;

/// What one number and a group of lanes both compute with: a formula written once over `T`
/// gives an instant its value and a batch of steps theirs, with the same bits (every operation
/// is IEEE 754's, rounded once, lane by lane).
pub trait Arith:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
}

impl<T> Arith for T where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Div<Output = T>
{
}

/// Arithmetic on one group of modes, for the per-step kernels.
pub trait Vector:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + AddAssign
{
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// A stored group.
    fn load(l: &Lanes) -> Self;
    /// A group from values in registers.
    fn from_array(a: [f64; LANES]) -> Self;
    /// Stores the group in `dst` (directly: a copy through a temporary would be split into
    /// narrower moves, and the next full-width load of `dst` would stall on them).
    fn put(self, dst: &mut Lanes);
    /// The group as stored.
    #[inline(always)]
    fn store(self) -> Lanes {
        let mut out = Lanes::ZERO;
        self.put(&mut out);
        out
    }
    /// The sum of the lanes, ((l0 + l1) + (l2 + l3)).
    fn sum(self) -> f64;
    /// self × b + c, rounded once.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// c − self × b, rounded once.
    fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// |self| lane by lane (the sign bit cleared).
    fn abs(self) -> Self;
    /// √self lane by lane, correctly rounded (IEEE 754), so every copy gives the same bits.
    fn sqrt(self) -> Self;
    /// Per lane with 0 ≤ u < end: ⌊u⌋ and u − ⌊u⌋ (exact); per other lane: `end` and 0. How a
    /// table finds the intervals its points lie in (end past its last one).
    fn floor_within(self, end: u32) -> ([u32; LANES], Self);
    /// Six groups from [`LANES`] rows of six: group k holds every row's k-th value (how a
    /// table's coefficients are gathered for the points its lanes read).
    #[inline(always)]
    fn gather6(rows: [&[f64; 6]; LANES]) -> [Self; 6] {
        std::array::from_fn(|k| Self::from_array(rows.map(|r| r[k])))
    }
    /// The sums of four groups at once, each in [`Vector::sum`]'s order.
    #[inline(always)]
    fn sum4(v: [Self; 4]) -> [f64; 4] {
        v.map(Self::sum)
    }
    /// Every lane zero.
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }
}

/// One value per mode of a group, as stored.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(transparent)]
pub struct Lanes(wide::f64x4);

impl Lanes {
    /// Every lane zero.
    pub const ZERO: Lanes = Lanes(wide::f64x4::ZERO);
    /// Every lane one.
    pub const ONE: Lanes = Lanes(wide::f64x4::ONE);

    /// The lanes of an array.
    #[inline(always)]
    pub fn new(v: [f64; LANES]) -> Self {
        Lanes(wide::f64x4::new(v))
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn as_array(&self) -> &[f64; LANES] {
        self.0.as_array()
    }

    /// The lanes as a mutable array.
    #[inline(always)]
    pub fn as_mut_array(&mut self) -> &mut [f64; LANES] {
        self.0.as_mut_array()
    }
}

impl Vector for Lanes {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes(wide::f64x4::splat(x))
    }
    #[inline(always)]
    fn load(l: &Lanes) -> Self {
        *l
    }
    #[inline(always)]
    fn from_array(a: [f64; LANES]) -> Self {
        Lanes::new(a)
    }
    #[inline(always)]
    fn put(self, dst: &mut Lanes) {
        *dst = self;
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        let [a, b, c, d] = self.0.to_array();
        (a + b) + (c + d)
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        let (x, y, z) = (self.0.to_array(), b.0.to_array(), c.0.to_array());
        Lanes::new(std::array::from_fn(|l| x[l].mul_add(y[l], z[l])))
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        let (x, y, z) = (self.0.to_array(), b.0.to_array(), c.0.to_array());
        Lanes::new(std::array::from_fn(|l| (-x[l]).mul_add(y[l], z[l])))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lanes(self.0.abs())
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lanes::new(self.0.to_array().map(f64::sqrt))
    }
    #[inline(always)]
    fn floor_within(self, end: u32) -> ([u32; LANES], Self) {
        let (mut j, mut t) = ([end; LANES], [0.0; LANES]);
        for (l, &u) in self.as_array().iter().enumerate() {
            if u >= 0.0 && u < end as f64 {
                // The truncation of u ≥ 0 is its floor; through i32, one instruction each way.
                let k = u as i32;
                (j[l], t[l]) = (k as u32, u - k as f64);
            }
        }
        (j, Lanes::new(t))
    }
}

macro_rules! lane_ops {
    ($t:ty, $wrap:expr, $add:path, $sub:path, $mul:path, $div:path) => {
        impl Add for $t {
            type Output = $t;
            #[inline(always)]
            fn add(self, o: $t) -> $t {
                $wrap($add(self.0, o.0))
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline(always)]
            fn sub(self, o: $t) -> $t {
                $wrap($sub(self.0, o.0))
            }
        }
        impl Mul for $t {
            type Output = $t;
            #[inline(always)]
            fn mul(self, o: $t) -> $t {
                $wrap($mul(self.0, o.0))
            }
        }
        impl Div for $t {
            type Output = $t;
            #[inline(always)]
            fn div(self, o: $t) -> $t {
                $wrap($div(self.0, o.0))
            }
        }
        impl AddAssign for $t {
            #[inline(always)]
            fn add_assign(&mut self, o: $t) {
                *self = *self + o;
            }
        }
    };
}

lane_ops!(
    Lanes,
    Lanes,
    std::ops::Add::add,
    std::ops::Sub::sub,
    std::ops::Mul::mul,
    std::ops::Div::div
);

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx;

/// Lane 0 of each group: the value of a scalar computed as its group form in every lane (so
/// that it has the bits a group gives it).
#[inline(always)]
pub fn lane0<const N: usize>(groups: [Lanes; N]) -> [f64; N] {
    groups.map(|g| g.as_array()[0])
}

/// Whether this CPU can run the copies compiled for [`Avx`] (AVX2 and FMA).
#[cfg(target_arch = "x86_64")]
pub(crate) fn avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// Whether a test comparing the AVX2 copy with the portable one can compare them here; says
/// "skipped" on stderr when it cannot, so that such a test never passes silently without
/// having compared anything.
#[cfg(test)]
pub(crate) fn avx2_or_skip(test: &str) -> bool {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        return true;
    }
    eprintln!(
        "{test}: skipped: this CPU has no AVX2 and FMA, so there is no second copy to compare"
    );
    false
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Lanes, Vector};
    use std::arch::x86_64::*;
    use std::ops::{Add, AddAssign, Div, Mul, Sub};

    /// A group of modes in one AVX register. Only the solver's AVX2 copy, which runs after
    /// checking the CPU, computes with it: its operations are AVX and FMA instructions, inlined
    /// into that copy (nowhere else would they be valid).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Avx(__m256d);

    // SAFETY (every `unsafe` below): `Avx` values exist only inside functions compiled with
    // `target_feature(enable = "avx2,fma")`, which are called only on CPUs that have both; the
    // pointers are to 32-byte aligned `Lanes` (wide's f64x4).
    impl Vector for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Avx(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn load(l: &Lanes) -> Self {
            Avx(unsafe { _mm256_load_pd(l.as_array().as_ptr()) })
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            Avx(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            Avx(unsafe { _mm256_fnmadd_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            Avx(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Avx(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn gather6(rows: [&[f64; 6]; 4]) -> [Self; 6] {
            unsafe {
                // Each row's first four as one vector, its last two as a half; then the 4×4
                // and the two 2×2 transposes.
                let a = rows.map(|r| _mm256_loadu_pd(r.as_ptr()));
                let b = rows.map(|r| _mm_loadu_pd(r.as_ptr().add(4)));
                let (t0, t1) = (
                    _mm256_unpacklo_pd(a[0], a[1]),
                    _mm256_unpackhi_pd(a[0], a[1]),
                );
                let (t2, t3) = (
                    _mm256_unpacklo_pd(a[2], a[3]),
                    _mm256_unpackhi_pd(a[2], a[3]),
                );
                let u = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(b[0]), b[2]);
                let v = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(b[1]), b[3]);
                [
                    Avx(_mm256_permute2f128_pd::<0x20>(t0, t2)),
                    Avx(_mm256_permute2f128_pd::<0x20>(t1, t3)),
                    Avx(_mm256_permute2f128_pd::<0x31>(t0, t2)),
                    Avx(_mm256_permute2f128_pd::<0x31>(t1, t3)),
                    Avx(_mm256_unpacklo_pd(u, v)),
                    Avx(_mm256_unpackhi_pd(u, v)),
                ]
            }
        }
        #[inline(always)]
        fn floor_within(self, end: u32) -> ([u32; 4], Self) {
            unsafe {
                let e = _mm256_set1_pd(end as f64);
                let inside = _mm256_and_pd(
                    _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, _mm256_setzero_pd()),
                    _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, e),
                );
                let floor =
                    _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0);
                let t = _mm256_and_pd(_mm256_sub_pd(self.0, floor), inside);
                let j = _mm256_cvttpd_epi32(_mm256_blendv_pd(e, floor, inside));
                let mut out = [0u32; 4];
                _mm_storeu_si128(out.as_mut_ptr().cast(), j);
                (out, Avx(t))
            }
        }
        #[inline(always)]
        fn sum4([a, b, c, d]: [Self; 4]) -> [f64; 4] {
            unsafe {
                // Pairs of lanes of a and b, and of c and d, then the halves exchanged so that
                // one addition finishes all four sums.
                let (ab, cd) = (_mm256_hadd_pd(a.0, b.0), _mm256_hadd_pd(c.0, d.0));
                let lo = _mm256_permute2f128_pd::<0x20>(ab, cd);
                let hi = _mm256_permute2f128_pd::<0x31>(ab, cd);
                *Avx(_mm256_add_pd(lo, hi)).store().as_array()
            }
        }
        #[inline(always)]
        fn from_array([a, b, c, d]: [f64; 4]) -> Self {
            Avx(unsafe { _mm256_set_pd(d, c, b, a) })
        }
        #[inline(always)]
        fn put(self, dst: &mut Lanes) {
            unsafe { _mm256_store_pd(dst.as_mut_array().as_mut_ptr(), self.0) };
        }
        #[inline(always)]
        fn sum(self) -> f64 {
            unsafe {
                // (l0 + l1, ·, l2 + l3, ·), then the two halves added.
                let pairs = _mm256_hadd_pd(self.0, self.0);
                _mm_cvtsd_f64(_mm_add_sd(
                    _mm256_castpd256_pd128(pairs),
                    _mm256_extractf128_pd::<1>(pairs),
                ))
            }
        }
    }

    #[inline(always)]
    fn add(a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_add_pd(a, b) }
    }
    #[inline(always)]
    fn sub(a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_sub_pd(a, b) }
    }
    #[inline(always)]
    fn mul(a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_mul_pd(a, b) }
    }
    #[inline(always)]
    fn div(a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_div_pd(a, b) }
    }

    lane_ops!(Avx, Avx, add, sub, mul, div);
}

#[cfg(test)]
mod tests {
    use super::*;

    type Results = (
        Lanes,
        Lanes,
        f64,
        Lanes,
        [([u32; LANES], Lanes); 2],
        [Lanes; 6],
    );

    fn arithmetic<V: Vector>() -> Results {
        let a = V::load(&Lanes::new([1.0, 2.0, 3.0, 4.0]));
        let b = V::splat(0.5);
        let c = V::load(&Lanes::new([1e16, 1.0, -1e16, 1.0]));
        let within = |u: [f64; LANES]| {
            let (j, t) = V::from_array(u).floor_within(7);
            (j, t.store())
        };
        (
            (a * b + a - b).store(),
            (a / V::splat(2.0)).store(),
            c.sum(),
            V::load(&Lanes::new([-0.0, -2.5, 3.0, f64::NEG_INFINITY]))
                .abs()
                .store(),
            [
                within([0.0, 6.75, 3.5, 1e-300]),
                within([-1e-300, 7.0, f64::NAN, 1e300]),
            ],
            V::gather6(ROWS.each_ref()).map(V::store),
        )
    }

    const ROWS: [[f64; 6]; LANES] = [
        [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        [10.0, 11.0, 12.0, 13.0, 14.0, 15.0],
        [20.0, 21.0, 22.0, 23.0, 24.0, 25.0],
        [30.0, 31.0, 32.0, 33.0, 34.0, 35.0],
    ];

    #[test]
    fn lane_wise_arithmetic_and_fixed_order_sum() {
        let (x, y, s, a, [inside, outside], g) = arithmetic::<Lanes>();
        for (k, g) in g.iter().enumerate() {
            assert_eq!(g.as_array(), &ROWS.map(|r| r[k]));
        }
        assert_eq!(x.as_array(), &[1.0, 2.5, 4.0, 5.5]);
        assert_eq!(y.as_array(), &[0.5, 1.0, 1.5, 2.0]);
        // (1e16 + 1) + (−1e16 + 1) in that order rounds to 0; other orders give 2.
        assert_eq!(s, 0.0);
        assert_eq!(a.as_array(), &[0.0, 2.5, 3.0, f64::INFINITY]);
        assert_eq!(inside, ([0, 6, 3, 0], Lanes::new([0.0, 0.75, 0.5, 1e-300])));
        assert_eq!(outside, ([7; LANES], Lanes::ZERO));
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_computes_the_same_bits() {
        #[target_feature(enable = "avx2,fma")]
        fn on_avx() -> Results {
            arithmetic::<Avx>()
        }
        if avx2_or_skip("avx_computes_the_same_bits") {
            // SAFETY: the CPU has AVX2 and FMA.
            assert_eq!(unsafe { on_avx() }, arithmetic::<Lanes>());
        }
    }
}
