"""ratslam.System from Python: building, feeding frames and odometry, reading the results."""
import math

import numpy as np
import pytest

import ratslam
from conftest import TINY_CONFIG, block_texture


def test_presets_are_listed_and_build_a_system():
    names = ratslam.presets()
    for name in ("stlucia", "irat", "oxford", "demo"):
        assert name in names
    system = ratslam.System.from_preset("irat")
    assert system.topic_root == "irat_red"
    assert system.frames == 0 and system.templates == 0
    assert ratslam.System(preset="oxford").topic_root == "/newcollege/"


def test_module_states_its_licence():
    assert ratslam.__license__ == "GPL-3.0-or-later"


def test_unknown_preset_raises_value_error_listing_the_presets():
    with pytest.raises(ValueError, match="nope") as info:
        ratslam.System.from_preset("nope")
    assert "stlucia" in str(info.value)


def test_config_file_builds_a_system(tiny_config):
    system = ratslam.System.from_config(tiny_config)
    assert system.topic_root == "tiny"
    assert system.backend  # a name such as "cpu"


def test_bad_config_key_raises_value_error_naming_the_key(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("[ratslam]\ntemplate_x_size=16\nvt_match_treshold=0.1\n")
    with pytest.raises(ValueError, match="vt_match_treshold") as info:
        ratslam.System.from_config(str(path))
    assert isinstance(info.value, ratslam.ConfigError)
    assert "bad.txt:3" in str(info.value)


def test_bad_config_value_raises_value_error_naming_the_key(tmp_path):
    path = tmp_path / "bad_value.txt"
    path.write_text("[ratslam]\nvt_match_threshold=-1\n")
    with pytest.raises(ValueError, match="vt_match_threshold"):
        ratslam.System.from_config(str(path))


def test_missing_config_file_raises_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="no_such.txt"):
        ratslam.System.from_config(str(tmp_path / "no_such.txt"))


def test_preset_or_config_exactly_one():
    with pytest.raises(ValueError, match="exactly one"):
        ratslam.System()
    with pytest.raises(ValueError, match="exactly one"):
        ratslam.System(preset="demo", config="x.txt")


def test_repeated_frame_is_recognised(tiny_config):
    rng = np.random.default_rng(1)
    a, b = block_texture(rng), block_texture(rng)
    system = ratslam.System.from_config(tiny_config)
    first = system.step(a)
    second = system.step(b, vtrans=0.5, vrot=0.0, dt=0.1)
    again = system.step(a, vtrans=0.5, vrot=0.0, dt=0.1)
    # Two different textures make two templates; the repeat matches the first exactly.
    assert (first.template_id, first.template_new) == (0, True)
    assert (second.template_id, second.template_new) == (1, True)
    assert (again.template_id, again.template_new) == (0, False)
    assert (again.view_id, again.is_new) == (0, False)  # the names before the CSV rule
    assert again.match_error == pytest.approx(0.0, abs=1e-12)
    assert math.isinf(first.match_error)  # nothing stored to compare with
    assert system.templates == 2 and system.frames == 3
    assert [r.frame for r in (first, second, again)] == [0, 1, 2]
    assert again.time == pytest.approx(0.2)


def test_grey_and_bgr_frames_of_the_same_scene_give_the_same_template(tiny_config):
    # A BGR frame's template is the mean of (B+G+R)/765: equal channels give the grey template.
    rng = np.random.default_rng(2)
    grey = block_texture(rng)
    bgr = np.repeat(grey[:, :, None], 3, axis=2)
    system = ratslam.System.from_config(tiny_config)
    system.step(grey)
    result = system.step(bgr, vtrans=0.1, dt=0.1)
    assert (result.template_id, result.template_new) == (0, False)
    rgb = system.step(bgr[:, :, ::-1], vtrans=0.1, dt=0.1, rgb=True)  # a strided view
    assert (rgb.template_id, rgb.template_new) == (0, False)


