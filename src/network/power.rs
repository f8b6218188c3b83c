//! The exact power (regular-triangulation) test for spheres: the predicate
//! of the weighted Delaunay triangulation (extension beyond the paper, issue 13).
//!
//! Each sphere (centre p, radius r) is lifted to (p, |p|² − r²) in 4D. Sphere
//! e *conflicts* with the tetrahedron of spheres a, b, c, d when its lifted
//! point lies below the hyperplane through theirs, i.e. when e's power distance
//! to the tetrahedron's orthosphere (the sphere orthogonal to all four) is
//! negative. With the rows taken relative to e the test is
//!
//! ```text
//!          | a−e  |a−e|² − r_a² + r_e² |
//!   det    | b−e  |b−e|² − r_b² + r_e² |   > 0  ⇔  e conflicts   (for orient3d(a,b,c,d) > 0)
//!          | c−e  |c−e|² − r_c² + r_e² |
//!          | d−e  |d−e|² − r_d² + r_e² |
//! ```
//!
//! which for equal radii is Shewchuk's insphere determinant (the same
//! expansion, the same sign convention). The `robust` crate has orient3d and
//! insphere but not this lifted test, so it is evaluated here: in f64 with a
//! forward error bound (a filter), and — only when the sign is not certain —
//! exactly, in integers: every input f64 is m·2^k, so after scaling by the
//! smallest exponent all 20 inputs are integers and the determinant is an
//! integer polynomial of degree 5 (`num-bigint`).

use num_bigint::BigInt;
use std::cmp::Ordering;

/// Shewchuk's insphere expansion of the 4 × 4 determinant [d_i, lift_i]
/// (rows d = a, b, c, dd), in any number type with `&x * &y`, `-`, `+`
/// (f64 and `BigInt`). With `$minus` = `+` it is the permanent of the same
/// terms, the scale of the f64 rounding error.
macro_rules! expansion {
    ($a:expr, $b:expr, $c:expr, $dd:expr, $lift:expr, $minus:tt) => {{
        let (a, b, c, dd, lift) = ($a, $b, $c, $dd, $lift);
        let ab = &a[0] * &b[1] $minus &b[0] * &a[1];
        let bc = &b[0] * &c[1] $minus &c[0] * &b[1];
        let cd = &c[0] * &dd[1] $minus &dd[0] * &c[1];
        let da = &dd[0] * &a[1] $minus &a[0] * &dd[1];
        let ac = &a[0] * &c[1] $minus &c[0] * &a[1];
        let bd = &b[0] * &dd[1] $minus &dd[0] * &b[1];
        let abc = &a[2] * &bc $minus &b[2] * &ac + &c[2] * &ab;
        let bcd = &b[2] * &cd $minus &c[2] * &bd + &dd[2] * &bc;
        let cda = &c[2] * &da + &dd[2] * &ac + &a[2] * &cd;
        let dab = &dd[2] * &ab + &a[2] * &bd + &b[2] * &da;
        (&lift[3] * &abc $minus &lift[2] * &dab) + (&lift[1] * &cda $minus &lift[0] * &bcd)
    }};
}

/// Relative forward-error bound of the f64 evaluation: the computed entries
/// carry ≤ 7 roundings (differences, three squares and their sums, two
/// weights), the expansion ≤ 12 more; 19 ε ≈ 4.2e-15 of the permanent. The
/// filter uses 1e-13, about 24 times that (the worst error seen on 11 700
/// near-degenerate cases was 0.72 ε of the permanent).
const FILTER: f64 = 1e-13;

/// Below this permanent the f64 evaluation may have lost digits to
/// underflow; the exact path decides.
const TINY: f64 = 1e-250;

/// Sign of the power test: `Greater` when sphere `e` conflicts with the
/// positively oriented tetrahedron `t` (see the module doc), `Equal` when
/// it lies exactly on the orthosphere. `rt` and `re` are the radii.
pub fn power_test(t: [[f64; 3]; 4], rt: [f64; 4], e: [f64; 3], re: f64) -> Ordering {
    let (det, perm) = float_det(t, rt, e, re);
    if perm.is_finite() && perm > TINY && det.abs() > FILTER * perm {
        return if det > 0.0 {
            Ordering::Greater
        } else {
            Ordering::Less
        };
    }
    exact_sign(t, rt, e, re)
}

/// The determinant and its permanent (the same expansion in absolute
/// values, the scale of the rounding error).
fn float_det(t: [[f64; 3]; 4], rt: [f64; 4], e: [f64; 3], re: f64) -> (f64, f64) {
    let d: [[f64; 3]; 4] = std::array::from_fn(|i| std::array::from_fn(|k| t[i][k] - e[k]));
    let re2 = re * re;
    let lift: [f64; 4] = std::array::from_fn(|i| {
        d[i][0] * d[i][0] + d[i][1] * d[i][1] + d[i][2] * d[i][2] - rt[i] * rt[i] + re2
    });
    let lift_mag: [f64; 4] = std::array::from_fn(|i| {
        d[i][0] * d[i][0] + d[i][1] * d[i][1] + d[i][2] * d[i][2] + rt[i] * rt[i] + re2
    });
    let det = expansion!(&d[0], &d[1], &d[2], &d[3], &lift, -);
    let abs_d: [[f64; 3]; 4] = std::array::from_fn(|i| std::array::from_fn(|k| d[i][k].abs()));
    let perm = expansion!(&abs_d[0], &abs_d[1], &abs_d[2], &abs_d[3], &lift_mag, +);
    (det, perm)
}

