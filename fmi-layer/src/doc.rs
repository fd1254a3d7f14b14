//! The variable list as an HTML page (an FMU's documentation/index.html). Version-neutral.

use std::fmt::Write;

use crate::model::ModelInfo;
use crate::table::{esc, num, Start, Variable};

/// The variable list as an HTML page (the FMU's documentation/index.html).
pub fn documentation_html(info: &ModelInfo, vars: &[Variable], intro_html: &str) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 8px;text-align:left}}</style>\
         </head><body><h1>{0}</h1><p>{1}</p>{2}<h2>Variables</h2><table><tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>unit (display)</th><th>start</th><th>range</th><th>description</th></tr>\n",
        esc(info.model_name),
        esc(info.description),
        intro_html
    );
    for v in vars {
        let start = match v.start {
            Start::None => String::new(),
            Start::Real(x) => num(x),
            Start::Integer(x) => x.to_string(),
            Start::Boolean(x) => x.to_string(),
            Start::String(x) => esc(x),
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let range = if v.min.is_some() || v.max.is_some() { v.range_text() } else { String::new() };
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(v.name),
            v.vr,
            v.ty,
            v.causality,
            esc(&unit),
            start,
            range,
            esc(v.description)
        );
    }
    h.push_str("</table></body></html>\n");
    h
}
