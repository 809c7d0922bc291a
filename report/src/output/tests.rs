//! Tests of the result-file writers: NPY headers and round trips, CSV, atomic writes.

use super::*;
use std::process::Command;

fn header_text(bytes: &[u8]) -> String {
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    String::from_utf8(bytes[10..10 + len].to_vec()).unwrap()
}

#[test]
fn npy_header_is_format_1_0_aligned() {
    for shape in [vec![], vec![5], vec![3, 4], vec![2, 3, 4], vec![1, 0]] {
        let n: usize = shape.iter().product();
        let data: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let b = npy_f64_bytes(&shape, &data).unwrap();
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let h = header_text(&b);
        assert_eq!((10 + h.len()) % 64, 0, "{h:?}");
        assert!(h.ends_with('\n'));
        assert!(h.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': ("), "{h:?}");
        assert_eq!(b.len(), 10 + h.len() + 8 * n);
    }
    assert!(header_text(&npy_f64_bytes(&[7], &[0.0; 7]).unwrap()).contains("'shape': (7,)"));
    assert!(header_text(&npy_f64_bytes(&[], &[1.5]).unwrap()).contains("'shape': ()"));
    assert!(header_text(&npy_f64_bytes(&[2, 3], &[0.0; 6]).unwrap()).contains("'shape': (2, 3)"));
}

#[test]
fn npy_round_trips_values_and_shape() {
    let data: Vec<f64> = (0..24).map(|i| (i as f64 - 7.3).powi(3) * 1e-7 + f64::EPSILON * i as f64).collect();
    let b = npy_f64_bytes(&[2, 3, 4], &data).unwrap();
    let a = parse_npy(&b).unwrap();
    assert_eq!(a.shape, vec![2, 3, 4]);
    assert_eq!(a.data, NpyData::F64(data.clone()));
    // Little-endian float64 right after the header, in C order.
    let first = 10 + header_text(&b).len();
    assert_eq!(&b[first..first + 8], &data[0].to_le_bytes());
    assert_eq!(&b[first + 8 * 5..first + 8 * 6], &data[5].to_le_bytes());

    let c: Vec<Complex64> = (0..6).map(|i| Complex64::new(i as f64, -0.5 * i as f64)).collect();
    let b = npy_c128_bytes(&[3, 2], &c).unwrap();
    assert!(header_text(&b).contains("'<c16'"));
    let a = parse_npy(&b).unwrap();
    assert_eq!(a.shape, vec![3, 2]);
    assert_eq!(a.data, NpyData::C128(c));
}

#[test]
fn npy_rejects_shape_mismatch_and_garbage() {
    assert!(matches!(npy_f64_bytes(&[2, 3], &[0.0; 5]), Err(OutputError::Data(_))));
    assert!(matches!(npy_f64_bytes(&[usize::MAX, 3], &[0.0; 5]), Err(OutputError::Data(_))));
    assert!(parse_npy(b"not an npy file").is_err());
    let mut b = npy_f64_bytes(&[4], &[1.0, 2.0, 3.0, 4.0]).unwrap();
    b.pop();
    assert!(parse_npy(&b).is_err(), "truncated data must be rejected");
}

#[test]
fn numpy_reads_what_we_write() {
    let has_numpy =
        Command::new("python3").args(["-c", "import numpy"]).output().map(|o| o.status.success()).unwrap_or(false);
    if !has_numpy {
        eprintln!("python3 with numpy not available: skipping the cross-check with numpy.load");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("a.npy");
    let c = dir.path().join("c.npy");
    let data: Vec<f64> = (0..12).map(|i| i as f64 * 0.25 - 1.0).collect();
    write_npy_f64(&f, &[3, 4], &data).unwrap();
    let cdata: Vec<Complex64> = (0..4).map(|i| Complex64::new(i as f64, 1.0 - i as f64)).collect();
    write_npy_c128(&c, &[4], &cdata).unwrap();
    let script = format!(
        "import numpy as np\n\
         a = np.load({f:?}); c = np.load({c:?})\n\
         assert a.shape == (3, 4) and a.dtype == np.float64, (a.shape, a.dtype)\n\
         assert (a == np.arange(12).reshape(3, 4) * 0.25 - 1.0).all()\n\
         assert c.dtype == np.complex128 and (c == np.arange(4) + 1j * (1 - np.arange(4))).all()\n\
         np.save({g:?}, np.arange(6.0).reshape(2, 3) / 3)\n",
        f = f.to_string_lossy(),
        c = c.to_string_lossy(),
        g = dir.path().join("g.npy").to_string_lossy(),
    );
    let out = Command::new("python3").args(["-c", &script]).output().unwrap();
    assert!(out.status.success(), "numpy check failed: {}", String::from_utf8_lossy(&out.stderr));
    let g = parse_npy(&fs::read(dir.path().join("g.npy")).unwrap()).unwrap();
    assert_eq!(g.shape, vec![2, 3]);
    assert_eq!(g.data, NpyData::F64((0..6).map(|i| i as f64 / 3.0).collect()));
}

#[test]
fn csv_has_header_and_round_trips() {
    let t = Table::new()
        .column("omega [rad/s]", vec![0.2, 1.0, 1e-7])
        .column("gamma", vec![1.0 / 3.0, f64::NAN, f64::INFINITY])
        .column("a,b", vec![-2.5e20, 0.0, -0.0]);
    let s = t.to_csv().unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], "omega [rad/s],gamma,\"a,b\"");
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[2], "1,NaN,0");
    for (r, line) in lines[1..].iter().enumerate() {
        for (c, field) in line.split(',').enumerate() {
            let v: f64 = match field {
                "NaN" => f64::NAN,
                "Inf" => f64::INFINITY,
                "-Inf" => f64::NEG_INFINITY,
                f => f.parse().unwrap(),
            };
            let want = t.columns()[c].1[r];
            assert!(v == want || (v.is_nan() && want.is_nan()), "{field} vs {want}");
        }
    }
    let bad = Table::new().column("a", vec![1.0]).column("b", vec![1.0, 2.0]);
    assert!(matches!(bad.to_csv(), Err(OutputError::Data(m)) if m.contains("'b'")));
}

