"""The package: its submodules mirror the C++ namespaces, importable by their full names."""
import importlib

import activesense


def test_every_namespace_is_a_submodule_importable_by_name():
    for name in ("core", "geometry", "vision", "estimation", "zoom", "grip", "classify"):
        module = importlib.import_module("activesense." + name)
        assert module is getattr(activesense, name)
        assert module.__name__ == "activesense." + name


def test_classes_report_their_public_module():
    assert activesense.vision.HierarchicalTracker.__module__ == "activesense.vision"
    assert activesense.geometry.StereoHead.__module__ == "activesense.geometry"


def test_the_version_is_the_headers_version():
    import os
    import re
    header = os.path.join(os.environ["ACTIVESENSE_SOURCE_DIR"], "include", "activesense", "version.hpp")
    text = open(header).read()
    parts = [re.search(r"#define ACTIVESENSE_VERSION_%s (\d+)" % p, text).group(1) for p in ("MAJOR", "MINOR", "PATCH")]
    assert activesense.__version__ == ".".join(parts)


def test_help_shows_parameters_and_units():
    doc = activesense.vision.TrackerParameters.search_margin_px.__doc__
    assert "pixels" in doc
    assert "dt seconds" in activesense.estimation.ConstantAccelerationModel.predict.__doc__
