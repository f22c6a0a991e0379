//! The deterministic twin of a sampling study over a design grid: every design point run once
//! with its uncertain parameters at their base values (the design as it would be made without
//! tolerances: Table 1's aligned thrust on a smooth rail, unless `base` says otherwise), into
//! nominal.csv beside the samples ([`crate::study::store::nominal`]), so that a chart can mark
//! where the deterministic optimum sits against the robust (p99) one. One simulation per design
//! point, run after the samples (a few seconds for Figure 14's grid).

use crate::evaluate::Evaluator;
use crate::study::plan::Plan;
use crate::study::store::TableError;
use crate::study::store::nominal::{NominalRow, fields, write};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Runs every design point of `plan` at the base values and writes DIR/nominal.csv; None for
/// a study without a design grid to compare over.
pub fn write_nominal<E: Evaluator + Sync>(
    dir: &Path,
    plan: &Plan,
    eval: &E,
) -> Result<Option<PathBuf>, TableError> {
    if plan.designs() < 2 {
        return Ok(None);
    }
    let rows: Vec<Vec<String>> = (0..plan.designs())
        .into_par_iter()
        .map(|design| {
            let coords = plan.design_coordinates(design);
            // The design's coordinates alone: every uncertain parameter keeps its base value.
            let p = plan.params_or_invalid(&coords);
            let evaluation = plan.setup_at(&coords).evaluate(&p, eval);
            fields(&NominalRow {
                design,
                fields: plan.design_fields(design),
                evaluation: &evaluation,
            })
        })
        .collect();
    write(dir, &plan.design_factors(), &rows).map(Some)
}
