"""Shared fixtures: small generated images, configs and datasets (nothing read from outside)."""
import numpy as np
import pytest

# Raw front end settings for small images: 16x8 templates, no crop, no normalisation.
TINY_CONFIG = """[general]
topic_root=tiny
[ratslam]
template_x_size=16
template_y_size=8
vt_shift_match=1
vt_step_match=1
vt_match_threshold=0.1
"""


def block_texture(rng, height=32, width=64, blocks=(4, 8)):
    """A random block texture: neighbouring places differ by a mean |diff| of about 0.3."""
    cells = rng.integers(0, 256, size=blocks, dtype=np.uint8)
    return np.kron(cells, np.ones((height // blocks[0], width // blocks[1]), dtype=np.uint8))


def write_pgm(path, image):
    """Binary PGM (P5): an image format the reader takes, written without an image library."""
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (image.shape[1], image.shape[0]))
        f.write(np.ascontiguousarray(image).tobytes())


@pytest.fixture
def tiny_config(tmp_path):
    path = tmp_path / "tiny.txt"
    path.write_text(TINY_CONFIG)
    return str(path)


@pytest.fixture
def tiny_traversals(tmp_path):
    """12 places as traversal lap_a, repeated with +-3 grey levels of noise as lap_b, and the
    correspondence CSV (place p of lap_a is place p of lap_b)."""
    rng = np.random.default_rng(12345)
    root = tmp_path / "data"
    (root / "lap_a").mkdir(parents=True)
    (root / "lap_b").mkdir()
    rows = ["index,lap_a,lap_b"]
    for p in range(12):
        image = block_texture(rng)
        noise = rng.integers(-3, 4, size=image.shape)
        repeat = np.clip(image.astype(np.int16) + noise, 0, 255).astype(np.uint8)
        name = "img%d.pgm" % p
        write_pgm(root / "lap_a" / name, image)
        write_pgm(root / "lap_b" / name, repeat)
        rows.append("%d,lap_a/%s,lap_b/%s" % (p, name, name))
    (root / "ground_truth.csv").write_text("\n".join(rows) + "\n")
    return {"lap_a": str(root / "lap_a"), "lap_b": str(root / "lap_b"),
            "ground_truth": str(root / "ground_truth.csv")}
