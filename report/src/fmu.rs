//! FMUs of a reduced plant (docs/fmi.md): the output rows from the basis, the Linux binary
//! compiled from the FMU's own sources with the system C compiler, and the zip archive.
//! The FMU is built in memory and written atomically, so a failed compile leaves nothing.

use crate::error::ReportError;
use crate::output::write_atomic;
use crate::simulation::recorded_masses;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use wing_compiler::emit::fmi::{Deflection, FmiVersion, FmuFile, FmuSources, OutputRow};
use wing_runtime::reduce::PlantLift;
use wing_runtime::BilinearModel;

/// The output rows of a plant lift: yaw, roll, pitch (when the rotation is free), then the
/// recorded masses' deflections named as in `wingc simulate`'s time series.
pub fn output_rows(lift: &PlantLift, bil: &BilinearModel) -> Vec<OutputRow> {
    let mut rows = Vec::new();
    if let Some(o) = &lift.orientation {
        for (name, what, row) in [
            ("yaw", "yaw angle (about body z)", &o[0]),
            ("roll", "roll angle (about body y)", &o[1]),
            ("pitch", "pitch angle (about body x)", &o[2]),
        ] {
            rows.push(OutputRow {
                name: name.into(),
                description: format!("{what}, small-angle: the row of the basis"),
                unit: "rad",
                row: row.clone(),
            });
        }
    }
    let names = recorded_masses(&bil.parts.geometry, &lift.mass_ids);
    for (k, row) in lift.mass_rows.iter().enumerate() {
        let (name, description) = match names.get(k) {
            Some(m) => (
                m.column.clone(),
                format!(
                    "body-frame z displacement of mass {} ({} of wing {}, middle chordwise row)",
                    m.index, m.station, m.wing
                ),
            ),
            None => (format!("z_{}", lift.mass_ids[k]), format!("z displacement of mass {}", lift.mass_ids[k])),
        };
        rows.push(OutputRow { name, description, unit: "m", row: row.clone() });
    }
    rows
}

/// The deflection outputs of a bilinear FMU: the masses `wingc simulate` records, named as
/// in its time series.
pub fn deflections(geometry: &wing_model::geometry::Geometry) -> Vec<Deflection> {
    let ids = wing_runtime::simulate::default_recorded_masses(geometry);
    recorded_masses(geometry, &ids)
        .into_iter()
        .map(|m| Deflection {
            description: format!(
                "body-frame z displacement of mass {} ({} of wing {}, middle chordwise row)",
                m.index, m.station, m.wing
            ),
            name: m.column,
            index: m.index,
        })
        .collect()
}

/// The C compiler used for the binary: `$CC`, else `cc`.
pub fn c_compiler() -> String {
    std::env::var("CC").ok().filter(|c| !c.trim().is_empty()).unwrap_or_else(|| "cc".to_string())
}

/// A scratch directory removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    /// The directory `dir`, created, and removed when dropped or when the process is
    /// interrupted ([`crate::output::remove_temporaries`]).
    fn new(dir: PathBuf) -> Result<Scratch, ReportError> {
        crate::output::register_temporary(&dir);
        let scratch = Scratch(dir);
        std::fs::create_dir_all(&scratch.0)
            .map_err(|e| ReportError::Failed(format!("{}: {e}", scratch.0.display())))?;
        Ok(scratch)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
        crate::output::forget_temporary(&self.0);
    }
}

