//! What the benches share.

use std::sync::Arc;
use tipoff::model::{MeasuredRail, Options, Params};

/// Options with a rail profile measured every 2 cm (401 points) over `p`'s guideway.
pub fn measured_profile(p: &Params) -> Options {
    let x: Vec<f64> = (0..=400).map(|i| i as f64 * p.l / 400.0).collect();
    let r = x
        .iter()
        .map(|x| 1e-3 * (2.1 * x).sin() + 3e-4 * (7.3 * x).cos())
        .collect();
    Options {
        rail_profile: Some(Arc::new(
            MeasuredRail::new("bench", x, r).expect("a valid profile"),
        )),
        ..Options::default()
    }
}
