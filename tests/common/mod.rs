//! Pieces the tests share: driving the binary ([`cli`]), and for the independent references
//! (tests/vehicle.rs, tests/fe_reference.rs) Newton–Euler
//! for the rigid vehicle, written from scratch, and a classical Runge–Kutta step for a beam with
//! the vehicle's pitch rate beside it. Nothing here comes from the engine.

#![allow(dead_code)] // each test file uses its own part

pub mod burn;
pub mod cli;

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use tipoff::model::{Excitation, Params};

/// Newton–Euler for the vehicle as maps from the shoes' transverse accelerations to the contact
/// forces. Two shoes: the CG's acceleration is r2 a_R + r1 a_F, the pitch's (a_F − a_R)/d, and
///     m ȳ̈ = m ḡ + f_T − R − F,    J θ̄̈ = d (r1 R − r2 F) + M_T.
/// Pivoting on the rear shoe: the CG's acceleration is a_R + d1 θ̈*, so
///     m (a_R + d1 θ̈*) = m ḡ + f_T − R*,    J θ̈* = d1 R* + M_T.
pub struct NewtonEuler {
    two: Matrix2<f64>,
    pivot: Matrix2<f64>,
    m: f64,
    j: f64,
    d: f64,
    r1: f64,
    gbar: f64,
}

impl NewtonEuler {
    pub fn new(p: &Params) -> Self {
        let r1 = p.d1 / p.d;
        NewtonEuler {
            two: Matrix2::new(1.0, 1.0, p.d * r1, -p.d * (1.0 - r1)),
            pivot: Matrix2::new(p.m * p.d1, 1.0, p.j, -p.d1),
            m: p.m,
            j: p.j,
            d: p.d,
            r1,
            gbar: p.g * p.theta_e.cos(),
        }
    }

    /// [R, F] for shoe accelerations `a` under excitation `x`.
    pub fn two_shoe(&self, a: [f64; 2], x: &Excitation) -> [f64; 2] {
        let r2 = 1.0 - self.r1;
        let rhs = Vector2::new(
            self.m * self.gbar + x.force - self.m * (r2 * a[0] + self.r1 * a[1]),
            self.j * (a[1] - a[0]) / self.d - x.moment,
        );
        let f = self.two.lu().solve(&rhs).expect("a regular 2x2 system");
        [f[0], f[1]]
    }

    /// (θ̈*, R*) for a rear-shoe acceleration `a_r` under excitation `x`.
    pub fn pivot(&self, a_r: f64, x: &Excitation) -> (f64, f64) {
        let rhs = Vector2::new(self.m * (self.gbar - a_r) + x.force, x.moment);
        let s = self.pivot.lu().solve(&rhs).expect("a regular 2x2 system");
        (s[0], s[1])
    }

    /// The forces' affine dependence on the shoes' accelerations, λ = f0 + F a: two shoes give
    /// [R, F], one (pivoting) gives [R*].
    pub fn affine(&self, shoes: usize) -> (Vec<f64>, DMatrix<f64>) {
        self.affine_under(shoes, &Excitation::default())
    }

    /// [`NewtonEuler::affine`] under excitation `x`.
    pub fn affine_under(&self, shoes: usize, x: &Excitation) -> (Vec<f64>, DMatrix<f64>) {
        let at = |a: &[f64]| -> Vec<f64> {
            match shoes {
                2 => self.two_shoe([a[0], a[1]], x).to_vec(),
                _ => vec![self.pivot(a[0], x).1],
            }
        };
        let f0 = at(&vec![0.0; shoes]);
        let mut fa = DMatrix::zeros(shoes, shoes);
        for d in 0..shoes {
            let mut unit = vec![0.0; shoes];
            unit[d] = 1.0;
            let col = at(&unit);
            for c in 0..shoes {
                fa[(c, d)] = col[c] - f0[c];
            }
        }
        (f0, fa)
    }
}

/// A beam's generalised coordinates and velocities, and the vehicle's pitch and pitch rate.
#[derive(Clone)]
pub struct Motion {
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub pitch: f64,
    pub pitch_rate: f64,
}

/// One classical Runge–Kutta step of length h from t, with `accel(t, q, v, pitch)` giving the
/// beam's accelerations and the pitch acceleration (the pitch integrates the pitch rate).
pub fn rk4(
    t: f64,
    h: f64,
    s: &Motion,
    accel: impl Fn(f64, &DVector<f64>, &DVector<f64>, f64) -> (DVector<f64>, f64),
) -> Motion {
    let f = |t: f64, q: &DVector<f64>, v: &DVector<f64>, pitch: f64, rate: f64| {
        let (a, pa) = accel(t, q, v, pitch);
        (v.clone(), a, rate, pa)
    };
    let (k1q, k1v, k1p, k1t) = f(t, &s.q, &s.v, s.pitch, s.pitch_rate);
    let (k2q, k2v, k2p, k2t) = f(
        t + h / 2.0,
        &(&s.q + &k1q * (h / 2.0)),
        &(&s.v + &k1v * (h / 2.0)),
        s.pitch + k1p * h / 2.0,
        s.pitch_rate + k1t * h / 2.0,
    );
    let (k3q, k3v, k3p, k3t) = f(
        t + h / 2.0,
        &(&s.q + &k2q * (h / 2.0)),
        &(&s.v + &k2v * (h / 2.0)),
        s.pitch + k2p * h / 2.0,
        s.pitch_rate + k2t * h / 2.0,
    );
    let (k4q, k4v, k4p, k4t) = f(
        t + h,
        &(&s.q + &k3q * h),
        &(&s.v + &k3v * h),
        s.pitch + k3p * h,
        s.pitch_rate + k3t * h,
    );
    Motion {
        q: &s.q + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0),
        v: &s.v + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0),
        pitch: s.pitch + (k1p + 2.0 * k2p + 2.0 * k3p + k4p) * (h / 6.0),
        pitch_rate: s.pitch_rate + (k1t + 2.0 * k2t + 2.0 * k3t + k4t) * (h / 6.0),
    }
}
