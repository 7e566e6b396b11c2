//! The dependency tree keeps one major version of syn (the project's rule: the macro, thiserror,
//! clap and serde's derive must agree, or every build compiles two syn's). Read from Cargo.lock.

#[test]
fn one_major_version_of_syn_in_the_lock_file() {
    let lock = include_str!("../../Cargo.lock");
    let mut majors: Vec<&str> = Vec::new();
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line == "name = \"syn\"" {
            let version = lines.next().expect("a version line follows the name");
            let major = version
                .trim_start_matches("version = \"")
                .split('.')
                .next()
                .expect("a major version");
            majors.push(major);
        }
    }
    assert!(!majors.is_empty(), "syn is in the lock file");
    majors.dedup();
    assert_eq!(majors, vec!["2"], "syn majors in Cargo.lock: {majors:?}");
}
