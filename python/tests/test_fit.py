"""Fitting from Python on the small test model: recovery of a known face, agreement with mlw_fit, argument checks."""

import subprocess
import sys
import threading

import numpy as np
import pytest

import pcl_mlwave as mlw

# The C++ fitting tests' options for the small model (tests/fitting/test_multilinear_wavelet_fitter.cpp), one thread,
# over the library defaults: where the calibrated fit_static.yaml differs from them (box, surface rho_L, pose from the
# surface, scale prior, solver tolerance, passes, per-level sampling and the normal test), the library default is given,
# so that the dict over fit_static.yaml is the same fit.
SMALL_MODEL_CONFIG = {"threads": 1, "vertex_sampling_levels": -1, "vertex_sampling_levels_per_level": [-1, -1, -1],
                      "surface_passes": [6, 5, 4, 3, 2, 1], "max_correspondence_distance": 15.0,
                      "max_normal_angle_deg": 180.0, "max_normal_angle_deg_per_level": [180.0, 180.0, 180.0],
                      "landmark_smoothing_weight": 0.0, "surface_box_half_width": 0.5, "surface_landmark_weight": 1.0,
                      "similarity_refinement_last_level": -1, "scale_prior_sigma": 0.0,
                      "solver_function_tolerance": 1e-6}


def rms(a, b):
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


@pytest.fixture(scope="module")
def small_fit(small_model, posed_face):
    truth, points, landmarks, similarity = posed_face
    return mlw.fit(small_model, points, landmarks=landmarks, config=SMALL_MODEL_CONFIG)


def test_fit_recovers_a_known_face_and_similarity(small_model, posed_face, small_fit):
    truth, points, landmarks, similarity = posed_face
    result = small_fit
    assert isinstance(result, mlw.FitResult)
    assert result.vertices.shape == (117, 3) and result.model_vertices.shape == (117, 3)
    mean_face, _ = small_model.mean_face()  # the fit starts near the mean face
    start = rms(truth, mean_face @ similarity[:3, :3].T + similarity[:3, 3])
    assert rms(result.vertices, truth) < min(0.15, 0.25 * start)
    assert abs(result.scale - 1.08) < 0.01
    np.testing.assert_allclose(result.similarity[:3, :3], similarity[:3, :3], atol=0.02)
    assert np.linalg.norm(result.translation - similarity[:3, 3]) < 0.6
    np.testing.assert_allclose(result.similarity[:3, :3], result.scale * result.rotation, atol=1e-12)
    assert result.converged in (True, False) and result.report["landmarks_used"] == 8
    assert result.report["passes"] and {"stage", "level", "final_cost", "converged"} <= set(result.report["passes"][0])
    assert result.report["total_seconds"] > 0.0 and result.report["warnings"] == []
    assert result.distances.shape == (117,) and np.nanmax(result.distances) < 6.0
    assert result.has_correspondence.dtype == np.bool_ and result.has_correspondence.all()
    assert set(result.landmarks) == set(landmarks)
    assert rms(np.array(list(result.landmarks.values())), np.array([landmarks[n] for n in result.landmarks])) < 1.0
    assert not result.vertices.flags.writeable  # a view into the result


def test_fit_result_is_consistent_with_the_model(small_model, small_fit):
    result = small_fit
    assert result.identity_weights.shape == (3, 117) and result.expression_weights.shape == (3, 117)
    shape, faces = small_model.synthesize(result.identity_weights, result.expression_weights)
    np.testing.assert_allclose(shape, result.model_vertices, atol=1e-9)
    scan_frame = result.model_vertices @ result.similarity[:3, :3].T + result.similarity[:3, 3]
    np.testing.assert_allclose(scan_frame, result.vertices, atol=1e-9)
    np.testing.assert_array_equal(faces, result.faces)
    mesh = result.mesh(holes="none")
    np.testing.assert_array_equal(mesh.vertices, result.vertices)
    np.testing.assert_array_equal(result.mesh("model", holes="none").vertices, result.model_vertices)
    with pytest.raises(mlw.InvalidInputError, match="frame"):
        result.mesh("world")
    with pytest.raises(mlw.InvalidInputError, match="holes"):
        result.mesh(holes="open")


