//! FMUs (docs/fmi.md): `modelDescription.xml` is well formed and lists the variables with
//! the value references of the generated C; the C glue compiles with the strict flags for
//! FMI 3.0 and 2.0; the archive holds the sources and the binary; `wingc fmu` refuses what it
//! cannot export, and a missing C compiler leaves no file. (FMPy's validation and the
//! comparisons with `wingc simulate` are the pytest suite `tests/fmi`, run by `.ci/run`.)

mod common;

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;
use std::process::Command;
use wing_compiler::emit::fmi::{Causality, FmiVersion, FmuSources, FmuSpec, LatticeFmuSpec, LatticePlant, VarKind};
use wing_model::ReducedPlant;
use wing_report::fmu::{archive, deflections, input_descriptions, output_rows};
use wing_runtime::gait::GaitSystem;
use wing_runtime::reduce::{BasisKind, ReducedModel};

const R: usize = 8;

fn plant() -> (ReducedPlant, wing_runtime::reduce::PlantLift, wing_runtime::BilinearModel) {
    let m = wing_models::bilinear("triangular").expect("model");
    let sys = GaitSystem::new(&m).expect("system");
    let red = ReducedModel::new(&m, &sys, R, &BasisKind::Modal).expect("reduced");
    let lift = red.plant_lift(&m, None).expect("lift");
    (red.plant(&m, &[("v_y".into(), m.parts.v_y)]), lift, m)
}

fn spec<'a>(
    p: &'a ReducedPlant,
    lift: &wing_runtime::reduce::PlantLift,
    m: &wing_runtime::BilinearModel,
) -> FmuSpec<'a> {
    FmuSpec {
        plant: p,
        rows: output_rows(lift, m),
        input_descriptions: input_descriptions(&m.parts.geometry),
        schedule: None,
        default_experiment: (10.0, 1e-3),
        wingc_version: "test",
    }
}

/// The `#define WF_VR_<NAME> <n>u` values of the configuration header.
fn defines(config: &str) -> BTreeMap<String, u32> {
    config
        .lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            (w.next()? == "#define").then_some(())?;
            let name = w.next()?.strip_prefix("WF_VR_")?;
            Some((name.to_string(), w.next()?.trim_end_matches('u').parse().ok()?))
        })
        .collect()
}