/// Compiles the FMU's sources into the Linux shared library (`-std=c99 -O2 -shared -fPIC`,
/// warnings on) with the compiler `cc`, and returns its bytes.
pub fn compile_binary(files: &[FmuFile], version: FmiVersion, cc: &str) -> Result<Vec<u8>, ReportError> {
    check_target(cc)?;
    let dir = std::env::temp_dir().join(format!(
        "wingc-fmu-{}-{}",
        std::process::id(),
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos())
    ));
    let scratch = Scratch::new(dir)?;
    for f in files.iter().filter(|f| f.path.starts_with("sources/")) {
        let path = scratch.0.join(&f.path["sources/".len()..]);
        std::fs::write(&path, &f.bytes).map_err(|e| ReportError::Failed(format!("{}: {e}", path.display())))?;
    }
    let lib = scratch.0.join("fmu.so");
    let out = Command::new(cc)
        .current_dir(&scratch.0)
        .args(["-std=c99", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-fvisibility=default", "-I."])
        .arg(version.glue_file())
        .arg("-o")
        .arg(&lib)
        .arg("-lm")
        .output()
        .map_err(|e| {
            ReportError::Failed(format!(
                "cannot run the C compiler `{cc}` ({e}): install one (gcc or clang), set CC to it, \
                 or pass --source-only for an FMU without a binary that the importer compiles"
            ))
        })?;
    if !out.status.success() {
        return Err(ReportError::Failed(format!(
            "the C compiler `{cc}` failed on the FMU's sources ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim_end()
        )));
    }
    std::fs::read(&lib).map_err(|e| ReportError::Failed(format!("{}: {e}", lib.display())))
}

/// Refuses a compiler that does not build for x86-64 Linux, the only platform folder the
/// archive files its binary under (`binaries/x86_64-linux`, `binaries/linux64`): a cross
/// compiler or another host would ship a binary under the wrong platform's name. A
/// compiler that cannot say (`-dumpmachine` unknown to it) is taken at its word.
fn check_target(cc: &str) -> Result<(), ReportError> {
    let Ok(out) = Command::new(cc).arg("-dumpmachine").output() else { return Ok(()) };
    let target = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if !out.status.success() || target.is_empty() {
        return Ok(());
    }
    if target.starts_with("x86_64") && target.contains("linux") {
        return Ok(());
    }
    Err(ReportError::Failed(format!(
        "the C compiler `{cc}` builds for `{target}`, but wingc files an FMU's binary as x86-64 Linux only; pass \
         --source-only and let the importer compile the sources on its platform"
    )))
}

/// The FMU archive of `files` and, when given, the Linux binary.
pub fn archive(
    files: &[FmuFile],
    binary: Option<&[u8]>,
    version: FmiVersion,
    identifier: &str,
) -> Result<Vec<u8>, ReportError> {
    use zip::write::SimpleFileOptions;
    let zip_err = |e: zip::result::ZipError| ReportError::Failed(format!("writing the FMU archive: {e}"));
    let io_err = |e: std::io::Error| ReportError::Failed(format!("writing the FMU archive: {e}"));
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    // a fixed time stamp: the same plant gives the same archive
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for f in files {
        zip.start_file(f.path.as_str(), options).map_err(zip_err)?;
        zip.write_all(&f.bytes).map_err(io_err)?;
    }
    if let Some(bin) = binary {
        zip.start_file(format!("{}/{identifier}.so", version.linux_binary_dir()), options).map_err(zip_err)?;
        zip.write_all(bin).map_err(io_err)?;
    }
    Ok(zip.finish().map_err(zip_err)?.into_inner())
}

/// Builds the FMU of `spec` (a reduced or a bilinear plant) for `version` (compiling the
/// binary unless `source_only`) and writes it to `out` atomically. Returns the archive's
/// file names.
pub fn write_fmu(
    spec: &dyn FmuSources,
    version: FmiVersion,
    source_only: bool,
    out: &Path,
) -> Result<Vec<String>, ReportError> {
    let files = spec.files(version);
    let binary = if source_only { None } else { Some(compile_binary(&files, version, &c_compiler())?) };
    let identifier = spec.model_identifier();
    let bytes = archive(&files, binary.as_deref(), version, &identifier)?;
    write_atomic(out, &bytes)?;
    let mut names: Vec<String> = files.into_iter().map(|f| f.path).collect();
    if binary.is_some() {
        names.push(format!("{}/{identifier}.so", version.linux_binary_dir()));
    }
    Ok(names)
}

/// What each actuator input is: the actuated joints in joint order.
pub fn input_descriptions(geometry: &wing_model::geometry::Geometry) -> Vec<String> {
    use wing_model::geometry::JointKind;
    geometry
        .joints
        .iter()
        .filter(|j| j.actuated)
        .enumerate()
        .map(|(a, j)| {
            let kind = match j.kind {
                JointKind::Root => "root",
                JointKind::Span => "spanwise",
                JointKind::Chord => "chordwise",
            };
            let wing = geometry.wings.get(j.wing).map_or("?", |w| w.name.as_str());
            format!("torque of actuator {a}: the {kind} joint at mass {} of wing {wing}", j.mass)
        })
        .collect()
}

/// Reads a `schedule.json` and checks that it was made for `bil` at `params`; returns it with
/// its C header rendered in double (the FMU computes in double).
pub fn read_schedule(
    path: &Path,
    bil: &BilinearModel,
    params: &[(String, f64)],
) -> Result<(crate::schedule::ScheduleFile, String), ReportError> {
    use wing_runtime::gait::result::model_hash_text;
    let text = wing_dsl::source_file::read_text(path, wing_dsl::source_file::MAX_RESULT_BYTES)
        .map_err(|e| ReportError::Invalid(format!("{}: {e}", path.display())))?;
    let mut file: crate::schedule::ScheduleFile = serde_json::from_str(&text)
        .map_err(|e| ReportError::Invalid(format!("{}: not a schedule.json of wingc: {e}", path.display())))?;
    let want = model_hash_text(bil.model_hash);
    if file.model_hash != want {
        return Err(ReportError::Invalid(format!(
            "{}: the schedule was made for model hash {}, this model is {want}: make the schedule again \
             with `wingc gait schedule`",
            path.display(),
            file.model_hash
        )));
    }
    for (name, value) in params {
        match file.tunables.get(name) {
            Some(v) if v.to_bits() == value.to_bits() => {}
            other => {
                return Err(ReportError::Invalid(format!(
                    "{}: the schedule was made with {name} = {}, this plant has {name} = {value}",
                    path.display(),
                    other.map_or_else(|| "nothing".to_string(), |v| v.to_string())
                )))
            }
        }
    }
    // the hash matched, but the other fields are the file's word: a hand-edited name
    // would reach C identifiers, and `header` file paths (an absolute one would be written
    // outside the FMU's scratch directory), so both come from the model instead
    if file.schedule.model != bil.parts.name || file.n_inputs != bil.n_inputs() {
        return Err(ReportError::Invalid(format!(
            "{}: the schedule names model `{}` with {} inputs, this model is `{}` with {}: make the \
             schedule again with `wingc gait schedule`",
            path.display(),
            file.schedule.model,
            file.n_inputs,
            bil.parts.name,
            bil.n_inputs()
        )));
    }
    file.header = wing_compiler::emit::c::schedule_file_name(&bil.parts.name);
    file.real = "double".into();
    let header = crate::schedule::header_text(&file, bil.model_hash)?;
    Ok((file, header))
}