def test_python_fit_equals_mlw_fit_on_the_same_files(tmp_path, small_model_path, small_model, posed_face, mlw_fit_tool):
    truth, points, landmarks, _ = posed_face
    mlw.save_mesh(tmp_path / "scan.obj", points)  # a cloud; OBJ numbers are exact
    mlw.save_landmarks(tmp_path / "scan.txt", landmarks)
    config = tmp_path / "fit.yaml"
    config.write_text("fit:\n" + "".join(f"  {key}: {value}\n" for key, value in SMALL_MODEL_CONFIG.items()))
    subprocess.run([mlw_fit_tool, "--model", str(small_model_path), "--scan", str(tmp_path / "scan.obj"),
                    "--landmarks", str(tmp_path / "scan.txt"), "--config", str(config), "--output",
                    str(tmp_path / "out" / "fit.obj"), "--quiet"], check=True)

    scan = mlw.load_mesh(tmp_path / "scan.obj")
    result = mlw.fit(small_model, scan, landmarks=mlw.load_landmarks(tmp_path / "scan.txt"), config=config)
    tool_mesh = mlw.load_mesh(tmp_path / "out" / "fit.obj")
    np.testing.assert_allclose(result.vertices, tool_mesh.vertices, rtol=0, atol=1e-9)
    identity, expression = mlw.load_fit_weights(tmp_path / "out" / "fit.weights.txt")
    np.testing.assert_allclose(result.identity_weights, identity, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.expression_weights, expression, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.similarity, mlw.load_similarity(tmp_path / "out" / "fit.transform.txt"),
                               rtol=0, atol=1e-9)
    np.testing.assert_array_equal(tool_mesh.faces, result.mesh().faces)
    # the same options as a dict over fit_static.yaml give the same fit as the file over the library defaults
    again = mlw.Fitter(small_model, SMALL_MODEL_CONFIG).fit(points, landmarks=landmarks)
    np.testing.assert_allclose(again.vertices, result.vertices, rtol=0, atol=1e-9)


def test_fits_run_in_parallel_threads_with_the_same_result(small_model, posed_face, small_fit):
    truth, points, landmarks, _ = posed_face
    fitter = mlw.Fitter(small_model, SMALL_MODEL_CONFIG)
    results = [None, None]

    def work(i):
        results[i] = fitter.fit(points, landmarks=landmarks)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for result in results:
        np.testing.assert_array_equal(result.vertices, small_fit.vertices)


def test_fit_raises_the_library_errors(small_model, posed_face, tmp_path):
    truth, points, landmarks, _ = posed_face
    # (without landmarks the pose is searched for: test_sample_fit.py fits the sample so and refuses a plane)
    two = dict(list(landmarks.items())[:2])
    with pytest.raises(mlw.InvalidInputError, match="landmark"):
        mlw.fit(small_model, points, landmarks=two, config=SMALL_MODEL_CONFIG)
    far = dict(landmarks, nose_tip=landmarks["nose_tip"] + np.array([0.0, 0.0, 80.0]))
    with pytest.raises(mlw.InvalidInputError, match="nose_tip"):
        mlw.fit(small_model, points, landmarks=far, config=SMALL_MODEL_CONFIG)
    with pytest.raises(mlw.InvalidInputError, match="no points"):
        mlw.fit(small_model, np.zeros((0, 3)), landmarks=landmarks)
    with pytest.raises(ValueError):  # InvalidInputError is a ValueError
        mlw.fit(small_model, np.full((10, 3), np.inf), landmarks=landmarks)


def test_fit_checks_array_shapes_and_dtypes(small_model, posed_face):
    truth, points, landmarks, _ = posed_face
    with pytest.raises(mlw.InvalidInputError, match=r"fit: points: expected an \(N, 3\) array of points, got shape \(3, 100\)"):
        mlw.fit(small_model, points[:100].T, landmarks=landmarks)
    with pytest.raises(TypeError, match="fit: points: dtype complex128 is not a real number type"):
        mlw.fit(small_model, points.astype(complex), landmarks=landmarks)
    with pytest.raises(TypeError, match="fit: points: dtype bool is not a real number type"):
        mlw.fit(small_model, points > 0, landmarks=landmarks)
    with pytest.raises(mlw.InvalidInputError, match="fit: 10 normals for"):
        mlw.fit(small_model, points, normals=np.ones((10, 3)), landmarks=landmarks)
    with pytest.raises(mlw.InvalidInputError, match=r"landmarks\['nose_tip'\]: expected 3 coordinates"):
        mlw.fit(small_model, points, landmarks=dict(landmarks, nose_tip=(1.0, 2.0)))
    with pytest.raises(TypeError, match="landmarks: expected a mapping"):
        mlw.fit(small_model, points, landmarks=[(1.0, 2.0, 3.0)])
    with pytest.raises(TypeError, match="landmark names must be strings"):
        mlw.fit(small_model, points, landmarks={1: (1.0, 2.0, 3.0)})
    with pytest.raises(mlw.InvalidInputError, match="references vertex"):
        mlw.fit(small_model, points, faces=[[0, 1, len(points)]], landmarks=landmarks)
    # float32 and integer points are converted, not rejected
    result = mlw.fit(small_model, points.astype(np.float32), landmarks=landmarks, config=SMALL_MODEL_CONFIG)
    assert result.vertices.shape == (117, 3)