#[test]
fn the_model_description_is_well_formed_and_lists_the_variables() {
    let (p, lift, m) = plant();
    let s = spec(&p, &lift, &m);
    let config = s.config_header();
    let vr = defines(&config);
    for version in [FmiVersion::Fmi3, FmiVersion::Fmi2] {
        let text = s.model_description(version);
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{version:?}: {e}\n{text}"));
        let root = doc.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some(version.attribute()));
        let token = if version == FmiVersion::Fmi3 { "instantiationToken" } else { "guid" };
        assert_eq!(root.attribute(token), Some(s.token().as_str()));
        assert!(config.contains(&format!("#define WF_TOKEN \"{}\"", s.token())));
        let tag = if version == FmiVersion::Fmi3 { "Float64" } else { "ScalarVariable" };
        let listed: Vec<(String, u32, String)> = doc
            .descendants()
            .filter(|n| n.has_tag_name(tag))
            .map(|n| {
                (
                    n.attribute("name").expect("name").to_string(),
                    n.attribute("valueReference").expect("vr").parse().expect("a number"),
                    n.attribute("causality").expect("causality").to_string(),
                )
            })
            .collect();
        let want = s.variables(version);
        assert_eq!(listed.len(), want.len());
        for (l, w) in listed.iter().zip(&want) {
            assert_eq!((&l.0, l.1, l.2.as_str()), (&w.name, w.vr, w.causality.attribute()));
        }
        // the value references are the C glue's
        let at = |name: &str| listed.iter().find(|l| l.0 == name).map(|l| l.1);
        assert_eq!(at("u_0"), Some(vr["U"]));
        assert_eq!(at("u_399"), Some(vr["U"] + 399));
        assert_eq!(at("v0"), Some(vr["V0"]));
        assert_eq!(at("stiffness_scale"), Some(vr["KSCALE"]));
        assert_eq!(at("v_y"), Some(vr["V"]));
        assert_eq!(at("y"), Some(vr["Y"]));
        assert_eq!(at("yaw"), Some(vr["ROWS"]));
        assert_eq!(at("z_left_tip"), Some(vr["ROWS"] + 6));
        assert_eq!(at("tunable_v_y"), Some(vr["TUN"]));
        let outputs: Vec<&str> = listed.iter().filter(|l| l.2 == "output").map(|l| l.0.as_str()).collect();
        assert_eq!(
            outputs,
            ["v_y", "y", "yaw", "roll", "pitch", "z_right_root", "z_right_tip", "z_left_root", "z_left_tip"]
        );
        let inputs = want.iter().filter(|v| v.causality == Causality::Input).count();
        assert_eq!(inputs, m.n_inputs());
        let states = want.iter().filter(|v| v.kind == VarKind::Derivative).count();
        match version {
            FmiVersion::Fmi3 => {
                assert_eq!(states, 2 * R + 2);
                assert_eq!(at("th_0"), Some(vr["TH"]));
                assert_eq!(at("thd_0"), Some(vr["THD"]));
                assert_eq!(at("der(th_0)"), Some(vr["DER"]));
                let ders = doc.descendants().filter(|n| n.has_tag_name("ContinuousStateDerivative")).count();
                assert_eq!(ders, 2 * R + 2);
                assert!(doc.descendants().any(|n| n.has_tag_name("ModelExchange")));
            }
            FmiVersion::Fmi2 => {
                assert_eq!(states, 0);
                // ModelStructure indices are 1-based positions of the outputs
                let idx: Vec<usize> = doc
                    .descendants()
                    .filter(|n| n.has_tag_name("Outputs"))
                    .flat_map(|n| n.children().filter(|c| c.has_tag_name("Unknown")))
                    .map(|c| c.attribute("index").expect("index").parse().expect("a number"))
                    .collect();
                let names: Vec<&str> = idx.iter().map(|&i| listed[i - 1].0.as_str()).collect();
                assert_eq!(names, outputs);
            }
        }
    }
}

fn gcc() -> bool {
    let found = Command::new("gcc").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "gcc not found but it is required");
    found
}

fn write_sources(s: &dyn FmuSources, version: FmiVersion, dir: &Path) {
    for f in s.files(version).iter().filter(|f| f.path.starts_with("sources/")) {
        std::fs::write(dir.join(&f.path["sources/".len()..]), &f.bytes).expect("write");
    }
}

#[test]
fn the_glue_compiles_with_strict_flags() {
    if !gcc() {
        return;
    }
    let (p, lift, m) = plant();
    let s = spec(&p, &lift, &m);
    for version in [FmiVersion::Fmi3, FmiVersion::Fmi2] {
        let dir = tempfile::tempdir().expect("tempdir");
        write_sources(&s, version, dir.path());
        let out = Command::new("gcc")
            .current_dir(dir.path())
            .args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-pedantic", "-shared", "-fPIC", "-I."])
            .arg(version.glue_file())
            .args(["-o", "fmu.so", "-lm"])
            .output()
            .expect("gcc runs");
        assert!(out.status.success(), "{version:?}:\n{}", String::from_utf8_lossy(&out.stderr));
        // every function of the standard is exported
        let nm = Command::new("nm").args(["-D", "--defined-only"]).arg(dir.path().join("fmu.so")).output();
        let nm = nm.ok().filter(|o| o.status.success());
        // CI sets WINGC_REQUIRE_GCC: there binutils' nm must run, not be skipped
        assert!(nm.is_some() || std::env::var_os("WINGC_REQUIRE_GCC").is_none(), "nm -D did not run");
        if let Some(nm) = nm {
            let syms = String::from_utf8_lossy(&nm.stdout).into_owned();
            let header = match version {
                FmiVersion::Fmi3 => include_str!("../compiler/src/emit/fmi/headers/fmi3Functions.h"),
                FmiVersion::Fmi2 => include_str!("../compiler/src/emit/fmi/headers/fmi2Functions.h"),
            };
            let prefix = if version == FmiVersion::Fmi3 { "FMI3_Export " } else { "FMI2_Export " };
            let mut n = 0;
            for line in header.lines().filter_map(|l| l.trim().strip_prefix(prefix)) {
                let name = line.split_whitespace().nth(1).expect("a name").trim_end_matches(';');
                assert!(syms.lines().any(|l| l.ends_with(&format!(" {name}"))), "{version:?}: {name} not exported");
                n += 1;
            }
            assert!(n > 30, "{n} functions");
        }
    }
}

