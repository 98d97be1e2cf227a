"""ratslam.evaluate on a small generated two-traversal dataset with a known answer."""
import json
import os

import pytest

import ratslam


def test_evaluate_returns_the_summary_with_the_known_answer(tiny_traversals, tiny_config, tmp_path):
    out = tmp_path / "out"
    summary = ratslam.evaluate(
        images=[tiny_traversals["lap_a"], tiny_traversals["lap_b"]],
        ground_truth=tiny_traversals["ground_truth"], out_dir=str(out),
        configs=[tiny_config], thresholds=[0.0, 0.05, 1.0], tolerance=0)
    # 12 places twice; each lap_b frame has one true place in lap_a.
    assert summary["frames"] == 24
    assert summary["positives"] == 12
    assert summary["ground_truth"]["kind"] == "traversals"
    (config,) = summary["configs"]
    assert config["name"] == "raw_tiny"
    for key in ("best_f1", "precision_at_best_f1", "recall_at_best_f1",
                "recall_at_100_precision", "auc", "view_cells", "curve", "threshold_at_best_f1"):
        assert key in config
    # Threshold 0.05 lies between a place's repeat (< 0.02) and another place (~0.3).
    assert config["best_f1"] == 1.0
    assert config["threshold_at_best_f1"] == 0.05
    assert config["view_cells"] == 12
    assert [p["threshold"] for p in config["curve"]] == [0.0, 0.05, 1.0]
    # The dict is the summary.json written to out_dir.
    with open(out / "summary.json") as f:
        assert json.load(f)["configs"][0]["best_f1"] == config["best_f1"]
    assert os.path.exists(out / "runs" / "raw_tiny" / "experience_map.json")


def test_evaluate_takes_a_threshold_spec(tiny_traversals, tiny_config, tmp_path):
    summary = ratslam.evaluate(
        images=[tiny_traversals["lap_a"], tiny_traversals["lap_b"]],
        ground_truth=tiny_traversals["ground_truth"], out_dir=str(tmp_path / "out"),
        configs=[tiny_config], thresholds="0.01:0.1:4", full_runs=False)
    (config,) = summary["configs"]
    assert config["name"] == "raw_tiny"
    assert len(config["curve"]) == 4
    assert config["run_dir"] == ""


def test_evaluate_errors_carry_the_cpp_message(tiny_traversals, tmp_path):
    images = [tiny_traversals["lap_a"], tiny_traversals["lap_b"]]
    with pytest.raises(RuntimeError, match="missing.csv"):
        ratslam.evaluate(images=images, ground_truth=str(tmp_path / "missing.csv"),
                         out_dir=str(tmp_path / "out"), presets=["demo"])
    with pytest.raises(ValueError, match="fog"):
        ratslam.evaluate(images=images, ground_truth=tiny_traversals["ground_truth"],
                         out_dir=str(tmp_path / "out"), presets=["demo"], perturb="fog:x=1")
    with pytest.raises(ValueError, match="presets= or configs="):
        ratslam.evaluate(images=images, ground_truth=tiny_traversals["ground_truth"],
                         out_dir=str(tmp_path / "out"))
    assert not os.path.exists(tmp_path / "out" / "summary.json")
