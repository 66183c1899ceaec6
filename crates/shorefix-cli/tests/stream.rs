//! `locate` and `project` on points from `--input` (a file or a pipe): the
//! same bytes as the points given as arguments, in input order; bad lines
//! named by their line number (or `bad_input` results with `--keep-going`);
//! `-o FILE` written atomically (a failed run leaves no file).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn camera() -> String {
    root()
        .join("examples/cameras/gdynia.toml")
        .to_string_lossy()
        .into_owned()
}

/// Runs shorefix with `args`, `stdin` written to it from a thread (a closed
/// pipe on its side is no error here).
fn run(args: &[&str], stdin: Option<Vec<u8>>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_shorefix"))
        .current_dir(root())
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    let writer = stdin.map(|bytes| {
        let mut pipe = child.stdin.take().expect("stdin");
        std::thread::spawn(move || {
            let _ = pipe.write_all(&bytes);
        })
    });
    let out = child.wait_with_output().expect("waits");
    if let Some(w) = writer {
        w.join().expect("writer");
    }
    out
}

#[track_caller]
fn ok(out: &Output) -> &[u8] {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    &out.stdout
}

/// A one-line error (status 1) containing every `needle`; its stderr.
#[track_caller]
fn fails(out: &Output, needles: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{err:?} does not contain {n:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// `count` pixels as the strings given to the command: most in and around
/// the image (above and below the horizon), written in shortest round-trip
/// form, every seventh with more digits than an f64 holds (so that the two
/// parsers must round alike), a few negative and integer.
fn pixel_strings(count: usize) -> Vec<(String, String)> {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|i| {
            let u = -40.0 + 2000.0 * next();
            let v = -20.0 + 1120.0 * next();
            match i % 7 {
                0 => (format!("{u:.20}"), format!("{v:.19}")),
                1 => (format!("{}", u.round()), format!("{}", v.round())),
                _ => (format!("{u}"), format!("{v}")),
            }
        })
        .collect()
}

fn columns(points: &[(String, String)], sep: &str, end: &str) -> Vec<u8> {
    points
        .iter()
        .map(|(u, v)| format!("{u}{sep}{v}{end}"))
        .collect::<String>()
        .into_bytes()
}

/// Arguments, what goes to stdin, what the case is.
type Case<'a> = (Vec<String>, Option<Vec<u8>>, &'a str);

#[test]
fn twenty_thousand_points_from_a_file_or_a_pipe_give_the_bytes_of_the_arguments() {
    let points = pixel_strings(20_000);
    let dir = tempfile::tempdir().expect("tmp");
    let cam = camera();
    let mut argv: Vec<&str> = vec!["locate", &cam];
    for (u, v) in &points {
        argv.push(u);
        argv.push(v);
    }
    let file = dir.path().join("points.txt");
    std::fs::write(&file, columns(&points, " ", "\n")).expect("write");
    let file = file.to_string_lossy().into_owned();
    let crlf = dir.path().join("points-crlf.csv");
    std::fs::write(&crlf, columns(&points, ", ", "\r\n")).expect("write");
    let crlf = crlf.to_string_lossy().into_owned();
    let json_in: Vec<u8> = points
        .iter()
        .map(|(u, v)| format!("{{\"v\":{v},\"u\":{u}}}\n"))
        .collect::<String>()
        .into_bytes();

    for json in [false, true] {
        let mut a = argv.clone();
        if json {
            a.push("--json");
        }
        let want = run(&a, None);
        let want = ok(&want);
        // One line a point (and the header), in input order.
        let lines: Vec<&[u8]> = want.split(|&b| b == b'\n').collect();
        assert_eq!(lines.len(), points.len() + usize::from(!json) + 1);
        if json {
            for (line, (u, v)) in lines.iter().zip(&points) {
                let o: Value = serde_json::from_slice(line).expect("JSON");
                assert_eq!(o["u"].as_f64(), Some(u.parse::<f64>().unwrap()));
                assert_eq!(o["v"].as_f64(), Some(v.parse::<f64>().unwrap()));
            }
        }
        let with = |extra: &[&str]| {
            let mut v = vec!["locate", cam.as_str()];
            v.extend_from_slice(extra);
            if json {
                v.push("--json");
            }
            v.into_iter().map(str::to_owned).collect::<Vec<_>>()
        };
        let cases: Vec<Case> = vec![
            (with(&["--input", &file]), None, "file"),
            (
                with(&["--input", "-"]),
                Some(columns(&points, " ", "\n")),
                "pipe",
            ),
            (with(&["--input", &crlf]), None, "CRLF, commas"),
            (
                with(&["--input", "-", "--json-input"]),
                Some(json_in.clone()),
                "JSON lines",
            ),
        ];
        for (args, stdin, what) in cases {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let got = run(&args, stdin);
            assert!(
                ok(&got) == want,
                "{what}, json {json}: output differs from the arguments'"
            );
        }
    }
}