#[test]
fn format_f64_round_trips() {
    for v in [0.1, 1.0 / 3.0, 1e-300, 123456.789, 9.99e14, 1e15, -4.2e-5, 5e-324, f64::MAX] {
        assert_eq!(format_f64(v).parse::<f64>().unwrap(), v, "{}", format_f64(v));
    }
    assert_eq!(format_f64(1e20), "1e20");
}

#[test]
fn output_dir_writes_atomically_and_records() {
    let tmp = tempfile::tempdir().unwrap();
    let mut out = OutputDir::create(tmp.path().join("run/one")).unwrap();
    let j = out.write_json("sub/result.json", &serde_json::json!({"gamma": 1.5, "w": [4.0, 8.0]})).unwrap();
    out.write_csv("curve.csv", &Table::new().column("x", vec![1.0, 2.0])).unwrap();
    out.write_npy("a.npy", &[2], &[1.0, 2.0]).unwrap();
    out.write_text("report.md", "# hi\n").unwrap();
    out.write_text("report.md", "# hello\n").unwrap();
    let text = fs::read_to_string(&j).unwrap();
    assert!(text.ends_with("}\n") && text.contains("\"gamma\": 1.5"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["w"][1], 8.0);
    assert_eq!(fs::read_to_string(out.path("report.md")).unwrap(), "# hello\n");
    let rel: Vec<String> = out.relative_files().iter().map(|p| p.to_string_lossy().into_owned()).collect();
    assert_eq!(rel, ["sub/result.json", "curve.csv", "a.npy", "report.md"]);
    // No temporary files are left behind.
    let names: Vec<String> =
        fs::read_dir(out.root()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

#[test]
fn files_an_earlier_run_left_and_this_one_did_not_write_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let mut earlier = OutputDir::create(tmp.path()).unwrap();
    for name in ["a.csv", "b.svg", "c.png", "mine.txt"] {
        earlier.write_text(name, "old\n").unwrap();
    }
    let mut out = OutputDir::create(tmp.path()).unwrap();
    out.write_text("a.csv", "new\n").unwrap();
    out.record(out.path("c.png"));
    out.remove_unwritten(&["a.csv", "b.svg", "c.png", "never.npy"]).unwrap();
    let mut names: Vec<String> =
        fs::read_dir(out.root()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    // b.svg was the earlier run's only; mine.txt is not a file this kind of run writes
    assert_eq!(names, ["a.csv", "c.png", "mine.txt"]);
    assert_eq!(fs::read_to_string(out.path("a.csv")).unwrap(), "new\n");
}

#[cfg(unix)]
#[test]
fn an_atomic_write_follows_a_link_and_keeps_the_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().unwrap();
    let real = tmp.path().join("model.wing");
    fs::write(&real, "old").unwrap();
    fs::set_permissions(&real, fs::Permissions::from_mode(0o640)).unwrap();
    let link = tmp.path().join("link.wing");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    write_atomic(&link, b"new").unwrap();
    assert!(fs::symlink_metadata(&link).unwrap().is_symlink(), "the link is kept");
    assert_eq!(fs::read_to_string(&real).unwrap(), "new", "the file it names is replaced");
    assert_eq!(fs::metadata(&real).unwrap().permissions().mode() & 0o777, 0o640);
}

#[test]
fn failed_write_leaves_old_file_intact() {
    let tmp = tempfile::tempdir().unwrap();
    let mut out = OutputDir::create(tmp.path()).unwrap();
    out.write_npy("a.npy", &[2], &[1.0, 2.0]).unwrap();
    let before = fs::read(out.path("a.npy")).unwrap();
    // A shape error is found before anything touches the disk.
    assert!(out.write_npy("a.npy", &[3], &[1.0, 2.0]).is_err());
    // A rename onto a directory fails after the temporary file was written.
    fs::create_dir(out.path("dir.json")).unwrap();
    assert!(matches!(out.write_json("dir.json", &1.0), Err(OutputError::Io { .. })));
    assert_eq!(fs::read(out.path("a.npy")).unwrap(), before);
    let leftovers: Vec<_> = fs::read_dir(out.root())
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    assert_eq!(out.files().len(), 1);
}
