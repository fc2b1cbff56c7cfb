"""activesense.core: the library's exceptions arrive in Python with the same message."""
import math

import pytest

from activesense import core, geometry, vision, InvalidArgument, ParseError


def test_invalid_argument_is_a_value_error_with_the_cpp_message():
    with pytest.raises(InvalidArgument) as raised:
        vision.HierarchicalTracker(vision.TrackerParameters(levels=9))
    assert isinstance(raised.value, ValueError)
    assert str(raised.value) == "activesense: levels must lie in [1, 6], got 9"


def test_parse_error_carries_file_line_and_reason(tmp_path):
    bad = tmp_path / "lens.yml"
    bad.write_text("%YAML:1.0\n---\nformat: activesense-lens\nformat_version: 2\n")
    with pytest.raises(ParseError) as raised:
        geometry.load_lens_calibration(str(bad))
    error = raised.value
    assert isinstance(error, RuntimeError)
    assert error.file == str(bad)
    assert error.line == 0
    assert error.reason == "format_version must be 1"
    assert str(error) == str(bad) + ":0: format_version must be 1"


def test_angles_wrap_as_in_cpp():
    assert core.wrap_two_pi(-0.5) == pytest.approx(2 * math.pi - 0.5, abs=1e-15)
    assert core.wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2, abs=1e-15)
    assert core.circular_distance(0.1, 2 * math.pi - 0.1) == pytest.approx(0.2, abs=1e-15)
    assert math.isnan(core.wrap_pi(float("inf")))


def test_log_det_reports_a_matrix_that_is_no_covariance():
    assert core.log_det_spd([[4.0, 0.0], [0.0, 1.0]]).value == pytest.approx(math.log(4.0), abs=1e-15)
    result = core.log_det_spd([[1.0, 2.0], [2.0, 1.0]])
    assert not result.ok()
    assert result.status == core.MatrixStatus.not_positive_definite
    assert math.isnan(result.value)
