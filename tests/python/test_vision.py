"""activesense.vision: the tracker from numpy, the same track as examples/track_sequence."""
import csv
import os
import subprocess

import numpy as np
import pytest
from PIL import Image

from conftest import data_dir
from activesense import vision, InvalidArgument


def read_grey(path):
    """An image file as a 2-D uint8 array (Pillow; an 8-bit PGM is read as stored)."""
    with Image.open(path) as image:
        return np.asarray(image.convert("L"))


def cpp_number(value):
    """A number as the C++ CSV writes it (std::ostream's default: 6 significant digits)."""
    return "%.6g" % value


def textured(seed, shape=(240, 320)):
    rng = np.random.default_rng(seed)
    image = rng.random(shape).astype(np.float32) * 255
    # A smooth texture: box-filtered noise.
    kernel = np.ones(5, np.float32) / 5
    image = np.apply_along_axis(np.convolve, 0, image, kernel, "same")
    return np.apply_along_axis(np.convolve, 1, image, kernel, "same").astype(np.float32)


@pytest.mark.skipif(data_dir() is None or not os.environ.get("ACTIVESENSE_TRACK_SEQUENCE"),
                    reason="needs the real data and examples/track_sequence")
def test_the_track_of_visp_mire2_is_the_track_sequence_csv(tmp_path):
    folder = os.path.join(data_dir(), "visp-mire2")
    region = (184.0, 165.0, 32.0, 32.0)
    csv_path = tmp_path / "track.csv"
    subprocess.run([os.environ["ACTIVESENSE_TRACK_SEQUENCE"], folder, "--init", "184,165,32,32", "--csv",
                    str(csv_path)], check=True, capture_output=True)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    frames = sorted(name for name in os.listdir(folder) if name.endswith(".pgm"))
    assert len(rows) == len(frames) == 200
    tracker = vision.HierarchicalTracker(vision.TrackerParameters(levels=3))
    assert tracker.initialise(read_grey(os.path.join(folder, frames[0])), region)
    assert rows[0]["x"] == cpp_number(tracker.position()[0]) and rows[0]["y"] == cpp_number(tracker.position()[1])
    tracked = 0
    for row, name in zip(rows[1:], frames[1:]):
        r = tracker.track(read_grey(os.path.join(folder, name)))
        got = [cpp_number(r.position[0]), cpp_number(r.position[1]), cpp_number(r.scale),
               vision.to_string(r.status), cpp_number(r.zncc), str(sum(r.iterations))]
        assert got == [row["x"], row["y"], row["scale"], row["status"], row["zncc"], row["iterations"]], row["frame"]
        tracked += r.tracking()
    assert tracked == 199


def test_uint8_and_float32_images_track_alike_and_views_are_not_copied():
    image = textured(3)
    shifted = np.roll(image, (2, -3), axis=(0, 1))
    results = []
    for convert in (lambda a: a.astype(np.float32), lambda a: np.clip(a, 0, 255).astype(np.uint8)):
        tracker = vision.HierarchicalTracker()
        assert tracker.initialise(convert(image), (140, 100, 32, 32))
        r = tracker.track(convert(shifted))
        assert r.tracking() and r.status == vision.TrackStatus.tracking
        results.append(r.position)
    np.testing.assert_allclose(results[0], [155.5 - 3, 115.5 + 2], atol=0.05)
    np.testing.assert_allclose(results[1], results[0], atol=0.05)
    # A view of rows and columns of a larger array (contiguous rows) tracks without a copy: the
    # same result as the copied region.
    big = np.zeros((400, 500), np.float32)
    big[50:290, 60:380] = shifted
    tracker_view, tracker_copy = vision.HierarchicalTracker(), vision.HierarchicalTracker()
    assert tracker_view.initialise(image, (140, 100, 32, 32)) and tracker_copy.initialise(image, (140, 100, 32, 32))
    view = big[50:290, 60:380]
    assert not view.flags.c_contiguous
    assert tracker_view.track(view).position.tolist() == tracker_copy.track(np.ascontiguousarray(view)).position.tolist()


def test_bad_images_raise_with_what_was_expected():
    tracker = vision.HierarchicalTracker()
    image = textured(4)
    with pytest.raises(TypeError, match="uint8 or float32, got float64"):
        tracker.initialise(image.astype(np.float64), (10, 10, 32, 32))
    with pytest.raises(ValueError, match="2-D"):
        tracker.track(np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(ValueError, match="contiguous rows"):
        tracker.track(image[:, ::2])
    with pytest.raises(ValueError, match="contiguous rows"):
        tracker.track(image.T)
    with pytest.raises(TypeError, match="numpy array"):
        tracker.track([[1, 2], [3, 4]])
    # An image the tracker cannot use is a status, as in C++.
    assert tracker.initialise(image, (10, 10, 32, 32))
    assert tracker.track(np.zeros((2, 2), np.float32)).status == vision.TrackStatus.invalid_image


def test_bad_parameters_raise_and_keywords_are_checked():
    with pytest.raises(InvalidArgument, match="coarse_search_px"):
        vision.HierarchicalTracker(vision.TrackerParameters(coarse_search_px=9))
    with pytest.raises(TypeError, match="no field 'level'"):
        vision.TrackerParameters(level=2)
    with pytest.raises(TypeError, match="no field 'validate'"):
        vision.TrackerParameters(validate=2)
    with pytest.raises(TypeError):
        vision.TrackerParameters(levels="three")


def test_prediction_and_zoom_notification_move_the_estimate():
    tracker = vision.HierarchicalTracker()
    assert tracker.initialise(textured(5), (140, 100, 32, 32))
    tracker.set_prediction(np.array([150.0, 110.0]), 1.0)
    assert tracker.position().tolist() == [150.0, 110.0]
    tracker.notify_zoom(2.0, np.array([160.0, 120.0]), np.array([160.0, 120.0]))
    assert tracker.position().tolist() == [140.0, 100.0]
    assert tracker.scale() == 2.0
