//! The variable list as people read it: an HTML page (an FMU's documentation/index.html) and a
//! Markdown page (a repository's docs), both from the same cells. Version-neutral.

use std::fmt::Write;

use crate::model::ModelInfo;
use crate::table::{esc, num, ArrayLength, Start, Variable, VariableTable};

const HEADER: [&str; 8] = ["name", "vr", "type", "causality", "unit (display)", "start", "range", "description"];
const ARRAY_HEADER: [&str; 5] = ["name", "vr", "unit (display)", "values", "description"];

/// Array `k`'s cells, unescaped: the arrays are outputs of FMI 3.0 only.
fn array_cells(table: &VariableTable, k: usize) -> [String; 5] {
    let a = &table.arrays()[k];
    let unit = match table.array_units(k) {
        (Some(u), Some(d)) => format!("{u} ({d})"),
        (Some(u), None) => u.to_string(),
        _ => String::new(),
    };
    let values = match a.length {
        ArrayLength::Of(names) => names.join(", "),
        ArrayLength::SizedBy(n) => format!("{n} (structural parameter)"),
    };
    [a.name.to_string(), a.vr.to_string(), unit, values, a.description.to_string()]
}

/// One row's cells, unescaped.
fn cells(v: &Variable) -> [String; 8] {
    let start = match v.start {
        Start::None => String::new(),
        Start::Real(x) => num(x),
        Start::Integer(x) => x.to_string(),
        Start::Boolean(x) => x.to_string(),
        Start::String(x) => x.to_string(),
    };
    let unit = match (v.unit, v.display_unit) {
        (Some(u), Some(d)) => format!("{u} ({d})"),
        (Some(u), None) => u.to_string(),
        _ => String::new(),
    };
    let range = if v.min.is_some() || v.max.is_some() { v.range_text() } else { String::new() };
    [
        v.name.to_string(),
        v.vr.to_string(),
        format!("{:?}", v.ty),
        format!("{:?}", v.causality),
        unit,
        start,
        range,
        v.description.to_string(),
    ]
}

/// The variable list as an HTML page (the FMU's documentation/index.html).
pub fn documentation_html(info: &ModelInfo, table: &VariableTable, intro_html: &str) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 8px;text-align:left}}</style>\
         </head><body><h1>{0}</h1><p>{1}</p>{2}<h2>Variables</h2><table><tr>",
        esc(info.model_name),
        esc(info.description),
        intro_html
    );
    for c in HEADER {
        let _ = write!(h, "<th>{c}</th>");
    }
    h.push_str("</tr>\n");
    let row = |h: &mut String, c: &[String]| {
        let _ = write!(h, "<tr><td><code>{}</code></td>", esc(&c[0]));
        for x in &c[1..] {
            let _ = write!(h, "<td>{}</td>", esc(x));
        }
        h.push_str("</tr>\n");
    };
    for v in table.vars() {
        row(&mut h, &cells(v));
    }
    h.push_str("</table>\n");
    if !table.arrays().is_empty() {
        h.push_str("<h2>Arrays (FMI 3.0 only: Float64 outputs)</h2><table><tr>");
        for c in ARRAY_HEADER {
            let _ = write!(h, "<th>{c}</th>");
        }
        h.push_str("</tr>\n");
        for k in 0..table.arrays().len() {
            row(&mut h, &array_cells(table, k));
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}

/// The variable list as a Markdown page, with a first line saying it is generated and by what.
pub fn documentation_markdown(info: &ModelInfo, table: &VariableTable, generated_by: &str) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "<!-- Generated from the variable table by `{generated_by}`; do not edit. -->");
    let _ = writeln!(m, "# {} variables\n\n{}\n", info.model_name, info.description);
    let _ = writeln!(m, "| {} |", HEADER.join(" | "));
    let _ = writeln!(m, "|{}", "---|".repeat(HEADER.len()));
    for v in table.vars() {
        let c = cells(v).map(|x| x.replace('|', "\\|"));
        let _ = writeln!(m, "| `{}` | {} |", c[0], c[1..].join(" | "));
    }
    if !table.arrays().is_empty() {
        let _ = writeln!(m, "\n## Arrays (FMI 3.0 only: Float64 outputs)\n");
        let _ = writeln!(m, "| {} |", ARRAY_HEADER.join(" | "));
        let _ = writeln!(m, "|{}", "---|".repeat(ARRAY_HEADER.len()));
        for k in 0..table.arrays().len() {
            let c = array_cells(table, k).map(|x| x.replace('|', "\\|"));
            let _ = writeln!(m, "| `{}` | {} |", c[0], c[1..].join(" | "));
        }
    }
    m
}
