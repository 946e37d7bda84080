#!/usr/bin/env python3
"""The verdict table of docs/validation.md from a `rheoband validate --paper` summary.

usage: paper_table.py DIR
Prints one markdown row per check: name, the paper's number, this engine's numbers (mean +- block
sem of single runs; fitted numbers without errors), verdict or "pending: k of n runs".
"""
import json
import os
import sys


def ms(v, digits=3):
    if v is None or v.get("mean") is None:
        return "-"
    if v.get("sem") is None:
        return "%.*g" % (digits, v["mean"])
    return "%.*g +- %.2g" % (digits, v["mean"], v["sem"])


def num(x, digits=3):
    return "-" if x is None else "%.*g" % (digits, x)


def measured(c):
    m = c["measured"]
    name = c["name"]
    if name == "bagnold":
        return "decade slopes " + ", ".join(
            "%s (%.0e..%.0e)" % (num(w["slope"]), w["rate_min"], w["rate_max"]) for w in m["decade_slopes"])
    if name == "yield_below_phi_j":
        return "; ".join("phi %.2f: sigma(1e-5) %s, slope %s" % (r["phi"], ms(r["sigma_1e-5"]), num(r["slope"]))
                         for r in m["per_phi"])
    if name == "isostatic_z":
        return "; ".join("phi %.2f: z_y %s, z(%.0e) %s" % (r["phi"], ms(r["z_y"]), r["rate_fast"], ms(r["z_fast"]))
                         for r in m["per_phi"])
    if name == "energy_u2z":
        return "; ".join("phi %.2f: %s" % (r["phi"], ms(r["E_over_u2_z"])) for r in m["per_phi"])
    if name == "negative_pressure":
        return "; ".join("%.0e: %s" % (r["rate"], ms(r["pressure"], 2)) for r in m["pressure"])
    if name == "non_monotonic":
        return "; ".join("phi %.2f: gdot* %s (%s sem)" % (r["phi"], num(r["rate_star"]), num(r["depth_sem"], 2))
                         for r in m["per_phi"])
    if name == "mu_peak":
        return "; ".join("phi %.2f: mu peak at %s, gdot* %s" % (r["phi"], num(r["rate_mu_peak"]), num(r.get("rate_star")))
                         for r in m["per_phi"])
    if name == "tau_a_collapse":
        return "max sigma-hat ratio %s over %d common points; z falls through 4 at gdot/u = %s" % (
            num(m["max_sigma_hat_ratio"]), len(m["points"]), ", ".join(num(x) for x in m["z_cross_rate_over_u"]))
    if name == "jamming":
        return "phi_J %s, zeta0 %s, alpha %s, beta %s (against 0.843: alpha %s, beta %s); sigma change 1e-5 to 1e-4 up to %s" % (
            num(m["phi_J"], 4), num(m["zeta0"]), num(m["alpha"]), num(m["beta"]),
            num(m["alpha_at_paper_phi_J"]), num(m["beta_at_paper_phi_J"]), num(m["sigma_change_1e-5_to_1e-4_max"], 2))
    if name == "low_rate_plateau":
        return "; ".join("phi %.2f: change %s" % (r["phi"], num(r["relative_change_1e-6_to_1e-5"], 2))
                         for r in m["per_phi"])
    return json.dumps(m)[:200]


def main():
    summary = json.load(open(os.path.join(sys.argv[1], "summary.json")))
    print("| check | paper | this engine | verdict |")
    print("|---|---|---|---|")
    for c in summary["checks"]:
        paper = ", ".join("%s %s" % (k, v) for k, v in c["paper"].items()) if c["paper"] else "-"
        verdict = c["status"] if c["verdict"] == "pending" else c["verdict"]
        text = measured(c) if c["runs_finished"] else "-"
        if c.get("not_stationary"):
            text += " (not stationary: %s)" % ", ".join(c["not_stationary"])
        print("| %s | %s | %s | %s |" % (c["name"], paper, text, verdict))
    print()
    print("%d of %d runs finished, %.0f wall seconds of single-core runs, %.3g particle-steps" % (
        summary["runs_finished"], summary["runs_planned"], summary["wall_seconds_finished"],
        summary["particle_steps_finished"]))


if __name__ == "__main__":
    main()
