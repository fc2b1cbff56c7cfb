"""activesense.classify: the wavelet classifier trained from numpy images, saved and loaded."""
import math
import os

import numpy as np
import pytest
import yaml
from PIL import Image

from conftest import data_dir
from activesense import classify, InvalidArgument, ParseError


def coil(object_class, degrees):
    path = os.path.join(data_dir(), "coil20", "obj%d__%d.png" % (object_class, degrees))
    with Image.open(path) as image:
        return np.asarray(image.convert("L"))


@pytest.mark.skipif(data_dir() is None, reason="needs the real data (coil20)")
def test_coil20_poses_between_the_training_views_and_a_saved_model(tmp_path):
    # Two objects, trained every 20 degrees; the views 10 degrees off the training poses (never
    # seen) classified. Bound: the continuous pose within 10 degrees (half the training step) on
    # at least 30 of the 36 views, the class right on all; measured 34 of 36 (the worst 15.3 degrees
    # off, the median 0.93) and 36 of 36.
    views = [classify.TrainingView(coil(o, d), o, math.radians(d)) for o in (1, 2) for d in range(0, 360, 20)]
    classifier = classify.WaveletPoseClassifier()
    classifier.train(views)
    assert classifier.region_size() == (128, 128)
    right_class = close_pose = 0
    for o in (1, 2):
        for d in range(10, 360, 20):
            c = classifier.classify(coil(o, d))
            assert c.ok() and c.status == classify.ClassifyStatus.ok
            best = c.best()
            right_class += best.object_class == o
            error = abs((math.degrees(best.pose_rad) - d + 180) % 360 - 180)
            close_pose += error <= 10
            assert 0 <= best.confidence <= 1
    assert right_class == 36
    assert close_pose >= 30
    path = str(tmp_path / "model.yml")
    classifier.save(path)
    loaded = classify.WaveletPoseClassifier()
    loaded.load(path)
    a, b = classifier.classify(coil(2, 130)), loaded.classify(coil(2, 130))
    assert [(h.object_class, h.pose_rad) for h in a.hypotheses] == [(h.object_class, h.pose_rad) for h in b.hypotheses]
    # The model is plain YAML: PyYAML reads it, each pose's matrices as {rows, cols, dt, data}.
    with open(path) as f:
        model = yaml.safe_load(f)
    assert model["format"] == "activesense-wavelet-model" and [c["class"] for c in model["classes"]] == [1, 2]
    pose = model["classes"][0]["poses"][1]
    assert pose["pose_rad"] == pytest.approx(math.radians(20), abs=1e-6)  # trained at a float pose
    cells = (128 >> 3) ** 2
    assert (pose["mean"]["rows"], pose["mean"]["dt"], len(pose["mean"]["data"])) == (2 * cells, "f", 2 * cells)
    assert set(pose["object"]["data"]) <= {0, 1} and pose["object"]["dt"] == "u"


def test_bad_views_and_regions():
    rng = np.random.default_rng(2)
    classifier = classify.WaveletPoseClassifier()
    assert classifier.classify(np.zeros((128, 128), np.uint8)).status == classify.ClassifyStatus.empty_model
    with pytest.raises(InvalidArgument, match="views"):
        classifier.train([])
    with pytest.raises(InvalidArgument, match="region_px = 128"):
        classifier.train([classify.TrainingView(np.zeros((64, 64), np.uint8), 0, 0.0)])
    with pytest.raises(TypeError, match="uint8 or float32"):
        classify.TrainingView(np.zeros((128, 128)), 0, 0.0)
    classifier.train([classify.TrainingView((rng.random((128, 128)) * 255).astype(np.uint8), 0, 0.1 * k)
                      for k in range(4)])
    assert classifier.classify(np.zeros((64, 64), np.uint8)).status == classify.ClassifyStatus.wrong_size
    with pytest.raises(InvalidArgument, match="scale"):
        classify.WaveletPoseClassifier(classify.WaveletClassifierParameters(scale=9))
    with pytest.raises(ParseError):
        classifier.load("/nonexistent/model.yml")


def test_alignment_search_reports_where_the_object_lies():
    # Eight poses of a smooth random texture on a dark background, each pose the texture rolled
    # by 16 px. A training view with its object moved by (2, -1) px: the default classifier finds
    # the pose and says where the object lies; without the search it says (0, 0).
    rng = np.random.default_rng(4)
    texture = rng.random((96, 256)) * 200 + 30
    texture = np.real(np.fft.ifft2(np.fft.fft2(texture) * (np.abs(np.fft.fftfreq(256))[None, :] < 0.08)
                                   * (np.abs(np.fft.fftfreq(96))[:, None] < 0.08)))

    def view(k):
        image = np.full((128, 128), 10.0)
        image[16:112, 16:112] = np.roll(texture, -16 * k, axis=1)[:, :96]
        return np.clip(image, 0, 255).astype(np.uint8)

    views = [classify.TrainingView(view(k), 1, 2 * math.pi * k / 8) for k in range(8)]
    searching = classify.WaveletPoseClassifier()
    searching.train(views)
    params = classify.WaveletClassifierParameters(alignment=classify.AlignmentSearch.none())
    assert params.normalise_shading  # the default features, only the search off
    plain = classify.WaveletPoseClassifier(params)
    plain.train(views)
    moved = np.roll(np.roll(view(3), 2, axis=1), -1, axis=0)
    best = searching.classify(moved).best()
    assert best.object_class == 1
    assert abs((math.degrees(best.pose_rad) - 135 + 180) % 360 - 180) < 5
    assert best.alignment.offset_px == (2.0, -1.0) and best.alignment.scale == 1.0
    assert plain.classify(moved).best().alignment.offset_px == (0.0, 0.0)
    search = classify.WaveletClassifierParameters().alignment
    assert (search.shift_px, search.scale_steps, search.prior_sd_px) == (2, 1, 1.5)
    with pytest.raises(InvalidArgument, match="prior_sd_px"):
        classify.AlignmentSearch(prior_sd_px=0.0).validate()
