use super::*;

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn temporary_names_are_random_of_our_pattern_without_the_pid() {
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("map.exr");
    let a = Temporary::beside(&target).expect("a");
    let b = Temporary::beside(&target).expect("b");
    assert_ne!(a.path(), b.path());
    for t in [&a, &b] {
        let name = t.path().file_name().expect("name");
        assert!(is_temporary_name(name), "{name:?}");
        let s = name.to_string_lossy();
        assert!(
            s.starts_with(".map.exr.shorefix-") && s.ends_with(".tmp"),
            "{s}"
        );
        assert!(!s.contains(&std::process::id().to_string()), "{s}");
        assert_eq!(t.path().parent(), Some(dir.path()));
    }
    for n in [
        ".map.exr.tmp123",
        ".map.exr.shorefix-abc.tmp",
        "map.exr",
        ".x.shorefix-ab/cdefg.tmp",
    ] {
        assert!(!is_temporary_name(OsStr::new(n)), "{n}");
    }
    drop((a, b));
    assert!(names(dir.path()).is_empty());
}

#[cfg(unix)]
#[test]
fn exclusive_creation_does_not_follow_a_planted_symlink() {
    let dir = tempfile::tempdir().expect("tempdir");
    let victim = dir.path().join("VICTIM");
    std::fs::write(&victim, "precious").expect("victim");
    let planted = dir.path().join(".out.toml.shorefix-AAAAAAAA.tmp");
    std::os::unix::fs::symlink(&victim, &planted).expect("symlink");
    let e = create_exclusive(&planted).expect_err("must not open through the link");
    assert_eq!(e.kind(), io::ErrorKind::AlreadyExists, "{e}");
    assert_eq!(std::fs::read_to_string(&victim).expect("read"), "precious");
    assert!(std::fs::symlink_metadata(&planted)
        .expect("link")
        .file_type()
        .is_symlink());
    // Nor does the stale sweep remove (or follow) a symlink of our pattern.
    assert_eq!(remove_stale_temporaries(dir.path()), 0);
    assert!(planted.symlink_metadata().is_ok());
    assert_eq!(std::fs::read_to_string(&victim).expect("read"), "precious");
}

#[cfg(unix)]
#[test]
fn the_stale_sweep_removes_unlocked_temporaries_only() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A live temporary (locked by this process through its own handle).
    let live_tmp = Temporary::beside(&dir.path().join("live.exr")).expect("live");
    assert!(live_tmp.path().exists());
    // A dead run's temporary: our pattern, nobody holds its lock.
    let stale = dir.path().join(".map.exr.shorefix-Zx81Qa0b.tmp");
    std::fs::write(&stale, "half a map").expect("stale");
    // Not ours: another program's temporary and a plain file.
    let other = dir.path().join(".map.exr.Zx81Qa.tmp");
    std::fs::write(&other, "x").expect("other");
    let plain = dir.path().join("notes.txt");
    std::fs::write(&plain, "x").expect("plain");
    // A FIFO of our pattern must not block the sweep.
    let fifo = dir.path().join(".f.shorefix-abcdefgh.tmp");
    let st = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(st.success());

    assert_eq!(remove_stale_temporaries(dir.path()), 1);
    assert!(!stale.exists());
    assert!(other.exists() && plain.exists() && fifo.symlink_metadata().is_ok());
    assert!(live_tmp.path().exists(), "a live temporary was removed");
    // A new temporary sweeps its folder too.
    std::fs::write(&stale, "again").expect("stale");
    let t = Temporary::beside(&dir.path().join("map.exr")).expect("t");
    assert!(!stale.exists());
    assert!(live_tmp.path().exists());
    drop(t);
}

#[test]
fn a_capped_read_refuses_a_stream_and_a_file_past_the_cap() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("f");
    std::fs::write(&p, vec![b'a'; 1000]).expect("write");
    assert_eq!(
        read_capped(&p, 1000, "thing").expect("at the cap").len(),
        1000
    );
    let e = read_capped(&p, 999, "thing").expect_err("past the cap");
    assert!(e.0.contains("thing") && e.0.contains("999 bytes"), "{e}");
    assert!(e.0.starts_with(&p.display().to_string()), "{e}");
    #[cfg(unix)]
    {
        let e = read_capped(Path::new("/dev/zero"), 3 * MIB, "camera file")
            .expect_err("an endless stream");
        assert_eq!(
            e.0,
            "/dev/zero: the camera file is larger than its limit of 3 MiB"
        );
    }
    let e = read_capped(dir.path(), 10, "camera file").expect_err("a folder");
    assert!(e.0.contains("folder"), "{e}");
    std::fs::write(&p, [0xff, 0xfe]).expect("write");
    assert!(read_text_capped(&p, 10, "camera file").is_err());
}

