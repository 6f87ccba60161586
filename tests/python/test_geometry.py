"""patchseg.features, patchseg.geodesic and the mesh files."""

import numpy as np
import pytest

import patchseg
from conftest import MESHES, run_cli


def flat_grid(n: int, spacing: float):
    """An n x n grid of vertices in the z = 0 plane, two triangles a cell."""
    xs, ys = np.meshgrid(np.arange(n) * spacing, np.arange(n) * spacing, indexing="xy")
    vertices = np.stack([xs.ravel(), ys.ravel(), np.zeros(n * n)], axis=1)
    faces = []
    for row in range(n - 1):
        for col in range(n - 1):
            a = row * n + col
            faces += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
    return vertices, np.array(faces, dtype=np.int32)


def test_geodesics_on_a_plane_are_euclidean():
    vertices, faces = flat_grid(9, 0.25)
    source = 40  # the centre
    distance = patchseg.geodesic(vertices, faces, source)
    assert distance.shape == (len(vertices),) and distance.dtype == np.float64
    np.testing.assert_allclose(distance, np.linalg.norm(vertices - vertices[source], axis=1), atol=1e-12)


def test_geodesic_radius_stops_the_propagation():
    vertices, faces = flat_grid(9, 0.25)
    distance = patchseg.geodesic(vertices, faces, 0, radius=0.6)
    euclidean = np.linalg.norm(vertices - vertices[0], axis=1)
    assert np.all(np.isinf(distance[euclidean > 0.6 + 0.25]))
    near = euclidean <= 0.6
    np.testing.assert_allclose(distance[near], euclidean[near], atol=1e-12)


def test_geodesic_of_a_file_matches_the_command_line(cli, tmp_path):
    mesh = MESHES / "tetrahedron.obj"
    out = tmp_path / "distances.txt"
    run_cli(cli, "geodesic", mesh, "--source", 1, "--out", out)
    np.testing.assert_array_equal(patchseg.geodesic(mesh, source=1), np.loadtxt(out))


def test_geodesic_source_past_the_end_is_a_usage_error():
    with pytest.raises(patchseg.UsageError, match=r"--source 9 is not a vertex of .*tetrahedron\.obj"):
        patchseg.geodesic(MESHES / "tetrahedron.obj", source=9)


def test_features_match_the_command_line(cli, mannequin, tmp_path):
    out = tmp_path / "features.npy"
    run_cli(cli, "features", mannequin, "--out", out)
    values = patchseg.features(mannequin)
    vertices, _ = patchseg.read_mesh(mannequin)
    assert values.shape == (len(vertices), len(patchseg.feature_channels()))
    assert values.dtype == np.float32
    assert values.min() >= 0 and values.max() <= 1
    np.testing.assert_array_equal(values, np.load(out))
    assert not values.flags.owndata and values.base is not None  # the C++ matrix, not a copy
    assert patchseg.feature_channels("WCA")[-1] == "agd" and len(patchseg.feature_channels("SWCA")) == 50


def test_features_of_arrays_leave_stray_vertices_nan():
    vertices, faces = patchseg.read_mesh(MESHES / "isolated_vertex.obj")
    with pytest.warns(UserWarning, match=r"1 vertex in no face left without descriptors \(NaN rows\)"):
        values = patchseg.features(vertices, faces)
    stray = np.setdiff1d(np.arange(len(vertices)), faces)
    assert len(stray) == 1
    assert np.all(np.isnan(values[stray])) and not np.any(np.isnan(np.delete(values, stray, axis=0)))


def test_unknown_feature_letter_is_a_usage_error():
    with pytest.raises(patchseg.UsageError, match="set=WXA: .*X"):
        patchseg.features(MESHES / "tetrahedron.obj", set="WXA")


@pytest.mark.parametrize("name", ["nan_coordinate.obj", "index_out_of_range.obj", "truncated.off", "no_faces.obj"])
def test_malformed_files_raise_naming_the_file(name):
    path = MESHES / name
    with pytest.raises(patchseg.InputError, match=name) as caught:
        patchseg.read_mesh(path)
    assert caught.value.path == str(path)
    assert isinstance(caught.value, patchseg.Error)


def test_malformed_arrays_raise_naming_the_arrays():
    vertices, faces = flat_grid(3, 1.0)
    faces[0, 0] = 1000
    with pytest.raises(patchseg.InputError, match="<arrays>: .*index"):
        patchseg.geodesic(vertices, faces)
    with pytest.raises(patchseg.InputError, match="scan: "):
        patchseg.features(vertices, faces, name="scan")


def test_write_and_read_a_mesh(tmp_path):
    vertices, faces = flat_grid(4, 0.5)
    labels = np.arange(len(vertices), dtype=np.int32) % 8 + 1
    path = tmp_path / "grid.ply"
    patchseg.write_mesh(path, vertices, faces, vertex_labels=labels)
    read_vertices, read_faces = patchseg.read_mesh(path)
    np.testing.assert_allclose(read_vertices, vertices)
    np.testing.assert_array_equal(read_faces, faces)
    assert read_vertices.dtype == np.float64 and read_faces.dtype == np.int32
    assert "property int label" in path.read_text()
    assert not read_vertices.flags.owndata  # the reader's buffer


def test_part_names():
    assert patchseg.part_names == ("head", "hand", "lower arm", "upper arm", "torso", "upper leg", "lower leg", "foot")
    assert patchseg.part_name(5) == "torso"
