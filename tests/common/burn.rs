//! A thrust curve and the vehicle it burns, read and written here from the thrust data and
//! docs/model.md's formulas alone ("The burning vehicle"), for the references that check the
//! engine's depleting runs (tests/burn.rs, tests/fe_reference.rs).

use std::path::Path;
use tipoff::model::Params;

/// A piecewise-linear thrust as the test reads it: through `points` (after an implied (0, 0)),
/// `tail` newtons after the last point (P_max on the ramp, 0 after a motor's burnout).
pub struct Thrust {
    pub points: Vec<(f64, f64)>,
    pub tail: f64,
}

impl Thrust {
    /// The paper's ramp, times thrust_scale.
    pub fn ramp(p: &Params) -> Thrust {
        let s = p.thrust_scale;
        Thrust {
            points: vec![(0.0, 0.0), (p.t_b, s * p.p_max)],
            tail: s * p.p_max,
        }
    }

    /// A RASP file read here afresh (comments, the header, then time–thrust pairs), times
    /// `scale`; with the header's propellant mass, kg.
    pub fn eng(path: &Path, scale: f64) -> (Thrust, f64) {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with(';'));
        let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let propellant: f64 = header[4].parse().unwrap();
        let mut points = vec![(0.0, 0.0)];
        for l in lines {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            points.push((v[0], scale * v[1]));
        }
        (Thrust { points, tail: 0.0 }, propellant)
    }

    pub fn at(&self, t: f64) -> f64 {
        for w in self.points.windows(2) {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            if t < t1 {
                return p0 + (p1 - p0) * (t - t0) / (t1 - t0);
            }
        }
        self.tail
    }

    /// ∫₀ᵗ P, exactly (trapezoids of the linear pieces).
    pub fn impulse(&self, t: f64) -> f64 {
        let mut sum = 0.0;
        for w in self.points.windows(2) {
            let ((t0, p0), (t1, _)) = (w[0], w[1]);
            let end = t.min(t1);
            if end <= t0 {
                return sum;
            }
            sum += 0.5 * (p0 + self.at(end)) * (end - t0);
        }
        let last = self.points.last().unwrap().0;
        sum + self.tail * (t - last).max(0.0)
    }

    pub fn total(&self) -> f64 {
        self.impulse(self.points.last().unwrap().0)
    }

    pub fn breaks(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.0).collect()
    }
}

/// The vehicle as the propellant burnt by t leaves it, from docs/model.md's formulas: m(t),
/// d1(t) and the inertia about the current CG (from `inertia` at t = 0).
pub fn vehicle_at(p: &Params, thrust: &Thrust, c_e: f64, inertia: f64, t: f64) -> (f64, f64, f64) {
    let burnt = thrust.impulse(t) / c_e;
    let m = p.m - burnt;
    let dp = p.d1 + p.propellant_offset;
    let d1 = (p.m * p.d1 - burnt * dp) / m;
    let kp = p.propellant_gyration;
    let j = inertia + p.m * p.d1 * p.d1 - burnt * (dp * dp + kp * kp) - m * d1 * d1;
    (m, d1, j)
}
