//! The committed verification report (docs/verification/) is what
//! `asphalt-dem report` produces now: the document never goes stale.
//! Regenerate with `cargo run --release -- report`.
//!
//! Compared token by token: the text between numbers exactly, and the numbers
//! within what last-bit noise can do. faer picks its SIMD kernels at run time,
//! so the Marshall forces differ in the last bits from CPU to CPU (1.4e-14
//! relative, docs/model.md "Determinism"), which shows in the 16-digit numbers
//! and, at a rounding boundary, flips the last printed digit. So a number
//! matches when it is within 1e-9 relative, or, printed with at least 4
//! significant digits, within one unit in its last printed digit; integers
//! (counts, pixel coordinates) and short numbers (tolerances such as `1e-12`,
//! quoted paper values) are compared within 1e-9 relative, i.e. exactly. A
//! stale report differs in its text or by more than that; the first
//! difference is reported with its line.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_possible_wrap,
    reason = "decimals of a printed number: a handful of digits"
)]
mod common;

/// Relative tolerance of any number in the report.
const REL: f64 = 1e-9;

/// A piece of the text: a number (as printed) or the text up to the next one.
#[derive(Debug, PartialEq)]
enum Tok<'a> {
    Text(&'a str),
    Num(&'a str),
}

/// Split into numbers and the text between them. A number is
/// `digits[.digits][e[+-]digits]` not glued to a word (`fig12`, `#FF0000`,
/// `eqn24_...` stay text); its sign stays in the text.
fn tokens(s: &str) -> Vec<Tok<'_>> {
    let b = s.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'#' || c == b'.';
    let mut out = Vec::new();
    let (mut i, mut text_start) = (0, 0);
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !word(b[i - 1])) {
            let start = i;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
                i += 1;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    while j < b.len() && b[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            if text_start < start {
                out.push(Tok::Text(&s[text_start..start]));
            }
            out.push(Tok::Num(&s[start..i]));
            text_start = i;
        } else {
            i += 1;
        }
    }
    if text_start < b.len() {
        out.push(Tok::Text(&s[text_start..]));
    }
    out
}

/// One unit in the last printed digit of `t`, when `t` has a decimal point
/// and at least 4 significant digits; otherwise 0.
fn last_digit_unit(t: &str) -> f64 {
    let (mantissa, exp) = match t.find(['e', 'E']) {
        Some(k) => (&t[..k], t[k + 1..].parse::<i32>().unwrap()),
        None => (t, 0),
    };
    let Some(dot) = mantissa.find('.') else {
        return 0.0;
    };
    let decimals = (mantissa.len() - dot - 1) as i32;
    let significant = mantissa
        .bytes()
        .filter(u8::is_ascii_digit)
        .skip_while(|&c| c == b'0')
        .count();
    if significant < 4 {
        return 0.0;
    }
    10f64.powi(exp - decimals)
}

/// Do two printed numbers agree within the noise allowed above?
fn numbers_agree(committed: &str, now: &str) -> bool {
    if committed == now {
        return true;
    }
    let (a, b): (f64, f64) = (committed.parse().unwrap(), now.parse().unwrap());
    let tol =
        (REL * a.abs().max(b.abs())).max(last_digit_unit(committed).max(last_digit_unit(now)));
    // A hair above the unit: the printed values themselves are rounded in binary.
    (a - b).abs() <= tol * (1.0 + 1e-9)
}

/// The first difference between the committed and the regenerated text, as
/// "line N: committed `..` now `..`", or None.
fn first_difference(committed: &str, now: &str) -> Option<String> {
    let (ta, tb) = (tokens(committed), tokens(now));
    let mut line = 1;
    for k in 0..ta.len().max(tb.len()) {
        let (a, b) = (ta.get(k), tb.get(k));
        let same = match (a, b) {
            (Some(Tok::Num(x)), Some(Tok::Num(y))) => numbers_agree(x, y),
            (Some(x), Some(y)) => x == y,
            _ => false,
        };
        if !same {
            let show = |t: Option<&Tok>| match t {
                Some(Tok::Num(s)) | Some(Tok::Text(s)) => s.chars().take(120).collect::<String>(),
                None => "<end>".to_string(),
            };
            return Some(format!(
                "line {line}: committed `{}`, now `{}`",
                show(a),
                show(b)
            ));
        }
        if let Some(Tok::Text(s)) = a {
            line += s.matches('\n').count();
        }
    }
    None
}

#[test]
fn committed_report_equals_regenerated() {
    let files = asphalt_dem::report::build(&common::root().join("verification")).unwrap();
    let dir = common::root().join("docs").join("verification");
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        asphalt_dem::report::FILE_NAMES,
        "report::FILE_NAMES (checked by `report`'s preflight) must list build()'s files"
    );
    for (name, bytes) in &files {
        let committed = std::fs::read(dir.join(name)).unwrap_or_else(|_| {
            panic!("docs/verification/{name} missing: run `cargo run --release -- report`")
        });
        if committed == *bytes {
            continue;
        }
        let (c, n) = (
            String::from_utf8(committed).unwrap(),
            String::from_utf8(bytes.clone()).unwrap(),
        );
        if let Some(d) = first_difference(&c, &n) {
            panic!(
                "docs/verification/{name} is stale ({d}): run `cargo run --release -- report` and commit"
            );
        }
        eprintln!("docs/verification/{name}: equal up to last-digit noise in its numbers");
    }
    let report = String::from_utf8(files[0].1.clone()).unwrap();
    // Every verdict names its test, and every case appears.
    for c in asphalt_dem::verification::load_all(&common::root().join("verification")).unwrap() {
        assert!(
            report.contains(&c.id) && report.contains(&c.test),
            "{}",
            c.id
        );
    }
    assert!(report.contains("tests/crosscheck_lammps.rs") && report.contains("docs/crosscheck.md"));
}

#[test]
fn the_comparison_catches_stale_text_and_numbers_and_forgives_last_digit_noise() {
    let base =
        "| F | 10.9900 kN | 1.098999955270029e1 | 14 cases: 3 reproduced | rel 1e-12 | fig12 |\n";
    assert_eq!(first_difference(base, base), None);
    // Noise: the 16-digit number in its last bits; a 4-decimal number flips its last digit.
    let noisy = base
        .replace("1.098999955270029e1", "1.098999955270028e1")
        .replace("10.9900", "10.9899");
    assert_eq!(first_difference(base, &noisy), None);
    // Stale: text, a count, a tolerance, a word-glued number, a real change.
    for stale in [
        base.replace("kN", "N"),
        base.replace("3 reproduced", "4 reproduced"),
        base.replace("1e-12", "2e-12"),
        base.replace("fig12", "fig13"),
        base.replace("10.9900", "10.9898"),
        base.replace("1.098999955270029e1", "1.098999945270029e1"),
        base.replace(" |\n", " | extra |\n"),
    ] {
        let d = first_difference(base, &stale);
        assert!(d.is_some(), "not caught: {stale}");
    }
    assert_eq!(
        first_difference("a\nb 1.0\n", "a\nb 2.0\n").unwrap(),
        "line 2: committed `1.0`, now `2.0`"
    );
}