def test_config_goes_through_the_launch_config_loader(small_model, posed_face, tmp_path):
    truth, points, landmarks, _ = posed_face
    # the launch config loader's own messages; a dict's problems are InvalidInputError (a ValueError)
    with pytest.raises(mlw.InvalidInputError, match="config dict: unknown fitting parameter 'fit.smoothnes'"):
        mlw.Fitter(small_model, {"smoothnes": 1.0})
    with pytest.raises(ValueError, match="'fit.threads' must be an integer"):
        mlw.Fitter(small_model, {"threads": "many"})
    with pytest.raises(mlw.InvalidInputError, match="max_correspondence_distance must be finite and > 0"):
        mlw.Fitter(small_model, {"max_correspondence_distance": -1})
    # a launch config file's problems are FileError naming the file, as in mlw_fit
    bad = tmp_path / "bad.yaml"
    bad.write_text("fit:\n  smoothing_weight: 100\n  smoothnes: 1\n")
    with pytest.raises(mlw.FileError, match="unknown fitting parameter 'fit.smoothnes'") as caught:
        mlw.Fitter(small_model, bad)
    assert caught.value.file == str(bad)
    assert mlw.Fitter(small_model, {"solver": "paper", "surface_passes": [2, 1]}).threads == 0
    with pytest.raises(mlw.InvalidInputError, match="unknown key 'extra.key'"):
        mlw.Fitter(small_model, {"fit": {"threads": 1}, "extra": {"key": 1}})
    with pytest.raises(mlw.FileError, match="missing.yaml"):
        mlw.Fitter(small_model, tmp_path / "missing.yaml")
    with pytest.raises(TypeError, match="config: expected None, a launch config path or a dict"):
        mlw.Fitter(small_model, 42)
    assert mlw.Fitter(small_model, {"threads": np.int64(3)}).threads == 3  # numpy scalars are plain values
    assert mlw.Fitter(small_model, {"fit": {"threads": 2}}).threads == 2
    assert mlw.Fitter(small_model).threads == 0  # fit_static.yaml: all cores


def test_the_library_warnings_are_python_warnings(small_model, posed_face):
    truth, points, landmarks, _ = posed_face
    swap = {"left": "right", "right": "left"}
    mirrored = {"_".join(swap.get(part, part) for part in name.split("_")): p for name, p in landmarks.items()}
    assert set(mirrored) == set(landmarks)
    assert not np.array_equal(mirrored["eye_left_outer_corner"], landmarks["eye_left_outer_corner"])
    with pytest.warns(UserWarning, match="fit: the landmarks look mirrored"):
        result = mlw.fit(small_model, points, landmarks=mirrored, config=SMALL_MODEL_CONFIG)
    assert result.report["mirrored_landmarks_corrected"] and len(result.report["warnings"]) == 1
    assert rms(result.vertices, truth) < 0.15
    # a scan in cm read as mm: the landmark spread gives it away, as mlw_fit warns
    with pytest.warns(UserWarning, match="the data look like cm, not mm"):
        mlw.fit(small_model, points * 0.1, landmarks={n: p * 0.1 for n, p in landmarks.items()},
                config=SMALL_MODEL_CONFIG)


def test_a_fit_releases_the_gil(small_model, posed_face):
    """While one thread fits, another Python thread runs. With the switch interval made huge, a thread waiting for the
    GIL gets it only when the holder releases it: if fit() held it, the main thread could run again only after the
    worker had finished all its fits."""
    truth, points, landmarks, _ = posed_face
    fitter = mlw.Fitter(small_model, SMALL_MODEL_CONFIG)
    started = threading.Event()
    state = {"finished": False}

    def work():
        started.set()
        for _ in range(5):  # about 0.1 s each
            fitter.fit(points, landmarks=landmarks)
        state["finished"] = True

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker = threading.Thread(target=work)
        worker.start()
        started.wait()
        finished_when_this_thread_ran = state["finished"]
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert state["finished"] and not finished_when_this_thread_ran
