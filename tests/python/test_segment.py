"""patchseg.segment and patchseg.Segmenter against the command line."""

import gc
import os

import numpy as np
import pytest

import patchseg
from conftest import run_cli


@pytest.fixture(scope="session")
def cli_segmentation(cli, mannequin, tmp_path_factory):
    """What `patchseg segment` writes for the mannequin."""
    out = tmp_path_factory.mktemp("cli") / "figure.ply"
    run_cli(cli, "segment", mannequin, "-o", out, "--no-png")
    return out


@pytest.fixture(scope="session")
def file_result(segmenter, mannequin):
    calls = []
    result = segmenter.segment(mannequin, progress=lambda done, total: calls.append((done, total)))
    return result, calls


def test_shapes_dtypes_and_labels_in_range(file_result, mannequin):
    result, _ = file_result
    vertices, faces = patchseg.read_mesh(mannequin)
    assert result.vertex_labels.shape == (len(vertices),)
    assert result.face_labels.shape == (len(faces),)
    assert result.probabilities.shape == (len(vertices), len(patchseg.part_names))
    assert result.vertex_confidence.shape == (len(vertices),)
    assert result.vertex_labels.dtype == np.int32 and result.face_labels.dtype == np.int32
    assert result.probabilities.dtype == np.float32 and result.vertex_confidence.dtype == np.float32
    for labels in (result.vertex_labels, result.face_labels):
        assert labels.min() >= 1 and labels.max() <= 8
    # A figure shows every part.
    assert set(np.unique(result.face_labels)) == set(range(1, 9))
    np.testing.assert_allclose(result.probabilities.sum(axis=1), 1.0, atol=1e-4)
    np.testing.assert_array_equal(result.probabilities.argmax(axis=1) + 1, result.vertex_labels)
    assert result.classified_vertices == len(vertices)
    assert result.body["vertices"] == len(vertices) and result.body["components"] == 1


def test_progress_reports_every_grid(file_result):
    result, calls = file_result
    assert calls, "the progress callback was never called"
    assert calls[-1][0] == calls[-1][1] == result.classified_vertices


def test_labels_match_the_command_line(file_result, cli_segmentation, tmp_path):
    result, _ = file_result
    cli_vertex = np.loadtxt(cli_segmentation.with_suffix(".vertex.txt"), dtype=np.int32)
    cli_face = np.loadtxt(cli_segmentation.with_suffix(".face.txt"), dtype=np.int32)
    np.testing.assert_array_equal(result.vertex_labels, cli_vertex)
    np.testing.assert_array_equal(result.face_labels, cli_face)
    # The files written from Python are the command's, byte for byte.
    out = tmp_path / "figure.ply"
    result.write(out, picture=False)
    for suffix in (".vertex.txt", ".face.txt", ".confidence.txt"):
        assert out.with_suffix(suffix).read_bytes() == cli_segmentation.with_suffix(suffix).read_bytes(), suffix
    assert out.read_bytes() == cli_segmentation.read_bytes()


def test_arrays_segment_as_the_file_does(file_result, mannequin):
    result, _ = file_result
    vertices, faces = patchseg.read_mesh(mannequin)
    # float32 positions and int64 indices are converted.
    from_arrays = patchseg.segment(vertices.astype(np.float32), faces.astype(np.int64))
    np.testing.assert_array_equal(from_arrays.face_labels, result.face_labels)
    np.testing.assert_array_equal(from_arrays.vertex_labels, result.vertex_labels)


def test_arrays_are_views_of_the_result(file_result):
    result, _ = file_result
    labels = result.face_labels
    assert not labels.flags.owndata and labels.base is not None
    assert not labels.flags.writeable
    # Two reads share one buffer: no copy was made.
    assert np.shares_memory(labels, result.face_labels)
    assert np.shares_memory(result.probabilities, result.probabilities)


def test_an_array_outlives_its_result(segmenter, mannequin):
    result = segmenter.segment(mannequin, max_vertices=200)
    labels, expected = result.vertex_labels, result.vertex_labels.copy()
    assert result.classified_vertices == 200
    del result
    gc.collect()
    np.testing.assert_array_equal(labels, expected)


def test_missing_model_names_it(tmp_path, mannequin):
    missing = tmp_path / "missing.psm"
    with pytest.raises(patchseg.InputError, match="no such model") as caught:
        patchseg.segment(mannequin, model=missing)
    assert caught.value.path == str(missing)


def test_bad_option_value_is_a_usage_error(segmenter, mannequin):
    with pytest.raises(patchseg.UsageError, match="face_vote=plurality"):
        segmenter.segment(mannequin, face_vote="plurality")
    with pytest.raises(ValueError):  # UsageError is a ValueError too
        segmenter.segment(mannequin, mirror="sideways")


def test_vertices_need_faces(segmenter):
    with pytest.raises(patchseg.UsageError, match="without faces"):
        segmenter.segment(np.zeros((3, 3)))


def test_bundled_model_ships_in_the_package():
    model = patchseg.default_model()
    if os.environ.get("PATCHSEG_MODEL"):
        assert model == os.environ["PATCHSEG_MODEL"]
    else:
        assert model.endswith(os.path.join("patchseg", "share", "models", "default.psm"))
        assert os.path.isfile(model)
