"""activesense.estimation: an EKF run from Python identical to the C++ one."""
import math

import numpy as np
import pytest

from conftest import reference_records
from activesense import estimation, geometry, InvalidArgument


def make_filter():
    x0 = np.zeros(9)
    x0[:3] = [2.5, 0.2, -0.1]
    p0 = np.diag([0.01, 0.01, 0.01, 0.25, 0.25, 0.25, 1.0, 1.0, 1.0])
    return estimation.TargetFilter(x0, p0)


def test_an_ekf_run_is_the_cpp_run_bit_for_bit():
    records = reference_records("ekf")
    head = geometry.StereoHead(0.3)
    k = geometry.PinholeIntrinsics(800.0, 800.0, 319.5, 239.5, 640, 480)
    cameras = head.cameras(head.fixate(np.array([2.5, 0.2, -0.1])).joints, k, k)
    model = estimation.ConstantAccelerationModel(0.5)
    ekf = make_filter()
    r = estimation.stereo_noise(0.5, 0.5)
    gate = estimation.chi_square_quantile(0.999, 4.0)
    statuses = []
    assert len(records["z"]) == len(records["filter"]) == 60
    for z_fields, expected in zip(records["z"], records["filter"]):
        frame = int(z_fields[0])
        z = np.array([float(v) for v in z_fields[1:]])
        predicted = model.predict(ekf, 0.04)
        if frame % 4 == 0:
            update = estimation.update_mono(ekf, cameras.left, z[:2], r[:2, :2],
                                            estimation.chi_square_quantile(0.999, 2.0))
        else:
            update = estimation.update_stereo(ekf, cameras, z, r, gate)
        assert int(expected[0]) == frame
        assert int(expected[1]) == int(predicted) and int(expected[2]) == int(update.status)
        values = [float(v) for v in expected[3:]]
        assert values[0] == update.nis or (math.isnan(values[0]) and math.isnan(update.nis))
        assert ekf.state().tolist() == values[1:10], frame
        # Eigen's reshaped() is column-major: the transpose's rows.
        assert ekf.covariance().T.reshape(-1).tolist() == values[10:], frame
        statuses.append(update.status)
    assert statuses[29] == estimation.UpdateStatus.gated_out
    assert statuses.count(estimation.UpdateStatus.accepted) == 59


def test_the_transition_and_process_noise_are_the_white_jerk_model():
    model = estimation.ConstantAccelerationModel(2.0)
    dt = 0.5
    f = model.transition(dt)
    assert f[0, 3] == dt and f[0, 6] == dt * dt / 2 and f[3, 6] == dt and f[0, 1] == 0.0
    q = model.process_noise(dt)
    assert q[0, 0] == 2.0 * dt ** 5 / 20 and q[6, 6] == 2.0 * dt and q[0, 3] == 2.0 * dt ** 4 / 8


def test_nees_and_chi_square_quantiles():
    nees = estimation.normalised_error_squared(np.array([1.0, 2.0]), np.diag([1.0, 4.0]))
    assert nees.ok() and nees.value == 2.0
    assert estimation.chi_square_quantile(0.95, 1.0) == pytest.approx(3.841458820694124, rel=1e-12)
    band = estimation.average_consistency_band(3, 50)
    assert band.lower < 3.0 < band.upper and band.contains(3.0)


def test_bad_input_raises_or_is_a_status():
    with pytest.raises(InvalidArgument, match="P0"):
        estimation.TargetFilter(np.zeros(9), -np.eye(9))
    with pytest.raises(InvalidArgument, match="jerk_psd"):
        estimation.ConstantAccelerationModel(-1.0)
    with pytest.raises(TypeError):
        estimation.TargetFilter(np.zeros(8), np.eye(9))
    with pytest.raises(InvalidArgument, match="probability"):
        estimation.chi_square_quantile(1.5, 2.0)
    ekf = make_filter()
    before = ekf.state().copy()
    assert estimation.ConstantAccelerationModel().predict(ekf, -0.1) == estimation.PredictStatus.invalid_input
    assert ekf.state().tolist() == before.tolist()
