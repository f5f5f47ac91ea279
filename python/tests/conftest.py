"""Shared fixtures of the Python tests: paths from ctest's environment, the small test model, clean scans of it."""

import os
import subprocess

import numpy as np
import pytest

import pcl_mlwave as mlw


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"${name} is not set: run the Python tests through ctest (ctest --test-dir build -L python)")
    return value


@pytest.fixture(scope="session")
def source_dir():
    return _env_path("MLW_SOURCE_DIR")


@pytest.fixture(scope="session")
def mlw_fit_tool():
    if not os.environ.get("MLW_FIT") and os.environ.get("MLW_SOURCE_DIR"):
        pytest.skip("mlw_fit is not built (configured with -DMLW_BUILD_APPS=OFF)")
    return _env_path("MLW_FIT")


@pytest.fixture(scope="session")
def small_model_path(tmp_path_factory):
    """The C++ fitting tests' small model (9 x 13 grid, ranks 3 x 3, eight landmarks) as a file."""
    path = tmp_path_factory.mktemp("model") / "small.mlw"
    subprocess.run([_env_path("MLW_TEST_MODEL_TOOL"), str(path)], check=True)
    return path


@pytest.fixture(scope="session")
def small_model(small_model_path):
    return mlw.load_model(small_model_path)


def similarity_matrix(scale, axis, angle, translation):
    """The 4 x 4 matrix of scale * R(axis, angle) and translation (Rodrigues)."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rotation = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    matrix = np.eye(4)
    matrix[:3, :3] = scale * rotation
    matrix[:3, 3] = translation
    return matrix


def apply(matrix, points):
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def random_weights(model, spread, seed):
    """Per-coefficient weights near the training distribution: mean + spread * stddev * N(0, 1)."""
    rng = np.random.default_rng(seed)
    identity = model.identity_mean + spread * model.identity_stddev * rng.standard_normal(model.identity_mean.shape)
    expression = model.expression_mean + spread * model.expression_stddev * rng.standard_normal(
        model.expression_mean.shape)
    return identity, expression


def dense_scan(model, vertices):
    """The grid vertices and the midpoints of its horizontal, vertical and diagonal edges: a dense clean cloud."""
    rows, cols = model.grid_shape
    grid = vertices.reshape(rows, cols, 3)
    parts = [grid, 0.5 * (grid[:, 1:] + grid[:, :-1]), 0.5 * (grid[1:] + grid[:-1]),
             0.5 * (grid[1:, 1:] + grid[:-1, :-1])]
    return np.concatenate([p.reshape(-1, 3) for p in parts])


@pytest.fixture(scope="session")
def posed_face(small_model):
    """A face of the small model (known weights) under a known similarity: (truth vertices, scan points,
    landmarks, similarity), all in the scan frame."""
    identity, expression = random_weights(small_model, 0.3, 3)
    shape, _ = small_model.synthesize(identity, expression)
    similarity = similarity_matrix(1.08, (0.3, 1.0, 0.2), 0.35, (12.0, -7.0, 40.0))
    truth = apply(similarity, shape)
    landmarks = {name: apply(similarity, position) for name, position in small_model.landmarks(shape).items()}
    return truth, dense_scan(small_model, truth), landmarks, similarity
