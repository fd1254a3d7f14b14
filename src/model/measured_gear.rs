//! Measured gears (docs/measured-gears.md): a gear's profile traces per tooth, its pitch deviations
//! and, optionally, its runout readings, in a CSV file a gear measuring machine's report fills.
//!
//! ```text
//! # GearDyn gear file 1          (comment lines start with #)
//! record,tooth,roll_length,value
//! profile,0,0.011932,1.2e-06      roll length (m, from the base circle) and deviation (m)
//! ...
//! pitch,0,,3.4e-06                cumulative pitch deviation, tangential at the reference circle (m)
//! runout,0,,2.0e-06               ball-probe reading in the gap after tooth 0 (m; optional)
//! ```
//!
//! Profile deviations are along the flank normal, positive for more material, and taken relative
//! to the tooth's pitch position: GearDyn adds `cos(alpha)` times the tooth's cumulative pitch
//! deviation to the trace as it stands, so a trace should read 0 at the reference diameter.
//! Teeth are numbered in the order they enter the mesh. Every tooth needs a trace covering at least
//! the evaluation range (the active flank from its start less the tip's 5 %) and one pitch value.

use crate::maths;
use std::fmt;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::gear_flanks::{FlankFrame, GearFlanks, EVALUATION_RANGE};
use super::table;

/// The header line every file carries.
pub const HEADER: &str = "record,tooth,roll_length,value";

/// Why a gear file was refused: the file, the line (0: the file as a whole) and the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct GearFileError {
    pub file: PathBuf,
    pub line: usize,
    pub problem: String,
}

impl fmt::Display for GearFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "{} line {}: {}", self.file.display(), self.line, self.problem)
        } else {
            write!(f, "{}: {}", self.file.display(), self.problem)
        }
    }
}

impl std::error::Error for GearFileError {}

#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredTooth {
    /// Trace points: u and deviation (m), u increasing.
    pub u: Vec<f64>,
    pub trace: Vec<f64>,
    pub cumulative_pitch: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredGear {
    pub frame: FlankFrame,
    pub teeth: Vec<MeasuredTooth>,
    pub runout: Option<Vec<f64>>,
}

/// A trace's u grid is the table grid when it runs from 0 to 1 in equal steps (to 1e-9).
fn is_uniform(u: &[f64]) -> bool {
    let n = u.len();
    n >= 2 && u.iter().enumerate().all(|(i, &x)| (x - i as f64 / (n - 1) as f64).abs() <= 1e-9)
}

impl MeasuredGear {
    /// Read and check a gear file for a gear of this frame.
    pub fn read(path: &Path, frame: FlankFrame) -> Result<Self, GearFileError> {
        let err = |line: usize, problem: String| GearFileError { file: path.to_path_buf(), line, problem };
        let text = std::fs::read_to_string(path).map_err(|e| err(0, format!("cannot be read: {e}")))?;
        Self::parse(&text, frame).map_err(|(line, problem)| err(line, problem))
    }