#[test]
fn project_reads_many_points_with_the_bytes_of_one_point_a_run() {
    let cam = camera();
    let points: Vec<(String, String, Option<String>)> = (0..40)
        .map(|i| {
            let lat = 54.53 + 0.0007 * f64::from(i);
            let lon = 18.56 + 0.00093 * f64::from(i);
            let h = (i % 3 == 0).then(|| format!("{}", 31.4 + 0.25 * f64::from(i)));
            (format!("{lat}"), format!("{lon}"), h)
        })
        .collect();
    for json in [false, true] {
        let flag: &[&str] = if json { &["--json"] } else { &[] };
        let mut want = Vec::new();
        for (k, (lat, lon, h)) in points.iter().enumerate() {
            let mut a = vec!["project", &cam, lat, lon];
            a.extend(h.as_deref());
            a.extend_from_slice(flag);
            let out = run(&a, None);
            let text = ok(&out);
            // One header for the whole table.
            let skip = if json || k == 0 {
                0
            } else {
                text.iter().position(|&b| b == b'\n').unwrap() + 1
            };
            want.extend_from_slice(&text[skip..]);
        }
        let input: String = points
            .iter()
            .map(|(lat, lon, h)| match h {
                Some(h) => format!("{lat} {lon} {h}\n"),
                None => format!("{lat},{lon}\n"),
            })
            .collect();
        let mut a = vec!["project", &cam, "--input", "-"];
        a.extend_from_slice(flag);
        let got = run(&a, Some(input.into_bytes()));
        assert_eq!(
            String::from_utf8_lossy(ok(&got)),
            String::from_utf8_lossy(&want)
        );
    }
}

/// Every bad line: one error line naming the input and the line, status 1;
/// with `-o FILE`, no file and no temporary left.
#[test]
fn a_bad_line_is_one_error_naming_its_line_and_leaves_no_output_file() {
    let cam = camera();
    let cases: &[(&str, &[u8], &[&str])] = &[
        (
            "truncated line",
            b"960 700\n960",
            &["line 2", "1 column, expected 2 (u v)"],
        ),
        (
            "not a number",
            b"960 700\n960 7x0\n",
            &["line 2", "column 2 (v)", "not a number", "\"7x0\""],
        ),
        (
            "three values",
            b"960 700 5\n",
            &["line 1", "3 columns, expected 2"],
        ),
        (
            "NaN",
            b"# comment\n\nNaN 700\n",
            &["line 3", "column 1 (u)", "not a finite number"],
        ),
        (
            "inf",
            b"960 -inf\n",
            &["line 1", "column 2 (v)", "not a finite number"],
        ),
        ("empty field", b"960,,700\n", &["line 1", "3 columns"]),
        (
            "not UTF-8",
            b"960 700\n96\xff0 700\n",
            &["line 2", "not UTF-8"],
        ),
    ];
    for (what, input, needles) in cases {
        let dir = tempfile::tempdir().expect("tmp");
        let out_file = dir.path().join("out.txt");
        let o = out_file.to_string_lossy().into_owned();
        for extra in [&[][..], &["--json"][..], &["-o", o.as_str()][..]] {
            let mut a = vec!["locate", &cam, "--input", "-"];
            a.extend_from_slice(extra);
            let out = run(&a, Some(input.to_vec()));
            let err = fails(&out, needles);
            assert!(err.starts_with("shorefix: stdin: line "), "{what}: {err}");
        }
        assert!(!out_file.exists(), "{what}: a half-written output");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{what}");
    }
    // JSON lines.
    let json_cases: &[(&[u8], &[&str])] = &[
        (
            b"{\"u\":960,\"v\":700}\n{\"u\":960,\"v\":",
            &["line 2", "EOF"],
        ),
        (b"{\"u\":960,\"v\":\"7\"}\n", &["line 1", "invalid type"]),
        (b"{\"u\":960}\n", &["line 1", "`v` missing"]),
        (b"{\"u\":960,\"v\":1e999}\n", &["line 1", "out of range"]),
        (
            b"{\"u\":960,\"v\":700,\"w\":1}\n",
            &["line 1", "unknown key `w`, expected `u`, `v`"],
        ),
        (b"{\"u\":960,\"v\":700,\"id\":\"a\"}\n", &["line 1", "--id"]),
        (
            b"{\"u\":960,\"v\":700,\"lat\":1}\n",
            &["line 1", "unknown key `lat`"],
        ),
        (
            b"{\"u\":960,\"v\":700,\"u\":1}\n",
            &["line 1", "duplicate field `u`"],
        ),
        (b"[960, 700]\n", &["line 1"]),
    ];
    for (input, needles) in json_cases {
        let out = run(
            &["locate", &cam, "--input", "-", "--json-input"],
            Some(input.to_vec()),
        );
        fails(&out, needles);
    }
    // project: a latitude out of range, on line 2 of a file.
    let dir = tempfile::tempdir().expect("tmp");
    let f = dir.path().join("p.txt");
    std::fs::write(&f, "54.54 18.59\n95 18.59 31.4\n").unwrap();
    let f = f.to_string_lossy().into_owned();
    let out = run(&["project", &cam, "--input", &f], None);
    let err = fails(
        &out,
        &["line 2", "column 1 (lat): must be in [-90, 90], got 95"],
    );
    assert!(err.contains(&f), "{err}");
}

