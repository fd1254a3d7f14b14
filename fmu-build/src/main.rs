//! Builds each model's release cdylib and packs `target/fmu/GearDyn.fmu` and the rig's
//! `Motor.fmu` and `Brake.fmu` (examples/rig): modelDescription.xml, binaries/<platform>/<id>.<ext>
//! and documentation/index.html, with GearDyn's set B start values beside them as
//! `target/fmu/GearDyn_setB.json`.
//! Run: cargo run --release -p fmu-build [-- --platforms linux64,win64,aarch64-linux,darwin64|all]
//! (default linux64, the fast build; a release packs all: platforms.rs, docs/platforms.md).
//!
//! A model crate is an rlib; its shared library is the same crate built with its `fmi-export`
//! feature as a cdylib (`cargo rustc --crate-type cdylib`), so that this tool can link all three
//! models' rlibs, for their model descriptions, without their C symbols clashing.
//!
//! `-- --case-fmu OUT.fmu --start-values FILE` packs the binary of target/fmu/GearDyn.fmu (built
//! before) as a case FMU: the file's `name = value` start values become the defaults of its
//! modelDescription.xml and ship as resources/start_values.txt, which the binary applies at
//! fmi2Instantiate (the cross-check tree, scripts/cross_check.py). `--resource FILE` (repeatable)
//! adds a file to the case FMU's resources/, e.g. a measured gear that a start value names
//! (`gear.measured_file = my_gear.csv`: relative names are looked up there). `--fmi3` packs the
//! case as an FMI 3.0 FMU (GearDyn3.fmu's description, the binaries under FMI 3.0's folders).
//!
//! Each model is packed twice from one binary, which exports both `fmi2*` and `fmi3*`:
//! `<Model>.fmu` (FMI 2.0) and `<Model>3.fmu` (FMI 3.0).

use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

mod platforms;
use platforms::Platform;

/// An element's attribute, as text.
fn attribute(e: &quick_xml::events::BytesStart, name: &str) -> Option<String> {
    e.attributes().flatten().find(|a| a.key.as_ref() == name.as_bytes()).map(|a| String::from_utf8_lossy(&a.value).into_owned())
}

/// Parses the XML and checks what an importer relies on, for either version. Returns the number
/// of variables.
fn check_model_description(xml: &str) -> Result<usize, String> {
    if xml.contains(r#"fmiVersion="3.0""#) {
        check_model_description_fmi3(xml)
    } else {
        check_model_description_fmi2(xml)
    }
}

/// FMI 3.0: one value-reference space for every variable, scalars and arrays; every output listed
/// in ModelStructure as an Output, and nothing else; every Dimension's value reference a
/// structural parameter.
fn check_model_description_fmi3(xml: &str) -> Result<usize, String> {
    let mut reader = Reader::from_str(xml);
    let (mut vrs, mut outputs, mut listed, mut structural, mut dims) =
        (HashSet::new(), HashSet::new(), HashSet::new(), HashSet::new(), vec![]);
    let (mut n, mut in_variables) = (0usize, false);
    loop {
        match reader.read_event().map_err(|e| format!("XML not well-formed at {}: {e}", reader.buffer_position()))? {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |name: &str| attribute(&e, name);
                match e.name().as_ref() {
                    b"ModelVariables" => in_variables = true,
                    b"Float64" | b"Int32" | b"UInt64" | b"Boolean" | b"String" | b"Enumeration" if in_variables => {
                        n += 1;
                        let name = attr("name").unwrap_or_default();
                        let vr = attr("valueReference").ok_or_else(|| format!("{name} has no valueReference"))?;
                        if !vrs.insert(vr.clone()) {
                            return Err(format!("value reference {vr} is used twice (again by {name})"));
                        }
                        match attr("causality").as_deref() {
                            Some("output") => {
                                outputs.insert(vr);
                            }
                            Some("structuralParameter") => {
                                structural.insert(vr);
                            }
                            _ => {}
                        }
                    }
                    b"Dimension" => {
                        if let Some(vr) = attr("valueReference") {
                            dims.push(vr);
                        }
                    }
                    b"Output" => {
                        listed.insert(attr("valueReference").ok_or("Output without valueReference")?);
                    }
                    _ => {}
                }
            }
            Event::End(e) if e.name().as_ref() == b"ModelVariables" => in_variables = false,
            _ => {}
        }
    }
    if outputs != listed {
        return Err(format!(
            "ModelStructure/Output differs from the outputs: {:?}",
            outputs.symmetric_difference(&listed).collect::<Vec<_>>()
        ));
    }
    if let Some(vr) = dims.iter().find(|vr| !structural.contains(*vr)) {
        return Err(format!("a Dimension refers to value reference {vr}, which is not a structural parameter"));
    }
    Ok(n)
}

