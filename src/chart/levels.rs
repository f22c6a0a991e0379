//! Which values a chart marks: contour levels that resolve the region near the best value
//! (bands of 0.1 rad/s made the whole optimum region one band), colours by band so that every
//! band is told apart however narrow, a diverging scale centred on zero for differences, and
//! 1-2-5 ticks on a logarithmic axis.

use plotters::style::RGBColor;

/// How a contour chart's levels are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Levels {
    /// From the data: denser towards its best value (the least, or the greatest when `higher`
    /// is better).
    Auto {
        /// A higher value is the better one.
        higher: bool,
    },
    /// Denser towards the best end of a fixed range (shared by twin charts, so that one colour
    /// means one value on both).
    Range {
        /// The range's ends.
        lo: f64,
        hi: f64,
        /// A higher value is the better one.
        higher: bool,
        /// Further values the levels are dense near (twins' optima).
        near: Vec<f64>,
    },
    /// Exactly these levels.
    Given(Vec<f64>),
    /// Symmetric about zero, for a signed difference.
    Diverging,
}

/// Fewest bands a contour over the data is split into.
pub const MIN_BANDS: usize = 12;

/// The excesses over the best value tried as levels, as fractions of its size (or of the
/// range's): a 1-1.5-2-3-5-7 sequence.
fn excesses() -> impl Iterator<Item = f64> {
    (-4..=4).flat_map(|k| {
        [1.0, 1.5, 2.0, 3.0, 5.0, 7.0]
            .into_iter()
            .map(move |m| m * 10f64.powi(k))
    })
}

/// The round number nearest `x` on a grid of 1, 2 or 5 × 10ᵏ no coarser than `spacing`.
fn round_to(x: f64, spacing: f64) -> f64 {
    if !(spacing > 0.0 && spacing.is_finite()) {
        return x;
    }
    let mag = 10f64.powf(spacing.log10().floor());
    let step = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s <= spacing)
        .unwrap_or(mag);
    let r = (x / step).round() * step;
    // Written to 12 significant digits, so that 0.15 + 0.01 reads 0.16.
    format!("{r:.11e}").parse().unwrap_or(r)
}

/// Levels over [lo, hi], denser towards `best` (lo or hi): the best value times 1 + e (or the
/// range's, when the values are not all of one sign) for e on a 1-1.5-2-3-5-7 sequence, each
/// rounded to a round number no coarser than its distance from the previous one; at least
/// [`MIN_BANDS`] − 1 inside the range.
pub fn toward_best(lo: f64, hi: f64, higher: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let (best, far) = if higher { (hi, lo) } else { (lo, hi) };
    let span = hi - lo;
    // The scale excesses are fractions of: the best value itself when the values are all of
    // its sign (a rate within 2 % of the best), else the range.
    let scale = if lo > 0.0 || hi < 0.0 {
        best.abs()
    } else {
        span
    };
    let reach = span / scale;
    let mut targets: Vec<f64> = excesses()
        .filter(|&e| e < reach && e >= reach * 1e-3)
        .collect();
    // Enough levels over a narrow reach: keep at most 16, the finest dropped first.
    if targets.len() > 16 {
        targets.drain(..targets.len() - 16);
    }
    let toward = |e: f64| {
        if higher {
            best - e * scale
        } else {
            best + e * scale
        }
    };
    let mut levels: Vec<f64> = Vec::new();
    let mut previous = 0.0;
    for e in targets {
        let gap = (e - previous) * scale;
        let l = round_to(toward(e), gap);
        let inside = l > lo && l < hi;
        let fresh = levels.last().is_none_or(|&p| (l - p).abs() > 1e-12 * span);
        if inside && fresh {
            levels.push(l);
        }
        previous = e;
    }
    let _ = far;
    if levels.len() + 1 < MIN_BANDS {
        levels.extend(super::nice_levels(lo, hi, MIN_BANDS + 2));
    }
    levels.retain(|&l| l > lo && l < hi);
    levels.sort_by(f64::total_cmp);
    levels.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * span);
    levels
}

