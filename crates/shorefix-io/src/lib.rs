//! # shorefix-io
//!
//! How shorefix reads and writes files (the rules for users are in
//! `docs/files.md`):
//!
//! - **Outputs** ([`Output`], [`write_file`]): a regular file (or a missing
//!   one) is replaced atomically — a temporary file in the target's own
//!   folder, fsynced, renamed over the target, the folder fsynced. A symlink is
//!   followed to its final file, which is replaced (the link stays a link); a
//!   dangling symlink is refused. A character device or a FIFO is written
//!   into directly, as `cp` does (no temporary, no rename). A directory, a
//!   socket or a block device is refused.
//! - **Temporaries** ([`Temporary`]): a random name
//!   `.<target name>.shorefix-<8 random characters>.tmp`, created with
//!   `O_CREAT | O_EXCL | O_NOFOLLOW` (a planted file or symlink at that name
//!   makes the creation fail and another name be tried, never followed), mode
//!   0600 until it is complete, and an exclusive `flock` held for as long as
//!   the writer lives. A registry of live temporaries lets the signal thread
//!   ([`install_signal_cleanup`], feature `signals`) remove them on SIGINT,
//!   SIGTERM and SIGHUP; a temporary left by SIGKILL or a crash is removed by
//!   the next writer in that folder, which removes only names of this
//!   pattern whose lock it can take (so never a live run's file).
//! - **Inputs** ([`read_capped`], [`read_text_capped`]): read whole under a
//!   size cap, through `Read::take(cap + 1)` so that pipes and devices
//!   (`/dev/zero`) are bounded too; the caps are the constants below.
//!
//! Errors ([`Error`]) are one line that starts with the path.