fn check_model_description_fmi2(xml: &str) -> Result<usize, String> {
    let mut reader = Reader::from_str(xml);
    let (mut vrs, mut outputs, mut listed) = (HashSet::new(), Vec::new(), HashSet::new());
    let (mut index, mut in_outputs, mut current_type_key) = (0usize, false, None::<(String, String)>);
    loop {
        match reader.read_event().map_err(|e| format!("XML not well-formed at {}: {e}", reader.buffer_position()))? {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |name: &str| attribute(&e, name);
                match e.name().as_ref() {
                    b"ScalarVariable" => {
                        index += 1;
                        let vr = attr("valueReference").ok_or("ScalarVariable without valueReference")?;
                        let name = attr("name").unwrap_or_default();
                        current_type_key = Some((name, vr));
                        if attr("causality").as_deref() == Some("output") {
                            outputs.push(index);
                        }
                    }
                    b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration" if current_type_key.is_some() => {
                        let (name, vr) = current_type_key.take().unwrap();
                        // Enumerations share the Integer value-reference space.
                        let space = match e.name().as_ref() {
                            b"Enumeration" | b"Integer" => "Integer".to_string(),
                            t => String::from_utf8_lossy(t).into_owned(),
                        };
                        if !vrs.insert((space.clone(), vr.clone())) {
                            return Err(format!("value reference {vr} of {space} is used twice (again by {name})"));
                        }
                    }
                    b"Outputs" => in_outputs = true,
                    b"Unknown" if in_outputs => {
                        listed.insert(attr("index").ok_or("Unknown without index")?.parse::<usize>().map_err(|e| e.to_string())?);
                    }
                    _ => {}
                }
            }
            Event::End(e) if e.name().as_ref() == b"Outputs" => in_outputs = false,
            _ => {}
        }
    }
    for i in &outputs {
        if !listed.contains(i) {
            return Err(format!("output variable {i} is not listed in ModelStructure/Outputs"));
        }
    }
    if listed.len() != outputs.len() {
        return Err("ModelStructure/Outputs lists a variable that is not an output".into());
    }
    Ok(index)
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// One FMU this tool packs.
struct Model {
    identifier: &'static str,
    package: &'static str,
    model_description: fn() -> String,
    /// The FMI 3.0 description: the same binary packed as `<identifier>3.fmu`.
    model_description_fmi3: fn() -> String,
    documentation: fn() -> String,
}

const MODELS: &[Model] = &[
    Model {
        identifier: "GearDyn",
        package: "geardyn",
        model_description: geardyn::fmu::model_description,
        model_description_fmi3: geardyn::fmu::model_description_fmi3,
        documentation: geardyn::fmu::documentation,
    },
    Model {
        identifier: "Motor",
        package: "rig-motor",
        model_description: rig_motor::model_description,
        model_description_fmi3: rig_motor::model_description_fmi3,
        documentation: rig_motor::documentation,
    },
    Model {
        identifier: "Brake",
        package: "rig-brake",
        model_description: rig_brake::model_description,
        model_description_fmi3: rig_brake::model_description_fmi3,
        documentation: rig_brake::documentation,
    },
];

