//! sin and cos on [`Vector`]s, so that a sinusoidal rail costs a few vector operations per group
//! of steps instead of a library call per shoe and step. The library's sin and cos have no
//! vector form, and `wide`'s is compiled for the crate's baseline instructions and called out
//! of line; this one is written on the solver's own [`Vector`] operations, so it runs inlined
//! on whichever copy the solver runs and has the same bits on each (its fused multiply-adds are
//! the CPU's where it has them, exact software otherwise, like the solver's). Each lane depends
//! on that lane alone, so an angle has the same bits alone (in every lane) and among others.
//!
//! The method is Cephes' (as in Agner Fog's vector class library): the angle reduced by the
//! nearest multiple q of π/2 in three parts, minimax polynomials on [−π/4, π/4], and the
//! quadrant's cos(qπ/2), sin(qπ/2) ∈ {0, ±1} recovered exactly from the fraction
//! q/4 − round(q/4). Within 2 ulp of the library for |x| up to 1e5 (tested).

use super::Vector;

/// 1.5 · 2⁵²: adding and subtracting it rounds |v| < 2⁵¹ to the nearest integer (ties to even).
const ROUND: f64 = 6755399441055744.0;
// The constants as Cephes prints them (more digits than a double holds, so that each is the
// double nearest the value meant).
/// π/2 in three parts, the first two with trailing zeros, summing to π/2 far beyond a double.
#[allow(clippy::excessive_precision)]
const DP1: f64 = 7.853981554508209228515625E-1 * 2.0;
#[allow(clippy::excessive_precision)]
const DP2: f64 = 7.94662735614792836714E-9 * 2.0;
#[allow(clippy::excessive_precision)]
const DP3: f64 = 3.06161699786838294307E-17 * 2.0;
/// sin r = r + r³ Σ SIN_i r²ⁱ on [−π/4, π/4].
#[allow(clippy::excessive_precision)]
const SIN: [f64; 6] = [
    -1.66666666666666307295E-1,
    8.33333333332211858878E-3,
    -1.98412698295895385996E-4,
    2.75573136213857245213E-6,
    -2.50507477628578072866E-8,
    1.58962301576546568060E-10,
];
/// cos r = 1 − r²/2 + r⁴ Σ COS_i r²ⁱ on [−π/4, π/4].
#[allow(clippy::excessive_precision)]
const COS: [f64; 6] = [
    4.16666666666665929218E-2,
    -1.38888888888730564116E-3,
    2.48015872888517045348E-5,
    -2.75573141792967388112E-7,
    2.08757008419747316778E-9,
    -1.13585365213876817300E-11,
];

/// Nearest integer of every lane, |v| < 2⁵¹.
#[inline(always)]
fn round<V: Vector>(v: V) -> V {
    (v + V::splat(ROUND)) - V::splat(ROUND)
}

/// Σ c_i x^i by Horner's rule.
#[inline(always)]
fn poly<V: Vector>(x: V, c: &[f64; 6]) -> V {
    let mut p = V::splat(c[5]);
    for &ci in c[..5].iter().rev() {
        p = p.mul_add(x, V::splat(ci));
    }
    p
}

/// (sin x, cos x) of every lane.
#[inline(always)]
pub fn sin_cos_lanes<V: Vector>(x: V) -> (V, V) {
    let s = V::splat;
    let q = round(x * s(std::f64::consts::FRAC_2_PI));
    let r = q.neg_mul_add(s(DP3), q.neg_mul_add(s(DP2), q.neg_mul_add(s(DP1), x)));
    let r2 = r * r;
    let sr = (r * r2).mul_add(poly(r2, &SIN), r);
    let cr = (r2 * r2).mul_add(poly(r2, &COS), r2.neg_mul_add(s(0.5), s(1.0)));
    // f = q/4 − round(q/4) is 0, ±1/4 or ±1/2 as q ≡ 0, ±1, 2 (mod 4), so that
    // cos(qπ/2) = 1 − 4|f| and sin(qπ/2) = 8f (1 − 2|f|), each exactly 0 or ±1 (and the
    // products and sums with them exact).
    let q4 = q * s(0.25);
    let f = q4 - round(q4);
    let a = f.abs();
    let (cq, sq) = (s(1.0) - s(4.0) * a, s(8.0) * f * (s(1.0) - s(2.0) * a));
    (sr.mul_add(cq, cr * sq), sr.neg_mul_add(sq, cr * cq))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{LANES, Lanes};

    /// (sin x, cos x): [`sin_cos_lanes`] in every lane, as a scalar reading of a sinusoidal
    /// rail computes it.
    fn sin_cos(x: f64) -> (f64, f64) {
        let (s, c) = sin_cos_lanes(Lanes::splat(x));
        (s.as_array()[0], c.as_array()[0])
    }

    /// [`sin_cos_lanes`] of [`LANES`] angles given as an array.
    fn sin_cos_array<V: Vector>(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
        let (s, c) = sin_cos_lanes(V::from_array(x));
        (*s.store().as_array(), *c.store().as_array())
    }

    /// Within 2 ulp of the library's (or 2⁻⁵² absolute near a zero), over a rail's arguments
    /// and far beyond, in every quadrant and at its edges.
    #[test]
    fn sin_cos_agrees_with_the_library() {
        let mut worst = 0.0f64;
        for i in -200_000..200_000 {
            let x = i as f64 * 0.0137 + 1e-3 * ((i % 13) as f64);
            for x in [x, x * 37.0, std::f64::consts::FRAC_PI_4 * (i % 9) as f64] {
                let (s, c) = sin_cos(x);
                let (es, ec) = x.sin_cos();
                for (g, e) in [(s, es), (c, ec)] {
                    let err = (g - e).abs() / e.abs().max(1.0) / f64::EPSILON;
                    worst = worst.max(err);
                }
            }
        }
        assert!(worst <= 2.0, "worst {worst} ulp");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    /// A lane computed among others has the bits it has alone, on every copy.
    #[test]
    fn a_lane_has_its_bits_alone_and_among_others() {
        let x = [0.3, -17.25, 123.456, 1e4 + 0.1];
        let (s, c) = sin_cos_array::<Lanes>(x);
        for l in 0..LANES {
            assert_eq!(sin_cos(x[l]), (s[l], c[l]));
        }
        #[cfg(target_arch = "x86_64")]
        if crate::model::lanes::avx2_or_skip("a_lane_has_its_bits_alone_and_among_others") {
            #[target_feature(enable = "avx2,fma")]
            fn on_avx(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
                sin_cos_array::<crate::model::Avx>(x)
            }
            // SAFETY: the CPU has AVX2 and FMA.
            assert_eq!(unsafe { on_avx(x) }, (s, c));
        }
    }
}