use std::ffi::OsStr;
use std::fmt;
use std::fs::{File, Metadata, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[cfg(unix)]
use std::os::unix::fs::{FileTypeExt, MetadataExt, OpenOptionsExt, PermissionsExt};

/// A file could not be read or written: one line naming the file and what is
/// wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error(pub String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Error {}

fn err(path: &Path, what: impl fmt::Display) -> Error {
    Error(format!("{}: {what}", path.display()))
}

// ---------------------------------------------------------------------------
// Input caps
// ---------------------------------------------------------------------------

/// One mebibyte, bytes.
const MIB: u64 = 1 << 20;

/// The largest camera file read, bytes (1 MiB). A camera file is a few
/// hundred bytes to a few kilobytes of TOML; lookup maps embed it whole in
/// their header.
pub const CAMERA_FILE_CAP: u64 = MIB;
/// The largest points file read, bytes (64 MiB): at about 45 bytes a line,
/// some 1.5 million control or horizon points, thousands of times more than
/// a survey or a traced horizon gives.
pub const POINTS_FILE_CAP: u64 = 64 * MIB;
/// The largest frame image read (PNG or JPEG), bytes (1 GiB): a 16-bit RGBA
/// 8K frame stored without compression is 265 MB.
pub const FRAME_CAP: u64 = 1024 * MIB;
/// The largest geoid grid read, bytes (2 GiB): PROJ's largest global grid,
/// EGM2008 at 1′ as GTX, is 933 MB.
pub const GEOID_GRID_CAP: u64 = 2048 * MIB;

/// A cap as people write it ("1 MiB", "2 GiB").
#[must_use]
pub fn cap_text(cap: u64) -> String {
    if cap >= 1024 * MIB && cap % (1024 * MIB) == 0 {
        format!("{} GiB", cap / (1024 * MIB))
    } else if cap >= MIB && cap % MIB == 0 {
        format!("{} MiB", cap / MIB)
    } else {
        format!("{cap} bytes")
    }
}

/// Reads the whole of `path` (`what` names it in errors: "camera file"), at
/// most `cap` bytes. Pipes, FIFOs and devices are read through
/// `take(cap + 1)`, so `/dev/zero` is an error after `cap + 1` bytes, not
/// the end of the memory; a regular file larger than `cap` is refused before
/// it is read.
pub fn read_capped(path: &Path, cap: u64, what: &str) -> Result<Vec<u8>, Error> {
    let too_big = || {
        err(
            path,
            format!("the {what} is larger than its limit of {}", cap_text(cap)),
        )
    };
    let file = File::open(path).map_err(|e| err(path, e))?;
    let meta = file.metadata().map_err(|e| err(path, e))?;
    if meta.is_dir() {
        return Err(err(path, format!("is a folder, not a {what}")));
    }
    // Room for the whole of a regular file (and the byte that shows it grew
    // past its length); a stream starts at 64 KiB.
    let mut want: u64 = 64 * 1024;
    if meta.is_file() {
        if meta.len() > cap {
            return Err(too_big());
        }
        want = meta.len() + 1;
    }
    let limit = cap + 1;
    let mut buf: Vec<u8> = Vec::new();
    let mut r = file.take(limit);
    loop {
        // Grow by doubling, never past cap + 1 bytes: a stream at the cap
        // costs the cap, not twice it.
        let next = want.max(2 * buf.len() as u64).min(limit) as usize;
        buf.try_reserve_exact(next - buf.len())
            .map_err(|_| err(path, format!("out of memory reading the {what}")))?;
        let room = (buf.capacity() - buf.len()) as u64;
        // read_to_end into exactly `room` bytes: it stops when they are
        // filled (the inner take ends) or at the end of the input.
        let n = (&mut r)
            .take(room)
            .read_to_end(&mut buf)
            .map_err(|e| err(path, e))? as u64;
        if buf.len() as u64 > cap {
            return Err(too_big());
        }
        if n < room || buf.len() as u64 >= limit {
            break;
        }
    }
    Ok(buf)
}

/// [`read_capped`] as UTF-8 text.
pub fn read_text_capped(path: &Path, cap: u64, what: &str) -> Result<String, Error> {
    let bytes = read_capped(path, cap, what)?;
    String::from_utf8(bytes).map_err(|e| {
        err(
            path,
            format!(
                "the {what} is not UTF-8 text (byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

// ---------------------------------------------------------------------------
// Same file
// ---------------------------------------------------------------------------

/// A file's identity: device and inode (the same through symlinks and hard
/// links), or on other systems its canonical path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileId(#[cfg(unix)] (u64, u64), #[cfg(not(unix))] PathBuf);

impl FileId {
    /// The identity of the file `path` names, following symlinks; `None` when
    /// there is none.
    #[must_use]
    pub fn of(path: &Path) -> Option<Self> {
        #[cfg(unix)]
        {
            std::fs::metadata(path)
                .ok()
                .map(|m| FileId((m.dev(), m.ino())))
        }
        #[cfg(not(unix))]
        {
            std::fs::canonicalize(path).ok().map(FileId)
        }
    }
}

/// Whether `a` and `b` are one existing file (device + inode).
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    matches!((FileId::of(a), FileId::of(b)), (Some(x), Some(y)) if x == y)
}

// ---------------------------------------------------------------------------
// Where an output goes
// ---------------------------------------------------------------------------

/// What writing to a path does ([`destination`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// Replace this regular file (or create it) atomically: the path itself,
    /// or the final file a symlink leads to.
    Replace(PathBuf),
    /// Write into this existing character device or FIFO directly.
    Direct(PathBuf),
}

fn kind_refusal(meta: &Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_dir() {
        return Some("is a folder, not a file: give a file name");
    }
    #[cfg(unix)]
    {
        if t.is_socket() {
            return Some("is a socket: not written to");
        }
        if t.is_block_device() {
            return Some("is a block device: not written to (write to a file and copy it)");
        }
    }
    None
}

fn is_direct(meta: &Metadata) -> bool {
    #[cfg(unix)]
    {
        let t = meta.file_type();
        t.is_char_device() || t.is_fifo()
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        false
    }
}

/// Decides what writing to `path` does (see the crate docs).
pub fn destination(path: &Path) -> Result<Destination, Error> {
    let link = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Ok(Destination::Replace(path.to_path_buf()))
        }
        Err(e) => return Err(err(path, e)),
    };
    let meta = if link.file_type().is_symlink() {
        match std::fs::metadata(path) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                let to = std::fs::read_link(path)
                    .map(|t| t.display().to_string())
                    .unwrap_or_default();
                return Err(err(
                    path,
                    format!(
                        "is a symlink to {to}, which does not exist: not written through (remove the link or create its target)"
                    ),
                ));
            }
            Err(e) => return Err(err(path, e)),
        }
    } else {
        link.clone()
    };
    if let Some(why) = kind_refusal(&meta) {
        return Err(err(path, why));
    }
    if is_direct(&meta) {
        return Ok(Destination::Direct(path.to_path_buf()));
    }
    if link.file_type().is_symlink() {
        let target = std::fs::canonicalize(path).map_err(|e| err(path, e))?;
        return Ok(Destination::Replace(target));
    }
    Ok(Destination::Replace(path.to_path_buf()))
}