#[cfg(unix)]
#[test]
fn destinations_by_file_kind() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let missing = d.join("new.exr");
    assert_eq!(
        destination(&missing).expect("new"),
        Destination::Replace(missing.clone())
    );
    let e = destination(d).expect_err("a folder");
    assert!(e.0.contains("folder"), "{e}");
    let sock = d.join("sock");
    let _l = std::os::unix::net::UnixListener::bind(&sock).expect("bind");
    assert!(destination(&sock).expect_err("socket").0.contains("socket"));
    let fifo = d.join("fifo");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo")
        .success());
    assert_eq!(
        destination(&fifo).expect("fifo"),
        Destination::Direct(fifo.clone())
    );
    assert_eq!(
        destination(Path::new("/dev/full")).expect("char device"),
        Destination::Direct("/dev/full".into())
    );
    let dangling = d.join("dangling");
    std::os::unix::fs::symlink("nowhere.toml", &dangling).expect("symlink");
    let e = destination(&dangling).expect_err("dangling");
    assert!(
        e.0.contains("nowhere.toml") && e.0.contains("does not exist"),
        "{e}"
    );
    std::fs::create_dir(d.join("sub")).expect("sub");
    let real = d.join("sub/real.toml");
    std::fs::write(&real, "old").expect("real");
    let link = d.join("link.toml");
    std::os::unix::fs::symlink("sub/real.toml", &link).expect("symlink");
    assert_eq!(
        destination(&link).expect("link"),
        Destination::Replace(std::fs::canonicalize(&real).expect("canonical"))
    );
}

#[cfg(unix)]
#[test]
fn writing_through_a_symlink_replaces_its_target_and_keeps_the_link() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    std::fs::create_dir(d.join("sub")).expect("sub");
    let real = d.join("sub/real.toml");
    std::fs::write(&real, "old").expect("real");
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).expect("chmod");
    let link = d.join("link.toml");
    std::os::unix::fs::symlink("sub/real.toml", &link).expect("symlink");
    write_file(&link, b"new").expect("writes");
    assert!(link
        .symlink_metadata()
        .expect("link")
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&real).expect("read"), "new");
    let mode = std::fs::metadata(&real).expect("meta").permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
    assert_eq!(names(d), ["link.toml", "sub"]);
    assert_eq!(names(&d.join("sub")), ["real.toml"]);
}

#[test]
fn an_output_dropped_unfinished_leaves_the_old_file_and_no_temporary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("map.exr");
    std::fs::write(&p, "old").expect("old");
    let mut out = Output::create(&p).expect("create");
    out.file_mut().write_all(b"half").expect("write");
    drop(out);
    assert_eq!(std::fs::read_to_string(&p).expect("read"), "old");
    assert_eq!(names(dir.path()), ["map.exr"]);
    let mut out = Output::create(&p).expect("create");
    out.file_mut().write_all(b"whole").expect("write");
    out.commit().expect("commit");
    assert_eq!(std::fs::read_to_string(&p).expect("read"), "whole");
    assert_eq!(names(dir.path()), ["map.exr"]);
}

#[cfg(unix)]
#[test]
fn a_full_device_is_one_error_line_and_stays_a_device() {
    let full = Path::new("/dev/full");
    let is_char = || {
        std::fs::symlink_metadata(full)
            .map(|m| m.file_type().is_char_device())
            .unwrap_or(false)
    };
    if !is_char() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "/dev/full is not a character device"
        );
        eprintln!("skipped: /dev/full is not a character device here");
        return;
    }
    let e = write_file(full, b"bytes").expect_err("ENOSPC");
    assert!(e.0.starts_with("/dev/full: writing: "), "{e}");
    assert!(!e.0.contains('\n'));
    let mut out = Output::create(full).expect("opens");
    out.file_mut().write_all(&[7u8; 100_000]).expect("spooled");
    let e = out.commit().expect_err("ENOSPC");
    assert!(e.0.starts_with("/dev/full: writing: "), "{e}");
    assert!(is_char(), "/dev/full was replaced");
}

#[test]
fn same_file_through_hard_and_symbolic_links() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = dir.path().join("a.csv");
    std::fs::write(&a, "1").expect("a");
    let b = dir.path().join("b.csv");
    std::fs::write(&b, "1").expect("b");
    let hard = dir.path().join("hard.csv");
    std::fs::hard_link(&a, &hard).expect("hard link");
    assert!(same_file(&a, &hard));
    assert!(!same_file(&a, &b));
    assert!(!same_file(&a, &dir.path().join("missing")));
    #[cfg(unix)]
    {
        let soft = dir.path().join("soft.csv");
        std::os::unix::fs::symlink(&hard, &soft).expect("symlink");
        assert!(same_file(&soft, &a));
    }
}
