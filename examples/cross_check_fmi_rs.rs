//! The fmi-rs importer of the cross-check kit (scripts/cross_check.py): runs one case FMU of the
//! cross-check tree with the `fmi` crate, as an FMI 2.0 importer other than fmpy would, and
//! writes its `<Case>_out.csv`. It reads the case's `_ref.opt` (start, stop, step), its `_in.csv`
//! if there is one, and the output names from `_ref.csv`'s header.
//!
//! Inputs are applied as the cross-check rules and fmpy apply them: at the start of each
//! communication step, linearly interpolated between rows, the value after the event where two
//! rows share a time. Communication points are start + n h. Outputs are recorded after
//! initialisation and after every step.
//!
//! Run: cargo run --release --example cross_check_fmi_rs -- CASE_DIR OUT.csv
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::import;

/// Python's math.isclose with its defaults (rel_tol 1e-9, abs_tol 0): the test fmpy uses.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

struct Series {
    names: Vec<String>,
    t: Vec<f64>,
    /// Per column, the values at the times of `t`.
    cols: Vec<Vec<f64>>,
}

fn read_csv(path: &Path) -> Result<Series, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().ok_or("empty CSV")?.split(',').map(|s| s.trim().trim_matches('"').to_string()).collect();
    let mut t = vec![];
    let mut cols = vec![vec![]; header.len() - 1];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = line.split(',').map(|x| x.trim().parse::<f64>().map_err(|e| format!("{x:?}: {e}"))).collect::<Result<_, _>>()?;
        t.push(v[0]);
        for (c, x) in cols.iter_mut().zip(&v[1..]) {
            c.push(*x);
        }
    }
    Ok(Series { names: header[1..].to_vec(), t, cols })
}

impl Series {
    /// The value at `time`, as fmpy's Input.interpolate computes it for a continuous input with
    /// after_event = true (hold outside the table; right-hand value at an event).
    fn at(&self, c: usize, time: f64) -> f64 {
        let (t, y) = (&self.t, &self.cols[c]);
        if t.len() < 2 {
            return y[0];
        }
        let mut i0 = t.partition_point(|&x| x < time); // numpy searchsorted, side = left
        if i0 == 0 {
            return y[0];
        }
        if i0 == t.len() {
            return y[t.len() - 1];
        }
        if isclose(time, t[i0]) && i0 < t.len() - 1 && isclose(t[i0], t[i0 + 1]) {
            while i0 < t.len() - 1 && isclose(t[i0], t[i0 + 1]) {
                i0 += 1;
            }
            return y[i0];
        }
        let (a, b) = (i0 - 1, i0);
        let w0 = (t[b] - time) / (t[b] - t[a]);
        let w1 = 1.0 - w0;
        w0 * y[a] + w1 * y[b]
    }
}

fn read_opt(path: &Path) -> Result<(f64, f64, f64), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let get = |key: &str| -> Result<f64, String> {
        text.lines()
            .find_map(|l| l.split_once(',').filter(|(k, _)| k.trim() == key).map(|(_, v)| v.trim().to_string()))
            .ok_or(format!("{key} missing from {}", path.display()))?
            .parse()
            .map_err(|e| format!("{key}: {e}"))
    };
    Ok((get("StartTime")?, get("StopTime")?, get("StepSize")?))
}

