"""activesense.geometry: projection, fixation, triangulation and the lens file from Python."""
import numpy as np
import pytest
import yaml

from activesense import geometry, InvalidArgument, ParseError


def test_projection_is_the_pinhole_formula_with_its_jacobian():
    k = geometry.PinholeIntrinsics(fx=800.0, fy=700.0, cx=320.0, cy=240.0, width=640, height=480)
    camera = geometry.CameraView(np.eye(4), k)
    p = geometry.project(camera, np.array([0.2, -0.1, 2.0]))
    assert p.ok() and p.status == geometry.ProjectionStatus.ok
    # Exact in binary: 800 * 0.1 + 320 and 700 * -0.05 + 240 round the same way in C++ and Python.
    assert p.pixel.tolist() == [800.0 * (0.2 / 2.0) + 320.0, 700.0 * (-0.1 / 2.0) + 240.0]
    assert p.depth == 2.0
    expected = np.array([[800.0 / 2.0, 0.0, -800.0 * 0.1 / 2.0], [0.0, 700.0 / 2.0, 700.0 * 0.05 / 2.0]])
    np.testing.assert_allclose(p.jacobian, expected, rtol=0, atol=1e-12)
    assert geometry.project(camera, np.array([0.0, 0.0, -1.0])).status == geometry.ProjectionStatus.behind_camera


def test_fixation_puts_the_point_on_both_principal_points_and_triangulation_finds_it():
    head = geometry.StereoHead(0.3)
    point = np.array([2.0, 0.3, -0.4])
    fixation = head.fixate(point)
    assert fixation.ok()
    k = geometry.PinholeIntrinsics()
    cameras = head.cameras(fixation.joints, k, k)
    stereo = geometry.project(cameras, point)
    np.testing.assert_allclose(stereo.pixels, [k.cx, k.cy, k.cx, k.cy], atol=1e-9)
    found = geometry.triangulate(cameras, stereo.pixels[:2], stereo.pixels[2:], 0.5, 0.5)
    assert found.ok()
    np.testing.assert_allclose(found.point, point, atol=1e-9)
    assert found.covariance.shape == (3, 3)
    assert np.all(np.linalg.eigvalsh(found.covariance) > 0)
    # The 4x4 pose of the left camera: its centre at +y, half the baseline from the tilt axis.
    np.testing.assert_allclose(head.head_from_camera(geometry.Side.left, fixation.joints)[:3, 3],
                               cameras.left.centre(), atol=0)
    assert np.linalg.norm(cameras.left.centre() - cameras.right.centre()) == pytest.approx(0.3, abs=1e-15)


def test_lens_calibration_survives_a_file_round_trip(tmp_path):
    lens = geometry.ZoomLensModel.parametric(geometry.PinholeIntrinsics(), 10.0)
    path = str(tmp_path / "lens.yml")
    geometry.save_lens_calibration(path, lens)
    loaded = geometry.load_lens_calibration(path)
    for position in (0.0, 123.4, 999.0):
        a, b = lens.intrinsics(position), loaded.intrinsics(position)
        assert (a.fx, a.fy, a.cx, a.cy) == (b.fx, b.fy, b.cx, b.cy)
    assert lens.focal_to_position(lens.intrinsics(400.0).fx) == pytest.approx(400.0, abs=1e-9)


