//! A motor's thrust curve as the model sees it: a piecewise-linear P(t) from (0, 0) through the
//! measured points to zero thrust at burnout, and nothing after. Reading it from a file is the
//! input side's business ([`crate::motor`]); here it is only numbers, checked once.

use serde::{Deserialize, Serialize};

/// A thrust curve: times (s) and thrusts (N), (0, 0) first, 0 thrust last.
///
/// It can only be built through [`ThrustCurve::new`] (and [`ThrustCurve::with_masses`]), or read
/// back from a sweep.json through the same checks, so a curve that exists is a valid one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Curve", into = "Curve")]
pub struct ThrustCurve {
    /// The motor's name (the file's designation, or its file name).
    name: String,
    /// (t, P) points in s and N, strictly increasing in t, starting at (0, 0) and ending at
    /// the burn time with P = 0.
    points: Vec<(f64, f64)>,
    /// Propellant mass, kg, when the file gives it.
    propellant: Option<f64>,
    /// Loaded mass, kg, when the file gives it.
    total_mass: Option<f64>,
}

/// A thrust curve as stored in sweep.json.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Curve {
    name: String,
    points: Vec<(f64, f64)>,
    propellant: Option<f64>,
    total_mass: Option<f64>,
}

impl TryFrom<Curve> for ThrustCurve {
    type Error = String;
    fn try_from(c: Curve) -> Result<Self, String> {
        if c.points.first() != Some(&(0.0, 0.0)) {
            return Err(format!(
                "motor {}: a stored curve starts at (0 s, 0 N)",
                c.name
            ));
        }
        ThrustCurve::new(&c.name, c.points)
            .and_then(|t| t.with_masses(c.propellant, c.total_mass))
            .map_err(|e| format!("motor {}: {e}", c.name))
    }
}

impl From<ThrustCurve> for Curve {
    fn from(t: ThrustCurve) -> Self {
        Curve {
            name: t.name,
            points: t.points,
            propellant: t.propellant,
            total_mass: t.total_mass,
        }
    }
}

impl ThrustCurve {
    /// A curve through `points` (the implied (0, 0) added when missing); why not, otherwise.
    pub fn new(name: &str, mut points: Vec<(f64, f64)>) -> Result<Self, String> {
        if points.first().is_none_or(|p| p.0 > 0.0) {
            points.insert(0, (0.0, 0.0));
        }
        for (k, w) in points.windows(2).enumerate() {
            if w[1].0.partial_cmp(&w[0].0) != Some(std::cmp::Ordering::Greater) {
                return Err(format!(
                    "time {} s after {} s (point {}): times must increase",
                    w[1].0,
                    w[0].0,
                    k + 2
                ));
            }
        }
        if let Some((k, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.0.is_finite() && p.1.is_finite() && p.1 >= 0.0))
        {
            return Err(format!(
                "point {} ({} s, {} N): thrust must be a finite number >= 0",
                k + 1,
                p.0,
                p.1
            ));
        }
        if points.len() < 2 {
            return Err("no thrust points".into());
        }
        if points.last().is_some_and(|p| p.1 != 0.0) {
            return Err(format!(
                "the last point ({} s, {} N) must have zero thrust: it is the burn time",
                points[points.len() - 1].0,
                points[points.len() - 1].1
            ));
        }
        Ok(ThrustCurve {
            name: name.to_string(),
            points,
            propellant: None,
            total_mass: None,
        })
    }

    /// The curve with the motor's propellant and loaded mass (kg), or why they are not masses:
    /// each, when given, a finite number > 0, the propellant no more than the loaded mass.
    pub fn with_masses(
        mut self,
        propellant: Option<f64>,
        total_mass: Option<f64>,
    ) -> Result<Self, String> {
        for (what, m) in [("propellant mass", propellant), ("loaded mass", total_mass)] {
            if let Some(m) = m
                && !(m.is_finite() && m > 0.0)
            {
                return Err(format!("{what} {m} kg: expected a finite number > 0"));
            }
        }
        if let (Some(p), Some(t)) = (propellant, total_mass)
            && p > t
        {
            return Err(format!(
                "propellant mass {p} kg exceeds the loaded mass {t} kg"
            ));
        }
        self.propellant = propellant;
        self.total_mass = total_mass;
        Ok(self)
    }

    /// The motor's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The (t, P) points, s and N: (0, 0) first, zero thrust last.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Propellant mass, kg, when the file gives it.
    pub fn propellant(&self) -> Option<f64> {
        self.propellant
    }

    /// Loaded mass, kg, when the file gives it.
    pub fn total_mass(&self) -> Option<f64> {
        self.total_mass
    }

    /// P(t), N: linear between points, 0 before 0 and after burnout.
    pub fn at(&self, t: f64) -> f64 {
        let p = &self.points;
        let k = p.partition_point(|q| q.0 <= t);
        if k == 0 || k >= p.len() {
            return 0.0;
        }
        let ((t0, p0), (t1, p1)) = (p[k - 1], p[k]);
        p0 + (p1 - p0) * (t - t0) / (t1 - t0)
    }

