#!/usr/bin/python3
"""How a session added with `ratslam run --extend` met the map it extended.

  tools/cross_session_check.py FIRST_RUN EXTEND_RUN [--tolerance N]

FIRST_RUN and EXTEND_RUN are the output folders of the run that made the map and of the
`--extend` run. The two traversals must be frame-aligned (frame i of both shows the same place,
as in Gardens Point Walking and Nordland). Prints: frames of the new session that matched a view
cell of the first, how many of those lie within N frames of the true place (the first session's
frames that used that view cell), frames that ran on the first session's experiences, and the
links that join the two sessions' experiences, and the map-level placement of the new session's
frames (as `ratslam eval`'s map_localised / map_wrong / map_new, docs/results.md "Map-level
scores"): on an experience made by a first-session frame within N frames of the true place, made
by a first-session frame elsewhere, or made in the new session.
"""
import argparse
import csv
import os
import sys


def read_csv(folder, name):
    path = os.path.join(folder, name)
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("first_run")
    parser.add_argument("extend_run")
    parser.add_argument("--tolerance", type=int, default=3, help="frames (default 3)")
    args = parser.parse_args()
    first = read_csv(args.first_run, "frames.csv")
    second = read_csv(args.extend_run, "frames.csv")
    links = read_csv(args.extend_run, "links.csv")
    if not first or not second:
        sys.exit("a frames.csv holds no frames")
    frames_of = {}
    for row in first:
        frames_of.setdefault(int(row["template_id"]), []).append(int(row["frame"]))
    first_cells = max(frames_of) + 1
    first_experiences = max(int(r["experience_id"]) for r in first) + 1
    maker = {}  # experience id -> first-session frame index that made it (first current after)
    for i, row in enumerate(first):
        maker.setdefault(int(row["experience_id"]), i)
    matched = right = on_first = 0
    localised = wrong = 0
    for i, row in enumerate(second):
        e = int(row["experience_id"])
        if e in maker:
            if abs(maker[e] - i) <= args.tolerance:
                localised += 1
            else:
                wrong += 1
        cell = int(row["template_id"])
        if cell < first_cells and row["template_new"] == "0":
            matched += 1
            if any(abs(f - i) <= args.tolerance for f in frames_of[cell]):
                right += 1
        if int(row["experience_id"]) < first_experiences:
            on_first += 1
    cross = sum(1 for l in links
                if (int(l["from"]) < first_experiences) != (int(l["to"]) < first_experiences))
    print(f"{len(second)} frames in the new session")
    print(f"matched a view cell of the first session: {matched}, "
          f"{right} of them within {args.tolerance} frames of the true place")
    print(f"on the first session's experiences: {on_first}")
    print(f"links between the sessions' experiences: {cross}")
    n = len(second)
    made_new = n - localised - wrong
    precision = localised / (localised + wrong) if localised + wrong else 1.0
    print(f"map: localised {localised / n:.3f}, wrong {wrong / n:.3f}, new {made_new / n:.3f}, "
          f"precision {precision:.3f}")


if __name__ == "__main__":
    main()