/// Levels over [lo, hi] dense towards its best end and towards each of `near` as well: the
/// union of [`toward_best`] from each.
pub fn toward_each(lo: f64, hi: f64, higher: bool, near: &[f64]) -> Vec<f64> {
    let mut all = toward_best(lo, hi, higher);
    for &n in near {
        let (a, b) = if higher { (lo, n) } else { (n, hi) };
        if b > a {
            all.extend(toward_best(a, b, higher));
        }
    }
    let span = hi - lo;
    all.sort_by(f64::total_cmp);
    // Levels of two sets closer than a thousandth of the range are one.
    all.dedup_by(|a, b| (*a - *b).abs() <= 1e-3 * span);
    all
}

/// The span a difference's colour bar covers: ±max(|lo|, |hi|) when the data change sign, from
/// zero to the far end when they do not (a difference of one sign everywhere is told apart by
/// its size, and half a bar of unused colours would only wash it out).
pub fn diverging_span(lo: f64, hi: f64) -> (f64, f64) {
    let m = lo.abs().max(hi.abs());
    if hi <= 0.0 {
        (-m, 0.0)
    } else if lo >= 0.0 {
        (0.0, m)
    } else {
        (-m, m)
    }
}

/// Levels for a difference. When it changes sign: symmetric about zero, covering
/// ±max(|lo|, |hi|), zero and ±(1, 2, 5) × 10ᵏ, the smallest a hundredth of the largest, six a
/// side at most (finer ones would crowd the zero line, the one that matters). When it has one
/// sign: about ten round numbers from zero to its far end.
pub fn diverging(lo: f64, hi: f64) -> Vec<f64> {
    let m = lo.abs().max(hi.abs());
    if !(m.is_finite() && m > 0.0) {
        return vec![0.0];
    }
    let (a, b) = diverging_span(lo, hi);
    if a == 0.0 || b == 0.0 {
        return super::nice_levels(a, b, 12)
            .into_iter()
            .filter(|&v| v >= a && v <= b && v.abs() < m)
            .collect();
    }
    let mut pos: Vec<f64> = (-6..=6)
        .flat_map(|k| [1.0, 2.0, 5.0].into_iter().map(move |x| x * 10f64.powi(k)))
        .map(|v| round_to(v, v))
        .filter(|&v| v < m && v >= m * 1e-2)
        .collect();
    if pos.len() > 6 {
        pos.drain(..pos.len() - 6);
    }
    let mut out: Vec<f64> = pos.iter().rev().map(|v| -v).collect();
    out.push(0.0);
    out.extend(pos);
    out
}

/// The band edges of a chart: its levels, and the data's ends outside them.
pub fn edges(levels: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut t: Vec<f64> = levels.to_vec();
    if t.first().is_none_or(|&f| f > lo) {
        t.insert(0, lo);
    }
    if t.last().is_none_or(|&l| l < hi) {
        t.push(hi);
    }
    t
}

/// The colour of band `k` of `n` (counted from the best end): viridis from dark (best) to
/// light, evenly by band, so that narrow bands near the optimum are told apart as well as
/// wide ones.
pub fn sequential(k: usize, n: usize) -> RGBColor {
    super::viridis(k as f64 / (n.max(2) - 1) as f64)
}

/// The colour of a band between `a` and `b` of a signed quantity on a diverging scale: white
/// at zero, blue below (deeper the further the band is from zero, by rank among the negative
/// bands, `of`), red above.
pub fn diverging_colour(rank: usize, of: usize, negative: bool) -> RGBColor {
    let t = (rank as f64 + 1.0) / of.max(1) as f64;
    let (r, g, b) = if negative {
        (33.0, 102.0, 172.0)
    } else {
        (178.0, 24.0, 43.0)
    };
    let mix = |c: f64| (255.0 + (c - 255.0) * t.clamp(0.0, 1.0)).round() as u8;
    RGBColor(mix(r), mix(g), mix(b))
}

