//! `ep g2 --ring` element by element, run as a program: the Fermilab lattice's keys and its
//! transfer-matrix tunes against an independent transcription of the thick-lens matrices here,
//! losses on the aperture (counted, summed by `ep merge`, no NaN), a particle started outside
//! the aperture, and the EDM scan with its picture against `atan(eta beta / 2a)`.

use crate::support::{check_xml, ep, json, scratch, stderr, stdout};

const FERMILAB: [&str; 4] = ["--quads", "4", "--quad-coverage", "0.43"];

/// The vertical tune of `K` stations covering `F` with average index `n`, from the product of
/// the station's thick focusing lens and the arc's drift (lengths in units of R0, so the
/// radius drops out): `K acos(tr / 2) / 2 pi`.
fn vertical_tune(k: f64, f: f64, n: f64) -> f64 {
    let w = (n / f).sqrt();
    let (lq, ld) = (
        std::f64::consts::TAU * f / k,
        std::f64::consts::TAU * (1.0 - f) / k,
    );
    let (c, cp) = ((w * lq).cos(), -w * (w * lq).sin());
    // [[1, ld], [0, 1]] [[c, s], [cp, c]]: the trace is c + ld cp + c.
    let trace = 2.0 * c + ld * cp;
    k * (trace / 2.0).acos() / std::f64::consts::TAU
}

#[test]
fn the_fermilab_lattice_reports_its_tunes_spin_tune_and_survival() {
    let v = json(
        &[
            &["g2", "--magic", "--ring", "--turns", "20", "--json"][..],
            &FERMILAB[..],
        ]
        .concat(),
    );
    for key in [
        "spin_tune",
        "spin_tune_theory",
        "survival",
        "spin_tilt_rad",
        "spin_tilt_theory_rad",
        "tune_vertical_theory",
        "tune_radial_theory",
    ] {
        assert!(v[key].as_f64().is_some(), "{key} in {v}");
    }
    assert_eq!(v["lost"], false);
    assert_eq!(v["survival"].as_f64(), Some(1.0));
    let nu_y = v["tune_vertical_theory"].as_f64().unwrap();
    let reference = vertical_tune(4.0, 0.43, 0.108);
    assert!((nu_y - reference).abs() < 1e-12, "{nu_y} vs {reference}");
    assert!((nu_y - 0.108f64.sqrt()).abs() > 1e-3);
    let (nu_s, theory) = (
        v["spin_tune"].as_f64().unwrap(),
        v["spin_tune_theory"].as_f64().unwrap(),
    );
    // a gamma for the magic muon: 0.001165920705 * 29.3044 = 0.034167.
    assert!((theory - 0.034167).abs() < 1e-5, "{theory}");
    assert!((nu_s / theory - 1.0).abs() < 1e-9, "{nu_s} vs {theory}");
}

#[test]
fn a_beam_taller_than_the_aperture_loses_particles_and_merges_them() {
    let common = [
        "g2",
        "--magic",
        "--ring",
        "--beam",
        "12",
        "--sigma-y",
        "0.03",
        "--aperture",
        "0.045",
        "--turns",
        "6",
        "--json",
    ];
    let whole = json(&[&common[..], &["--threads", "2"], &FERMILAB[..]].concat());
    let text = whole.to_string();
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let lost = whole["lost"].as_u64().unwrap();
    assert!(lost > 0 && lost < 12, "{whole}");
    let histogram: Vec<u64> = whole["losses_by_turn"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_u64().unwrap())
        .collect();
    assert_eq!(histogram.len(), 6);
    assert_eq!(histogram.iter().sum::<u64>(), lost);
    let survival = whole["survival"].as_f64().unwrap();
    assert_eq!(survival, (12 - lost) as f64 / 12.0);
    assert!(whole["f_a_hz"].as_f64().is_some());
    let dir = scratch("cli_ring_losses");
    let mut files = Vec::new();
    for i in [1, 2] {
        let shard = format!("{i}/2");
        let o = ep(&[
            &common[..],
            &FERMILAB[..],
            &["--threads", "1", "--shard", &shard],
        ]
        .concat());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let file = dir.join(format!("part{i}.json"));
        std::fs::write(&file, stdout(&o)).unwrap();
        files.push(file.display().to_string());
    }
    let merged = json(&["merge", &files[0], &files[1]]);
    for key in ["lost", "survival", "losses_by_turn", "f_a_hz", "particles"] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
}

#[test]
fn a_particle_started_outside_the_aperture_is_lost_with_status_0() {
    let o = ep(&[
        "g2",
        "--magic",
        "--ring",
        "--vertical-amplitude",
        "0.05",
        "--aperture",
        "0.045",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains("NaN"), "{text}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["lost"], true);
    assert_eq!(v["survival"].as_f64(), Some(0.0));
    assert_eq!(v["lost_turn"].as_u64(), Some(0));
    assert!(v["f_a_hz"].is_null(), "{v}");
}

#[test]
fn an_edm_scan_measures_the_tilt_and_draws_it() {
    let dir = scratch("cli_ring_edm");
    let svg = dir.join("tilt.svg");
    let svg_arg = svg.display().to_string();
    let v = json(&[
        "g2",
        "--magic",
        "--ring",
        "--turns",
        "60",
        "--scan",
        "edm=1e-5,1e-4",
        "--plot",
        &svg_arg,
        "--json",
    ]);
    assert_eq!(v["scan"], "edm");
    for p in v["points"].as_array().unwrap() {
        let eta = p["value"].as_f64().unwrap();
        let tilt = p["spin_tilt_rad"].as_f64().unwrap();
        // atan(eta beta / 2a), beta = 0.99942 and a = 0.001165920705 for the magic muon.
        let theory = (eta * 0.999417 / (2.0 * 0.001165920705)).atan();
        assert!(
            (tilt / theory - 1.0).abs() < 0.01,
            "eta {eta}: {tilt} vs {theory}"
        );
    }
    let doc = std::fs::read_to_string(&svg).unwrap();
    assert!(check_xml(&doc) > 10);
    assert!(doc.contains("atan(eta beta / 2a)"));
}

#[test]
fn bad_lattice_input_is_one_line_and_status_2() {
    for args in [
        &["g2", "--ring", "--magic", "--quads", "0"][..],
        &["g2", "--ring", "--magic", "--quad-coverage", "1.5"][..],
        &[
            "g2",
            "--ring",
            "--magic",
            "--quads",
            "1",
            "--quad-coverage",
            "0.02",
            "--n",
            "0.9",
        ][..],
        &["g2", "--ring", "--magic", "--aperture", "-1"][..],
        &["g2", "--ring", "--magic", "--edm", "inf"][..],
    ] {
        let o = ep(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "ep {args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "ep {args:?}: {err}");
    }
}
