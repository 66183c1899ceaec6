//! Compares two outputs of the shorefix examples line by line and token by
//! token: words must be equal, numbers within a tolerance (default 1e-9,
//! absolute, in the unit printed: degrees, metres, pixels). A number is a
//! decimal float or `0x` + 16 hex digits, the IEEE 754 bits of an f64 (the
//! firmware prints those). Lines starting with `#` are comments and skipped.
//!
//! `cargo run -p shorefix-ffi --example compare -- EXPECTED ACTUAL [TOL]`:
//! prints a one-line summary (lines, numbers, how many bit-identical, max
//! |difference|) and exits 1 at the first mismatch, naming it.
#![allow(clippy::print_stdout)]

use std::process::exit;

fn number(t: &str) -> Option<f64> {
    if let Some(hex) = t.strip_prefix("0x") {
        return u64::from_str_radix(hex, 16).ok().map(f64::from_bits);
    }
    if t.chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
    {
        return t.parse().ok();
    }
    None
}

fn lines(path: &str) -> Vec<String> {
    match std::fs::read_to_string(path) {
        Ok(s) => s
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(str::to_owned)
            .collect(),
        Err(e) => {
            eprintln!("compare: {path}: {e}");
            exit(2);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(a), Some(b)) = (args.first(), args.get(1)) else {
        eprintln!("usage: compare EXPECTED ACTUAL [TOL]");
        exit(2);
    };
    let tol: f64 = args.get(2).and_then(|t| t.parse().ok()).unwrap_or(1e-9);
    let (la, lb) = (lines(a), lines(b));
    if la.len() != lb.len() {
        eprintln!("compare: {a} has {} lines, {b} has {}", la.len(), lb.len());
        exit(1);
    }
    let (mut numbers, mut identical, mut max_diff) = (0usize, 0usize, 0.0f64);
    for (n, (x, y)) in la.iter().zip(&lb).enumerate() {
        let (tx, ty): (Vec<&str>, Vec<&str>) = (
            x.split_whitespace().collect(),
            y.split_whitespace().collect(),
        );
        let fail = |why: &str| -> ! {
            eprintln!(
                "compare: line {}: {why}\n  expected: {x}\n  actual:   {y}",
                n + 1
            );
            exit(1);
        };
        if tx.len() != ty.len() {
            fail("different token counts");
        }
        for (p, q) in tx.iter().zip(&ty) {
            match (number(p), number(q)) {
                (Some(u), Some(v)) => {
                    numbers += 1;
                    if u.to_bits() == v.to_bits() {
                        identical += 1;
                        continue;
                    }
                    let d = (u - v).abs();
                    if d.is_nan() || d > tol {
                        fail(&format!("{p} vs {q}: |difference| {d:e} > {tol:e}"));
                    }
                    max_diff = max_diff.max(d);
                }
                _ if p == q => {}
                _ => fail(&format!("{p:?} vs {q:?}")),
            }
        }
    }
    println!(
        "compare: {} lines, {numbers} numbers, {identical} bit-identical, max |difference| {max_diff:e} (tolerance {tol:e})",
        la.len()
    );
}
