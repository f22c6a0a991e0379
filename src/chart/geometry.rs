//! Post-processing of marching-squares output for drawing: from the contour crate's cell
//! coordinates to axis values, clipping to the data rectangle, and joining holes into their
//! outer ring (plotters fills simple polygons only).

/// Where grid index position `pos` (0 ..= n−1, fractional) lies on an axis with `values`.
pub fn interp(values: &[f64], pos: f64) -> f64 {
    let n = values.len();
    if n == 1 {
        return values[0];
    }
    let pos = pos.clamp(0.0, (n - 1) as f64);
    let i = (pos.floor() as usize).min(n - 2);
    let f = pos - i as f64;
    values[i] + f * (values[i + 1] - values[i])
}

/// A point in grid index space.
pub type Pt = (f64, f64);

/// Clips a closed ring to the rectangle [0, w] × [0, h] (Sutherland–Hodgman).
pub fn clip_ring(ring: &[Pt], w: f64, h: f64) -> Vec<Pt> {
    type Inside = fn(Pt, f64) -> bool;
    type Cut = fn(Pt, Pt, f64) -> Pt;
    let edges: [(Inside, Cut, f64); 4] = [
        (|p, b| p.0 >= b, |a, c, b| lerp_x(a, c, b), 0.0),
        (|p, b| p.0 <= b, |a, c, b| lerp_x(a, c, b), w),
        (|p, b| p.1 >= b, |a, c, b| lerp_y(a, c, b), 0.0),
        (|p, b| p.1 <= b, |a, c, b| lerp_y(a, c, b), h),
    ];
    let mut out: Vec<Pt> = ring.to_vec();
    for (inside, cut, b) in edges {
        let input = std::mem::take(&mut out);
        for (k, &cur) in input.iter().enumerate() {
            let prev = input[(k + input.len() - 1) % input.len()];
            match (inside(prev, b), inside(cur, b)) {
                (true, true) => out.push(cur),
                (true, false) => out.push(cut(prev, cur, b)),
                (false, true) => {
                    out.push(cut(prev, cur, b));
                    out.push(cur);
                }
                (false, false) => {}
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

fn lerp_x(a: Pt, c: Pt, x: f64) -> Pt {
    let t = (x - a.0) / (c.0 - a.0);
    (x, a.1 + t * (c.1 - a.1))
}

fn lerp_y(a: Pt, c: Pt, y: f64) -> Pt {
    let t = (y - a.1) / (c.1 - a.1);
    (a.0 + t * (c.0 - a.0), y)
}

/// Clips an open polyline to [0, w] × [0, h]; returns the pieces inside.
pub fn clip_line(line: &[Pt], w: f64, h: f64) -> Vec<Vec<Pt>> {
    let mut pieces = Vec::new();
    let mut cur: Vec<Pt> = Vec::new();
    for seg in line.windows(2) {
        match clip_segment(seg[0], seg[1], w, h) {
            Some((a, b)) => {
                if cur.last().is_none_or(|&l| dist(l, a) > 1e-12) {
                    if cur.len() > 1 {
                        pieces.push(std::mem::take(&mut cur));
                    }
                    cur = vec![a];
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    pieces.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        pieces.push(cur);
    }
    pieces
}

fn dist(a: Pt, b: Pt) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Liang–Barsky clipping of one segment.
fn clip_segment(a: Pt, b: Pt, w: f64, h: f64) -> Option<(Pt, Pt)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Twice the signed area of a ring: positive when it turns counter-clockwise.
fn turning(ring: &[Pt]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

/// Joins each hole into the outer ring through a zero-width cut at their closest vertices,
/// so that the result fills as the polygon with holes. Each hole is walked against the outer
/// ring's turn, so its winding number is zero under either fill rule: the contour crate gives a
/// band's holes the same turn as its outline, which an SVG viewer's default (non-zero) rule
/// fills over, painting a band's colour across the bands inside it.
pub fn keyhole(outer: &[Pt], holes: &[Vec<Pt>]) -> Vec<Pt> {
    let mut ring = outer.to_vec();
    let turn = turning(outer);
    for hole in holes.iter().filter(|h| h.len() >= 3) {
        let reversed: Vec<Pt>;
        let hole = if turning(hole) * turn > 0.0 {
            reversed = hole.iter().rev().copied().collect();
            &reversed
        } else {
            hole
        };
        // Squared distances: the closest pair is the same, without a square root per pair
        // (this loop is most of a fine contour's drawing).
        let mut best = (f64::INFINITY, 0, 0);
        for (i, &p) in ring.iter().enumerate() {
            for (j, &q) in hole.iter().enumerate() {
                let d = (p.0 - q.0) * (p.0 - q.0) + (p.1 - q.1) * (p.1 - q.1);
                if d < best.0 {
                    best = (d, i, j);
                }
            }
        }
        let (_, i, j) = best;
        let mut joined = Vec::with_capacity(ring.len() + hole.len() + 2);
        joined.extend_from_slice(&ring[..=i]);
        joined.extend(hole[j..].iter().chain(&hole[..=j]).copied());
        joined.extend_from_slice(&ring[i..]);
        ring = joined;
    }
    ring
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many times `ring` winds around `p` (the non-zero rule fills where this is not 0).
    fn winding(ring: &[Pt], p: Pt) -> i32 {
        let n = ring.len();
        let mut w = 0;
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let side = (b.0 - a.0) * (p.1 - a.1) - (p.0 - a.0) * (b.1 - a.1);
            if a.1 <= p.1 && b.1 > p.1 && side > 0.0 {
                w += 1;
            } else if a.1 > p.1 && b.1 <= p.1 && side < 0.0 {
                w -= 1;
            }
        }
        w
    }

    #[test]
    fn a_keyholed_hole_is_empty_under_the_non_zero_rule_whichever_way_it_turns() {
        let outer = vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)];
        let ccw = vec![(4.0, 4.0), (6.0, 4.0), (6.0, 6.0), (4.0, 6.0)];
        let cw: Vec<Pt> = ccw.iter().rev().copied().collect();
        for hole in [ccw, cw] {
            let ring = keyhole(&outer, std::slice::from_ref(&hole));
            assert_eq!(winding(&ring, (5.0, 5.0)), 0, "{hole:?}");
            assert_eq!(winding(&ring, (2.0, 7.0)).abs(), 1, "{hole:?}");
        }
    }

    /// The contour crate's bands around a peak: the outer band's ring, keyholed, leaves the
    /// peak to the inner band (its hole comes with its outline's turn).
    #[test]
    fn a_band_around_a_peak_leaves_the_peak_unpainted() {
        let (w, h) = (7, 7);
        let v: Vec<f64> = (0..h * w)
            .map(|k| {
                let (x, y) = ((k % w) as f64 - 3.0, (k / w) as f64 - 3.0);
                (-(x * x + y * y) / 4.0).exp()
            })
            .collect();
        let bands = contour::ContourBuilder::new(w, h, true)
            .isobands(&v, &[0.2, 0.5, 1.1])
            .unwrap();
        let ring = |r: &geo_types::LineString<f64>| -> Vec<Pt> {
            r.0.iter().map(|c| (c.x, c.y)).collect()
        };
        let poly = &bands[0].geometry().0[0];
        let holes: Vec<Vec<Pt>> = poly.interiors().iter().map(ring).collect();
        assert_eq!(holes.len(), 1);
        let joined = keyhole(&ring(poly.exterior()), &holes);
        // Grid value (3, 3), the peak, sits at (3.5, 3.5) in the crate's coordinates.
        assert_eq!(winding(&joined, (3.5, 3.5)), 0);
        assert_eq!(winding(&joined, (1.6, 3.5)).abs(), 1);
    }

    #[test]
    fn interpolation_follows_uneven_axes() {
        let v = [1.0, 2.0, 4.0];
        assert_eq!(interp(&v, 0.0), 1.0);
        assert_eq!(interp(&v, 1.5), 3.0);
        assert_eq!(interp(&v, 2.0), 4.0);
        assert_eq!(interp(&v, 9.0), 4.0);
    }

    #[test]
    fn clipping_keeps_the_inside() {
        let square = [(-1.0, -1.0), (3.0, -1.0), (3.0, 3.0), (-1.0, 3.0)];
        let c = clip_ring(&square, 2.0, 2.0);
        assert!(
            c.iter()
                .all(|p| (0.0..=2.0).contains(&p.0) && (0.0..=2.0).contains(&p.1))
        );
        assert_eq!(c.len(), 4);
        let pieces = clip_line(&[(-1.0, 1.0), (3.0, 1.0)], 2.0, 2.0);
        assert_eq!(pieces, vec![vec![(0.0, 1.0), (2.0, 1.0)]]);
        assert!(clip_line(&[(-1.0, 5.0), (3.0, 5.0)], 2.0, 2.0).is_empty());
    }
}