/// Builds a model's release cdylib with its C exports for each platform: (folder/file, bytes).
fn build_binaries(m: &Model, platforms: &[Platform]) -> Result<Vec<(String, Vec<u8>)>, String> {
    platforms
        .iter()
        .map(|&p| {
            eprintln!("fmu-build: building the release cdylib of {} for {}", m.identifier, p.folder());
            let started = std::time::Instant::now();
            let bytes = platforms::build(&root(), &target_dir(), m.package, m.identifier, p)?;
            eprintln!(
                "fmu-build: {} for {}: {:.2} MB, built in {:.0} s",
                m.identifier,
                p.folder(),
                bytes.len() as f64 * 1e-6,
                started.elapsed().as_secs_f64()
            );
            Ok((format!("{}/{}", p.folder(), p.library(m.identifier)), bytes))
        })
        .collect()
}

/// The same binaries under FMI 3.0's folder names.
fn fmi3_binaries(binaries: &[(String, Vec<u8>)]) -> Vec<(String, Vec<u8>)> {
    let mut out = vec![];
    for (name, bytes) in binaries {
        let (folder, file) = name.split_once('/').expect("folder/file");
        let platform = Platform::of_folder(folder).expect("a known platform folder");
        out.extend(platform.folders_fmi3().iter().map(|f| (format!("{f}/{file}"), bytes.clone())));
    }
    out
}

fn target_dir() -> PathBuf {
    std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"))
}

/// Writes an FMU archive: the XML (checked first), the binary, the documentation and, for a case
/// FMU, its start values and other files as resources.
fn pack(
    m: &Model,
    path: &Path,
    xml: &str,
    binaries: &[(String, Vec<u8>)],
    start_values: Option<&str>,
    resources: &[(String, Vec<u8>)],
) -> Result<usize, String> {
    let n = check_model_description(xml)?;
    let docs = (m.documentation)();
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    entries.extend(binaries.iter().map(|(name, bytes)| (format!("binaries/{name}"), bytes.as_slice())));
    entries.push(("documentation/index.html".into(), docs.as_bytes()));
    if let Some(text) = start_values {
        entries.push((format!("resources/{}", geardyn::fmi_layer::start_file::FILE), text.as_bytes()));
    }
    entries.extend(resources.iter().map(|(name, data)| (format!("resources/{name}"), data.as_slice())));
    write_zip(path, &entries)?;
    Ok(n)
}

