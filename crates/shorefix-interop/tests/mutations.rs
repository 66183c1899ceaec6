//! Bad input never panics: the fixtures with bytes changed, cut and
//! repeated, through every reader, give a calibration or a one-line error.

mod common;

use common::data;
use shorefix_interop::cirn::{self, text};
use shorefix_interop::opencv;

/// A small deterministic generator (64-bit LCG, Knuth's constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// `bytes` with a few random edits: a byte replaced (often by one of the
/// formats' own punctuation), a range cut, or a range repeated.
fn mutate(bytes: &[u8], rng: &mut Lcg) -> Vec<u8> {
    const PUNCT: &[u8] = b"0123456789.-e:[],<>/\"' \n\t#%!{}";
    let mut b = bytes.to_vec();
    for _ in 0..1 + rng.below(4) {
        if b.is_empty() {
            break;
        }
        let at = rng.below(b.len());
        match rng.below(4) {
            0 => b[at] = rng.next() as u8,
            1 => b[at] = PUNCT[rng.below(PUNCT.len())],
            2 => {
                let end = (at + 1 + rng.below(16)).min(b.len());
                b.drain(at..end);
            }
            _ => {
                let end = (at + 1 + rng.below(16)).min(b.len());
                let piece = b[at..end].to_vec();
                b.splice(at..at, piece);
            }
        }
    }
    b
}

fn one_line(r: Result<impl Sized, shorefix_interop::Error>) {
    if let Err(e) = r {
        assert!(!e.0.contains('\n') && !e.0.is_empty(), "{e:?}");
    }
}

#[test]
fn mutated_opencv_files_give_a_calibration_or_one_line() {
    let mut rng = Lcg(20_261_217);
    for name in [
        "opencv_k5.yaml",
        "opencv_k14.xml",
        "opencv_k8.yaml",
        "opencv_k5col.xml",
    ] {
        let bytes = std::fs::read(data(name)).unwrap();
        for _ in 0..1500 {
            let m = mutate(&bytes, &mut rng);
            one_line(opencv::parse(&String::from_utf8_lossy(&m)));
        }
    }
}

#[test]
fn mutated_cirn_files_give_a_calibration_or_one_line() {
    let mut rng = Lcg(17_122_026);
    for name in ["cirn_calibration.mat", "cirn_calibration_compressed.mat"] {
        let bytes = std::fs::read(data(name)).unwrap();
        for _ in 0..20000 {
            one_line(cirn::parse_mat(&mutate(&bytes, &mut rng)));
        }
    }
    let bytes = std::fs::read(data("cirn_calibration.txt")).unwrap();
    for _ in 0..20000 {
        one_line(text::parse(&String::from_utf8_lossy(&mutate(
            &bytes, &mut rng,
        ))));
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let deep = 200_000;
    let yaml = format!("%YAML:1.0\n---\na: {}\n", "[".repeat(deep));
    one_line(opencv::parse(&yaml));
    let yaml = format!(
        "%YAML:1.0\n---\na: {}1{}\n",
        "[".repeat(deep),
        "]".repeat(deep)
    );
    one_line(opencv::parse(&yaml));
    let xml = format!(
        "<?xml version=\"1.0\"?>\n<opencv_storage>{}</opencv_storage>",
        "<a>".repeat(deep)
    );
    one_line(opencv::parse(&xml));
}