#[test]
fn the_archive_holds_sources_and_binary() {
    let (p, lift, m) = plant();
    let s = spec(&p, &lift, &m);
    let files = s.files(FmiVersion::Fmi2);
    let bytes = archive(&files, Some(b"not really a binary"), FmiVersion::Fmi2, "triangular").expect("zip");
    // the same input gives the same archive (no time stamps)
    assert_eq!(bytes, archive(&files, Some(b"not really a binary"), FmiVersion::Fmi2, "triangular").expect("zip"));
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a zip");
    let mut names: Vec<String> =
        (0..zip.len()).map(|i| zip.by_index(i).expect("entry").name().expect("a name").to_string()).collect();
    names.sort();
    for want in [
        "modelDescription.xml",
        "binaries/linux64/triangular.so",
        "sources/wingc_fmi2.c",
        "sources/wingc_fmu_core.h",
        "sources/wingc_fmu_config.h",
        "sources/triangular_plant.h",
        "sources/fmi2Functions.h",
        "sources/LICENSE_fmi_headers.txt",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} missing from {names:?}");
    }
    let mut xml = String::new();
    zip.by_name("modelDescription.xml").expect("entry").read_to_string(&mut xml).expect("read");
    assert_eq!(xml, s.model_description(FmiVersion::Fmi2));
}

fn wingc(args: &[&str], cc: Option<&str>) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_wingc"));
    cmd.args(args);
    if let Some(cc) = cc {
        cmd.env("CC", cc);
    }
    cmd.output().expect("wingc runs")
}

/// The generated C header of a paper model (checked in, and fresh: tests/generated_fresh.rs).
fn header(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("generated").join(format!("{name}.h")))
        .expect("generated header")
}

/// The lattice FMU of a paper model, as `wingc fmu MODEL --plant bilinear|nonlinear` makes it.
fn lattice_spec<'a>(
    name: &'a str,
    plant: LatticePlant,
    header: &'a str,
    m: &'a wing_runtime::BilinearModel,
) -> LatticeFmuSpec<'a> {
    let g = &m.parts.geometry;
    LatticeFmuSpec {
        model: name,
        model_hash: wing_runtime::gait::result::model_hash_text(m.model_hash),
        plant,
        header,
        n_theta: m.n_theta(),
        n_masses: g.n_masses(),
        n_inputs: m.n_inputs(),
        free_axes: g.free_axis_list(),
        rotation_free: g.rotation_free,
        tunables: wing_models::tunable_names(name)
            .expect("names")
            .iter()
            .map(|n| n.to_string())
            .zip(wing_models::default_params(name).expect("defaults"))
            .collect(),
        deflections: deflections(g),
        input_descriptions: input_descriptions(g),
        schedule: None,
        default_experiment: (10.0, 1e-3),
        wingc_version: "test",
    }
}

