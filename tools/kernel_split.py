#!/usr/bin/env python3
"""The joint stage's cost per joint-step of the intact and the broken-element kernel instances.

Reads two `crushlab bench --lab` reports of the same case and thread count, one window where few joints
have broken elements (before the peak) and one where many have (after it), and solves the two windows'
joint-stage seconds for the two costs, assuming each kernel's cost per joint-step is the same in both:

    tools/kernel_split.py PRE.json POST.json

e.g. with PRE from `--warmup-steps 0 --steps 33000` and POST from `--warmup-steps 33000 --steps 40000` of
bench/cases/ball_plane_quick.toml (docs/performance.md, "Where a lab run's time goes").
"""
import json
import sys


def window(path):
    """A report, its joint-steps in the intact and in the broken-element instance, its joint-stage seconds.
    The few joint-steps of the one-joint reference path (0.003 % after the quick run's peak) are left out."""
    with open(path) as f:
        w = json.load(f)
    js = w["window"]["joint_steps"]
    return w, js["intact_kernel"], js["unbonded_kernel"], w["stages_s"]["joints"]


def main(argv):
    if len(argv) != 3:
        print("usage: tools/kernel_split.py PRE.json POST.json", file=sys.stderr)
        return 2
    first, second = window(argv[1]), window(argv[2])
    (w1, a1, b1, s1), (_, a2, b2, s2) = first, second
    det = a1 * b2 - a2 * b1
    if det == 0:
        print("kernel_split: the two windows have the same kernel mix; nothing to solve", file=sys.stderr)
        return 2
    intact = (s1 * b2 - s2 * b1) / det
    broken = (a1 * s2 - a2 * s1) / det
    print(f"threads {w1['threads']}: intact {intact * 1e9:.1f} ns, broken-element {broken * 1e9:.1f} ns "
          f"per joint-step ({broken / intact:.1f} x)")
    for name, (w, a, b, s) in (("first", first), ("second", second)):
        wall = w["wall_s"]
        print(f"  {name} window: {w['steps']} steps after {w['warmup_steps']}, {w['ball_steps_per_second']:.3e} ball-steps/s; "
              f"joint stage {s:.2f} s ({s / wall * 100:.0f} % of {wall:.2f} s), broken-element kernel {b * broken:.2f} s "
              f"({b * broken / wall * 100:.0f} % of the wall time, {b / (a + b) * 100:.1f} % of the joint-steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