#[test]
fn a_100_mb_line_is_refused_at_the_line_cap_without_being_read_whole() {
    let cam = camera();
    let mut input = b"960 700\n".to_vec();
    input.resize(100_000_000, b'7');
    let out = run(&["locate", &cam, "--input", "-", "--json"], Some(input));
    fails(&out, &["line 2", "longer than 64 KiB"]);
    // The first point's result came before.
    assert_eq!(out.stdout.iter().filter(|&&b| b == b'\n').count(), 1);
    // /dev/zero has no line end at all: the same error, not a run forever.
    let out = run(&["locate", &cam, "--input", "/dev/zero"], None);
    fails(&out, &["/dev/zero: line 1", "longer than 64 KiB"]);
    // With --keep-going: a bad_input line, and the next line is read.
    let mut input = vec![b'5'; 200_000];
    input.extend_from_slice(b"\n960 700\n");
    let out = run(
        &["locate", &cam, "--input", "-", "--json", "--keep-going"],
        Some(input),
    );
    let lines: Vec<Value> = ok(&out)
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_slice(l).expect("JSON"))
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["status"], "bad_input");
    assert_eq!(lines[0]["line"], 1);
    assert_eq!(lines[1]["status"], "ok");
}

#[test]
fn keep_going_writes_bad_input_lines_in_place_and_goes_on() {
    let cam = camera();
    let input = b"a 960 700\nb 960 x\n# note\nc 1 2 3\n\nd 960 10\n".to_vec();
    let out = run(
        &[
            "locate",
            &cam,
            "--input",
            "-",
            "--id",
            "--json",
            "--keep-going",
        ],
        Some(input.clone()),
    );
    let lines: Vec<Value> = ok(&out)
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_slice(l).expect("JSON"))
        .collect();
    let ids: Vec<&str> = lines.iter().map(|l| l["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["a", "b", "c", "d"]);
    let status: Vec<&str> = lines
        .iter()
        .map(|l| l["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["ok", "bad_input", "bad_input", "above_horizon"]);
    assert_eq!(lines[1]["line"], 2);
    assert_eq!(lines[2]["line"], 4);
    assert!(lines[1]["error"].as_str().unwrap().contains("column 3 (v)"));
    let keys: Vec<&String> = lines[1].as_object().unwrap().keys().collect();
    assert_eq!(keys, ["id", "line", "status", "error"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("2 bad input lines (the first: line 2)"),
        "{err}"
    );
    // The table: the id, dashes for u and v, the status, the line and error.
    let out = run(
        &["locate", &cam, "--input", "-", "--id", "--keep-going"],
        Some(input),
    );
    let text = String::from_utf8(ok(&out).to_vec()).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[0].starts_with("id "), "{text}");
    assert!(
        rows[2].starts_with("b ")
            && rows[2].contains(" - ")
            && rows[2].contains("bad_input      line 2: column 3 (v): not a number"),
        "{text}"
    );
}

#[test]
fn ids_pass_through_exactly_as_given() {
    let cam = camera();
    let input = "buoy\"7\" 960 700\nx\\y,960,700\n\u{e9}t\u{e9} 960 700\n";
    let out = run(
        &["locate", &cam, "--input", "-", "--id", "--json"],
        Some(input.as_bytes().to_vec()),
    );
    let ids: Vec<String> = ok(&out)
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| {
            let v: Value = serde_json::from_slice(l).expect("JSON");
            v["id"].as_str().expect("a string").to_owned()
        })
        .collect();
    assert_eq!(ids, ["buoy\"7\"", "x\\y", "\u{e9}t\u{e9}"]);
    // JSON input: a string id as given, an integer id as its digits.
    let input = b"{\"id\":\"a b\",\"u\":960,\"v\":700}\n{\"id\":12345678901234567890,\"u\":960,\"v\":700}\n";
    let out = run(
        &[
            "locate",
            &cam,
            "--input",
            "-",
            "--id",
            "--json-input",
            "--json",
        ],
        Some(input.to_vec()),
    );
    let text = String::from_utf8(ok(&out).to_vec()).unwrap();
    assert!(text.starts_with("{\"id\":\"a b\",\"u\":960.0,"), "{text}");
    assert!(
        text.contains("\n{\"id\":\"12345678901234567890\",\"u\":960.0,"),
        "{text}"
    );
    let out = run(
        &["locate", &cam, "--input", "-", "--id", "--json-input"],
        Some(b"{\"id\":1.5,\"u\":960,\"v\":700}\n".to_vec()),
    );
    fails(&out, &["line 1", "`id`: must be a string or an integer"]);
}

#[test]
fn an_empty_input_gives_no_results_and_status_0() {
    let cam = camera();
    for input in [&b""[..], b"\n\n# only a comment\r\n"] {
        let out = run(
            &["locate", &cam, "--input", "-", "--json"],
            Some(input.to_vec()),
        );
        assert!(ok(&out).is_empty());
        let out = run(&["locate", &cam, "--input", "-"], Some(input.to_vec()));
        let text = String::from_utf8(ok(&out).to_vec()).unwrap();
        assert_eq!(text.lines().count(), 1, "the header alone: {text}");
        assert!(out.stderr.is_empty());
    }
}

#[test]
fn output_file_holds_the_bytes_of_stdout_and_is_not_an_input() {
    let cam = camera();
    let dir = tempfile::tempdir().expect("tmp");
    let input = columns(&pixel_strings(3000), " ", "\n");
    let points = dir.path().join("pts.txt");
    std::fs::write(&points, &input).unwrap();
    let p = points.to_string_lossy().into_owned();
    let res = dir.path().join("res.jsonl");
    let r = res.to_string_lossy().into_owned();
    let stdout = run(&["locate", &cam, "--input", &p, "--json"], None);
    let dash = run(&["locate", &cam, "--input", &p, "--json", "-o", "-"], None);
    assert_eq!(ok(&dash), ok(&stdout));
    let file = run(&["locate", &cam, "--input", &p, "--json", "-o", &r], None);
    assert!(ok(&file).is_empty());
    assert_eq!(std::fs::read(&res).unwrap(), stdout.stdout);
    // The argument path writes -o too.
    let one = run(&["locate", &cam, "960", "700", "-o", &r], None);
    assert!(ok(&one).is_empty());
    assert!(std::fs::read_to_string(&res).unwrap().contains("ok"));
    // A bad line keeps the previous file as it was, and leaves no temporary.
    std::fs::write(&res, b"previous").unwrap();
    let bad = run(
        &["locate", &cam, "--input", "-", "-o", &r],
        Some(b"960 700\nx\n".to_vec()),
    );
    fails(&bad, &["line 2"]);
    assert_eq!(std::fs::read(&res).unwrap(), b"previous");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    // The input is never replaced.
    let same = run(&["locate", &cam, "--input", &p, "-o", &p], None);
    fails(&same, &["-o", "--input"]);
    assert_eq!(std::fs::read(&points).unwrap(), input);
}

#[test]
fn points_as_arguments_and_from_input_together_are_refused() {
    let cam = camera();
    let out = run(
        &["locate", &cam, "960", "700", "--input", "-"],
        Some(Vec::new()),
    );
    fails(&out, &["--input"]);
    let out = run(
        &["project", &cam, "54.54", "18.59", "--input", "-"],
        Some(Vec::new()),
    );
    fails(&out, &["--input"]);
    let out = run(&["locate", &cam, "--input", "missing-points.txt"], None);
    fails(&out, &["--input missing-points.txt"]);
    for flag in ["--id", "--json-input", "--keep-going"] {
        let out = run(&["locate", &cam, "960", "700", flag], None);
        fails(&out, &["--input"]);
    }
}

#[test]
fn a_closed_stdout_pipe_ends_the_run_quietly() {
    let cam = camera();
    let input = columns(&pixel_strings(200_000), " ", "\n");
    let mut child = Command::new(env!("CARGO_BIN_EXE_shorefix"))
        .args(["locate", &cam, "--input", "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    writer.join().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