/// Opens an existing device or FIFO for writing (blocks on a FIFO until a
/// reader opens it) and checks it is still one.
fn open_direct(path: &Path) -> Result<File, Error> {
    let mut o = OpenOptions::new();
    o.write(true);
    #[cfg(unix)]
    o.custom_flags(libc::O_NOCTTY | libc::O_CLOEXEC);
    let f = o.open(path).map_err(|e| err(path, e))?;
    let m = f.metadata().map_err(|e| err(path, e))?;
    if !is_direct(&m) {
        return Err(err(path, "changed while being opened: not written"));
    }
    Ok(f)
}

// ---------------------------------------------------------------------------
// Outputs
// ---------------------------------------------------------------------------

/// An output being written: [`Output::file`] is a seekable file to write
/// into, and [`Output::commit`] puts it in place. Dropped uncommitted, it
/// leaves the destination as it was and removes its temporary.
#[derive(Debug)]
pub struct Output {
    shown: PathBuf,
    kind: OutputKind,
}

#[derive(Debug)]
enum OutputKind {
    /// A temporary beside the target, renamed over it.
    Replace { tmp: Temporary, target: PathBuf },
    /// A device or FIFO, written from an unnamed spool file (EXR writers
    /// seek back; a FIFO cannot).
    Direct { device: File, spool: File },
}

impl Output {
    /// Starts writing `path` ([`destination`] says how). For a device or a
    /// FIFO the bytes go first to an unnamed temporary file in the system's
    /// temporary folder (gone with the process, whatever ends it) and are
    /// copied into the device by [`Output::commit`].
    pub fn create(path: &Path) -> Result<Self, Error> {
        let kind = match destination(path)? {
            Destination::Replace(target) => OutputKind::Replace {
                tmp: Temporary::beside(&target)?,
                target,
            },
            Destination::Direct(dev) => {
                let device = open_direct(&dev)?;
                let spool = tempfile::tempfile()
                    .map_err(|e| err(path, format!("cannot create a spool file: {e}")))?;
                OutputKind::Direct { device, spool }
            }
        };
        Ok(Self {
            shown: path.to_path_buf(),
            kind,
        })
    }

    /// The file to write into (seekable).
    #[must_use]
    pub fn file(&self) -> &File {
        match &self.kind {
            OutputKind::Replace { tmp, .. } => tmp.file(),
            OutputKind::Direct { spool, .. } => spool,
        }
    }

    /// [`Output::file`], mutably.
    pub fn file_mut(&mut self) -> &mut File {
        match &mut self.kind {
            OutputKind::Replace { tmp, .. } => tmp.file_mut(),
            OutputKind::Direct { spool, .. } => spool,
        }
    }

    /// Finishes: fsync, rename over the target, fsync of its folder; or, for
    /// a device or FIFO, copies what was written into it.
    pub fn commit(self) -> Result<(), Error> {
        let shown = self.shown;
        match self.kind {
            OutputKind::Replace { tmp, target } => tmp.persist(&target),
            OutputKind::Direct {
                mut device,
                mut spool,
            } => {
                spool.seek(SeekFrom::Start(0)).map_err(|e| err(&shown, e))?;
                io::copy(&mut spool, &mut device)
                    .and_then(|_| device.flush())
                    .map_err(|e| err(&shown, format!("writing: {e}")))
            }
        }
    }
}

/// Writes `bytes` to `path`: atomically for a file, directly into a device
/// or FIFO (see the crate docs).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    match destination(path)? {
        Destination::Replace(target) => {
            let mut tmp = Temporary::beside(&target)?;
            tmp.file_mut()
                .write_all(bytes)
                .map_err(|e| err(path, format!("writing: {e}")))?;
            tmp.persist(&target)
        }
        Destination::Direct(dev) => {
            let mut f = open_direct(&dev)?;
            f.write_all(bytes)
                .and_then(|()| f.flush())
                .map_err(|e| err(path, format!("writing: {e}")))
        }
    }
}

// ---------------------------------------------------------------------------
// Temporaries
// ---------------------------------------------------------------------------

