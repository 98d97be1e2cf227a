#!/usr/bin/env python3
"""Table 1 of Deng et al. 2023 from two `ratslam eval` per-frame files (frames_NAME.csv) of the
same front end at the same threshold: the original frames and the brightness-shifted ones.

Over the frames of the perturbed traversal (segment >= --segment): a frame's match "changed" when
the frame it matched (reference_frame; -1 for a new template) differs from the original run's; a
changed frame is an error when its new decision is not a true loop closure (a false match, or
no match where the original run had one).

usage: brightness_change_table.py ORIGINAL.csv PERTURBED.csv [--segment 1]
"""
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    segment = int(argv[argv.index("--segment") + 1]) if "--segment" in argv else 1
    original, perturbed = read(argv[1]), read(argv[2])
    if len(original) != len(perturbed):
        sys.exit(f"{argv[1]} has {len(original)} frames but {argv[2]} has {len(perturbed)}")
    frames = changed = wrong = wrong_false = wrong_lost = 0
    for a, b in zip(original, perturbed):
        if a["image"] != b["image"]:
            sys.exit(f"frame {a['frame']}: image {a['image']} vs {b['image']}")
        if int(a["segment"]) < segment:
            continue
        frames += 1
        if a["reference_frame"] == b["reference_frame"]:
            continue
        changed += 1
        if b["outcome"] != "true":
            wrong += 1
            if b["outcome"] == "false":
                wrong_false += 1
            else:
                wrong_lost += 1
    rate = 100.0 * changed / frames if frames else 0.0
    err = 100.0 * wrong / changed if changed else 0.0
    print(f"frames {frames} changed {changed} ({rate:.2f}%) errors {wrong} ({err:.2f}%): "
          f"{wrong_false} false matches, {wrong_lost} other (new template / not a loop)")


if __name__ == "__main__":
    main(sys.argv)
