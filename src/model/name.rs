//! A parameter named in a file (a spec, a sweep.json, a points list): a name that has been
//! found in the parameter table, so that whatever holds one never asks again whether it exists,
//! and whatever reads one back from disk refuses an unknown name where it stands.

use super::{PARAMS, ParamDef, param, param_list, param_names, suggest};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A parameter of [`PARAMS`], by reference; written as its name.
#[derive(Clone, Copy)]
pub struct ParamRef(&'static ParamDef);

impl ParamRef {
    /// The parameter called `name`, or what is said of a name no parameter has (with the
    /// closest one when it looks like a typo).
    pub fn new(name: &str) -> Result<ParamRef, String> {
        param(name)
            .map(ParamRef)
            .ok_or_else(|| unknown_parameter(name))
    }

    /// Its table entry.
    pub fn def(self) -> &'static ParamDef {
        self.0
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        self.0.name
    }
}

/// "unknown parameter `Lx`, did you mean `L`?; valid: EI, rho_A, …".
pub fn unknown_parameter(name: &str) -> String {
    let hint = suggest(name, &param_names().collect::<Vec<_>>())
        .map(|s| format!(", did you mean `{s}`?"))
        .unwrap_or_default();
    format!("unknown parameter `{name}`{hint}; valid: {}", param_list())
}

impl PartialEq for ParamRef {
    fn eq(&self, o: &Self) -> bool {
        self.name() == o.name()
    }
}

impl Eq for ParamRef {}

impl PartialOrd for ParamRef {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for ParamRef {
    /// Table order.
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        let at = |p: &ParamRef| PARAMS.iter().position(|d| d.name == p.name());
        at(self).cmp(&at(o))
    }
}

impl std::fmt::Debug for ParamRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.name())
    }
}

impl std::fmt::Display for ParamRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for ParamRef {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for ParamRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        ParamRef::new(&name).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_reads_back_only_if_the_table_has_it() {
        let l: ParamRef = serde_json::from_str("\"L\"").unwrap();
        assert_eq!(l.def().unit, "m");
        assert_eq!(serde_json::to_string(&l).unwrap(), "\"L\"");
        let e = serde_json::from_str::<ParamRef>("\"Lx\"").unwrap_err();
        assert!(e.to_string().contains("did you mean `L`?"), "{e}");
        assert!(ParamRef::new("EI").unwrap() < ParamRef::new("L").unwrap());
    }
}
