//! Rejected `#[euler_poincare]` declarations: every case in this folder (`tests/ui/<check>/`)
//! must fail to compile with exactly the reviewed message in its `.stderr` (one error per
//! mistake, the caret on the offending tokens). The cases sit in one folder per check (`names/`, `algebra/`, ..).
//! Regenerate after an intended change with `TRYBUILD=overwrite` and review the diff.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("*/*.rs");
}