    /// Parse a gear file's text; an error is (line, problem).
    pub fn parse(text: &str, frame: FlankFrame) -> Result<Self, (usize, String)> {
        let z = frame.teeth as usize;
        let mut traces: Vec<Vec<(f64, f64)>> = vec![vec![]; z];
        let mut first_line = vec![0usize; z];
        let mut pitch: Vec<Option<f64>> = vec![None; z];
        let mut runout: Vec<Option<f64>> = vec![None; z];
        let mut header = false;
        let mut last = 0;
        for (n, raw) in text.lines().enumerate() {
            let line = n + 1;
            last = line;
            // A spreadsheet's UTF-8 byte-order mark is no part of the header.
            let l = raw.trim_start_matches('\u{feff}').trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            if !header {
                if l.replace(' ', "") != HEADER {
                    return Err((line, format!("expected the header `{HEADER}`, found `{l}`")));
                }
                header = true;
                continue;
            }
            let cells: Vec<&str> = l.split(',').map(str::trim).collect();
            if cells.len() != 4 {
                return Err((line, format!("expected 4 comma-separated fields ({HEADER}), found {}", cells.len())));
            }
            let tooth: usize = cells[1].parse().map_err(|_| (line, format!("tooth `{}` is not a tooth number", cells[1])))?;
            if tooth >= z {
                return Err((line, format!("tooth {tooth}: the gear has {z} teeth (0 to {})", z - 1)));
            }
            let number = |s: &str, what: &str| -> Result<f64, (usize, String)> {
                let x: f64 = s.parse().map_err(|_| (line, format!("{what} `{s}` is not a number")))?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err((line, format!("{what} {x} is not finite")))
                }
            };
            let value = number(cells[3], "value")?;
            match cells[0] {
                "profile" => {
                    let roll = number(cells[2], "roll_length")?;
                    let u = frame.u_of_roll(roll);
                    if let Some(&(prev, _)) = traces[tooth].last() {
                        if u <= prev {
                            return Err((
                                line,
                                format!("tooth {tooth}: roll lengths must increase ({roll} m after {} m)", frame.roll_length(prev)),
                            ));
                        }
                    } else {
                        first_line[tooth] = line;
                    }
                    traces[tooth].push((u, value));
                }
                "pitch" | "runout" => {
                    let slot = if cells[0] == "pitch" { &mut pitch[tooth] } else { &mut runout[tooth] };
                    if slot.is_some() {
                        return Err((line, format!("tooth {tooth}: a second {} value", cells[0])));
                    }
                    *slot = Some(value);
                }
                other => return Err((line, format!("record `{other}` is none of profile, pitch, runout"))),
            }
        }
        if !header {
            return Err((last.max(1), format!("no header `{HEADER}`: not a gear file")));
        }
        let missing = |what: &str, have: &dyn Fn(usize) -> bool| -> Result<(), (usize, String)> {
            let none: Vec<String> = (0..z).filter(|&k| !have(k)).map(|k| k.to_string()).collect();
            if none.is_empty() {
                Ok(())
            } else {
                Err((last, format!("end of file: the gear has {z} teeth, and teeth {} have no {what}", none.join(", "))))
            }
        };
        missing("profile trace", &|k| !traces[k].is_empty())?;
        missing("pitch value", &|k| pitch[k].is_some())?;
        let some_runout = runout.iter().any(Option::is_some);
        if some_runout {
            missing("runout reading", &|k| runout[k].is_some())?;
        }
        let tol = 1e-6;
        for k in 0..z {
            let t = &traces[k];
            let (lo, hi) = (t[0].0, t[t.len() - 1].0);
            if t.len() < 2 || lo > tol || hi < EVALUATION_RANGE - tol {
                return Err((
                    first_line[k],
                    format!(
                        "tooth {k}: the trace covers roll lengths {:.4} to {:.4} mm, shorter than the evaluation range {:.4} to {:.4} mm",
                        frame.roll_length(lo) * 1e3,
                        frame.roll_length(hi) * 1e3,
                        frame.roll_length(0.0) * 1e3,
                        frame.roll_length(EVALUATION_RANGE) * 1e3
                    ),
                ));
            }
        }
        let teeth = traces
            .into_iter()
            .zip(pitch)
            .map(|(t, p)| MeasuredTooth {
                u: t.iter().map(|x| x.0).collect(),
                trace: t.iter().map(|x| x.1).collect(),
                cumulative_pitch: p.expect("checked"),
            })
            .collect();
        Ok(MeasuredGear { frame, teeth, runout: some_runout.then(|| runout.into_iter().map(|r| r.expect("checked")).collect()) })
    }

    /// The trace of tooth k at u, linear between its points and held at its ends, m.
    pub fn profile(&self, tooth: usize, u: f64) -> f64 {
        let t = &self.teeth[tooth];
        let i = t.u.partition_point(|&x| x <= u);
        if i == 0 {
            return t.trace[0];
        }
        if i == t.u.len() {
            return t.trace[i - 1];
        }
        let f = (u - t.u[i - 1]) / (t.u[i] - t.u[i - 1]);
        t.trace[i - 1] + (t.trace[i] - t.trace[i - 1]) * f
    }

    /// Deviation along the line of action: the trace plus the position, m.
    pub fn deviation(&self, tooth: usize, u: f64) -> f64 {
        self.profile(tooth, u) + maths::cos(self.frame.pressure_angle) * self.teeth[tooth].cumulative_pitch
    }

    /// The deviation at the trace's own points when they are the table's uniform grid over the
    /// active flank: the table then holds the file's values as they stand.
    pub fn uniform_values(&self, tooth: usize) -> Option<Vec<f64>> {
        let t = &self.teeth[tooth];
        let cos = maths::cos(self.frame.pressure_angle);
        is_uniform(&t.u).then(|| t.trace.iter().map(|y| y + cos * t.cumulative_pitch).collect())
    }
}

/// A gear's flanks as a gear file: each tooth's profile trace at `points` equally spaced u over
/// the active flank, its cumulative pitch deviation and, where known, its runout readings. Values
/// in Rust's shortest round-trip form, so that a file read back gives the same numbers.
pub fn write_gear_file(flanks: &GearFlanks, frame: &FlankFrame, points: usize, comment: &str) -> String {
    let z = flanks.teeth();
    let mut s = String::from("# GearDyn gear file 1 (docs/measured-gears.md)\n");
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(s, "# teeth = {z}; roll lengths from the base circle, deviations along the flank normal, all in m");
    s.push_str(HEADER);
    s.push('\n');
    for k in 0..z {
        let (profile, pitch): (Box<dyn Fn(f64) -> f64>, f64) = match flanks {
            GearFlanks::AsManufactured(g) => (Box::new(g.profile_of(k)), g.cumulative_pitch(k)),
            GearFlanks::Measured(g) => (Box::new(move |u| g.profile(k, u)), g.teeth[k].cumulative_pitch),
            // The paper's teeth sit at their ideal positions: the whole deviation is the trace.
            GearFlanks::Paper(t) => (Box::new(move |u| t[k].deviation(u)), 0.0),
        };
        // The same grid as the mesh's tables.
        for u in table::nodes(0.0, 1.0, points) {
            let _ = writeln!(s, "profile,{k},{:?},{:?}", frame.roll_length(u), profile(u));
        }
        let _ = writeln!(s, "pitch,{k},,{pitch:?}");
    }
    for (k, r) in flanks.runout_readings().iter().flatten().enumerate() {
        let _ = writeln!(s, "runout,{k},,{r:?}");
    }
    s
}
