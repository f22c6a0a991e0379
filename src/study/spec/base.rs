//! `$.base`: parameter values in force at every point, overriding Table 1.

use super::{Refusal, SpecFile};
use crate::model::{ParamRef, Params};

/// The base parameters and the angles written in degrees among them.
pub fn base(spec: &SpecFile) -> Result<(Params, Vec<ParamRef>), Refusal> {
    let mut base = Params::default();
    let mut degrees = Vec::new();
    for (name, written) in &spec.base.0 {
        let at = || format!("base.{name}");
        let p = ParamRef::new(name).map_err(|m| Refusal::at(at(), m))?;
        let def = p.def();
        let value = written.value(def).map_err(|m| Refusal::at(at(), m))?;
        base.set(name, value)
            .map_err(|e| Refusal::at(at(), e.to_string()))?;
        // A base value out of its parameter's range makes every point invalid: refuse it now.
        if !def.admits(value) {
            return Err(Refusal::at(
                at(),
                format!(
                    "{name} = {value}: expected {}; every point would be invalid",
                    def.range_text()
                ),
            ));
        }
        if written.in_degrees() {
            degrees.push(p);
        }
    }
    Ok((base, degrees))
}