/// What every temporary's name has between the target's name and the
/// random part.
const TAG: &str = ".shorefix-";
/// The random part's length.
const RANDOM_LEN: usize = 8;
/// Every temporary's name ends so.
const SUFFIX: &str = ".tmp";
/// The most of the target's name a temporary's name keeps, bytes (names are
/// at most 255 bytes).
const NAME_KEPT: usize = 200;

/// The live temporaries of this process: (key, path). Created, persisted
/// and removed under its lock, so the signal thread sees every one.
static LIVE: Mutex<Vec<(u64, PathBuf)>> = Mutex::new(Vec::new());
static NEXT_KEY: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn live() -> std::sync::MutexGuard<'static, Vec<(u64, PathBuf)>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A temporary file beside a target: created exclusively under a random
/// name, locked, registered for removal on signals; removed when dropped
/// unless persisted.
#[derive(Debug)]
pub struct Temporary {
    file: File,
    path: PathBuf,
    key: u64,
    /// Renamed into place: nothing to remove on drop.
    persisted: bool,
}

/// Whether `name` is one of our temporaries' names.
#[must_use]
pub fn is_temporary_name(name: &OsStr) -> bool {
    let Some(s) = name.to_str() else {
        return false;
    };
    let Some(rest) = s.strip_prefix('.').and_then(|r| r.strip_suffix(SUFFIX)) else {
        return false;
    };
    if rest.len() < TAG.len() + RANDOM_LEN {
        return false;
    }
    let (head, random) = rest.split_at(rest.len() - RANDOM_LEN);
    head.ends_with(TAG) && random.bytes().all(|b| b.is_ascii_alphanumeric())
}

fn folder_of(target: &Path) -> &Path {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Creates `path` as a new file: `O_CREAT | O_EXCL | O_NOFOLLOW`, mode 0600.
/// Fails (AlreadyExists) when anything is at `path`, a symlink included.
pub fn create_exclusive(path: &Path) -> io::Result<File> {
    let mut o = OpenOptions::new();
    o.read(true).write(true).create_new(true);
    #[cfg(unix)]
    o.mode(0o600)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC);
    o.open(path)
}

#[cfg(unix)]
fn try_lock(f: &File) -> io::Result<bool> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a file descriptor this File owns; no memory involved.
    let r = unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        return Ok(true);
    }
    let e = io::Error::last_os_error();
    if e.kind() == io::ErrorKind::WouldBlock {
        Ok(false)
    } else {
        Err(e)
    }
}

#[cfg(unix)]
fn same_inode(f: &File, path: &Path) -> bool {
    match (f.metadata(), std::fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Removes the temporaries of our naming in `dir` that no live process
/// holds: a name of the pattern, a regular file (not a symlink), whose
/// exclusive lock can be taken, still at that name. Returns how many were
/// removed. Errors are ignored (another writer's folder may not be ours to
/// clean).
// The count is for tests and reports; the removal is the point of a call.
#[allow(clippy::must_use_candidate)]
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    #[cfg(unix)]
    {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return 0;
        };
        let mut removed = 0;
        for entry in entries.flatten() {
            if !is_temporary_name(&entry.file_name()) {
                continue;
            }
            let path = entry.path();
            let mut o = OpenOptions::new();
            o.read(true)
                .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC);
            let Ok(f) = o.open(&path) else { continue };
            if !f.metadata().is_ok_and(|m| m.is_file()) {
                continue;
            }
            // Held by a live writer (here or in another process): keep it.
            if !matches!(try_lock(&f), Ok(true)) {
                continue;
            }
            if same_inode(&f, &path) && std::fs::remove_file(&path).is_ok() {
                removed += 1;
            }
        }
        removed
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        0
    }
}

