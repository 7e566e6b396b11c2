//! `ep g2 --ring` and `ep merge` run as a program: the pinned keys, the shifts against the
//! estimates the program prints beside them, and a sharded beam merged into exactly the
//! unsharded answer.

use crate::support::{check_xml, ep, ep_in, json, scratch, stderr, stdout};

#[test]
fn ring_json_has_the_pinned_keys_and_the_shift_matches_the_estimates() {
    let v = json(&[
        "g2",
        "--particle",
        "muon",
        "--magic",
        "--ring",
        "--n",
        "0.108",
        "--vertical-amplitude",
        "0.04",
        "--momentum-offset",
        "0.001",
        "--turns",
        "200",
        "--model",
        "bmt",
        "--json",
    ]);
    for key in [
        "f_a_hz",
        "f_a_theory_hz",
        "pitch_correction",
        "electric_correction",
    ] {
        assert!(v[key].as_f64().is_some(), "{key} in {v}");
    }
    let f = v["f_a_hz"].as_f64().unwrap();
    let theory = v["f_a_theory_hz"].as_f64().unwrap();
    let estimate =
        v["pitch_correction"].as_f64().unwrap() + v["electric_correction"].as_f64().unwrap();
    let shift = 1.0 - f / theory;
    assert!(
        (shift / estimate - 1.0).abs() < 0.01,
        "{shift} vs {estimate}"
    );
    let nu_y = v["tune_vertical"].as_f64().unwrap();
    assert!((nu_y - 0.108f64.sqrt()).abs() < 1e-3, "{nu_y}");
}

#[test]
fn sharded_beam_merges_into_the_unsharded_result() {
    let common = [
        "g2",
        "--magic",
        "--ring",
        "--beam",
        "7",
        "--sigma-delta",
        "0.001",
        "--sigma-y",
        "0.01",
        "--sigma-x",
        "0.003",
        "--seed",
        "5",
        "--turns",
        "8",
        "--json",
    ];
    let whole = json(&[&common[..], &["--threads", "2"]].concat());
    let dir = scratch("cli_ring_shards");
    let mut files = Vec::new();
    for i in [2, 1, 3] {
        let shard = format!("{i}/3");
        let o = ep_in(
            &dir,
            &[&common[..], &["--threads", "1", "--shard", &shard]].concat(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let file = dir.join(format!("part{i}.json"));
        std::fs::write(&file, stdout(&o)).unwrap();
        files.push(file.display().to_string());
    }
    let args: Vec<&str> = std::iter::once("merge")
        .chain(files.iter().map(String::as_str))
        .collect();
    let merged = json(&args);
    for key in [
        "f_a_hz",
        "pitch_correction",
        "electric_correction",
        "particles",
        "steps",
    ] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
    let o = ep(&["merge", &files[0], &files[1]]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
}

#[test]
fn bad_ring_input_is_one_line_and_status_2() {
    for args in [
        &["g2", "--ring", "--magic", "--model", "reduced"][..],
        &["g2", "--ring", "--field", "1"][..],
        &["g2", "--ring", "--magic", "--n", "1.5"][..],
        &["g2", "--ring", "--magic", "--beam", "4", "--shard", "5/4"][..],
        &["g2", "--ring", "--magic", "--beam", "4", "--threads", "0"][..],
        &["g2", "--ring", "--magic", "--scan", "pitch=0.01,0.02"][..],
        &[
            "g2",
            "--ring",
            "--magic",
            "--scan",
            "vertical-amplitude=0.01",
        ][..],
        &[
            "g2",
            "--ring",
            "--magic",
            "--scan",
            "momentum-offset=0.01,x",
        ][..],
    ] {
        let o = ep(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "ep {args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "ep {args:?}: {err}");
    }
}

/// The scan's points against the closed form it prints beside them (C_p = n A^2 / 4 R0^2), and
/// the picture it draws.
#[test]
fn a_vertical_amplitude_scan_tracks_the_pitch_estimate_and_draws_it() {
    let dir = scratch("cli_ring_scan");
    let svg = dir.join("pitch.svg");
    let svg_arg = svg.display().to_string();
    let v = json(&[
        "g2",
        "--magic",
        "--ring",
        "--turns",
        "100",
        "--scan",
        "vertical-amplitude=0.02,0.05",
        "--plot",
        &svg_arg,
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    for (p, a) in points.iter().zip([0.02, 0.05]) {
        assert_eq!(p["value"].as_f64(), Some(a));
        let c_p = 0.108 * a * a / (4.0 * 7.111996f64.powi(2));
        assert!((p["pitch_correction"].as_f64().unwrap() / c_p - 1.0).abs() < 1e-5);
        let ratio = p["measured_shift"].as_f64().unwrap() / c_p;
        assert!((ratio - 1.0).abs() < 1e-3, "A = {a}: {ratio}");
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("estimate"),
        "{}",
        &text[..100]
    );
    assert!(check_xml(&text) > 50);
}
