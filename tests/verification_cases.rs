//! Every case file in verification/ parses, has an evaluator, names a test
//! file that exists, and its pinned verdict is the one the numbers give.
mod common;

use asphalt_dem::scenario::Scenario;
use asphalt_dem::verification;

#[test]
fn every_case_is_evaluated_and_pinned() {
    let cases = verification::load_all(&common::root().join("verification")).unwrap();
    assert!(cases.len() >= 10);
    let sc = Scenario::canonical();
    for c in &cases {
        assert!(
            common::root().join(&c.test).is_file(),
            "{}: test file {} missing",
            c.id,
            c.test
        );
        let o = verification::evaluate(c, &sc).unwrap();
        assert_eq!(o.verdict, c.verdict, "{}", c.id);
        let n = o.computed.iter().filter(|x| !x.informational).count();
        assert_eq!(
            n,
            c.paper.len(),
            "{}: one computed value per paper value",
            c.id
        );
    }
}