/// An f64 as (signed integer mantissa, binary exponent): x = m · 2^k exactly.
fn decompose(x: f64) -> (i64, i32) {
    if x == 0.0 {
        return (0, 0);
    }
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let exp_bits = i32::try_from((bits >> 52) & 0x7ff).unwrap_or(0);
    let frac = bits & ((1u64 << 52) - 1);
    let (m, k) = if exp_bits == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp_bits - 1075)
    };
    (sign * i64::try_from(m).unwrap_or(0), k)
}

/// The exact sign, in integers scaled by the smallest exponent of the inputs.
fn exact_sign(t: [[f64; 3]; 4], rt: [f64; 4], e: [f64; 3], re: f64) -> Ordering {
    let mut vals: Vec<f64> = Vec::with_capacity(20);
    for p in &t {
        vals.extend_from_slice(p);
    }
    vals.extend_from_slice(&e);
    vals.extend_from_slice(&rt);
    vals.push(re);
    let parts: Vec<(i64, i32)> = vals.iter().map(|&v| decompose(v)).collect();
    let kmin = parts
        .iter()
        .filter(|p| p.0 != 0)
        .map(|p| p.1)
        .min()
        .unwrap_or(0);
    let int = |i: usize| -> BigInt {
        let (m, k) = parts[i];
        let shift = usize::try_from(k - kmin).unwrap_or(0);
        BigInt::from(m) << shift
    };
    let ev: [BigInt; 3] = std::array::from_fn(|k| int(12 + k));
    let re2 = {
        let r = int(19);
        &r * &r
    };
    let d: [[BigInt; 3]; 4] =
        std::array::from_fn(|i| std::array::from_fn(|k| int(3 * i + k) - &ev[k]));
    let lift: [BigInt; 4] = std::array::from_fn(|i| {
        let r = int(15 + i);
        &d[i][0] * &d[i][0] + &d[i][1] * &d[i][1] + &d[i][2] * &d[i][2] - &r * &r + &re2
    });
    let det = expansion!(&d[0], &d[1], &d[2], &d[3], &lift, -);
    det.sign().cmp(&num_bigint::Sign::NoSign)
}

#[cfg(test)]
mod tests {
    use super::{exact_sign, power_test};
    use robust::{Coord3D, insphere};
    use std::cmp::Ordering;

    fn c(p: [f64; 3]) -> Coord3D<f64> {
        Coord3D {
            x: p[0],
            y: p[1],
            z: p[2],
        }
    }

    /// Equal radii: the same sign as Shewchuk's insphere (and radius 0 too);
    /// the tetrahedron is positively oriented in orient3d's convention.
    #[test]
    fn equal_radii_is_insphere() {
        let t = [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        for (e, want) in [
            ([0.3, 0.3, 0.3], Ordering::Greater),
            ([2.0, 2.0, 2.0], Ordering::Less),
            ([1.0, 1.0, 0.0], Ordering::Equal),
        ] {
            let ins = insphere(c(t[0]), c(t[1]), c(t[2]), c(t[3]), c(e));
            assert_eq!(ins.partial_cmp(&0.0), Some(want));
            for r in [0.0, 0.25, 1.7] {
                assert_eq!(power_test(t, [r; 4], e, r), want, "r = {r}");
                assert_eq!(exact_sign(t, [r; 4], e, r), want, "exact, r = {r}");
            }
        }
    }

    /// A bigger sphere reaches further: a point outside the circumsphere of
    /// four points conflicts with them once its own radius is large enough.
    #[test]
    fn weight_moves_the_sign() {
        let t = [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let e = [1.2, 1.2, 1.2];
        // Circumsphere: centre (0.5,0.5,0.5), radius² 0.75; |e − o|² = 1.47.
        // Power of e: 1.47 − 0.75 − r_e² < 0 ⇔ r_e² > 0.72.
        assert_eq!(power_test(t, [0.0; 4], e, 0.8), Ordering::Less);
        assert_eq!(power_test(t, [0.0; 4], e, 0.9), Ordering::Greater);
        // Exactly on it: r_e² = 0.72 is not a binary fraction, so use the
        // exact path on a representable case: e = (1,1,1), |e − o|² = 0.75, r_e = 0.
        assert_eq!(
            power_test(t, [0.0; 4], [1.0, 1.0, 1.0], 0.0),
            Ordering::Equal
        );
    }

    /// Near-degenerate input goes to the exact path and agrees with it.
    #[test]
    fn filter_agrees_with_exact_near_degeneracy() {
        let t = [
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let r = [0.1, 0.2, 0.3, 0.4];
        for k in -3..=3 {
            let e = [1.0 + f64::from(k) * f64::EPSILON, 1.0, 1.0];
            assert_eq!(power_test(t, r, e, 0.5), exact_sign(t, r, e, 0.5));
        }
    }
}