def test_experiences_grow_along_a_route_and_arrays_have_the_right_dtypes(tiny_config):
    rng = np.random.default_rng(3)
    system = ratslam.System.from_config(tiny_config)
    assert system.experiences.shape == (0,)
    assert system.links.shape == (0,)
    counts = []
    results = []
    for _ in range(30):
        results.append(system.step(block_texture(rng), vtrans=1.0, vrot=0.05, dt=0.5))
        counts.append(len(system.experiences))
    # Every frame is a new place: a new view cell, hence a new experience, every frame.
    assert counts == list(range(1, 31))
    assert [r.template_id for r in results] == list(range(30))
    assert all(r.template_new for r in results)
    assert results[0].action == "create_node"
    assert {r.action for r in results} <= {"none", "create_node", "create_edge", "set_node"}
    exps = system.experiences
    links = system.links
    # The columns of experiences.csv and links.csv.
    assert exps.dtype.names == ("id", "x", "y", "th", "template_id", "time")
    assert links.dtype.names == ("from", "to", "d", "heading", "facing", "dt")
    assert exps.dtype["id"] == np.int32 and exps.dtype["x"] == np.float64
    assert links.dtype["from"] == np.int32 and links.dtype["d"] == np.float64
    assert exps.shape == (counts[-1],)
    assert list(exps["id"]) == list(range(len(exps)))
    # A chain of new places: experience k-1 -> k, each 1 m/s x 0.5 s = 0.5 m and 0.5 s apart,
    # turned by 0.05 rad/s x 0.5 s = 0.025 rad.
    assert links.shape == (len(exps) - 1,)
    assert list(links["from"]) == list(range(29)) and list(links["to"]) == list(range(1, 30))
    np.testing.assert_allclose(links["d"], 0.5)
    np.testing.assert_allclose(links["dt"], 0.5)
    np.testing.assert_allclose(links["facing"], 0.025)
    np.testing.assert_allclose(np.diff(exps["time"]), 0.5)
    # The route is driven forwards at 1 m/s: the map's last experience lies away from the first.
    assert math.hypot(exps["x"][-1] - exps["x"][0], exps["y"][-1] - exps["y"][0]) > 1.0
    last = results[-1]
    assert last.experience_id in set(exps["id"].tolist())
    x, y, th = last.map_pose
    assert all(math.isfinite(v) for v in (x, y, th))
    best = system.pose_cell_best
    assert len(best) == 3 and all(isinstance(v, float) for v in best)
    assert best == last.pose_cells


def test_bad_frames_and_odometry_raise_naming_the_problem(tiny_config):
    system = ratslam.System.from_config(tiny_config)
    image = block_texture(np.random.default_rng(4))
    with pytest.raises(TypeError, match="uint8"):
        system.step(image.astype(np.float32))
    with pytest.raises(ValueError, match=r"shape \(32, 64, 4\)"):
        system.step(np.zeros((32, 64, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match="vtrans"):
        system.step(image, vtrans=float("nan"))
    with pytest.raises(ValueError, match="dt"):
        system.step(image, dt=-0.1)
    system.step(image)
    with pytest.raises(ValueError, match="32x16 but earlier frames are 64x32"):
        system.step(image[:16, :32], dt=0.1)
    assert system.frames == 1  # the refused frames changed nothing


def test_unknown_backend_raises_value_error():
    with pytest.raises(ValueError, match="gpu9"):
        ratslam.System(preset="demo", backend="gpu9")


def test_sequence_view_cells_recognise_a_repeated_route_whose_single_frames_repeat(tmp_path):
    # 8 looks over 80 places: every place looks exactly like ~9 others, so a single frame
    # cannot tell them apart; a run of 12 places can.
    rng = np.random.default_rng(5)
    looks = [block_texture(rng) for _ in range(8)]
    route = rng.integers(0, 8, size=80)
    config = tmp_path / "seq.txt"
    config.write_text(TINY_CONFIG.replace("vt_shift_match=1", "vt_shift_match=0") +
                      "[sequence]\nuniqueness_threshold=0.8\nenhancement_radius=5\n"
                      "uniqueness_radius=5\nexclude_recent=30\n")
    system = ratslam.System(config=str(config), sequence=12)
    plain = ratslam.System(config=str(config))
    made_at = {}  # plain: template id -> frame that made it
    recognised_right = wrong = plain_right = 0
    for lap in range(2):
        for place, look in enumerate(route):
            frame = lap * len(route) + place
            noise = rng.integers(-2, 3, size=looks[look].shape)
            image = np.clip(looks[look].astype(np.int16) + noise, 0, 255).astype(np.uint8)
            r = system.step(image, 1.0, 0.0, 0.1)
            p = plain.step(image, 1.0, 0.0, 0.1)
            if p.template_new:
                made_at[p.template_id] = frame
            if lap == 0:
                assert r.matched_frame == -1
                continue
            if r.matched_frame >= 0:
                if r.matched_frame == place:
                    recognised_right += 1
                else:
                    wrong += 1
            if not p.template_new and made_at[p.template_id] == place:
                plain_right += 1
    assert recognised_right >= 80 - 11 - 5  # all but the first L - 1 and a few
    assert wrong == 0
    assert plain_right < 20  # a single frame's template is one of ~10 places


def test_sequence_length_must_not_be_negative():
    with pytest.raises(ValueError, match="sequence"):
        ratslam.System(preset="demo", sequence=-1)
    with pytest.raises(ValueError, match="front end"):
        ratslam.System(preset="demo", frontend="nope", sequence=10)
