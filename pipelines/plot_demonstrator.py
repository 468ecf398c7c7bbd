#!/usr/bin/env python3
"""Runs the demonstrator (pipelines/demonstrator.yaml) from Python and plots
its CSV with matplotlib: the errors against the true object's optimal view
per iteration, the supervisor's state shaded.

    PYTHONPATH=build/python python3 pipelines/plot_demonstrator.py [--quick] [--set NAME=VALUE]... [-o FILE.png]

The graph's prepare step (training the knowledge base) runs first when its
file is missing, as `visatec run` does: several minutes the first time.
--quick is the CI's configuration (12 training views in a knowledge base of
its own, build/knowledge_quick, the start above the object): about a minute.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import visatec  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
QUICK = ["knowledge=../build/knowledge_quick", "output=../build/output/demonstrator_quick", "train_theta_to=30", "train_phi_from=90", "train_phi_to=180", "train_step=30",
         "start=[0.05, -0.03, 0.45, 3.14159265358979, 0, 0]", "max_iterations=30"]


def run(graph_file, overrides):
    """The graph's pending prepare steps first, each a run of its own, then the graph."""
    for step in visatec.load(graph_file, set=overrides, structure_only=True).prepare:
        if step["pending"]:
            print(f"preparing with {step['graph']}", flush=True)
            run(step["graph"], step["set"])
    graph = visatec.load(graph_file, set=overrides)
    report = graph.run()
    print(f"{graph.name}: {report.ticks} ticks in {report.wall_seconds:.1f} s", flush=True)
    return graph


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--graph", default=os.path.join(HERE, "demonstrator.yaml"))
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--quick", action="store_true", help="the CI's small configuration")
    parser.add_argument("-o", "--output", help="the PNG (default: beside the CSV, demonstrator_python.png)")
    args = parser.parse_args()
    overrides = (QUICK if args.quick else []) + args.set
    graph = run(args.graph, overrides)

    log = next(n for n in graph.nodes if n["type"] == "demonstrator.Log")
    csv_file = os.path.join(os.path.dirname(os.path.abspath(args.graph)), log["params"]["path"])
    with open(csv_file, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{csv_file}: no iterations")
    iteration = [int(r["iteration"]) for r in rows]
    figure, (angles, position) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for column, label in [("truth_angular_error_deg", "angular"), ("truth_roll_error_deg", "roll")]:
        angles.plot(iteration, [float(r[column]) for r in rows], marker="o", label=label)
    angles.set_ylabel("error to the optimal view, deg")
    angles.set_yscale("log")
    angles.legend()
    position.plot(iteration, [float(r["truth_position_error_mm"]) for r in rows], marker="o", color="tab:green")
    position.set_ylabel("position error, mm")
    position.set_xlabel("iteration")
    states = list(dict.fromkeys(r["state"] for r in rows))
    for axes in (angles, position):
        for r, i in zip(rows, iteration):
            axes.axvspan(i - 0.5, i + 0.5, color=f"C{states.index(r['state']) + 3}", alpha=0.12, lw=0)
    position.text(0.01, 0.95, "states: " + ", ".join(states), transform=position.transAxes, va="top", fontsize=8)
    figure.suptitle(f"{graph.name}: errors per iteration (shading: supervisor state)")
    figure.tight_layout()
    output = args.output or os.path.join(os.path.dirname(csv_file), "demonstrator_python.png")
    figure.savefig(output, dpi=100)
    last = rows[-1]
    print(f"final: {float(last['truth_position_error_mm']):.1f} mm, {float(last['truth_angular_error_deg']):.2f} deg, "
          f"roll {float(last['truth_roll_error_deg']):.3f} deg; CSV {csv_file}; plot {output}")


if __name__ == "__main__":
    main()
