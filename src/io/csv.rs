//! Minimal CSV writer (numbers and fixed labels only; no quoting needed).

/// A table: header and rows of numbers, written with 17 significant digits.
pub fn table(header: &[&str], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let cells: Vec<String> = r.iter().map(|&x| super::f17(x)).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}
