//! The largest value of a sampled quantity, read between the samples: a smooth peak between two
//! steps is cut by O(h²) if only the samples are kept, which would make a sharp two-shoe pitch
//! peak (a long rail, short shoe spacing) the step's largest error. The parabola through the
//! three samples around a local maximum puts the peak's error at O(h³).

use crate::model::Phase;

/// Follows the largest of a quantity's samples, and the vertex of the parabola through each
/// interior local maximum and its two neighbours of the same phase.
#[derive(Debug, Clone, Copy)]
pub struct Peak {
    /// The largest value so far.
    max: f64,
    /// The two samples (t, y) before the newest, oldest first, and their phase (None: no
    /// window).
    window: Option<(Phase, [(f64, f64); 2])>,
    /// How many samples of `window`'s phase it holds (0, 1 or 2).
    held: u8,
}

impl Default for Peak {
    fn default() -> Self {
        Peak {
            max: 0.0,
            window: None,
            held: 0,
        }
    }
}

impl Peak {
    /// The largest value so far.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Takes the next sample y at time t of `phase`, in time order.
    #[inline(always)]
    pub fn push(&mut self, phase: Phase, t: f64, y: f64) {
        self.max = self.max.max(y);
        match &mut self.window {
            Some((p, w)) if *p == phase => {
                let [(t0, y0), (t1, y1)] = *w;
                // An interior local maximum: y1 ≥ both neighbours, on a parabola curved down
                // (p(t) = y1 + s (t − t1) + c (t − t1)², peak y1 − s²/4c inside [t0, t]).
                if self.held == 2 && y1 >= y0 && y1 >= y {
                    let (a, b) = (t1 - t0, t - t1);
                    let c = ((y - y1) / b - (y1 - y0) / a) / (a + b);
                    if c < 0.0 {
                        let s = (y - y1) / b - c * b;
                        self.max = self.max.max(y1 - s * s / (4.0 * c));
                    }
                }
                *w = [w[1], (t, y)];
                self.held = (self.held + 1).min(2);
            }
            _ => {
                self.window = Some((phase, [(t, y); 2]));
                self.held = 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled parabola's peak is found exactly, wherever it falls between samples; a monotone
    /// run keeps its largest sample; a new phase starts a new window.
    #[test]
    fn the_peak_of_a_parabola_is_found_between_its_samples() {
        for shift in [0.0, 0.13, 0.5, 0.77] {
            let mut p = Peak::default();
            for i in 0..10 {
                // Steps of 1, then of 0.25 from t = 1.
                let t = if i < 6 {
                    i as f64
                } else {
                    5.0 + 0.25 * (i - 5) as f64
                };
                let u = t - 4.0 - shift;
                p.push(Phase::TwoShoe, t, 3.0 - 0.25 * u * u);
            }
            assert!((p.max() - 3.0).abs() < 1e-12, "{shift}: {}", p.max());
        }
        let mut p = Peak::default();
        for i in 0..5 {
            p.push(Phase::TwoShoe, i as f64, i as f64);
        }
        assert_eq!(p.max(), 4.0);
        // Three samples across the phase boundary are not one parabola.
        let mut p = Peak::default();
        p.push(Phase::TwoShoe, 0.0, 0.0);
        p.push(Phase::TwoShoe, 1.0, 1.0);
        p.push(Phase::TipOff, 1.0, 0.5);
        assert_eq!(p.max(), 1.0);
    }
}
