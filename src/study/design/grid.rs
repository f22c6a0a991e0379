//! A full factorial grid: the design of a sweep over axes, each a parameter's values (or the
//! motors of a motor axis), the first varying slowest.

use super::Design;
use crate::model::{Kind, ParamDef, param};
use serde::{Deserialize, Serialize};

/// The categorical axis over motor files: `"axes": {"motor": {"values": ["a.eng", "b.eng"]}}`.
pub const MOTOR_AXIS: &str = "motor";

/// How a chart lays an axis out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxisScale {
    /// Evenly in value.
    Linear,
    /// Evenly in the logarithm (positive values only).
    Log,
}

/// One swept parameter and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Parameter name (or [`MOTOR_AXIS`]).
    pub name: String,
    /// Grid values, computed by index (a categorical axis: 0, 1, 2, … into `labels`).
    pub values: Vec<f64>,
    /// A categorical axis's category names (the motors of a motor axis); empty for a numeric one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<String>,
    /// How charts lay it out, when the spec says: else logarithmic where its values span more
    /// than a decade.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<AxisScale>,
}

impl Axis {
    /// Whether the axis names categories (motors) rather than values of a parameter.
    pub fn is_categorical(&self) -> bool {
        !self.labels.is_empty()
    }

    /// A value of the axis as a results field: its label on a categorical axis (a motor's
    /// name), else the number at round-trip precision.
    pub fn field(&self, v: f64) -> String {
        match self.labels.get(v as usize) {
            Some(l) if self.is_categorical() => l.clone(),
            _ => v.to_string(),
        }
    }

    /// Reads back a results field written by [`Axis::field`].
    pub fn parse_field(&self, text: &str) -> Option<f64> {
        match self.labels.iter().position(|l| l == text) {
            Some(i) => Some(i as f64),
            None => text.parse().ok(),
        }
    }

    /// The least and greatest value.
    pub fn range(&self) -> (f64, f64) {
        self.values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            })
    }

    /// Why the axis is not one a spec could have made, if it is not: a parameter of the table
    /// (or the motor axis with one label per value, 0, 1, 2, …), at least one value, every value
    /// finite and none twice, whole numbers where the parameter takes them.
    pub fn check(&self) -> Result<(), String> {
        if self.name == MOTOR_AXIS || self.is_categorical() {
            let counting = self.values.iter().enumerate().all(|(i, &v)| v == i as f64);
            if self.name != MOTOR_AXIS
                || !counting
                || self.labels.len() != self.values.len()
                || self.scale.is_some()
            {
                return Err(format!(
                    "axis `{}`: a motor axis has one label per value, its values 0, 1, 2, …",
                    self.name
                ));
            }
            return if self.values.is_empty() {
                Err("the motor axis names no motor".into())
            } else {
                Ok(())
            };
        }
        let def = param(&self.name).ok_or_else(|| crate::model::unknown_parameter(&self.name))?;
        check_values(&self.values, def).map_err(|m| format!("axis `{}`: {m}", self.name))?;
        if self.scale == Some(AxisScale::Log) && self.values.iter().any(|&v| v <= 0.0) {
            return Err(format!(
                "axis `{}`: a logarithmic axis takes values > 0 only",
                self.name
            ));
        }
        Ok(())
    }
}

/// Checks an axis's values: at least one, finite, whole numbers where the parameter takes them,
/// none repeated.
pub fn check_values(values: &[f64], def: &ParamDef) -> Result<(), String> {
    if values.is_empty() {
        return Err("empty: give at least one value".into());
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!("{bad} is not a finite number"));
    }
    if def.kind == Kind::Integer && values.iter().any(|v| !def.admits(*v)) {
        return Err(format!("{} takes {}", def.name, def.range_text()));
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    if sorted.windows(2).any(|w| w[0] == w[1]) {
        return Err("repeated value: each grid value may appear once".into());
    }
    Ok(())
}

/// A full factorial grid over its axes, the first varying slowest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Grid {
    /// The axes, first varying slowest.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// The axis indices of grid point `index` (first axis slowest).
    pub fn indices(&self, mut index: u64) -> Vec<usize> {
        let mut out = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len() as u64;
            out[k] = (index % n) as usize;
            index /= n;
        }
        out
    }

    /// The grid index of axis indices `idx` (first axis slowest).
    pub fn index_of(&self, idx: &[usize]) -> u64 {
        idx.iter()
            .zip(&self.axes)
            .fold(0u64, |acc, (&i, a)| acc * a.values.len() as u64 + i as u64)
    }

    /// The axis called `name`, with its position.
    pub fn axis(&self, name: &str) -> Option<(usize, &Axis)> {
        self.axes.iter().enumerate().find(|(_, a)| a.name == name)
    }

    /// Number of points, None past u64.
    pub fn checked_len(&self) -> Option<u64> {
        self.axes
            .iter()
            .try_fold(1u64, |acc, a| acc.checked_mul(a.values.len() as u64))
    }
}

impl Design for Grid {
    fn len(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    fn factors(&self) -> Vec<&str> {
        self.axes.iter().map(|a| a.name.as_str()).collect()
    }

    fn coordinates(&self, index: u64) -> Vec<f64> {
        self.indices(index)
            .iter()
            .zip(&self.axes)
            .map(|(&i, a)| a.values[i])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_read_back_axis_is_checked() {
        let axis = |name: &str, values: Vec<f64>, labels: Vec<&str>| Axis {
            name: name.into(),
            values,
            labels: labels.into_iter().map(String::from).collect(),
            scale: None,
        };
        assert!(axis("L", vec![6.0, 7.0], vec![]).check().is_ok());
        assert!(
            axis("motor", vec![0.0, 1.0], vec!["a", "b"])
                .check()
                .is_ok()
        );
        for (a, want) in [
            (axis("Lx", vec![6.0], vec![]), "did you mean `L`?"),
            (axis("L", vec![], vec![]), "empty"),
            (axis("L", vec![6.0, 6.0], vec![]), "repeated value"),
            (axis("L", vec![f64::NAN], vec![]), "not a finite number"),
            (axis("N", vec![2.5], vec![]), "whole number"),
            (axis("motor", vec![0.0, 2.0], vec!["a", "b"]), "0, 1, 2"),
            (axis("L", vec![0.0], vec!["a"]), "motor axis"),
            (
                Axis {
                    scale: Some(AxisScale::Log),
                    ..axis("rail_phase", vec![0.0, 1.0], vec![])
                },
                "logarithmic axis takes values > 0",
            ),
        ] {
            let e = a.check().unwrap_err();
            assert!(e.contains(want), "{a:?}: {e}");
        }
    }

    #[test]
    fn indices_and_index_are_inverse() {
        let g = Grid {
            axes: vec![
                Axis {
                    name: "L".into(),
                    values: vec![6.0, 7.0, 8.0],
                    labels: vec![],
                    scale: None,
                },
                Axis {
                    name: "d".into(),
                    values: vec![3.0, 3.5],
                    labels: vec![],
                    scale: None,
                },
            ],
        };
        for i in 0..g.len() {
            assert_eq!(g.index_of(&g.indices(i)), i);
        }
        assert_eq!(g.coordinates(3), [7.0, 3.5]);
    }
}