/// Whether values from `lo` to `hi` (all positive) span more than a decade: then they are
/// shown on a logarithmic axis.
pub fn spans_decades(lo: f64, hi: f64) -> bool {
    lo > 0.0 && hi / lo > 10.0
}

/// Tick positions of a logarithmic axis over [lo, hi] (values, not logarithms): 1, 2 and 5 ×
/// 10ᵏ, or only the powers of ten when those would be too many.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo) {
        return vec![lo];
    }
    let all = |ms: &[f64]| -> Vec<f64> {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (a..=b)
            .flat_map(|k| ms.iter().map(move |m| m * 10f64.powi(k)))
            .map(|v| round_to(v, v))
            .filter(|&v| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9))
            .collect()
    };
    let ticks = all(&[1.0, 2.0, 5.0]);
    if ticks.len() > 12 { all(&[1.0]) } else { ticks }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The design chart's range (0.153 to 0.70 rad/s): at least 12 bands, several of them
    /// within 3 % of the best value, the levels round numbers, denser towards the best.
    #[test]
    fn levels_split_the_optimum_region_into_several_bands() {
        let (lo, hi) = (0.1534, 0.7012);
        let l = toward_best(lo, hi, false);
        assert!(l.len() + 1 >= MIN_BANDS, "{l:?}");
        let near = l.iter().filter(|&&v| v < lo * 1.03).count();
        assert!(near >= 3, "{near} levels within 3 %: {l:?}");
        assert!(l.windows(2).all(|w| w[1] > w[0]));
        let gaps: Vec<f64> = l.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            gaps[0] < gaps[gaps.len() - 1] / 10.0,
            "denser near the best: {gaps:?}"
        );
        for v in &l {
            let digits = format!("{v}").trim_start_matches("0.").len();
            assert!(digits <= 5, "{v} is a round number");
        }
        // Higher is better: mirrored, denser at the top.
        let h = toward_best(-3000.0, 900.0, true);
        assert!(h.len() + 1 >= MIN_BANDS, "{h:?}");
        let g: Vec<f64> = h.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(g[g.len() - 1] < g[0], "{g:?}");
        // A narrow range still gets its bands.
        assert!(toward_best(0.4, 0.4004, false).len() + 1 >= MIN_BANDS);
    }

    /// A difference's levels are symmetric about zero, which is one of them.
    #[test]
    fn diverging_levels_are_centred_on_zero() {
        let l = diverging(-53.0, 14.0);
        assert!(l.contains(&0.0));
        for v in &l {
            assert!(l.contains(&-v), "{v} without {}", -v);
        }
        assert!(l.iter().any(|&v| v <= -50.0) && l.iter().all(|&v| v > -53.0));
        assert!(diverging_colour(0, 3, true).0 > diverging_colour(2, 3, true).0);
        // One sign everywhere: the bar runs from zero to the far end, in about ten bands, all
        // of them over the data's side.
        let one = diverging(-2.674, -0.31);
        assert_eq!(diverging_span(-2.674, -0.31), (-2.674, 0.0));
        assert!(one.len() >= 8 && one.contains(&0.0), "{one:?}");
        assert!(one.iter().all(|&v| v <= 0.0 && v > -2.674), "{one:?}");
        assert!(diverging(0.2, 3.0).iter().all(|v| (0.0..3.0).contains(v)));
    }

    #[test]
    fn a_log_axis_ticks_on_one_two_five() {
        assert_eq!(log_ticks(0.5, 24.0), vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert!(spans_decades(0.5, 24.0) && !spans_decades(6.0, 20.0));
        assert_eq!(
            log_ticks(1e-6, 1e3),
            (-6..=3)
                .map(|k| 10f64.powi(k))
                .map(|v| round_to(v, v))
                .collect::<Vec<_>>()
        );
    }
}