fn run(case_dir: &Path, out: &Path) -> Result<usize, String> {
    let case = case_dir.file_name().and_then(|n| n.to_str()).ok_or("case directory has no name")?;
    let file = |suffix: &str| case_dir.join(format!("{case}{suffix}"));
    let (start, stop, h) = read_opt(&file("_ref.opt"))?;
    let reference = read_csv(&file("_ref.csv"))?;
    let inputs = if file("_in.csv").is_file() { Some(read_csv(&file("_in.csv"))?) } else { None };

    let imp: Fmi2Import = import::from_path(file(".fmu")).map_err(|e| format!("fmi-rs cannot import {case}.fmu: {e}"))?;
    let table = <geardyn::fmu::GearDynFmu as geardyn::fmi_layer::CoSimulation>::table();
    let vr_of = |name: &str| table.lookup(name).map(|i| table.vars()[i].vr).ok_or(format!("{case}: no variable {name}"));
    let out_vrs: Vec<u32> = reference.names.iter().map(|n| vr_of(n)).collect::<Result<_, _>>()?;
    let in_vrs: Vec<u32> = match &inputs {
        Some(s) => s.names.iter().map(|n| vr_of(n)).collect::<Result<_, _>>()?,
        None => vec![],
    };
    let integer: Vec<bool> =
        reference.names.iter().map(|n| !matches!(table.vars()[table.lookup(n).unwrap()].ty, geardyn::fmi_layer::VarType::Real)).collect();

    let mut cs = imp.instantiate_cs("fmi-rs", false, false).map_err(|e| format!("instantiate: {e}"))?;
    let apply = |cs: &mut fmi::fmi2::instance::InstanceCS, time: f64| -> Result<(), String> {
        if let Some(s) = &inputs {
            let v: Vec<f64> = (0..s.names.len()).map(|c| s.at(c, time)).collect();
            cs.set_real(&in_vrs, &v).map_err(|e| format!("set inputs at {time}: {e}"))?;
        }
        Ok(())
    };
    cs.setup_experiment(None, start, None).map_err(|e| format!("setup: {e}"))?;
    cs.enter_initialization_mode().map_err(|e| format!("init: {e}"))?;
    apply(&mut cs, start)?;
    cs.exit_initialization_mode().map_err(|e| format!("exit init: {e}"))?;

    let mut rows: Vec<(f64, Vec<f64>)> = vec![];
    let mut sample = |cs: &mut fmi::fmi2::instance::InstanceCS, time: f64| -> Result<(), String> {
        let mut reals = vec![0.0; out_vrs.len()];
        // Integer outputs are read as integers, as an importer reads them.
        let (mut ints, mut int_vrs) = (vec![], vec![]);
        for (k, vr) in out_vrs.iter().enumerate() {
            if integer[k] {
                int_vrs.push(*vr);
                ints.push(0);
            }
        }
        let real_vrs: Vec<u32> = out_vrs.iter().zip(&integer).filter(|(_, i)| !**i).map(|(v, _)| *v).collect();
        let mut r = vec![0.0; real_vrs.len()];
        cs.get_real(&real_vrs, &mut r).map_err(|e| format!("get outputs: {e}"))?;
        if !int_vrs.is_empty() {
            cs.get_integer(&int_vrs, &mut ints).map_err(|e| format!("get outputs: {e}"))?;
        }
        let (mut ri, mut ii) = (0, 0);
        for (k, slot) in reals.iter_mut().enumerate() {
            if integer[k] {
                *slot = ints[ii] as f64;
                ii += 1;
            } else {
                *slot = r[ri];
                ri += 1;
            }
        }
        rows.push((time, reals));
        Ok(())
    };
    sample(&mut cs, start)?;
    let (mut time, mut n) = (start, 0u64);
    while !(time > stop || isclose(time, stop)) {
        let mut next = start + (n + 1) as f64 * h;
        if next > stop && !isclose(next, stop) {
            next = stop;
        }
        apply(&mut cs, time)?;
        cs.do_step(time, next - time, true).map_err(|e| format!("doStep at {time}: {e}"))?;
        time = next;
        sample(&mut cs, time)?;
        if isclose(time, start + (n + 1) as f64 * h) {
            n += 1;
        }
    }
    cs.terminate().map_err(|e| format!("terminate: {e}"))?;

    let mut text = format!("time,{}\n", reference.names.join(","));
    for (t, v) in &rows {
        text.push_str(&format!("{t:?}"));
        for (k, x) in v.iter().enumerate() {
            if integer[k] {
                text.push_str(&format!(",{}", *x as i64));
            } else {
                text.push_str(&format!(",{x:?}"));
            }
        }
        text.push('\n');
    }
    std::fs::write(out, text).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(rows.len())
}

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [case_dir, out] = args.as_slice() else {
        eprintln!("usage: cross_check_fmi_rs CASE_DIR OUT.csv");
        std::process::exit(2);
    };
    match run(case_dir, out) {
        Ok(n) => println!("{n} rows written to {}", out.display()),
        Err(e) => {
            eprintln!("cross_check_fmi_rs: {e}");
            std::process::exit(1);
        }
    }
}
