//! Numbers in messages: a few significant digits, never 300 (a leaf module
//! every layer may use).

#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "the decimal exponent of a finite non-zero f64 lies in [-324, 308]; the decimals are clamped to [0, 12]"
)]

/// `x` with at most 6 significant digits: plain notation for 1e-4 ≤ |x| < 1e6,
/// scientific otherwise; trailing zeros dropped; `NaN`, `inf`, `-inf` as such.
pub fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        // Digits after the point so that 6 significant digits show.
        let mag = a.log10().floor() as i32;
        let decimals = (5 - mag).clamp(0, 12) as usize;
        let s = format!("{x:.decimals$}");
        trim_zeros(&s)
    } else {
        let s = format!("{x:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim_zeros(m))
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s.to_owned()
    }
}

/// The scenario spelling of a unit enum variant (e.g. `rigid_heads`).
pub fn plain<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(str::to_owned))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::fmt_num;

    #[test]
    fn few_significant_digits() {
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(1.7976931348623157e308), "1.79769e308");
        assert_eq!(fmt_num(-135.0), "-135");
        assert_eq!(fmt_num(0.1 + 0.2), "0.3");
        assert_eq!(fmt_num(4.24879e6), "4.24879e6");
        assert_eq!(fmt_num(3e-7), "3e-7");
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(f64::NEG_INFINITY), "-inf");
        assert_eq!(fmt_num(-0.0), "0");
        assert_eq!(fmt_num(101.6), "101.6");
    }
}
