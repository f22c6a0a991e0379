//! Constraints `NAME OP NUMBER` on a parameter, a metric or a statistic (`L<=10`,
//! `min_front_force>=0`, `pull_off_fraction<=0.01`), and which way is better.

use super::{OptimumError, hint};
use crate::model::param_names;

/// Whether the best design has the least or the greatest value of the metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Goal {
    /// Lowest first (rates, displacements).
    #[default]
    Minimize,
    /// Highest first (contact-force margins).
    Maximize,
}

impl Goal {
    /// The value a minimisation sees: v, or −v when maximising (its own inverse).
    pub fn key(self, v: f64) -> f64 {
        match self {
            Goal::Minimize => v,
            Goal::Maximize => -v,
        }
    }
}

/// Comparison operators of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// <
    Lt,
    /// <=
    Le,
    /// >
    Gt,
    /// >=
    Ge,
    /// =
    Eq,
}

/// `NAME OP NUMBER`, e.g. `L<=10`.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Parameter or metric name.
    pub name: String,
    /// Comparison.
    pub op: Op,
    /// The number compared with.
    pub value: f64,
}

impl Constraint {
    /// Parses a constraint; `names` are the parameters and metrics it may name.
    pub fn parse(text: &str, names: &[String]) -> Result<Self, OptimumError> {
        let bad = |message: String| OptimumError::Constraint {
            text: text.to_string(),
            message,
        };
        for (wrong, right) in [("=>", ">="), ("=<", "<=")] {
            if text.contains(wrong) {
                return Err(bad(format!(
                    "`{wrong}` is not an operator; did you mean `{right}`?"
                )));
            }
        }
        let ops = [
            ("<=", Op::Le),
            (">=", Op::Ge),
            ("<", Op::Lt),
            (">", Op::Gt),
            ("==", Op::Eq),
            ("=", Op::Eq),
        ];
        let (at, sym, op) = ops
            .iter()
            .filter_map(|(sym, op)| text.find(sym).map(|at| (at, *sym, *op)))
            .min_by_key(|(at, sym, _)| (*at, std::cmp::Reverse(sym.len())))
            .ok_or_else(|| {
                bad("expected NAME OP NUMBER with OP one of <, <=, >, >=, = (e.g. L<=10)".into())
            })?;
        let name = text[..at].trim();
        let rhs = text[at + sym.len()..].trim();
        if !names.iter().any(|n| n == name) {
            return Err(bad(format!(
                "unknown name `{name}`{}; valid: {}",
                hint(name, names),
                names.join(", ")
            )));
        }
        let value: f64 = rhs
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad(format!("`{rhs}` is not a finite number")))?;
        Ok(Constraint {
            name: name.to_string(),
            op,
            value,
        })
    }

    /// Whether `x` satisfies it.
    pub fn holds(&self, x: f64) -> bool {
        match self.op {
            Op::Lt => x < self.value,
            Op::Le => x <= self.value,
            Op::Gt => x > self.value,
            Op::Ge => x >= self.value,
            Op::Eq => x == self.value,
        }
    }
}

/// Every name a constraint may use: the parameters and a results file's numeric `columns`.
pub fn constraint_names(columns: &[String]) -> Vec<String> {
    param_names()
        .map(String::from)
        .chain(columns.iter().cloned())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constraints_parse_and_hold() {
        let names: Vec<String> = ["L", "d", "max_pitch_rate"].map(String::from).to_vec();
        let c = Constraint::parse("L<=10", &names).unwrap();
        assert_eq!((c.name.as_str(), c.op, c.value), ("L", Op::Le, 10.0));
        assert!(c.holds(10.0) && !c.holds(10.5));
        assert_eq!(Constraint::parse("d >= 3.0", &names).unwrap().op, Op::Ge);
        assert_eq!(Constraint::parse("d=3", &names).unwrap().op, Op::Eq);
        assert_eq!(
            Constraint::parse("max_pitch_rate<0.3", &names).unwrap().op,
            Op::Lt
        );
        let msg = Constraint::parse("d=>3", &names).unwrap_err().to_string();
        assert!(msg.contains("did you mean `>=`?"), "{msg}");
        let msg = Constraint::parse("max_pitch_rat<1", &names)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("did you mean `max_pitch_rate`?"), "{msg}");
        for bad in ["L", "L<=", "L<=x", "Q<3", "L!=3", "<3", "L<=inf"] {
            assert!(Constraint::parse(bad, &names).is_err(), "{bad}");
        }
        let msg = Constraint::parse("Q<3", &names).unwrap_err().to_string();
        assert!(
            msg.contains("unknown name `Q`; valid: L, d, max_pitch_rate"),
            "{msg}"
        );
    }
}