#[test]
fn the_lattice_model_description_lists_the_variables_of_the_c_core() {
    for (name, plant) in [
        ("triangular", "bilinear"),
        ("high_aspect_single", "bilinear"),
        ("triangular", "nonlinear"),
        ("high_aspect_single", "nonlinear"),
    ] {
        let m = wing_models::bilinear(name).expect("model");
        let text = header(name);
        let kind = if plant == "bilinear" { LatticePlant::Bilinear } else { LatticePlant::Nonlinear };
        let s = lattice_spec(name, kind, &text, &m);
        let vr = defines(&s.config_header());
        let (nt, nr) = (m.n_theta() as u32, s.free_axes.len() as u32);
        for version in [FmiVersion::Fmi3, FmiVersion::Fmi2] {
            let xml = s.model_description(version);
            let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{name} {version:?}: {e}"));
            let tag = if version == FmiVersion::Fmi3 { "Float64" } else { "ScalarVariable" };
            let listed: Vec<(String, u32)> = doc
                .descendants()
                .filter(|n| n.has_tag_name(tag))
                .map(|n| {
                    let vr = n.attribute("valueReference").expect("vr").parse().expect("a number");
                    (n.attribute("name").expect("name").to_string(), vr)
                })
                .collect();
            let want = s.variables(version);
            assert_eq!(listed.len(), want.len());
            let at = |name: &str| listed.iter().find(|l| l.0 == name).map(|l| l.1);
            assert_eq!(at("u_0"), Some(vr["U"]));
            assert_eq!(at("v0"), Some(vr["V0"]));
            assert_eq!(at("stiffness_scale"), Some(vr["KSCALE"]));
            assert_eq!(at("tunable_v_y"), Some(vr["TUN"]));
            assert_eq!(at("tunable_k"), Some(vr["TUN"] + 1));
            let tunable = want.iter().find(|v| v.name == "tunable_k").expect("tunable_k");
            assert_eq!(tunable.causality, Causality::Parameter, "{name} {plant}");
            assert_eq!(at("v_y"), Some(vr["VEL"] + s.free_axes.iter().position(|&a| a == 1).expect("y") as u32));
            assert_eq!(at("y"), Some(vr["POS"] + s.free_axes.iter().position(|&a| a == 1).expect("y") as u32));
            assert_eq!(at("yaw"), s.rotation_free.then_some(vr["ORI"]));
            assert_eq!(at(&s.deflections[0].name), Some(vr["DEFL"]));
            // every value reference is below the end, and none is used twice
            let mut vrs: Vec<u32> = listed.iter().map(|l| l.1).collect();
            vrs.sort_unstable();
            vrs.dedup();
            assert_eq!(vrs.len(), listed.len(), "{name}: a value reference used twice");
            assert!(vrs.iter().all(|&v| v < vr["END"]));
            let states = want.iter().filter(|v| v.kind == VarKind::Derivative).count() as u32;
            if version == FmiVersion::Fmi3 {
                assert_eq!(states, 2 * nt + 2 * nr);
                assert_eq!(at(&format!("th_{}", nt - 1)), Some(vr["TH"] + nt - 1));
                assert_eq!(at("thd_0"), Some(vr["THD"]));
                assert_eq!(at("der(th_0)"), Some(vr["DER"]));
                assert_eq!(vr["END"], vr["DER"] + 2 * nt + 2 * nr);
            } else {
                assert_eq!(states, 0);
            }
        }
    }
}

#[test]
fn the_lattice_glue_compiles_with_strict_flags() {
    if !gcc() {
        return;
    }
    for (name, plant, versions) in [
        ("triangular", "bilinear", &[FmiVersion::Fmi3, FmiVersion::Fmi2][..]),
        ("high_aspect_single", "bilinear", &[FmiVersion::Fmi3][..]),
        ("triangular", "nonlinear", &[FmiVersion::Fmi3, FmiVersion::Fmi2][..]),
        ("high_aspect_single", "nonlinear", &[FmiVersion::Fmi3][..]),
    ] {
        let m = wing_models::bilinear(name).expect("model");
        let text = header(name);
        let kind = if plant == "bilinear" { LatticePlant::Bilinear } else { LatticePlant::Nonlinear };
        let s = lattice_spec(name, kind, &text, &m);
        for &version in versions {
            let dir = tempfile::tempdir().expect("tempdir");
            write_sources(&s, version, dir.path());
            let out = Command::new("gcc")
                .current_dir(dir.path())
                .args(["-std=c99", "-O0", "-Wall", "-Wextra", "-Werror", "-pedantic", "-fPIC", "-I.", "-c"])
                .arg(version.glue_file())
                .args(["-o", "fmu.o"])
                .output()
                .expect("gcc runs");
            assert!(out.status.success(), "{name} {plant} {version:?}:\n{}", String::from_utf8_lossy(&out.stderr));
        }
    }
}

