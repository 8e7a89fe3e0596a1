//! Presentation: the Markdown report (one function per section, in `sections`) and the stdout
//! table. The data they show is in `crate::model`; the cost join and the choice per chip in
//! `crate::cost`.

mod cells;
pub mod sections;
mod stdout;

pub use cells::{text_table, thousands, Align};
pub use stdout::table as stdout_table;

use crate::model::Outcome;

/// The Markdown report. `plots_rel` is the directory of the plots relative to the report
/// (None: no plots written). Its last section is the choice per chip.
pub fn markdown(o: &Outcome, plots_rel: Option<&str>) -> String {
    let mut s = String::new();
    sections::title(&mut s, o);
    sections::inputs(&mut s, o);
    sections::summary(&mut s, o);
    if let Some(rel) = plots_rel {
        sections::plots(&mut s, o, rel);
    }
    let rest: [fn(&mut String, &Outcome); 10] = [
        sections::measured,
        sections::pooled,
        sections::deviation,
        sections::per_recording,
        sections::peers,
        sections::grid,
        sections::wgyro,
        sections::tau,
        sections::cost,
        sections::recommendation,
    ];
    for section in rest {
        section(&mut s, o);
    }
    s
}
