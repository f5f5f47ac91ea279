"""Readers and writers from Python: meshes, landmarks, weights; the library's errors as Python exceptions."""

import gzip
import os

import numpy as np
import pytest

import pcl_mlwave as mlw


def quad_and_triangle():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.5]], dtype=float) * 10.0 + 0.123456789
    faces = [np.array([0, 1, 2, 3]), np.array([1, 4, 2])]
    return vertices, faces


@pytest.mark.parametrize("extension", [".obj", ".off", ".obj.gz", ".wrl"])
def test_text_formats_round_trip_exactly(tmp_path, extension):
    vertices, faces = quad_and_triangle()
    path = tmp_path / ("mesh" + extension)
    mlw.save_mesh(path, vertices, faces)
    mesh = mlw.load_mesh(path)
    assert isinstance(mesh, mlw.Mesh)
    assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape == (5, 3)
    np.testing.assert_array_equal(mesh.vertices, vertices)
    assert isinstance(mesh.faces, list)  # a quad and a triangle: one array per polygon
    assert [f.tolist() for f in mesh.faces] == [[0, 1, 2, 3], [1, 4, 2]]
    assert mesh.unit == "mm"


def test_uniform_faces_come_back_as_one_array_and_a_mesh_saves_as_given(tmp_path):
    vertices = np.array([[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    mlw.save_mesh(tmp_path / "a.ply", mlw.Mesh(vertices, faces, normals=normals))
    mesh = mlw.load_mesh(tmp_path / "a.ply")
    assert mesh.faces.dtype == np.int32 and mesh.faces.shape == (2, 3)
    np.testing.assert_array_equal(mesh.faces, faces)
    np.testing.assert_allclose(mesh.vertices, vertices)
    np.testing.assert_allclose(mesh.normals, normals)
    # the loaded Mesh saves again as it is
    mlw.save_mesh(tmp_path / "b.obj", mesh)
    np.testing.assert_array_equal(mlw.load_mesh(tmp_path / "b.obj").faces, faces)


def test_point_cloud_and_units(tmp_path):
    points = np.random.default_rng(1).normal(size=(50, 3))
    mlw.save_mesh(tmp_path / "cloud.pcd", points)
    cloud = mlw.load_mesh(str(tmp_path / "cloud.pcd"), unit="cm")
    assert cloud.is_cloud and cloud.faces.shape == (0, 3)
    assert cloud.unit == "cm"
    np.testing.assert_allclose(cloud.vertices, points, rtol=1e-6)  # pcd stores float32
    in_mm = cloud.converted_to("mm")
    assert in_mm.unit == "mm"
    np.testing.assert_allclose(in_mm.vertices, 10.0 * cloud.vertices)
    assert mlw.unit_factor("m", "mm") == 1000.0
    with pytest.raises(mlw.InvalidInputError):
        mlw.load_mesh(tmp_path / "cloud.pcd", unit="furlong")


def test_the_sample_scan_and_its_landmarks(source_dir):
    sample = os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0")
    scan = mlw.load_mesh(sample + ".bnt.gz")
    assert scan.num_vertices > 20000 and scan.num_faces > 20000
    assert np.isfinite(scan.vertices).all()
    raw = mlw.load_landmarks(sample + ".lm3", mapping="none")
    mapped = mlw.load_landmarks(sample + ".lm3")
    assert "Nose tip" in raw and "nose_tip" in mapped
    np.testing.assert_array_equal(mapped["nose_tip"], raw["Nose tip"])
    assert len(mapped) <= len(raw)
    assert all(value.shape == (3,) for value in mapped.values())


def test_landmarks_round_trip_and_convert_units(tmp_path):
    landmarks = {"nose_tip": (1.25, -2.5, 30.0), "chin_middle": np.array([0.0, -60.0, 10.0])}
    mlw.save_landmarks(tmp_path / "l.txt", landmarks)
    back = mlw.load_landmarks(tmp_path / "l.txt")
    assert list(back) == ["nose_tip", "chin_middle"]
    np.testing.assert_array_equal(back["nose_tip"], [1.25, -2.5, 30.0])
    mlw.save_landmarks(tmp_path / "cm.txt", landmarks, unit="cm")
    np.testing.assert_allclose(mlw.load_landmarks(tmp_path / "cm.txt", mapping="none")["nose_tip"], [0.125, -0.25, 3.0])
    np.testing.assert_allclose(mlw.load_landmarks(tmp_path / "cm.txt", unit="cm")["nose_tip"], [1.25, -2.5, 30.0])


def test_fit_weights_round_trip_exactly(tmp_path):
    rng = np.random.default_rng(3)
    identity, expression = rng.normal(size=(3, 40)), rng.normal(size=(2, 40)) / 3.0
    mlw.save_fit_weights(tmp_path / "w.txt.gz", identity, expression)
    back_identity, back_expression = mlw.load_fit_weights(tmp_path / "w.txt.gz")
    np.testing.assert_array_equal(back_identity, identity)
    np.testing.assert_array_equal(back_expression, expression)
    with pytest.raises(mlw.InvalidInputError):
        mlw.save_fit_weights(tmp_path / "bad.txt", identity, expression[:, :10])
    assert not (tmp_path / "bad.txt").exists()


def test_a_malformed_file_raises_file_error_naming_file_and_line(tmp_path):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(mlw.FileError) as caught:
        mlw.load_mesh(path)
    error = caught.value
    assert isinstance(error, OSError) and isinstance(error, mlw.MlwError)
    assert str(error).startswith(f"{path}:4: ")
    assert error.file == str(path) and error.line == 4 and error.byte_offset is None
    assert str(error) == f"{path}:4: {error.message}"


def test_missing_truncated_and_foreign_files(tmp_path, small_model_path):
    with pytest.raises(mlw.FileError, match="missing.obj"):
        mlw.load_mesh(tmp_path / "missing.obj")
    with pytest.raises(mlw.FileError, match="unknown"):
        mlw.load_mesh(tmp_path / "scan.xyz123")
    with pytest.raises(mlw.FileError, match="nothing.mlw"):
        mlw.load_model(tmp_path / "nothing.mlw")
    truncated = tmp_path / "truncated.mlw"
    truncated.write_bytes(small_model_path.read_bytes()[:1000])
    with pytest.raises(mlw.FileError) as caught:
        mlw.load_model(truncated)
    assert caught.value.file == str(truncated) and caught.value.byte_offset is not None
    assert "@byte" in str(caught.value)
    foreign = tmp_path / "foreign.mlw.gz"
    foreign.write_bytes(gzip.compress(b"this is not a model" * 10))
    with pytest.raises(mlw.FileError, match="foreign.mlw.gz"):
        mlw.load_model(foreign)


def test_save_mesh_checks_its_arrays(tmp_path):
    vertices = np.zeros((4, 3))
    with pytest.raises(mlw.InvalidInputError, match=r"vertices: expected an \(N, 3\) array of points, got shape \(4, 2\)"):
        mlw.save_mesh(tmp_path / "a.obj", np.zeros((4, 2)))
    with pytest.raises(TypeError, match="faces: dtype float64 is not an integer type"):
        mlw.save_mesh(tmp_path / "a.obj", vertices, np.array([[0.0, 1.0, 2.0]]))
    with pytest.raises(mlw.InvalidInputError, match="face 1 references vertex 7 of 4"):
        mlw.save_mesh(tmp_path / "a.obj", vertices, [[0, 1, 2], [1, 2, 7]])
    with pytest.raises(TypeError, match="vertices: dtype <U1 is not a real number type"):
        mlw.save_mesh(tmp_path / "a.obj", np.array([["a", "b", "c"]]))
    with pytest.raises(TypeError, match="vertices: expected an array of numbers"):
        mlw.save_mesh(tmp_path / "a.obj", [[1, 2, 3], [4, 5]])
    with pytest.raises(mlw.InvalidInputError, match="mask"):
        mlw.save_mesh(tmp_path / "a.obj", mlw.Mesh(vertices, mask=np.array([0, 1])))
    with pytest.raises(mlw.InvalidInputError, match="NaN"):
        mlw.save_mesh(tmp_path / "a.obj", np.full((3, 3), np.nan))
    with pytest.raises(mlw.FileError, match="a.xyz123"):
        mlw.save_mesh(tmp_path / "a.xyz123", vertices)
    assert list(tmp_path.iterdir()) == []  # nothing half-written
    assert ".obj" in mlw.readable_mesh_extensions() and ".bnt" in mlw.readable_mesh_extensions()
    assert ".ply" in mlw.writable_mesh_extensions()
