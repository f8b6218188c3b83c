//! Table 1 of Rimša et al. (2014): Prony constants of the matrix (eqn 1).
mod common;

#[test]
fn table1_constants() {
    common::check_case("table1_prony");
}
