//! The atomic write every map writer goes through: `shorefix_io::Output`
//! (the project's one atomic-write helper) with an early write-back.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::LutError;

/// How often a map being written is pushed to the disk ([`write_atomic`]).
const WRITEBACK_EVERY: std::time::Duration = std::time::Duration::from_millis(100);

/// Runs `body` on a buffered, seekable file and puts it in place at `path`
/// ([`shorefix_io::Output`]: a random exclusive temporary beside the target
/// — beside the file a symlink names — fsynced and renamed over it, the
/// folder fsynced; a character device or FIFO written into from an unnamed
/// spool). On any error the temporary is removed and `path` is not touched.
pub(crate) fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut File>) -> Result<(), LutError>,
) -> Result<(), LutError> {
    let io = |e: shorefix_io::Error| LutError::Io(e.0);
    let mut out = shorefix_io::Output::create(path).map_err(io)?;
    // While the body writes, a second handle pushes what is written so far
    // to the disk every WRITEBACK_EVERY, so that the closing fsync finds
    // little left to do (its errors are the closing fsync's to report).
    let early = out.file().try_clone().ok();
    let (stop, stopped) = std::sync::mpsc::channel::<()>();
    let writeback = early.map(|f| {
        std::thread::spawn(move || {
            while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
                stopped.recv_timeout(WRITEBACK_EVERY)
            {
                let _ = f.sync_data();
            }
        })
    });
    let written = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, out.file_mut());
        body(&mut w)?;
        w.flush()
            .map_err(|e| LutError::Io(format!("{}: writing: {e}", path.display())))
    })();
    drop(stop);
    if let Some(t) = writeback {
        let _ = t.join();
    }
    written?;
    out.commit().map_err(io)
}
