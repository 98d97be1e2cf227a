"""System.save / System.load / System.localise: a map saved from Python, continued in a second
session, and localised against; and the module's names."""
import re

import numpy as np
import pytest

import ratslam
from conftest import block_texture


def route(seed, places=40):
    """A route of distinct places, each a block texture, and its odometry (1 m/s, a gentle turn)."""
    rng = np.random.default_rng(seed)
    return [block_texture(rng) for _ in range(places)]


def drive(system, images, noise_seed=None):
    """Steps every image with the same odometry; noise_seed: +-2 grey levels of noise."""
    rng = np.random.default_rng(noise_seed) if noise_seed is not None else None
    results = []
    for image in images:
        if rng is not None:
            noise = rng.integers(-2, 3, size=image.shape)
            image = np.clip(image.astype(np.int16) + noise, 0, 255).astype(np.uint8)
        results.append(system.step(image, vtrans=1.0, vrot=0.1, dt=0.5))
    return results


def test_a_saved_map_loads_back_as_it_was(tiny_config, tmp_path):
    system = ratslam.System.from_config(tiny_config)
    drive(system, route(1))
    path = str(tmp_path / "map.db")
    system.save(path)
    loaded = ratslam.System.load(path)
    assert loaded.frames == system.frames == 40
    assert loaded.templates == system.templates == 40
    assert loaded.frontend == "raw"
    np.testing.assert_array_equal(loaded.experiences, system.experiences)
    np.testing.assert_array_equal(loaded.links, system.links)
    assert loaded.pose_cell_best == system.pose_cell_best
    (session,) = loaded.sessions
    assert (session["session"], session["first_frame"], session["frames"]) == (1, 0, 40)
    assert session["input"] == "python"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", session["started"])
    assert loaded.sessions == system.sessions


def test_save_refuses_an_existing_store_and_an_empty_system(tiny_config, tmp_path):
    system = ratslam.System.from_config(tiny_config)
    with pytest.raises(ValueError, match="no frame"):
        system.save(str(tmp_path / "empty.db"))
    assert not (tmp_path / "empty.db").exists()
    drive(system, route(2, places=3))
    path = tmp_path / "map.db"
    system.save(str(path))
    before = path.read_bytes()
    with pytest.raises(ratslam.MapStoreError, match="map.db: a map store already exists"):
        system.save(str(path))
    assert path.read_bytes() == before


def test_load_names_a_missing_store(tmp_path):
    with pytest.raises(ratslam.MapStoreError, match="nothing.db: no such map store"):
        ratslam.System.load(str(tmp_path / "nothing.db"))


def test_a_loaded_map_extended_by_a_second_session_closes_onto_the_first(tiny_config, tmp_path):
    images = route(3)
    first = ratslam.System.from_config(tiny_config)
    drive(first, images)
    path = str(tmp_path / "day1.db")
    first.save(path)
    second = ratslam.System.load(path)
    results = drive(second, images, noise_seed=4)
    # The second session's frames are numbered on from the first's.
    assert [r.frame for r in results] == list(range(40, 80))
    # Its places are the first session's: recognised at their templates (ids 0-39).
    recognised = [r for r in results if not r.template_new and r.template_id < 40]
    assert len(recognised) >= 36
    # Links join the two sessions' experiences (ids below and from the first session's count).
    old = len(first.experiences)
    links = second.links
    crossing = [(a, b) for a, b in zip(links["from"], links["to"]) if (a < old) != (b < old)]
    assert crossing
    # The second session began at no experience: not linked on from where the first one ended.
    assert results[0].action_src == -1
    assert [s["session"] for s in second.sessions] == [1, 2]
    assert second.sessions[1]["first_frame"] == 40 and second.sessions[1]["frames"] == 40
    # Saved again, both sessions come back.
    path2 = str(tmp_path / "day2.db")
    second.save(path2)
    again = ratslam.System.load(path2)
    assert again.sessions == second.sessions
    np.testing.assert_array_equal(again.links, second.links)


def test_localise_recognises_the_map_without_changing_it(tiny_config, tmp_path):
    images = route(5)
    system = ratslam.System.from_config(tiny_config)
    drive(system, images)
    path = str(tmp_path / "map.db")
    system.save(path)
    loaded = ratslam.System.load(path)
    experiences, links = loaded.experiences.copy(), loaded.links.copy()
    results = [loaded.localise(image, vtrans=1.0, vrot=0.1, dt=0.5) for image in images]
    assert [r.frame for r in results] == list(range(40))
    assert results[0].time == 0.0 and results[1].time == pytest.approx(0.5)
    # Every place is one of the map's, exactly: recognised at its own template.
    assert [r.template_id for r in results] == list(range(40))
    assert all(r.match_error == pytest.approx(0.0, abs=1e-12) for r in results)
    assert sum(r.experience_id >= 0 for r in results) >= 30
    for r in results:
        if r.experience_id >= 0:
            assert loaded.experiences["template_id"][r.experience_id] == r.template_id
            assert r.map_pose == pytest.approx(tuple(
                loaded.experiences[r.experience_id][k] for k in ("x", "y", "th")))
    np.testing.assert_array_equal(loaded.experiences, experiences)
    np.testing.assert_array_equal(loaded.links, links)
    assert loaded.templates == 40 and loaded.frames == 40
    # A place the map has never seen is not recognised.
    unknown = loaded.localise(block_texture(np.random.default_rng(99)), vtrans=1.0, dt=0.5)
    assert (unknown.template_id, unknown.experience_id) == (-1, -1)


def test_a_loaded_map_takes_only_images_of_its_size(tiny_config, tmp_path):
    system = ratslam.System.from_config(tiny_config)
    drive(system, route(6, places=3))
    path = str(tmp_path / "map.db")
    system.save(path)
    loaded = ratslam.System.load(path)
    small = np.zeros((16, 32), dtype=np.uint8)
    with pytest.raises(ValueError, match="32x16 but earlier frames are 64x32"):
        loaded.step(small)
    with pytest.raises(ValueError, match="32x16 but earlier frames are 64x32"):
        loaded.localise(small)


def test_names_follow_the_csv_columns_and_state_is_read_through_properties(tiny_config):
    system = ratslam.System.from_config(tiny_config)
    drive(system, route(7, places=3))
    # experiences.csv: id,x,y,th,template_id,time; links.csv: from,to,d,heading,facing,dt.
    assert system.experiences.dtype.names == ("id", "x", "y", "th", "template_id", "time")
    assert system.links.dtype.names == ("from", "to", "d", "heading", "facing", "dt")
    for name in ("frames", "templates", "experiences", "links", "pose_cell_best", "sessions"):
        assert isinstance(getattr(type(system), name), property), name
    for name in ("step", "localise", "save"):
        assert callable(getattr(system, name))
    assert "template_id" in ratslam.__doc__ and "property" in ratslam.__doc__


def test_docstrings_list_the_registry_front_ends():
    doc = ratslam.System.__init__.__doc__
    for name in ("raw", "hsi", "ft", "gist"):
        assert f"'{name}'" in doc
    assert "'semantic'" not in doc  # it needs a detector's options: not built from Python
    assert "'gist'" in ratslam.evaluate.__doc__
