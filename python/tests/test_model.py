"""The model from Python: what it is, synthesis, landmarks, and argument checks."""

import numpy as np
import pytest

import pcl_mlwave as mlw

from conftest import random_weights


def test_small_model_describes_itself(small_model):
    model = small_model
    assert isinstance(model, mlw.Model)
    assert model.grid_shape == (9, 13) and model.num_vertices == 117
    assert model.num_coefficients == 117 and model.num_levels == 3
    assert model.identity_rank == 3 and model.expression_rank == 3
    assert model.num_training_identities == 5 and model.num_training_expressions == 4
    assert model.basis == "linear" and model.unit == "mm"
    assert "nose_tip" in model.landmark_names and len(model.landmark_names) == 8
    assert model.faces.shape == (8 * 12, 4) and model.faces.dtype == np.int32
    assert model.mask.shape == (117,) and not model.mask.any()
    assert model.identity_mean.shape == (3, 117) and model.expression_stddev.shape == (3, 117)
    assert not model.identity_mean.flags.writeable  # a view into the model
    assert "117 coefficients" in repr(model)


def test_synthesis_is_the_grid_face_of_the_weights(small_model):
    vertices, faces = small_model.synthesize()
    assert vertices.shape == (117, 3) and vertices.dtype == np.float64 and vertices.flags.c_contiguous
    np.testing.assert_array_equal(faces, small_model.faces)
    mean_vertices, _ = small_model.mean_face()
    assert mean_vertices.shape == (117, 3)
    # the synthetic training faces lie near the template plane z ~ 0 with 10 mm spacing in x and y
    assert np.abs(mean_vertices[1, 0] - mean_vertices[0, 0] - 10.0) < 3.0
    identity, expression = random_weights(small_model, 1.0, 5)
    a, _ = small_model.synthesize(identity, expression)
    b, _ = small_model.synthesize(identity, expression + 0.1 * small_model.expression_stddev)
    assert np.isfinite(a).all() and not np.allclose(a, b)
    # float32 weights are converted to float64, not rejected
    np.testing.assert_allclose(small_model.synthesize(identity.astype(np.float32))[0],
                               small_model.synthesize(identity.astype(np.float32).astype(np.float64))[0])


def test_landmarks_and_mesh_of_a_face(small_model):
    vertices, _ = small_model.synthesize()
    landmarks = small_model.landmarks(vertices)
    assert list(landmarks) == small_model.landmark_names
    rows, cols = small_model.grid_shape
    np.testing.assert_array_equal(landmarks["nose_tip"], vertices[5 * cols + 6])  # the template puts it on (5, 6)
    np.testing.assert_allclose(landmarks["chin_middle"], 0.5 * (vertices[8 * cols + 6] + vertices[8 * cols + 7]))
    mesh = small_model.mesh(vertices)
    assert isinstance(mesh, mlw.Mesh) and mesh.num_vertices == 117 and mesh.num_faces == 96
    with pytest.raises(mlw.InvalidInputError, match="116 vertices, the model's grid has 117"):
        small_model.landmarks(vertices[:-1])


def test_synthesis_rejects_weights_of_the_wrong_shape_or_dtype(small_model):
    with pytest.raises(mlw.InvalidInputError, match=r"identity: expected shape \(3, 117\), got \(2, 117\)"):
        small_model.synthesize(np.zeros((2, 117)))
    with pytest.raises(mlw.InvalidInputError, match=r"expression: expected shape \(3, 117\), got \(117,\)"):
        small_model.synthesize(None, np.zeros(117))
    with pytest.raises(TypeError, match="complex128 is not a real number type"):
        small_model.synthesize(np.zeros((3, 117), dtype=complex))
    with pytest.raises(TypeError, match="got None"):
        small_model.landmarks(None)
    with pytest.raises(TypeError):
        small_model.synthesize("weights")


def test_the_shipped_default_model_loads(source_dir):
    model = mlw.load_model()
    assert model.grid_shape == (129, 193) and model.num_vertices == 129 * 193
    assert model.identity_rank == 3 and model.expression_rank == 3
    assert mlw.data_file("models/default.mlw.gz").startswith(source_dir)
