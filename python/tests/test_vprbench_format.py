"""A VPR-Bench-format folder (ref/, query/, ground_truth_new.npy written by numpy) converted with
tools/vprbench_ground_truth.py gives the same figures as our correspondence CSV of the same
ground truth; ratslam refuses the .npy itself with the way to convert it."""
import os
import subprocess
import sys

import numpy as np
import pytest

import ratslam
from conftest import block_texture, write_pgm

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "vprbench_ground_truth.py")
PLACES = 12
# Query i shows place ORDER[i]: not the reference order, so the indices must be followed.
ORDER = [3, 0, 7, 1, 11, 5, 9, 2, 10, 4, 8, 6]


@pytest.fixture
def vprbench(tmp_path):
    rng = np.random.default_rng(7)
    root = tmp_path / "dataset"
    (root / "ref").mkdir(parents=True)
    (root / "query").mkdir()
    places = [block_texture(rng) for _ in range(PLACES)]
    for p, image in enumerate(places):
        write_pgm(root / "ref" / ("%d.pgm" % p), image)
    # VPR-Bench's form: an object array of [query_index, list of reference indices]; here each
    # query's place and its neighbours (what our table says at tolerance 1).
    gt = np.empty((PLACES, 2), dtype=object)
    table = ["index,ref,query"]
    inverse = {p: i for i, p in enumerate(ORDER)}
    for i, p in enumerate(ORDER):
        noise = rng.integers(-3, 4, size=places[p].shape)
        write_pgm(root / "query" / ("%d.pgm" % i),
                  np.clip(places[p].astype(np.int16) + noise, 0, 255).astype(np.uint8))
        gt[i, 0] = i
        gt[i, 1] = list(range(max(0, p - 1), min(PLACES, p + 2)))
    for p in range(PLACES):
        table.append("%d,ref/%d.pgm,query/%d.pgm" % (p, p, inverse[p]))
    np.save(root / "ground_truth_new.npy", gt)
    (root / "table.csv").write_text("\n".join(table) + "\n")
    return root


def convert(npy, out, *extra):
    return subprocess.run([sys.executable, TOOL, str(npy), "--out", str(out), *extra],
                          capture_output=True, text=True)


def test_converted_vprbench_ground_truth_gives_our_csvs_figures(vprbench, tiny_config, tmp_path):
    csv = tmp_path / "list.csv"
    done = convert(vprbench / "ground_truth_new.npy", csv)
    assert done.returncode == 0, done.stderr
    lines = csv.read_text().splitlines()
    assert lines[0] == "query_index,query_file,ref_indices"
    assert lines[1] == "0,0.pgm,2;3;4"  # query 0 shows place 3
    assert len(lines) == PLACES + 1
    images = [str(vprbench / "ref"), str(vprbench / "query")]

    def evaluate(ground_truth, tolerance, name):
        return ratslam.evaluate(images=images, ground_truth=str(ground_truth),
                                out_dir=str(tmp_path / name), configs=[tiny_config],
                                thresholds=[0.0, 0.05, 1.0], tolerance=tolerance,
                                full_runs=False)

    listed = evaluate(csv, -1, "listed")
    ours = evaluate(vprbench / "table.csv", 1, "ours")
    assert listed["ground_truth"]["kind"] == "reference_lists"
    assert ours["ground_truth"]["kind"] == "traversals"
    assert listed["positives"] == ours["positives"] == PLACES
    (a,), (b,) = listed["configs"], ours["configs"]
    for key in ("best_f1", "precision_at_best_f1", "recall_at_best_f1",
                "recall_at_100_precision", "auc", "curve", "recall_at_n"):
        assert a[key] == b[key], key
    # Every query's own place is its nearest reference: Recall@1 is 1.
    assert [r["n"] for r in a["recall_at_n"]] == [1, 5, 10, 20]
    assert a["recall_at_n"][0]["recall"] == 1.0
    assert a["best_f1"] == 1.0


def test_npy_is_refused_with_the_conversion_and_bad_rows_are_named(vprbench, tiny_config,
                                                                  tmp_path):
    images = [str(vprbench / "ref"), str(vprbench / "query")]
    with pytest.raises(RuntimeError, match="tools/vprbench_ground_truth.py"):
        ratslam.evaluate(images=images, ground_truth=str(vprbench / "ground_truth_new.npy"),
                         out_dir=str(tmp_path / "out"), configs=[tiny_config])
    assert not os.path.exists(tmp_path / "out" / "summary.json")
    for row, bad, message in ((4, [99], "reference index 99"), (2, [], "empty reference list")):
        gt = np.load(vprbench / "ground_truth_new.npy", allow_pickle=True)
        gt[row, 1] = bad
        np.save(tmp_path / "bad.npy", gt)
        done = convert(tmp_path / "bad.npy", tmp_path / "bad.csv",
                       "--query-folder", str(vprbench / "query"),
                       "--reference-folder", str(vprbench / "ref"))
        assert done.returncode != 0
        assert "row %d" % row in done.stderr and message in done.stderr, done.stderr
        assert not os.path.exists(tmp_path / "bad.csv")
