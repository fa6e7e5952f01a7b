#!/usr/bin/env python3
"""Leave-one-out over the development recordings for every threshold that a
real recording chose (docs/tracking.md, "Development and validation").

For each threshold and each candidate value, every development recording is
tracked with laflector-tracker and scored with a loss:
  - a counting example: |unique confirmed tracks - label|;
  - a recording without labels: 1 when a confirmed track sat on static
    structure (evidence grid) for 1 s or more, plus the confirmed tracks at
    once beyond the people known to be there (stationary_legs: 4), plus the
    unique tracks beyond the fewest any candidate gives, relative to that
    fewest (every rule here was made to remove spurious tracks; the labelled
    counting examples guard against removing people).
Leave-one-out: for each development recording, the value that minimises the
summed loss of the other development recordings (ties: the shipped value,
then the smaller), and that value's loss and figures on the left-out one.
Then the value all development recordings choose, scored on validation.

  scripts/leave_one_out.py [--build build] [--data ../shared/data] [--out DIR] [--only NAME]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

DEVELOPMENT = ["counting_example1", "counting_example2", "counting_example3", "counting_example4",
               "stationary_legs_2to4_people", "stationary_populated_1", "corridor_sick_walkers"]
VALIDATION = ["counting_example5", "counting_example6", "counting_example7", "counting_example8",
              "stationary_populated_2", "stationary_populated_3"]
KNOWN_MAX_PEOPLE = {"stationary_legs_2to4_people": 4}

# name -> (shipped value, candidates, which options file, YAML for a value)
THRESHOLDS = {
    "flicker_flips": (150, [0, 50, 150, 400], "detector", lambda v: "background:\n  flicker_flips: %d\n" % v),
    "beside_distance_m": (0.5, [0.0, 0.3, 0.5, 0.7], "tracker",
                          lambda v: "lifecycle:\n  beside_distance_m: %g\n" % v),
    "confirm_min_travel_m": (0.3, [0.0, 0.15, 0.3, 0.5], "tracker",
                             lambda v: "lifecycle:\n  confirm_min_travel_m: %g\n" % v),
    "attached_gap_beams": (3, [-1, 0, 1, 3, 6], "detector", lambda v: "attached_gap_beams: %d\n" % v),
    "range_limit_margin_m": (0.05, [0.0, 0.05, 0.1, 0.2], "detector",
                             lambda v: "range_limit_margin_m: %g\nrange_limit_margin_rel: %g\n" % (v, 0.01 if v else 0.0)),
}


def run(args, name, option_kind, yaml_text, tag):
    out = os.path.join(args.out, tag)
    os.makedirs(out, exist_ok=True)
    site = os.path.join(args.out, "site.yaml")
    if not os.path.exists(site):
        open(site, "w").write("sensors:\n  - name: lidar\n")
    if name.startswith("counting_example"):
        inp = os.path.join(args.data, "ros2", name)
    else:
        inp = os.path.join(args.data, "ros1", name + ".bag")
    opt = os.path.join(out, "options.yaml")
    open(opt, "w").write(yaml_text)
    summary = os.path.join(out, name + ".json")
    if not os.path.exists(summary):
        flag = "--detector-options" if option_kind == "detector" else "--options"
        subprocess.run([os.path.join(args.build, "bin", "laflector-tracker"), "--site", site, "--input", inp,
                        "--tracks-csv", os.path.join(out, name + ".csv"), "--summary-json", summary, "--quiet",
                        flag, opt], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.load(open(summary))


def loss(name, j, labels, fewest):
    if name in labels:
        return abs(j["unique_tracks"] - labels[name])
    extra = max(0, j["max_concurrent"] - KNOWN_MAX_PEOPLE[name]) if name in KNOWN_MAX_PEOPLE else 0
    return (1 if j["max_on_static_s"] >= 1.0 else 0) + extra + (j["unique_tracks"] - fewest) / max(1, fewest)


def figure(name, j, labels):
    if name in labels:
        return "%d/%d tracks" % (j["unique_tracks"], labels[name])
    return "%d tracks, %d at once, %.2f s on static" % (j["unique_tracks"], j["max_concurrent"], j["max_on_static_s"])


def choose(values, shipped, total):
    return min(values, key=lambda v: (total(v), v != shipped, v))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", default=None, help="one threshold")
    args = ap.parse_args()
    args.out = args.out or tempfile.mkdtemp(prefix="laflector-loo.")
    labels = {r["bag"]: int(r["unique_people"])
              for r in csv.DictReader(open(os.path.join(args.data, "labels", "counting_unique_people.csv")))}
    for tname, (shipped, values, kind, yaml_of) in THRESHOLDS.items():
        if args.only and tname != args.only:
            continue
        res = {}  # (value, recording) -> summary
        for v in values:
            for name in DEVELOPMENT + VALIDATION:
                res[(v, name)] = run(args, name, kind, yaml_of(v), "%s_%s" % (tname, v))
        fewest = {n: min(res[(v, n)]["unique_tracks"] for v in values) for n in DEVELOPMENT + VALIDATION}
        L = {(v, n): loss(n, res[(v, n)], labels, fewest[n]) for (v, n) in res}
        print("== %s (shipped %s; candidates %s)" % (tname, shipped, values))
        print("  loss per value, development: " +
              ", ".join("%s: %.2f" % (v, sum(L[(v, n)] for n in DEVELOPMENT)) for v in values))
        print("  %-28s %8s %5s  %s" % ("left out", "choice", "loss", "figure on the left-out recording"))
        for out_name in DEVELOPMENT:
            v = choose(values, shipped, lambda x: sum(L[(x, n)] for n in DEVELOPMENT if n != out_name))
            print("  %-28s %8s %5.2f  %s" % (out_name, v, L[(v, out_name)], figure(out_name, res[(v, out_name)], labels)))
        v = choose(values, shipped, lambda x: sum(L[(x, n)] for n in DEVELOPMENT))
        print("  development chooses %s; validation loss %.2f (shipped %s: %.2f)" %
              (v, sum(L[(v, n)] for n in VALIDATION), shipped, sum(L[(shipped, n)] for n in VALIDATION)))
        for n in VALIDATION:
            print("    %-26s %s" % (n, figure(n, res[(v, n)], labels)))
        sys.stdout.flush()
    print("outputs: %s" % args.out)


if __name__ == "__main__":
    main()
