//! Bad input lines, counted by kind and skipped.

/// Why an input line was skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BadKind {
    /// Not the expected shape: no receive time, a non-number where a number
    /// belongs, characters outside the sentence's alphabet, a field out of
    /// its range.
    Malformed,
    /// Cut short: no `*hh` checksum, fewer fields than a sentence has, a
    /// payload shorter than its message type, a part of a multi-part message
    /// whose other part never came.
    Truncated,
    /// The `*hh` checksum does not match the sentence.
    BadChecksum,
    /// A message type the decoder does not read (`nmea-parser` reads 1–27
    /// except 7, 8 and 19).
    UnknownType,
    /// A multi-part message of more than two parts (the decoder joins two).
    TooManyParts,
    /// A position report without a position (latitude 91 or longitude 181,
    /// "not available").
    NoPosition,
    /// A receive time (or detection time) before the previous line's.
    OutOfOrder,
    /// A detection whose (u, v) is outside the image.
    OutsideImage,
}

impl BadKind {
    /// Every kind, in the order they are reported.
    pub const ALL: [BadKind; 8] = [
        BadKind::Malformed,
        BadKind::Truncated,
        BadKind::BadChecksum,
        BadKind::UnknownType,
        BadKind::TooManyParts,
        BadKind::NoPosition,
        BadKind::OutOfOrder,
        BadKind::OutsideImage,
    ];

    /// The kind's name on stderr and in JSON (`bad_checksum`, …).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            BadKind::Malformed => "malformed",
            BadKind::Truncated => "truncated",
            BadKind::BadChecksum => "bad_checksum",
            BadKind::UnknownType => "unknown_type",
            BadKind::TooManyParts => "too_many_parts",
            BadKind::NoPosition => "no_position",
            BadKind::OutOfOrder => "out_of_order",
            BadKind::OutsideImage => "outside_image",
        }
    }
}

/// Counts of skipped lines by [`BadKind`], with the first line number of
/// each kind (1-based) for the message.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BadLines {
    counts: [usize; BadKind::ALL.len()],
    first_line: [usize; BadKind::ALL.len()],
}

impl BadLines {
    /// Counts one bad line of `kind` at 1-based line number `line`.
    pub fn add(&mut self, kind: BadKind, line: usize) {
        let i = kind as usize;
        if let (Some(c), Some(f)) = (self.counts.get_mut(i), self.first_line.get_mut(i)) {
            if *c == 0 {
                *f = line;
            }
            *c += 1;
        }
    }

    /// How many lines of `kind` were skipped.
    #[must_use]
    pub fn count(&self, kind: BadKind) -> usize {
        self.counts.get(kind as usize).copied().unwrap_or(0)
    }

    /// All skipped lines.
    #[must_use]
    pub fn total(&self) -> usize {
        self.counts.iter().sum()
    }

    /// One line for stderr: `what: 3 bad lines skipped: 2 bad_checksum (first
    /// at line 7), 1 truncated (first at line 9)`; `None` when nothing was
    /// skipped.
    #[must_use]
    pub fn summary(&self, what: &str) -> Option<String> {
        if self.total() == 0 {
            return None;
        }
        let parts: Vec<String> = BadKind::ALL
            .iter()
            .filter(|k| self.count(**k) > 0)
            .map(|k| {
                let first = self.first_line.get(*k as usize).copied().unwrap_or(0);
                format!("{} {} (first at line {first})", self.count(*k), k.name())
            })
            .collect();
        let n = self.total();
        let s = if n == 1 { "" } else { "s" };
        Some(format!(
            "{what}: {n} bad line{s} skipped: {}",
            parts.join(", ")
        ))
    }
}
