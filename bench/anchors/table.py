"""The table of bench/anchors.sh: reads the JSON the three anchors wrote (ep.json and
ep_per_call.N.json, casadi.N.json and casadi_native.N.json for the interleaved rounds,
casadi_meta.json, scipy.json in --out), checks that they computed the same thing, and prints
one markdown table of the ratios against their targets (the README's "Speed" table), followed
by the details and the machine; the same text goes to --results.

Accuracy: every run's error is the max-norm distance of its state at t = 100 from the
reference, ep's Gauss6 at h = 1e-3. The reference's own error is bounded by its distance from
Gauss6 at h = 2e-3 and from SciPy's DOP853 at rtol 1e-13 (an independent integrator and
right-hand side); both are printed, and an error comparison closer than that bound is not
claimed.
"""

import argparse
import glob
import json
import os
import platform
import statistics
import subprocess
import sys

ROUND_OFF = 1e-13  # the invariants are O(1) here: 1e-13 is ~450 ulp of 1


def load(outdir, name):
    with open(os.path.join(outdir, name)) as f:
        return json.load(f)


def sh(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine():
    model, cpus = "unknown", str(os.cpu_count())
    for line in sh("lscpu").splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "Model name":
            model = value.strip()
        elif key.strip() == "CPU(s)":
            cpus = value.strip()
    rustc = sh("rustc", "-V").strip() or "rustc: unknown"
    cc = (sh("cc", "--version").splitlines() or ["cc: unknown"])[0]
    try:
        load1, load5, _ = os.getloadavg()
        load = f"{load1:.1f} (1 min), {load5:.1f} (5 min)"
    except OSError:
        load = "unknown"
    return model, cpus, rustc, cc, load


def best_of_rounds(outdir, stem):
    """The C harness's rounds (STEM.N.json) merged: each function's best time; the outputs at
    x0 must agree between rounds."""
    merged = None
    for path in sorted(glob.glob(os.path.join(outdir, f"{stem}.*.json"))):
        with open(path) as f:
            r = json.load(f)
        if merged is None:
            merged = r
            merged["rounds"] = 1
            continue
        merged["rounds"] += 1
        for name, fn in r["functions"].items():
            m = merged["functions"][name]
            if fn["at_x0_row_major"] != m["at_x0_row_major"]:
                raise SystemExit(f"table: {stem} {name} gave different values in {path}")
            m["ns_per_call"] = min(m["ns_per_call"], fn["ns_per_call"])
    if merged is None:
        raise SystemExit(f"table: no {stem}.N.json in {outdir}")
    return merged


def round_pairs(outdir):
    """(ep per-call timings, CasADi harness output) of each interleaved round N."""
    pairs = []
    for path in sorted(glob.glob(os.path.join(outdir, "casadi.*.json"))):
        n = path.rsplit(".", 2)[-2]
        with open(path) as f:
            c = json.load(f)
        with open(os.path.join(outdir, f"ep_per_call.{n}.json")) as f:
            e = json.load(f)["per_call"]
        pairs.append((e, c))
    if not pairs:
        raise SystemExit(f"table: no casadi.N.json in {outdir}")
    return pairs


def max_abs_diff(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


def check_same(name, got, want, tol=1e-13):
    if len(got) != len(want) or max_abs_diff(got, want) > tol * max(1.0, max(abs(v) for v in want)):
        raise SystemExit(f"table: {name} disagrees with ep at x0: {got} vs {want}")


def fmt_ns(v):
    return f"{v:.1f} ns"


def fmt_t(s):
    return f"{s * 1e3:.3g} ms" if s < 1 else f"{s:.3g} s"


def fmt_e(v):
    return f"{v:.1e}"


def yes(ok):
    return "**yes**" if ok else "**no**"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="folder with the anchors' JSON")
    ap.add_argument("--results", required=True, help="markdown file to write")
    ap.add_argument("--command", default="bench/anchors.sh", help="the command to print")
    args = ap.parse_args()

    ep = load(args.out, "ep.json")
    sci = load(args.out, "scipy.json")
    cas = best_of_rounds(args.out, "casadi")
    cas_native = best_of_rounds(args.out, "casadi_native")
    for path in sorted(glob.glob(os.path.join(args.out, "ep_per_call.*.json"))):
        with open(path) as f:
            extra = json.load(f)["per_call"]
        for key, value in extra.items():
            if key.endswith("_ns"):
                ep["per_call"][key] = min(ep["per_call"][key], value)
    cas_meta = load(args.out, "casadi_meta.json")
    cf, cnf = cas["functions"], cas_native["functions"]

    # 1. They computed the same thing.
    for key in ("rhs", "rhs_const"):
        check_same(f"CasADi {key}", cf[key]["at_x0_row_major"], ep["rhs_at_x0"])
    for key in ("jacobian", "jacobian_dense", "jacobian_const"):
        check_same(f"CasADi {key}", cf[key]["at_x0_row_major"], ep["jacobian_at_x0_row_major"])
    check_same("SymPy/lambdify rhs", sci["rhs_at_x0"], ep["rhs_at_x0"])

    # 2. Accuracy against the reference.
    ref = ep["reference"]["final_state"]
    ref_bound = max(
        max_abs_diff(ref, ep["reference"]["coarse_final_state"]),
        max_abs_diff(ref, sci["dop853_tight"]["final_state"]),
    )

    def err(run):
        return max_abs_diff(run["final_state"], ref)

    scipy_run = sci["dop853"]
    scipy_err = err(scipy_run)
    def loosest_matching(sweep):
        """The loosest ep tolerance at least as accurate as SciPy (error comparisons are only
        meaningful above the reference's own error)."""
        for entry in sweep:
            if err(entry["run"]) <= max(scipy_err, ref_bound):
                return entry
        return None

    adaptive = {name: ep["adaptive"][name]["run"] for name in ("dopri5", "dop853")}
    matched = {name: loosest_matching(ep["adaptive_sweeps"][f"{name}_sweep"]) for name in adaptive}
    mid = ep["implicit_midpoint"]["run"]
    g6 = ep["gauss6"]["run"]

    pc = ep["per_call"]
    # Ratios per round (ep and C measured back to back), then the median over the rounds: on a
    # shared machine the speed of the whole box drifts between rounds, and a ratio of two
    # timings taken seconds apart is steadier than a ratio of two separate minima.
    pairs = round_pairs(args.out)

    def ratio(ep_key, c_key):
        rs = sorted(e[ep_key] / c["functions"][c_key]["ns_per_call"] for e, c in pairs)
        return statistics.median(rs), rs[0], rs[-1]

    def show(r):
        med, lo, hi = r
        return f"**{med:.2f}**" + (f" ({lo:.2f}–{hi:.2f} over {len(pairs)} rounds)" if len(pairs) > 1 else "")

    rhs_r = ratio("rhs_ns", "rhs")
    jac_r = ratio("jacobian_ns", "jacobian")
    jac_dense_r = ratio("jacobian_ns", "jacobian_dense")
    rhs_ratio, jac_ratio, jac_dense_ratio = rhs_r[0], jac_r[0], jac_dense_r[0]
    # SciPy's time is its best CPU time: its 30-100 ms runs are preempted on a busy machine,
    # ep's ~1 ms runs rarely are, so best wall times would flatter ep (by ~1.5x at load 6 on 2
    # cores). ep's is its best wall time, which for such short runs is its CPU time.
    scipy_t = scipy_run["cpu_time_s"]
    inv = ["energy", "gravity_norm", "spin_along_gravity"]
    inv_label = {"energy": "energy", "gravity_norm": "Casimir \\|Γ\\|²", "spin_along_gravity": "Casimir Π·Γ"}
    rtol = ep["adaptive"]["dopri5"]["rtol"]
    flags = cas["compiler"]

    rows = [
        "| quantity | ep | anchor | ratio | target | met |",
        "|---|---|---|---|---|---|",
        f"| `rhs` per call | {fmt_ns(pc['rhs_ns'])} (generated) | {fmt_ns(cf['rhs']['ns_per_call'])} (CasADi C, `{flags}`) "
        f"| ep / CasADi = {show(rhs_r)} | ≤ 1.0 | {yes(rhs_ratio <= 1.0)} |",
        f"| `jacobian` per call | {fmt_ns(pc['jacobian_ns'])} (generated, dense 6×6) | {fmt_ns(cf['jacobian']['ns_per_call'])} "
        f"(CasADi C, sparse: {cf['jacobian']['nnz_out']} nonzeros) | ep / CasADi = {show(jac_r)} | ≤ 1.0 | {yes(jac_ratio <= 1.0)} |",
        f"| `jacobian` per call, both dense | {fmt_ns(pc['jacobian_ns'])} | {fmt_ns(cf['jacobian_dense']['ns_per_call'])} (CasADi, densified) "
        f"| ep / CasADi = {show(jac_dense_r)} | ≤ 1.0 | {yes(jac_dense_ratio <= 1.0)} |",
    ]
    label = {"dopri5": "Dopri5", "dop853": "Dop853"}
    for name, run in adaptive.items():
        speedup = scipy_t / run["wall_time_s"]
        e = err(run)
        rows += [
            f"| heavy top, t ∈ [0, 100], rtol {rtol:g}: time | {fmt_t(run['wall_time_s'])} ({label[name]}) "
            f"| {fmt_t(scipy_t)} CPU (SciPy DOP853, SymPy rhs via lambdify `{sci['lambdify_backend']}`; best wall {fmt_t(scipy_run['wall_time_s'])}) "
            f"| SciPy / ep = **{speedup:.0f}×** | ≥ 100× | {yes(speedup >= 100)} |",
            f"| same ({label[name]}): evaluations of the rhs | {run['evaluations']} | {scipy_run['evaluations']} | {run['evaluations'] / scipy_run['evaluations']:.2f} | — | — |",
            f"| same ({label[name]}): error at t = 100 (max-norm) | {fmt_e(e)} | {fmt_e(scipy_err)} | ep / SciPy = {e / scipy_err:.2f} | ≤ 1 | {yes(e <= max(scipy_err, ref_bound))} |",
        ]
        m = matched[name]
        if m is not None:
            m_run = m["run"]
            m_speedup = scipy_t / m_run["wall_time_s"]
            rows.append(
                f"| at equal or better accuracy: time | {fmt_t(m_run['wall_time_s'])} ({label[name]}, rtol {m['rtol']:g}, error {fmt_e(err(m_run))}) "
                f"| {fmt_t(scipy_t)} CPU (error {fmt_e(scipy_err)}) | SciPy / ep = **{m_speedup:.0f}×** | ≥ 100× | {yes(m_speedup >= 100)} |"
            )
        else:
            rows.append(f"| at equal or better accuracy | no {label[name]} tolerance in the sweep matched SciPy's error | | | ≥ 100× | **no** |")
    for k in inv:
        ok = mid["drift"][k] <= ROUND_OFF and scipy_run["drift"][k] > ROUND_OFF
        rows.append(
            f"| max drift of the {inv_label[k]} | {fmt_e(mid['drift'][k])} (implicit midpoint, h = {ep['implicit_midpoint']['dt']:g}) "
            f"| {fmt_e(scipy_run['drift'][k])} (SciPy DOP853, rtol {scipy_run['rtol']:g}) "
            f"| SciPy / ep = {scipy_run['drift'][k] / max(mid['drift'][k], 1e-300):.0f}× | ep at round-off (≤ {ROUND_OFF:g}), SciPy not | {yes(ok)} |"
        )
    headline = "\n".join(rows)

    # Details: every run.
    def run_row(name, run, e):
        d = run["drift"]
        t = fmt_t(run["wall_time_s"])
        if "cpu_time_s" in run:
            t = f"{fmt_t(run['cpu_time_s'])} CPU, {t} wall"
        return (
            f"| {name} | {t} | {run['steps']} | {run['evaluations']} | {fmt_e(e)} "
            f"| {fmt_e(d['energy'])} | {fmt_e(d['gravity_norm'])} | {fmt_e(d['spin_along_gravity'])} |"
        )

    runs = [
        "| run (t ∈ [0, 100]) | time (ep: wall) | steps | rhs evaluations | error at t = 100 | energy drift | \\|Γ\\|² drift | Π·Γ drift |",
        "|---|---|---|---|---|---|---|---|",
        run_row(f"SciPy DOP853, rtol {scipy_run['rtol']:g}, atol {scipy_run['atol']:g}", scipy_run, scipy_err),
        run_row(f"SciPy DOP853, rtol {sci['dop853_tight']['rtol']:g}, atol {sci['dop853_tight']['atol']:g} (one run)",
                sci["dop853_tight"], err(sci["dop853_tight"])),
    ]
    for name in adaptive:
        for entry in ep["adaptive_sweeps"][f"{name}_sweep"]:
            runs.append(run_row(f"ep {label[name]}, rtol {entry['rtol']:g}, atol {entry['atol']:g}", entry["run"], err(entry["run"])))
    runs.append(run_row(f"ep implicit midpoint, h = {ep['implicit_midpoint']['dt']:g}", mid, err(mid)))
    runs.append(run_row(f"ep Gauss6, h = {ep['gauss6']['dt']:g} (one run)", g6, err(g6)))
    runs_table = "\n".join(runs)

    lam = sci["lambdify_ns_per_call_with_asarray"]
    per_call = "\n".join(
        [
            "| function | ns per call |",
            "|---|---|",
            f"| ep generated `rhs` / `jacobian` | {pc['rhs_ns']:.1f} / {pc['jacobian_ns']:.1f} |",
            f"| ep hand-written oracle (`ep_tests::oracles::HeavyTop`, nalgebra) `rhs` / `jacobian` | {pc['hand_rhs_ns']:.1f} / {pc['hand_jacobian_ns']:.1f} |",
            f"| CasADi C `{flags}`: `rhs` / sparse `jacobian` / dense `jacobian` | {cf['rhs']['ns_per_call']:.1f} / {cf['jacobian']['ns_per_call']:.1f} / {cf['jacobian_dense']['ns_per_call']:.1f} |",
            f"| CasADi C `{cas_native['compiler']}` (information): same three | {cnf['rhs']['ns_per_call']:.1f} / {cnf['jacobian']['ns_per_call']:.1f} / {cnf['jacobian_dense']['ns_per_call']:.1f} |",
            f"| CasADi C `{flags}`, parameters folded in as constants (information): `rhs` / `jacobian` | {cf['rhs_const']['ns_per_call']:.1f} / {cf['jacobian_const']['ns_per_call']:.1f} |",
            "| SymPy `lambdify` rhs incl. `np.asarray` as solve_ivp calls it: "
            + ", ".join(f"`{k}` {v:.0f}" for k, v in lam.items())
            + f" (integrated with `{sci['lambdify_backend']}`) | |",
        ]
    )

    model, cpus, rustc, cc, loadavg = machine()
    v = sci["versions"]
    text = f"""## Anchors: ep against SymPy + SciPy and CasADi (heavy top)

Command: `{args.command}` (from the repository root; `--quick` for a smoke run).
Machine: {model}, {cpus} CPUs; {platform.system()} {platform.release()}; {rustc}; {cc};
Python {v['python']}, SymPy {v['sympy']}, NumPy {v['numpy']}, SciPy {v['scipy']}, CasADi {cas_meta['casadi']}.
Load average when the table was written: {loadavg}.

Problem: the heavy top `ep_systems::HeavyTop::default()` (I = (1, 1.5, 2.5), chi = (0.1, 0.2, 0.9), m g = 1),
x0 = {tuple(ep['x0'])}, t ∈ [0, {ep['t_end']:g}]. Per-call times are the best of {pc['repeats']} passes of
{pc['calls']} calls at a perturbed state (same loop in Rust and C) and of {cas['rounds']} interleaved rounds of ep and C;
the ratios are the median over the rounds of the ratio within a round (the range in brackets);
integration times the best of {ep['runs']} runs each: ep's wall time, SciPy's CPU time (`time.process_time`; its
30–100 ms runs are preempted on a busy machine where ep's ~1 ms runs are not, so its wall time would flatter ep).
Rust: release profile (opt-level 3, no target-cpu=native); C: `{flags}` (no -march=native, the same baseline target).

{headline}

Error at t = 100: max-norm distance from ep Gauss6 at h = {ep['reference']['dt']:g}; that reference is within
{fmt_e(ref_bound)} of both Gauss6 at h = {ep['reference']['coarse_dt']:g} and SciPy DOP853 at rtol {sci['dop853_tight']['rtol']:g}.
Drifts: max over every accepted step of |I(x(t)) − I(x0)|.

### Details

{runs_table}

{per_call}
"""
    sys.stdout.write(text)
    with open(args.results, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
