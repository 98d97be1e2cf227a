"""ratslam.tune: the local path and the Dask path (a local cluster of two worker processes on
127.0.0.1) pick the same trial and write the same chosen INI."""
import numpy as np
import pytest

import ratslam
from conftest import block_texture, write_pgm

SPACE = "[space]\nsequence.length = 2, 4\nsequence.enhancement_radius = 2, 5\n"


@pytest.fixture
def route(tmp_path):
    """30 places (10 looks, so single frames are ambiguous) as ref/ and, with noise, qry/."""
    rng = np.random.default_rng(7)
    looks = [block_texture(rng) for _ in range(10)]
    order = rng.integers(0, 10, size=30)
    (tmp_path / "ref").mkdir()
    (tmp_path / "qry").mkdir()
    rows = ["index,ref,qry"]
    for p, k in enumerate(order):
        noise = rng.integers(-5, 6, size=looks[k].shape)
        query = np.clip(looks[k].astype(np.int16) + noise, 0, 255).astype(np.uint8)
        name = "img%02d.pgm" % p
        write_pgm(tmp_path / "ref" / name, looks[k])
        write_pgm(tmp_path / "qry" / name, query)
        rows.append("%d,ref/%s,qry/%s" % (p, name, name))
    (tmp_path / "truth.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "space.ini").write_text(SPACE)
    (tmp_path / "tiny.ini").write_text(
        "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n")
    return tmp_path


def tune_into(route, out, client=None):
    return ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                        str(route / out), space=str(route / "space.ini"),
                        config=str(route / "tiny.ini"), tolerance=1, client=client)


def test_tune_locally_writes_the_chosen_ini(route):
    summary = tune_into(route, "local")
    assert summary["trials"] == 4
    assert 0 <= summary["chosen_trial"] < 4
    assert summary["choose_best_f1"] > 0.5
    ini = (route / "local" / "chosen.ini").read_text()
    assert "uniqueness_threshold=" in ini.replace(" ", "")


def test_tune_by_the_map(route):
    """objective='map': each trial's map on both parts, the pick by the choose part's map."""
    (route / "map_space.ini").write_text(
        "[space]\nratslam.exp_anchor = template, reseat\nsequence.length = 2\n")
    summary = ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                           str(route / "map"), space=str(route / "map_space.ini"),
                           config=str(route / "tiny.ini"), tolerance=1, objective="map",
                           map_precision=0.9)
    assert summary["objective"] == "map"
    assert 0.0 <= summary["choose_map_localised"] <= 1.0
    assert 0.0 <= summary["report_map_precision"] <= 1.0
    assert "choose map" in (route / "map" / "report.md").read_text()
    with pytest.raises(ValueError, match="objective"):
        ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                     str(route / "bad"), objective="maps")
    with pytest.raises(ValueError, match="pick"):
        ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                     str(route / "bad"), pick="worst")
    with pytest.raises(ValueError, match="worst-set pick"):
        ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                     str(route / "bad"), objective="map", pick="worst-set")
    with pytest.raises(ValueError, match="map precision"):
        ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                     str(route / "bad"), objective="map", map_precision=1.5)


def test_tune_with_fixed_settings(route):
    """fixed=: a set's own settings (as --fixed); one the space varies is refused."""
    (route / "radius.ini").write_text("[space]\nsequence.enhancement_radius = 2, 5\n")
    summary = ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                           str(route / "fixed"), space=str(route / "radius.ini"),
                           config=str(route / "tiny.ini"), tolerance=1,
                           fixed="sequence.length=4")
    assert summary["trials"] == 2
    first = (route / "fixed" / "chosen.ini").read_text().splitlines()[0]
    assert "as tuned: set 1: sequence.length=4" in first
    with pytest.raises(RuntimeError, match="fixes 'sequence.length'"):
        ratslam.tune(str(route / "ref"), str(route / "qry"), str(route / "truth.csv"),
                     str(route / "clash"), space=str(route / "space.ini"),
                     config=str(route / "tiny.ini"), tolerance=1, fixed="sequence.length=4")
    assert not (route / "clash").exists()


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # tornado, inside distributed
def test_dask_cluster_picks_as_the_local_path(route):
    distributed = pytest.importorskip("distributed")
    local = tune_into(route, "local")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        remote = tune_into(route, "dask", client=client)
        # Two sets (the pair twice, other tolerances) through the workers: the per-set results
        # travel as JSON and are summed here as the local path sums them.
        two = dict(space=str(route / "space.ini"), config=str(route / "tiny.ini"), tolerance=1)
        sets = ([str(route / "ref")] * 2, [str(route / "qry")] * 2, str(route / "truth.csv"))
        remote_sets = ratslam.tune(*sets, str(route / "dask_sets"), client=client, **two)
    local_sets = ratslam.tune(*sets, str(route / "local_sets"), **two)
    assert remote_sets == local_sets
    assert (route / "dask_sets" / "report.md").read_text().count("**Calibration set") == 2
    assert remote == local
    assert (route / "dask" / "chosen.ini").read_text() == \
        (route / "local" / "chosen.ini").read_text()
    assert (route / "dask" / "trials.csv").read_text().count("\n") == 5


def test_tune_one_sequence_revisiting_itself(route):
    """images=: the reference's frames then the query's in one folder, a pair list; the split
    comes after half of the revisit frames."""
    seq = route / "seq"
    seq.mkdir()
    pairs = ["query_image,matching_image"]
    for f in range(60):
        src = route / ("ref" if f < 30 else "qry") / ("img%02d.pgm" % (f % 30))
        (seq / ("f%02d.pgm" % f)).write_bytes(src.read_bytes())
        if f >= 30:
            pairs.append("f%02d.pgm,f%02d.pgm" % (f, f - 30))
    (route / "pairs.csv").write_text("\n".join(pairs) + "\n")
    summary = ratslam.tune("", "", str(route / "pairs.csv"), str(route / "one"),
                           images=str(seq), min_gap=10, space=str(route / "space.ini"),
                           config=str(route / "tiny.ini"))
    assert summary["trials"] == 4
    report = (route / "one" / "report.md").read_text()
    assert "One sequence of 60 frames" in report
    assert "Frames 0..44 choose" in report
    with pytest.raises(ValueError, match="in pairs"):
        ratslam.tune(str(route / "ref"), "", str(route / "pairs.csv"), str(route / "x"),
                     images=str(seq))
    # The pair and the sequence as one calibration: lists, one ground truth per set.
    both = ratslam.tune([str(route / "ref")], [str(route / "qry")],
                        [str(route / "truth.csv"), str(route / "pairs.csv")], str(route / "both"),
                        images=[str(seq)], min_gap=10, tolerance=1,
                        space=str(route / "space.ini"), config=str(route / "tiny.ini"))
    assert both["trials"] == 4
    assert "**Calibration set 2.** One sequence" in (route / "both" / "report.md").read_text()
