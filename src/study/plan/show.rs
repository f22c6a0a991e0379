//! How a plan's values are shown: an angle the spec wrote in degrees is shown in degrees (it is
//! stored in radians), a motor by its name, a named value (`body`) by its name, and what is held
//! fixed in a short phrase. Charts, listings and pages all say it the same way.

use super::Plan;
use crate::evaluate::GuidewayChoice;
use crate::model::{PARAMS, Params, param};
use crate::study::design::{Axis, MOTOR_AXIS};
use crate::text::{short, titled};

impl Plan {
    /// An axis as charts and listings show it: an angle the spec wrote in degrees has its
    /// values in degrees.
    pub fn shown_axis(&self, a: &Axis) -> Axis {
        let mut a = a.clone();
        if self.in_degrees(&a.name) {
            a.values = a.values.iter().map(|v| v.to_degrees()).collect();
        }
        a
    }

    /// A factor's axis title in the unit it is shown in: "Inclination theta_E (deg)", "Motor".
    pub fn factor_title(&self, name: &str) -> String {
        match param(name) {
            _ if name == MOTOR_AXIS => "Motor".into(),
            Some(d) if self.in_degrees(name) => format!("{} {} (deg)", d.title, d.name),
            _ => titled(name),
        }
    }

    /// Value `i` of a shown axis as text: a motor's name, "30 deg", "12".
    pub fn axis_value_text(&self, a: &Axis, i: usize) -> String {
        match a.labels.get(i) {
            Some(l) => l.clone(),
            None if self.in_degrees(&a.name) => format!("{} deg", short(a.values[i])),
            None => self.value_text(&a.name, a.values[i]),
        }
    }

    /// A value of parameter or factor `name` (stored unit) as text in the unit the spec used,
    /// or a category's name.
    pub fn value_text(&self, name: &str, v: f64) -> String {
        if let Some((_, a)) = self.axis(name)
            && a.is_categorical()
        {
            return a.field(v);
        }
        if let Some(choice) = param(name).and_then(|d| d.choices.get(v as usize))
            && v.fract() == 0.0
            && v >= 0.0
        {
            return choice.to_string();
        }
        if self.in_degrees(name) {
            format!("{}deg", short(v.to_degrees()))
        } else {
            short(v)
        }
    }

    /// "factor = value" for every design factor of design point `design` (a motor by name).
    pub fn design_text(&self, design: u64) -> String {
        self.design_factors()
            .into_iter()
            .zip(self.design_coordinates(design))
            .map(|(n, x)| format!("{n} = {}", self.value_text(n, x)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// A compact description of everything held fixed: the parameters no factor sets that
    /// differ from Table 1 (the rest are Table 1's, and saying so keeps a subtitle short).
    pub fn fixed_description(&self) -> String {
        let swept = self.factors();
        let derived = self.derived();
        let table1 = Params::default();
        let base = self.base();
        let mut parts: Vec<String> = PARAMS
            .iter()
            .filter(|d| !(swept.contains(&d.name) || derived.contains(&d.name)))
            .filter(|d| (d.get)(base) != (d.get)(&table1))
            // A follower left to follow (EI_lateral as EI) is said by what it follows.
            .filter(|d| d.follows.is_none_or(|f| (f.given)(base).is_some()))
            .map(|d| format!("{}={}", d.name, self.value_text(d.name, (d.get)(base))))
            .collect();
        if let Some(f) = self.cg_fraction() {
            parts.push(format!("d1={f}·d"));
        }
        let params = match parts.is_empty() {
            true => "Table 1".to_string(),
            false => format!("Table 1 but {}", parts.join(" ")),
        };
        let guideway = match self.guideway() {
            GuidewayChoice::Both => "elastic and rigid guideways",
            GuidewayChoice::Elastic => "elastic guideway",
            GuidewayChoice::Rigid => "rigid guideway",
        };
        format!("{params}; {} convention, {guideway}", self.conventions())
    }
}