    /// Burn time, s.
    pub fn burn_time(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.0)
    }

    /// Peak thrust, N.
    pub fn peak(&self) -> f64 {
        self.points.iter().map(|p| p.1).fold(0.0, f64::max)
    }

    /// ∫ P dt from 0 to t, N·s (the trapezoids of the piecewise-linear curve are exact).
    pub fn impulse_to(&self, t: f64) -> f64 {
        let mut total = 0.0;
        for w in self.points.windows(2) {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            if t <= t0 {
                break;
            }
            let end = t.min(t1);
            let pe = p0 + (p1 - p0) * (end - t0) / (t1 - t0);
            total += 0.5 * (p0 + pe) * (end - t0);
        }
        total
    }

    /// Total impulse, N·s.
    pub fn total_impulse(&self) -> f64 {
        self.impulse_to(self.burn_time())
    }
}

/// What a launch made of a motor: the figures `simulate` reports beside the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorReport {
    /// The motor's name.
    pub name: String,
    /// Total impulse, N·s (times thrust_scale).
    pub total_impulse: f64,
    /// Burn time, s.
    pub burn_time: f64,
    /// Thrust when the rear shoe leaves the rail, N (times thrust_scale).
    pub thrust_at_tipoff: f64,
    /// Propellant burnt by then, kg: the mass the vehicle lost when it depletes, else (the
    /// mass held constant) the file's propellant mass in proportion to the impulse delivered,
    /// when the file gives it.
    pub propellant_burnt_at_tipoff: Option<f64>,
    /// The exhaust velocity the vehicle's mass was depleted with, m/s (None: constant mass).
    pub exhaust_velocity: Option<f64>,
    /// How the vehicle's mass is treated.
    pub note: &'static str,
}

impl ThrustCurve {
    /// The report of a launch scaled by `scale` that tips off at `t_r`; `burnt`, when the
    /// vehicle depleted its mass, is the exhaust velocity and the mass it lost by t_r.
    pub fn report(&self, scale: f64, t_r: f64, burnt: Option<(f64, f64)>) -> MotorReport {
        let total = self.total_impulse();
        let (propellant, note) = match burnt {
            Some((_, lost)) => (
                Some(lost),
                "the vehicle's mass, CG and inertia follow the propellant burnt on the rail \
                 (mass_depletion = 1)",
            ),
            None => (
                self.propellant.map(|m| {
                    if total > 0.0 {
                        m * self.impulse_to(t_r) / total
                    } else {
                        0.0
                    }
                }),
                "the vehicle's mass m is held constant on the rail (propellant burnt is not \
                 subtracted)",
            ),
        };
        MotorReport {
            name: self.name.clone(),
            total_impulse: scale * total,
            burn_time: self.burn_time(),
            thrust_at_tipoff: scale * self.at(t_r),
            propellant_burnt_at_tipoff: propellant,
            exhaust_velocity: burnt.map(|b| b.0),
            note,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A curve read back from a sweep.json passes the checks a motor file's curve passes.
    #[test]
    fn a_stored_curve_is_checked_as_it_is_read() {
        let good = ThrustCurve::new("t", vec![(0.1, 1000.0), (1.0, 0.0)])
            .and_then(|c| c.with_masses(Some(0.5), Some(2.0)))
            .unwrap();
        let back: ThrustCurve =
            serde_json::from_str(&serde_json::to_string(&good).unwrap()).unwrap();
        assert_eq!(back, good);
        let curve =
            |points: &str, masses: &str| format!(r#"{{"name":"t","points":{points},{masses}}}"#);
        let fine = r#""propellant":null,"total_mass":null"#;
        let bad = [
            (curve("[]", fine), "starts at (0 s, 0 N)"),
            (curve("[[0,0],[0.5,10]]", fine), "must have zero thrust"),
            (
                curve("[[0,0],[0.5,10],[0.4,0]]", fine),
                "times must increase",
            ),
            (curve("[[0,0],[0.5,-1],[1,0]]", fine), "finite number >= 0"),
            (
                curve(
                    "[[0,0],[0.5,10],[1,0]]",
                    r#""propellant":-1,"total_mass":null"#,
                ),
                "propellant mass -1 kg",
            ),
            (
                curve("[[0,0],[0.5,10],[1,0]]", r#""propellant":3,"total_mass":2"#),
                "exceeds the loaded mass",
            ),
        ];
        for (json, want) in bad {
            let e = serde_json::from_str::<ThrustCurve>(&json)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{json}: {e}");
        }
    }

    #[test]
    fn a_curve_interpolates_and_integrates_exactly() {
        let c = ThrustCurve::new("t", vec![(0.1, 1000.0), (0.5, 600.0), (1.0, 0.0)]).unwrap();
        assert_eq!(c.points()[0], (0.0, 0.0));
        assert_eq!(c.at(0.05), 500.0);
        assert_eq!(c.at(0.3), 800.0);
        assert_eq!(c.at(2.0), 0.0);
        // 0.5·0.1·1000 + 0.4·800 + 0.5·0.5·600 = 50 + 320 + 150.
        assert!((c.total_impulse() - 520.0).abs() < 1e-9);
        assert!((c.impulse_to(0.1) - 50.0).abs() < 1e-12);
        assert_eq!(c.burn_time(), 1.0);
        assert!(ThrustCurve::new("t", vec![(0.5, 1.0), (0.4, 0.0)]).is_err());
        assert!(ThrustCurve::new("t", vec![(0.5, -1.0), (0.6, 0.0)]).is_err());
        assert!(ThrustCurve::new("t", vec![(0.5, 1.0), (0.6, 2.0)]).is_err());
    }
}