impl Temporary {
    /// A new temporary in `target`'s folder, named after it. Removes stale
    /// temporaries of our naming in that folder first.
    pub fn beside(target: &Path) -> Result<Self, Error> {
        let dir = folder_of(target);
        let name = target
            .file_name()
            .ok_or_else(|| err(target, "not a file name"))?
            .to_string_lossy();
        let mut cut = name.len().min(NAME_KEPT);
        while !name.is_char_boundary(cut) {
            cut -= 1;
        }
        let prefix = format!(".{}{TAG}", &name[..cut]);
        remove_stale_temporaries(dir);
        let fail = |e: io::Error| {
            err(
                target,
                format!("cannot create a temporary file in its folder: {e}"),
            )
        };
        for _ in 0..16 {
            let mut reg = live();
            let made = tempfile::Builder::new()
                .prefix(&prefix)
                .suffix(SUFFIX)
                .rand_bytes(RANDOM_LEN)
                .make_in(dir, create_exclusive)
                .map_err(fail)?;
            let (file, path) = made.keep().map_err(|e| fail(e.error))?;
            #[cfg(unix)]
            {
                // Between the creation and the lock another run's stale
                // sweep may have taken the lock and removed the name: then
                // the name is not ours any more; take another.
                match try_lock(&file) {
                    Ok(true) if same_inode(&file, &path) => {}
                    Ok(true) => continue,
                    Ok(false) => {
                        let _ = std::fs::remove_file(&path);
                        continue;
                    }
                    Err(e) => {
                        let _ = std::fs::remove_file(&path);
                        return Err(fail(e));
                    }
                }
            }
            let key = NEXT_KEY.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            reg.push((key, path.clone()));
            return Ok(Self {
                file,
                path,
                key,
                persisted: false,
            });
        }
        Err(fail(io::Error::other("16 names tried")))
    }

    /// The open temporary file.
    #[must_use]
    pub fn file(&self) -> &File {
        &self.file
    }

    /// [`Temporary::file`], mutably.
    pub fn file_mut(&mut self) -> &mut File {
        &mut self.file
    }

    /// The temporary's path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Puts the temporary in place of `target`: the mode of the file it
    /// replaces (else rw-r--r--), fsync, rename, fsync of the folder.
    pub fn persist(mut self, target: &Path) -> Result<(), Error> {
        let io = |what: &str, e: io::Error| err(target, format!("{what}: {e}"));
        #[cfg(unix)]
        {
            let mode = std::fs::metadata(target)
                .map(|m| m.permissions().mode() & 0o7777)
                .unwrap_or(0o644);
            self.file
                .set_permissions(std::fs::Permissions::from_mode(mode))
                .map_err(|e| io("setting permissions", e))?;
        }
        self.file.sync_all().map_err(|e| io("fsync", e))?;
        {
            // Under the registry's lock: the signal thread removes either the
            // temporary before the rename or nothing.
            let mut reg = live();
            std::fs::rename(&self.path, target).map_err(|e| io("renaming into place", e))?;
            reg.retain(|(k, _)| *k != self.key);
            self.persisted = true;
        }
        // The rename is durable once the folder is (not possible everywhere,
        // and the file is complete either way).
        if let Ok(d) = File::open(folder_of(target)) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if self.persisted {
            return;
        }
        let mut reg = live();
        let _ = std::fs::remove_file(&self.path);
        reg.retain(|(k, _)| *k != self.key);
    }
}

/// Removes every live temporary of this process (what the signal thread
/// does before it exits). Keeps the registry locked afterwards when
/// `hold` is true, so that no new temporary is made before the exit.
#[cfg(all(unix, feature = "signals"))]
fn remove_live_temporaries(hold: bool) {
    let reg = live();
    for (_, p) in reg.iter() {
        let _ = std::fs::remove_file(p);
    }
    if hold {
        std::mem::forget(reg);
    }
}

/// Starts a thread that, on SIGINT, SIGTERM or SIGHUP, removes this
/// process's live temporaries and exits with status 128 + the signal's
/// number. A signal that was ignored when the process started (`nohup`, a
/// background job's SIGINT) stays ignored. Call once, early, from `main`.
#[cfg(all(unix, feature = "signals"))]
pub fn install_signal_cleanup() -> Result<(), Error> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let wanted: Vec<i32> = [SIGINT, SIGTERM, SIGHUP]
        .into_iter()
        .filter(|&s| !ignored_at_start(s))
        .collect();
    let mut signals = signal_hook::iterator::Signals::new(&wanted)
        .map_err(|e| Error(format!("signal handlers: {e}")))?;
    std::thread::Builder::new()
        .name("shorefix-signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                remove_live_temporaries(true);
                std::process::exit(128 + sig);
            }
        })
        .map_err(|e| Error(format!("signal thread: {e}")))?;
    Ok(())
}

/// Whether `sig`'s disposition is "ignore" now (inherited from the parent).
#[cfg(all(unix, feature = "signals"))]
fn ignored_at_start(sig: i32) -> bool {
    // SAFETY: a zeroed sigaction is a valid out-parameter; a null new action
    // only queries the current one.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(sig, std::ptr::null(), &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN
    }
}

#[cfg(test)]
mod tests;