/// A zip archive of the entries, deflated; archives inside (FMUs in an SSP) are stored, not
/// compressed twice.
fn write_zip(path: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    for (name, data) in entries {
        let o = if name.ends_with(".fmu") { opts.compression_method(zip::CompressionMethod::Stored) } else { opts };
        zip.start_file(name.as_str(), o).map_err(|e| e.to_string())?;
        zip.write_all(data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

fn run(platforms: &[Platform]) -> Result<PathBuf, String> {
    let xml = geardyn::fmu::model_description();
    for (xml, file) in [(xml, "modelDescription.xml"), (geardyn::fmu::model_description_fmi3(), "fmi3/modelDescription.xml")] {
        let checked_in = root().join("modelDescription").join(file);
        if std::fs::read_to_string(&checked_in).ok().as_deref() != Some(xml.as_str()) {
            eprintln!(
                "fmu-build: warning: {} differs from the variable table; regenerate it (and docs/variables.md) with `cargo run -p fmu-build -- --write-model-description`",
                checked_in.display()
            );
        }
    }
    let out_dir = target_dir().join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    for m in MODELS {
        let binaries = build_binaries(m, platforms)?;
        let fmu_path = out_dir.join(format!("{}.fmu", m.identifier));
        let n = pack(m, &fmu_path, &(m.model_description)(), &binaries, None, &[])?;
        let size = std::fs::metadata(&fmu_path).map(|m| m.len()).unwrap_or(0);
        let each: Vec<String> = binaries.iter().map(|(name, b)| format!("{name} {:.2} MB", b.len() as f64 * 1e-6)).collect();
        eprintln!("fmu-build: {n} variables; wrote {} ({:.2} MB: {})", fmu_path.display(), size as f64 * 1e-6, each.join(", "));
        // The same library exports fmi3*: only the description differs.
        let fmu3_path = out_dir.join(format!("{}3.fmu", m.identifier));
        let n3 = pack(m, &fmu3_path, &(m.model_description_fmi3)(), &fmi3_binaries(&binaries), None, &[])?;
        eprintln!("fmu-build: {n3} variables (FMI 3.0); wrote {}", fmu3_path.display());
    }
    let set_b = out_dir.join("GearDyn_setB.json");
    std::fs::write(&set_b, geardyn::fmu::set_b_json()).map_err(|e| e.to_string())?;
    eprintln!("fmu-build: wrote {}", set_b.display());
    let ssp = pack_rig(&out_dir)?;
    eprintln!("fmu-build: wrote {}", ssp.display());
    Ok(out_dir.join("GearDyn.fmu"))
}

/// The test rig as an SSP (examples/rig/rig.ssp): examples/rig/SystemStructure.ssd with Motor.fmu,
/// Brake.fmu and GearDyn_rig.fmu (GearDyn with the rig's start inputs) as its resources.
fn pack_rig(out_dir: &Path) -> Result<PathBuf, String> {
    let rig = root().join("examples").join("rig");
    let gearbox = out_dir.join("GearDyn_rig.fmu");
    case_fmu(&gearbox, &rig.join("GearDyn_rig_start_values.txt"), &[], false)?;
    // The rig's gearbox as an FMI 3.0 FMU too, for the FMI 3.0 container (geardyn.rig).
    case_fmu(&out_dir.join("GearDyn3_rig.fmu"), &rig.join("GearDyn_rig_start_values.txt"), &[], true)?;
    let ssd = std::fs::read(rig.join("SystemStructure.ssd")).map_err(|e| format!("SystemStructure.ssd: {e}"))?;
    let path = rig.join("rig.ssp");
    let fmus: Vec<(&str, Vec<u8>)> = ["Motor.fmu", "Brake.fmu", "GearDyn_rig.fmu"]
        .into_iter()
        .map(|name| std::fs::read(out_dir.join(name)).map(|b| (name, b)).map_err(|e| format!("{name}: {e}")))
        .collect::<Result<_, _>>()?;
    let mut entries: Vec<(String, &[u8])> = vec![("SystemStructure.ssd".to_string(), ssd.as_slice())];
    entries.extend(fmus.iter().map(|(name, b)| (format!("resources/{name}"), b.as_slice())));
    write_zip(&path, &entries)?;
    Ok(path)
}

/// A case FMU: the same binary with other start values (see the module comment); with `fmi3`, an
/// FMI 3.0 FMU (its description and binary folders), else FMI 2.0.
fn case_fmu(out: &Path, start_values: &Path, resource_files: &[PathBuf], fmi3: bool) -> Result<PathBuf, String> {
    use geardyn::fmi_layer::{start_file, CoSimulation};
    use geardyn::fmu::GearDynFmu;
    let text = std::fs::read_to_string(start_values).map_err(|e| format!("{}: {e}", start_values.display()))?;
    let table = GearDynFmu::table();
    let parsed = start_file::parse(table, &text, &|t| geardyn::fmi_layer::enum_items::<GearDynFmu>(t))?;
    let pairs: Vec<(&str, geardyn::fmi_layer::Value)> = parsed.into_iter().map(|(i, v)| (table.vars()[i].name, v)).collect();
    let xml = if fmi3 {
        geardyn::fmi_layer::fmi3::model_description_with::<GearDynFmu>(&pairs)?
    } else {
        geardyn::fmi_layer::fmi2::model_description_with::<GearDynFmu>(&pairs)?
    };
    // The very binaries of GearDyn.fmu, every platform's, so every case runs the code the main
    // FMU ships.
    let main = target_dir().join("fmu").join("GearDyn.fmu");
    let archive = std::fs::File::open(&main).map_err(|e| format!("{}: {e} (run fmu-build first)", main.display()))?;
    let mut zip = zip::ZipArchive::new(archive).map_err(|e| format!("{}: {e}", main.display()))?;
    let names: Vec<String> = zip.file_names().filter(|n| n.starts_with("binaries/") && !n.ends_with('/')).map(String::from).collect();
    let mut binaries = Vec::new();
    for name in names {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut zip.by_name(&name).map_err(|e| e.to_string())?, &mut bytes).map_err(|e| e.to_string())?;
        binaries.push((name["binaries/".len()..].to_string(), bytes));
    }
    binaries.sort();
    if fmi3 {
        binaries = fmi3_binaries(&binaries);
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let mut resources = vec![];
    for file in resource_files {
        let name = file.file_name().and_then(|n| n.to_str()).ok_or_else(|| format!("{}: not a file name", file.display()))?;
        if name == start_file::FILE {
            return Err(format!("--resource {}: {name} is the case's own start file", file.display()));
        }
        resources.push((name.to_string(), std::fs::read(file).map_err(|e| format!("--resource {}: {e}", file.display()))?));
    }
    pack(&MODELS[0], out, &xml, &binaries, Some(&start_file::render(&pairs)), &resources)?;
    Ok(out.to_path_buf())
}

fn main() {
    if std::env::args().any(|a| a == "--write-model-description") {
        let root = root();
        let xml = geardyn::fmu::model_description();
        if let Err(e) = check_model_description(&xml) {
            eprintln!("fmu-build: {e}");
            std::process::exit(1);
        }
        let xml3 = geardyn::fmu::model_description_fmi3();
        if let Err(e) = check_model_description(&xml3) {
            eprintln!("fmu-build: FMI 3.0: {e}");
            std::process::exit(1);
        }
        std::fs::write(root.join("modelDescription/modelDescription.xml"), xml).expect("write modelDescription.xml");
        std::fs::create_dir_all(root.join("modelDescription/fmi3")).expect("create modelDescription/fmi3");
        std::fs::write(root.join("modelDescription/fmi3/modelDescription.xml"), xml3).expect("write fmi3/modelDescription.xml");
        std::fs::write(root.join("docs/variables.md"), geardyn::fmu::variables_markdown()).expect("write docs/variables.md");
        eprintln!(
            "fmu-build: wrote modelDescription/modelDescription.xml, modelDescription/fmi3/modelDescription.xml and docs/variables.md"
        );
        return;
    }
    let args: Vec<String> = std::env::args().collect();
    let arg = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).map(PathBuf::from);
    let result = match (arg("--case-fmu"), arg("--start-values")) {
        (Some(out), Some(sv)) => {
            let resources: Vec<PathBuf> = args.windows(2).filter(|w| w[0] == "--resource").map(|w| PathBuf::from(&w[1])).collect();
            case_fmu(&out, &sv, &resources, args.iter().any(|a| a == "--fmi3"))
        }
        (None, None) => match arg("--platforms") {
            Some(list) => Platform::parse(&list.to_string_lossy()).and_then(|p| run(&p)),
            None => run(&[Platform::Linux64]),
        },
        _ => Err("--case-fmu OUT.fmu and --start-values FILE go together".into()),
    };
    match result {
        Ok(p) => println!("{}", p.display()),
        Err(e) => {
            eprintln!("fmu-build: {e}");
            std::process::exit(1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::check_model_description;

    #[test]
    fn the_generated_xml_passes_the_checks() {
        assert!(check_model_description(&geardyn::fmu::model_description()).unwrap() > 60);
    }

    #[test]
    fn duplicate_value_references_and_unlisted_outputs_are_caught() {
        let xml = geardyn::fmu::model_description();
        let dup = xml.replacen(r#"valueReference="2""#, r#"valueReference="1""#, 1);
        assert!(check_model_description(&dup).unwrap_err().contains("used twice"));
        let first_output = xml.find(r#"<Unknown index="#).unwrap();
        let end = first_output + xml[first_output..].find("/>").unwrap() + 2;
        let unlisted = format!("{}{}", &xml[..first_output], &xml[end..]);
        assert!(check_model_description(&unlisted).unwrap_err().contains("not listed"));
        assert!(check_model_description("<a><b></a>").is_err());
    }
}
