//! Start values shipped with an FMU in `resources/start_values.txt`, one `name = value` a line
//! (`#` starts a comment). One binary then serves FMUs whose modelDescription.xml declares other
//! defaults, such as the cases of a cross-check tree: the packer writes the same values into
//! both, and the instance takes them as its defaults (also for a reset). The interface GUID
//! leaves start values out for the same reason.

use crate::table::{Causality, Value, Values, VarType, Variable, VariableTable};
use std::path::PathBuf;

/// The file's name inside `resources/`.
pub const FILE: &str = "start_values.txt";

/// The local path of a `file:` URI as FMI 2.0 passes fmuResourceLocation (`file:///p`, `file:/p`,
/// with %XX escapes). None for another scheme. On Windows, `file:///C:/d` names `C:/d`.
pub fn uri_to_path(uri: &str) -> Option<PathBuf> {
    uri_to_path_text(uri, cfg!(windows)).map(PathBuf::from)
}

/// `uri_to_path` for either kind of platform, so that both are tested on each.
fn uri_to_path_text(uri: &str, windows: bool) -> Option<String> {
    let (rest, host) = match uri.strip_prefix("file://") {
        // file://localhost/p and file:///p both name /p; file://server/share/p names a share.
        Some(r) => {
            let authority = &r[..r.find('/').unwrap_or(r.len())];
            let r = if authority.eq_ignore_ascii_case("localhost") { &r[authority.len()..] } else { r };
            (r, !r.starts_with('/'))
        }
        None => (uri.strip_prefix("file:")?, false),
    };
    if host && !windows {
        return None; // another machine's file
    }
    let unc = if host { "//" } else { "" };
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Some(b) = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let path = format!("{unc}{}", String::from_utf8(out).ok()?);
    // `/C:/d` (file:///C:/d, file:/C:/d) is a rooted path on Windows only without its slash.
    let b = path.as_bytes();
    if windows && b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        return Some(path[1..].to_string());
    }
    Some(path)
}

/// Parse the text of a start-values file against the table; every value is checked as a set call
/// would check it (settable causality, type, range, enumeration items).
pub fn parse(table: &VariableTable, text: &str, enum_items: &dyn Fn(&str) -> Option<Vec<i32>>) -> Result<Vec<(usize, Value)>, String> {
    let mut out = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = |msg: String| format!("{FILE} line {}: {msg}", n + 1);
        let (name, value) = line.split_once('=').ok_or_else(|| at(format!("expected `name = value`, found {line:?}")))?;
        let (name, value) = (name.trim(), value.trim());
        let i = table.lookup(name).ok_or_else(|| at(format!("no variable named {name:?}")))?;
        let v: &Variable = &table.vars()[i];
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(at(format!("{name} is not a parameter or an input")));
        }
        let bad = |what: &str| at(format!("{name} = {value:?} is not {what}"));
        let parsed = match v.ty {
            VarType::Real => Value::Real(value.parse::<f64>().map_err(|_| bad("a real number"))?),
            VarType::Integer | VarType::Enumeration(_) => Value::Integer(value.parse::<i32>().map_err(|_| bad("an integer"))?),
            VarType::Boolean => Value::Boolean(match value {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("true or false")),
            }),
            VarType::String => Value::String(value.to_string()),
        };
        let x = match parsed {
            Value::Real(x) => Some(x),
            Value::Integer(x) => Some(x as f64),
            _ => None,
        };
        if let Some(x) = x {
            if !x.is_finite() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                return Err(at(format!("{name} = {x} is out of range: allowed {}", v.range_text())));
            }
            if let VarType::Enumeration(t) = v.ty {
                if let Some(items) = enum_items(t) {
                    if !items.contains(&(x as i32)) {
                        return Err(at(format!("{name} = {x} is not an item of {t}: allowed {items:?}")));
                    }
                }
            }
        }
        out.push((i, parsed));
    }
    Ok(out)
}

/// The table's start values with a file's values applied.
pub fn defaults(table: &VariableTable, overrides: &[(usize, Value)]) -> Values {
    let mut v = table.start_values();
    for (i, x) in overrides {
        v.set(*i, x.clone());
    }
    v
}

/// The file's text for a list of (name, value) pairs, as the packer writes it.
pub fn render(pairs: &[(&str, Value)]) -> String {
    let mut s = String::from("# Start values of this FMU (read by the binary when it is instantiated).\n");
    for (name, v) in pairs {
        let text = match v {
            Value::Real(x) => format!("{x:?}"),
            Value::Integer(x) => x.to_string(),
            Value::Boolean(x) => x.to_string(),
            Value::String(x) => x.clone(),
        };
        s.push_str(&format!("{name} = {text}\n"));
    }
    s
}

/// The table's rows with other start values for some parameters and inputs (a case FMU's model
/// description), checked as the binary will read them: `render` of the same pairs.
pub fn rows_with<M: crate::CoSimulation>(overrides: &[(&str, Value)]) -> Result<Vec<Variable>, String> {
    use crate::table::Start;
    let table = M::table();
    let text = render(overrides);
    let parsed = parse(table, &text, &|t| crate::enum_items::<M>(t))?;
    let mut vars = table.vars().to_vec();
    for (i, v) in parsed {
        vars[i].start = match v {
            Value::Real(x) => Start::Real(x),
            Value::Integer(x) => Start::Integer(x),
            Value::Boolean(x) => Start::Boolean(x),
            // The table's rows hold 'static strings: an override lives as long as the process (a
            // packing tool's, which writes a few such descriptions and exits).
            Value::String(s) => Start::String(Box::leak(s.clone().into_boxed_str())),
        };
    }
    Ok(vars)
}

#[cfg(test)]
mod tests {
    use super::uri_to_path_text;

    #[test]
    fn file_uris_name_the_local_path_on_each_kind_of_platform() {
        for (uri, unix, windows) in [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources", "/tmp/a b/resources"),
            ("file:/tmp/r", "/tmp/r", "/tmp/r"),
            ("file://localhost/tmp/r", "/tmp/r", "/tmp/r"),
            // What fmpy and Windows tools pass: a drive letter after the third slash.
            (
                "file:///C:/Users/x/AppData/Local/Temp/tmp1/resources",
                "/C:/Users/x/AppData/Local/Temp/tmp1/resources",
                "C:/Users/x/AppData/Local/Temp/tmp1/resources",
            ),
            ("file:/Z:/tmp/r", "/Z:/tmp/r", "Z:/tmp/r"),
        ] {
            assert_eq!(uri_to_path_text(uri, false).as_deref(), Some(unix), "{uri}");
            assert_eq!(uri_to_path_text(uri, true).as_deref(), Some(windows), "{uri}");
        }
        assert_eq!(uri_to_path_text("http://example.org/r", true), None);
        // A Windows share: a UNC path there, another machine's file elsewhere.
        assert_eq!(uri_to_path_text("file://server/share/r", true).as_deref(), Some("//server/share/r"));
        assert_eq!(uri_to_path_text("file://server/share/r", false), None);
        assert_eq!(uri_to_path_text("file://LOCALHOST/C:/x", true).as_deref(), Some("C:/x"));
        assert_eq!(uri_to_path_text("file://localhostx/s/r", true).as_deref(), Some("//localhostx/s/r"));
    }
}
