//! geardyn-gear: the inspection of a gear pair as GearDyn draws or reads it (docs/model.md §3.1),
//! and gear files (docs/measured-gears.md).
//!
//!     geardyn-gear inspect [--set A|B] [NAME=VALUE ...]           JSON report on stdout
//!     geardyn-gear write pinion|gear FILE [--set A|B] [NAME=VALUE ...]
//!
//! NAME=VALUE are the FMU's parameters by their variable names (docs/variables.md), e.g.
//! `seed=3 gear.grade=8 profile_model=paper gear.measured_file=my_gear.csv`.

use geardyn::maths;
use std::process::ExitCode;

use fmi_layer::{start_file, CoSimulation, VarType};
use geardyn::fmu::{inputs_from, parameters_from, start_values_for, GearDynFmu};
use geardyn::model::gear_flanks::{FlankFrame, GearFlanks};
use geardyn::model::inspection::{Element, GearInspection};
use geardyn::model::measured_gear::write_gear_file;
use geardyn::model::parameters::{enum_name, PROFILE_MODELS};
use geardyn::model::profile_deviation::{table_points, ProfileDeviations};
use geardyn::model::tolerances::FlankTolerances;
use geardyn::model::{Inputs, Parameters, Simulation};
use serde_json::{json, Value};

fn parameters(args: &[String]) -> Result<(Parameters, Inputs), String> {
    let table = GearDynFmu::table();
    let mut values = table.start_values();
    let mut lines = vec![];
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--set" {
            match it.next().map(String::as_str) {
                Some("A") => {}
                Some("B") => {
                    for (name, v) in start_values_for(&Parameters::set_b()) {
                        values.set(table.index(name), v);
                    }
                }
                other => return Err(format!("--set {}: allowed A or B", other.unwrap_or(""))),
            }
        } else if let Some((name, value)) = a.split_once('=') {
            let (name, value) = (name.trim(), value.trim());
            // An enumeration may be given by its item's name.
            let item = table.lookup(name).and_then(|i| match table.vars()[i].ty {
                VarType::Enumeration(t) => {
                    GearDynFmu::info().enum_types.iter().find(|e| e.name == t)?.items.iter().find(|it| it.0 == value)
                }
                _ => None,
            });
            lines.push(match item {
                Some(it) => format!("{name} = {}", it.1),
                None => format!("{name} = {value}"),
            });
        } else {
            return Err(format!("`{a}`: expected NAME=VALUE or --set A|B"));
        }
    }
    let parsed = start_file::parse(table, &lines.join("\n"), &|t| fmi_layer::enum_items::<GearDynFmu>(t))
        .map_err(|e| e.replace(start_file::FILE, "arguments"))?;
    for (i, v) in parsed {
        values.set(i, v);
    }
    Ok((parameters_from(&values).map_err(|e| e.to_string())?, inputs_from(&values)))
}

fn gear_report(ins: &GearInspection, frame: &FlankFrame, grade: u32, flanks: &GearFlanks, on: bool) -> Value {
    let tol = FlankTolerances::iso1328(grade, frame.module, frame.reference_diameter);
    let elements: Vec<Value> = Element::ALL
        .iter()
        .map(
            |&e| json!({"symbol": e.symbol(), "value": ins.value(e), "tolerance": e.tolerance(&tol), "class": ins.element_class(e, frame)}),
        )
        .collect();
    let n = geardyn::model::inspection::TRACE_POINTS;
    let u: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
    let cos = maths::cos(frame.pressure_angle);
    // Profile traces as a measuring machine plots them: each tooth's deviation less its position.
    let traces: Vec<Vec<f64>> = (0..flanks.teeth())
        .map(|k| u.iter().map(|&x| if on { flanks.deviation(k, x) - cos * ins.teeth[k].cumulative_pitch } else { 0.0 }).collect())
        .collect();
    json!({
        "frame": frame,
        "nominal_grade": grade,
        "class": ins.class(frame),
        "tolerances": tol,
        "elements": elements,
        "inspection": ins,
        "trace_u": u,
        "trace_roll_length": u.iter().map(|&x| frame.roll_length(x)).collect::<Vec<_>>(),
        "traces": traces,
    })
}

fn run(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("inspect") => {
            let (p, inputs) = parameters(&args[1..])?;
            let model = enum_name(&PROFILE_MODELS, p.profile_model);
            let sim = Simulation::with_inputs(p, inputs).map_err(|e| e.to_string())?;
            let (p, d) = (sim.parameters(), sim.profile_deviations());
            let report = json!({
                "seed": p.seed,
                "profile_model": model,
                "pinion": gear_report(&sim.inspection(true), &d.pinion_frame, p.pinion.grade, &d.pinion, d.enabled()),
                "gear": gear_report(&sim.inspection(false), &d.gear_frame, p.gear.grade, &d.gear, d.enabled()),
                "pair": {"kinematic_error": sim.kinematic_error(), "static_deflection": sim.static_deflection(), "brake_torque": inputs.brake_torque},
            });
            println!("{report}");
            Ok(())
        }
        Some("write") => {
            let which = args.get(1).map(String::as_str).ok_or("write: which gear (pinion or gear)?")?;
            let file = args.get(2).ok_or("write: the file to write")?;
            let (p, _) = parameters(&args[3..])?;
            let d = ProfileDeviations::new(&p).map_err(|e| e.to_string())?;
            let (flanks, frame) = match which {
                "pinion" => (&d.pinion, &d.pinion_frame),
                "gear" => (&d.gear, &d.gear_frame),
                other => return Err(format!("write {other}: pinion or gear")),
            };
            let model = enum_name(&PROFILE_MODELS, p.profile_model);
            let comment = format!("{which} of seed {} ({model}), {} teeth, module {} m", p.seed, frame.teeth, p.module);
            std::fs::write(file, write_gear_file(flanks, frame, table_points(p.roughness_points as usize), &comment))
                .map_err(|e| format!("{file}: {e}"))?;
            Ok(())
        }
        _ => Err("usage: geardyn-gear inspect|write ... (see the source's header)".into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("geardyn-gear: {e}");
            ExitCode::from(2)
        }
    }
}