#[test]
fn wingc_fmu_refuses_what_it_cannot_export() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("x.fmu");
    let o = out.to_str().expect("utf-8");
    // the reduced plant's options with a lattice plant: a usage error that says so
    for (plant, flag) in [("bilinear", "--modes"), ("nonlinear", "--omega")] {
        let value = if flag == "--modes" { "4" } else { "4.0" };
        let r = wingc(&["fmu", "high_aspect_single", "--plant", plant, flag, value, "--out", o], None);
        assert_eq!(r.status.code(), Some(2), "{plant}");
        assert!(String::from_utf8_lossy(&r.stderr).contains(&format!("{flag} belongs to the reduced plant")));
    }
    // a negative stiffness is refused before anything is written
    let r = wingc(&["fmu", "triangular", "--plant", "nonlinear", "--set", "k=-0.001", "--out", o], None);
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("negative stiffness"));
    assert!(!out.exists());
    // a lattice plant above the dense limit is refused before any work
    let fine = wing_models::source("triangular").expect("source").replace("param d = 0.01 [m]", "param d = 0.0025 [m]");
    let wing = dir.path().join("fine.wing");
    std::fs::write(&wing, fine).expect("write");
    for plant in ["bilinear", "nonlinear"] {
        let r = wingc(&["fmu", wing.to_str().expect("utf-8"), "--plant", plant, "--out", o], None);
        assert_eq!(r.status.code(), Some(1));
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains("6403 coordinates") && err.contains("--plant reduced"), "{err}");
        assert!(!out.exists());
    }
    let r = wingc(&["fmu", "high_aspect_single", "--out", o], None);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--modes R is required"));
    // no C compiler: exit 1, a hint, and no file
    let r =
        wingc(&["fmu", "high_aspect_single", "--modes", "4", "--basis", "modal", "--out", o], Some("/nonexistent/cc"));
    assert_eq!(r.status.code(), Some(1));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("cannot run the C compiler") && err.contains("--source-only"), "{err}");
    assert!(!out.exists());
    // --source-only needs none
    let r = wingc(
        &["fmu", "high_aspect_single", "--modes", "4", "--basis", "modal", "--source-only", "--out", o],
        Some("/nonexistent/cc"),
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.exists());
}

#[test]
fn a_schedule_s_own_names_are_not_trusted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = dir.path().join("s");
    let r = wingc(&[&common::SMALL_SCHEDULE[..], &[s.to_str().expect("utf-8")]].concat(), None);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let path = s.join("schedule.json");
    let original: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    let out = dir.path().join("a.fmu");
    let o = out.to_str().expect("utf-8");
    let fmu = |file: &serde_json::Value| {
        std::fs::write(&path, file.to_string()).expect("write");
        wingc(
            &[
                "fmu",
                "triangular",
                "--modes",
                "8",
                "--schedule",
                path.to_str().expect("utf-8"),
                "--source-only",
                "--out",
                o,
            ],
            None,
        )
    };
    // the header's file name is the model's, whatever the file says: an absolute path
    // would have been written outside the FMU's scratch directory
    let target = dir.path().join("elsewhere.h");
    let mut edited = original.clone();
    edited["header"] = serde_json::json!(target.to_str().expect("utf-8"));
    let r = fmu(&edited);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(!target.exists(), "nothing written where the file's `header` pointed");
    let archive = zip::ZipArchive::new(std::fs::File::open(&out).expect("fmu")).expect("zip");
    let names: Vec<String> = archive.file_names().filter_map(Result::ok).map(|n| n.into_owned()).collect();
    assert!(names.iter().any(|n| n == "sources/triangular_schedule.h"), "{names:?}");
    // another model's name or input count is refused, with the way out
    for (field, value) in [("model", serde_json::json!("other")), ("n_inputs", serde_json::json!(3))] {
        let mut edited = original.clone();
        edited[field] = value;
        let r = fmu(&edited);
        // refused as the schedule's model hash is (the file does not fit the request)
        assert_eq!(r.status.code(), Some(2), "{field}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains("make the schedule again"), "{field}: {err}");
    }
}
