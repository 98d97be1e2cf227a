#!/usr/bin/python3
"""Converts VPR-Bench's ground_truth_new.npy to the per-query list CSV `ratslam` reads.

  tools/vprbench_ground_truth.py DATASET/ground_truth_new.npy [--query-folder DATASET/query]
                                 [--reference-folder DATASET/ref] [--out ground_truth.csv]

VPR-Bench stores, for each query, [query_index, [reference indices]] in a NumPy object array,
which only a pickle load can read (ratslam never unpickles; this script does, with numpy's
allow_pickle, so run it only on files you trust). Indices are positions in each folder's natural
name order (VPR-Bench numbers its images, so that is their numeric order), the order `ratslam`
lists a folder in. The CSV (`query_index,query_file,ref_indices`, references `;`-separated) names
each query's file, so `ratslam` checks that both sides agree on the order. Then:

  ratslam eval --images DATASET/ref --images DATASET/query --ground-truth ground_truth.csv ...
  ratslam match --reference DATASET/ref --query DATASET/query --ground-truth ground_truth.csv ...

Errors (an index out of range, an empty reference list, a malformed row) name the row.
"""
import argparse
import os
import re
import sys

import numpy as np

IMAGE_EXTENSIONS = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"}


def natural_key(name):
    """ratslam's natural_less: digit runs compare as numbers, fewer leading zeros first."""
    key = []
    for run in re.findall(r"\d+|\D+", name):
        key.append((0, int(run), len(run), "") if run.isdigit() else (1, 0, 0, run))
    return key


def list_images(folder):
    try:
        names = [n for n in os.listdir(folder)
                 if os.path.splitext(n)[1].lower() in IMAGE_EXTENSIONS
                 and os.path.isfile(os.path.join(folder, n))]
    except OSError as e:
        sys.exit(f"error: {folder}: {e.strerror}")
    if not names:
        sys.exit(f"error: {folder} holds no images")
    return sorted(names, key=natural_key)


def indices_of(value, row):
    """A row's reference indices as a list of ints (a list, an array or a single number)."""
    values = np.atleast_1d(np.asarray(value, dtype=object)).ravel().tolist()
    out = []
    for v in values:
        if isinstance(v, (bool, np.bool_)) or not float(v).is_integer() or v < 0:
            raise ValueError(f"row {row}: reference index {v!r} is not a non-negative integer")
        out.append(int(v))
    return out


def convert(npy_path, query_names, reference_count):
    """The CSV rows (query_index, query_file, [refs]) of a VPR-Bench ground truth."""
    gt = np.load(npy_path, allow_pickle=True)
    if gt.ndim != 2 or gt.shape[1] != 2:
        raise ValueError(f"{npy_path}: expected rows of [query_index, [reference indices]], "
                         f"got an array of shape {gt.shape}")
    rows, seen = [], set()
    for row, (query, refs) in enumerate(gt):
        q = indices_of(query, row)
        if len(q) != 1:
            raise ValueError(f"row {row}: query index {query!r} is not one integer")
        q = q[0]
        if q >= len(query_names):
            raise ValueError(f"row {row}: query index {q} is out of range: the query folder has "
                             f"{len(query_names)} images")
        if q in seen:
            raise ValueError(f"row {row}: query index {q} appears twice")
        seen.add(q)
        r = indices_of(refs, row)
        if not r:
            raise ValueError(f"row {row}: query {q} has an empty reference list")
        if reference_count is not None and max(r) >= reference_count:
            raise ValueError(f"row {row}: reference index {max(r)} of query {q} is out of "
                             f"range: the reference folder has {reference_count} images")
        rows.append((q, query_names[q], r))
    return rows


def write_csv(rows, out):
    lines = ["query_index,query_file,ref_indices"]
    lines += [f"{q},{name},{';'.join(str(i) for i in refs)}" for q, name, refs in rows]
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, out)  # nothing half-written is left under the final name


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("npy", help="VPR-Bench ground_truth_new.npy")
    parser.add_argument("--query-folder", help="the query images (default: query/ beside NPY)")
    parser.add_argument("--reference-folder",
                        help="the reference images, to check the indices (default: ref/ beside "
                             "NPY, when it exists)")
    parser.add_argument("--out", default="ground_truth.csv", help="CSV to write")
    args = parser.parse_args(argv)
    here = os.path.dirname(os.path.abspath(args.npy))
    query_folder = args.query_folder or os.path.join(here, "query")
    reference_folder = args.reference_folder or os.path.join(here, "ref")
    references = None
    if args.reference_folder or os.path.isdir(reference_folder):
        references = len(list_images(reference_folder))
    try:
        rows = convert(args.npy, list_images(query_folder), references)
    except (ValueError, TypeError, OSError) as e:
        sys.exit(f"error: {e}")
    write_csv(rows, args.out)
    print(f"{args.out}: {len(rows)} queries")


if __name__ == "__main__":
    main()