def test_lens_file_is_plain_yaml_that_pyyaml_reads_and_writes(tmp_path):
    lens = geometry.ZoomLensModel.parametric(geometry.PinholeIntrinsics(), 10.0)
    path = tmp_path / "lens.yml"
    geometry.save_lens_calibration(str(path), lens)
    document = yaml.safe_load(path.read_text())
    assert document["format"] == "activesense-lens" and document["format_version"] == 1
    assert (document["width"], document["height"]) == (lens.width(), lens.height())
    table = document["table_position_fx_fy_cx_cy_sigma"]
    assert (table["cols"], table["dt"]) == (6, "d")
    rows = np.array(table["data"], dtype=float).reshape(table["rows"], 6)
    expected = [[r.motor_position, r.fx, r.fy, r.cx, r.cy, r.sigma_px] for r in lens.table()]
    np.testing.assert_array_equal(rows, expected)  # 17 digits: the same doubles
    # A table PyYAML writes (one row of the focal lengths scaled) is read by the library.
    table["data"] = [v * (1.5 if i % 6 in (1, 2) else 1.0) for i, v in enumerate(table["data"])]
    edited = tmp_path / "edited.yml"
    edited.write_text(yaml.safe_dump(document))
    loaded = geometry.load_lens_calibration(str(edited))
    assert loaded.min_focal_px() == pytest.approx(1.5 * lens.min_focal_px(), rel=1e-15)


def test_bad_geometry_raises():
    with pytest.raises(InvalidArgument, match="baseline_m"):
        geometry.StereoHead(-0.1)
    skewed = np.eye(4)
    skewed[0, 1] = 0.5
    with pytest.raises(InvalidArgument, match="mount_left"):
        geometry.StereoHead(0.3, mount_left=skewed)
    with pytest.raises(InvalidArgument, match="fx"):
        geometry.PinholeIntrinsics(fx=-1.0)
    with pytest.raises(TypeError):
        geometry.project(geometry.CameraView(), np.zeros(4))
    with pytest.raises(InvalidArgument, match="fx"):
        geometry.ZoomLensModel([geometry.ZoomCalibrationPoint(0, 600, 600, 320, 240),
                                geometry.ZoomCalibrationPoint(10, 500, 500, 320, 240)], 640, 480)
    with pytest.raises(ParseError):
        geometry.load_lens_calibration("/nonexistent/lens.yml")


def test_distortion_in_the_lens_table_and_file_agrees_with_opencv_conventions(tmp_path):
    d = geometry.PlumbBobDistortion(k1=-0.28, k2=0.09, p1=0.0012, p2=-0.0007, k3=-0.012)
    k = geometry.PinholeIntrinsics(fx=532.8, fy=531.2, cx=342.5, cy=233.9, width=640, height=480)
    raw = d.distort_pixel(k, np.array([20.0, 15.0]))
    # The plumb_bob formula written out (cv.projectPoints' model).
    x, y = (20.0 - k.cx) / k.fx, (15.0 - k.cy) / k.fy
    r2 = x * x + y * y
    radial = 1 + d.k1 * r2 + d.k2 * r2 ** 2 + d.k3 * r2 ** 3
    xd = x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x)
    yd = y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y
    np.testing.assert_allclose(raw, [k.fx * xd + k.cx, k.fy * yd + k.cy], rtol=0, atol=1e-9)
    np.testing.assert_allclose(d.undistort_pixel(k, raw), [20.0, 15.0], rtol=0, atol=1e-8)
    assert d.undistort_pixel(k, np.array([np.nan, 1.0])) is None
    with pytest.raises(InvalidArgument, match="k2"):
        geometry.PlumbBobDistortion(k2=float("inf"))

    rows = [geometry.ZoomCalibrationPoint(0.0, 500.0, 500.0, 320.0, 240.0, distortion=d),
            geometry.ZoomCalibrationPoint(100.0, 900.0, 900.0, 320.0, 240.0)]
    lens = geometry.ZoomLensModel(rows, 640, 480)
    assert lens.has_distortion() and lens.distortion(0.0).coefficients() == d.coefficients()
    path = tmp_path / "lens.yml"
    geometry.save_lens_calibration(str(path), lens)
    document = yaml.safe_load(path.read_text())
    table = document["distortion_k1_k2_p1_p2_k3"]
    assert (table["rows"], table["cols"]) == (2, 5)
    assert table["data"] == list(d.coefficients()) + [0.0] * 5
    assert geometry.load_lens_calibration(str(path)).distortion(0.0).k3 == -0.012
