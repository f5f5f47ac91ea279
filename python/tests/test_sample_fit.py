"""The shipped sample scan fitted from Python (python/examples/fit_sample.py, as the README runs it) equals mlw_fit's
fit of the same files. One thread on both sides: results depend on the thread count. The only full-size fits of
the Python tests, about 10 to 20 s each."""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

import pcl_mlwave as mlw


def test_the_sample_example_fits_exactly_as_mlw_fit(tmp_path, source_dir, mlw_fit_tool):
    sample = os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0")
    subprocess.run([mlw_fit_tool, "--scan", sample + ".bnt.gz", "--landmarks", sample + ".lm3", "--output",
                    str(tmp_path / "tool" / "fit.obj"), "--threads", "1", "--quiet"], check=True)
    example = os.path.join(source_dir, "python", "examples", "fit_sample.py")
    run = subprocess.run([sys.executable, example, "--threads", "1", "--output", str(tmp_path / "python" / "fit.obj")],
                         check=True, capture_output=True, text=True)

    python_mesh, tool_mesh = mlw.load_mesh(tmp_path / "python" / "fit.obj"), mlw.load_mesh(tmp_path / "tool" / "fit.obj")
    assert python_mesh.vertices.shape == tool_mesh.vertices.shape == (129 * 193, 3)
    # OBJ numbers are shortest round-trip text, so the files hold the fits' exact doubles
    np.testing.assert_allclose(python_mesh.vertices, tool_mesh.vertices, rtol=0, atol=1e-9)
    # mixed quads and triangles (the openings' borders cut at 45 degrees) come as lists of index arrays
    assert len(python_mesh.faces) == len(tool_mesh.faces)
    assert all(np.array_equal(a, b) for a, b in zip(python_mesh.faces, tool_mesh.faces))
    np.testing.assert_array_equal(python_mesh.mask, tool_mesh.mask)
    python_weights = mlw.load_fit_weights(tmp_path / "python" / "fit.weights.txt")
    tool_weights = mlw.load_fit_weights(tmp_path / "tool" / "fit.weights.txt")
    for a, b in zip(python_weights, tool_weights):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)
    # and it is a fit: the median fitted vertex lies within 2 mm of its nearest scan point (1.3 mm measured)
    median = float(re.search(r"over (\d+) vertices: median ([0-9.]+) mm", run.stdout).group(2))
    assert median < 2.0, run.stdout


def test_the_sample_fits_without_landmarks_exactly_as_mlw_fit(tmp_path, source_dir, mlw_fit_tool):
    # The README's second main job: no landmarks, the face and its pose found on the scan
    sample = os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0")
    subprocess.run([mlw_fit_tool, "--scan", sample + ".bnt.gz", "--output", str(tmp_path / "tool" / "fit.obj"),
                    "--threads", "1", "--quiet"], check=True)
    model = mlw.load_model()
    scan = mlw.load_mesh(sample + ".bnt.gz")
    result = mlw.fit(model, scan, config={"threads": 1})

    tool_mesh = mlw.load_mesh(tmp_path / "tool" / "fit.obj")
    np.testing.assert_allclose(result.mesh().vertices, tool_mesh.vertices, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.similarity, mlw.load_similarity(tmp_path / "tool" / "fit.transform.txt"),
                               rtol=0, atol=1e-9)
    found = result.initialisation
    assert found is not None and found["method"].startswith("automatic"), found
    assert found["coverage"] > 0.5 and abs(found["scale"] - 1.0) < 0.05, found
    assert found["occlusion_aware"] is False, found  # the plain search takes the unoccluded sample
    # the fit is redone from the 15 upper-face landmarks made symmetric about the scan's symmetry plane
    symmetry = found["symmetry"]
    assert symmetry["refit"] is True and symmetry["mirror_inlier_share"] > 0.9, symmetry
    assert result.report["landmarks_used"] == 15
    # every template landmark is reported on the fitted face, and lies near the tool's detected ones
    tool_landmarks = mlw.load_landmarks(tmp_path / "tool" / "fit.landmarks.txt", mapping="none")
    assert set(result.landmarks) == set(tool_landmarks) and len(result.landmarks) >= 20
    for name, position in result.landmarks.items():
        np.testing.assert_allclose(position, tool_landmarks[name], rtol=0, atol=1e-6)
    # and it is a fit: the median fitted vertex within 1 mm of the scan
    used = result.has_correspondence
    assert np.median(result.distances[used]) < 1.0


def test_a_scan_without_a_face_raises_no_face_error():
    model = mlw.load_model()
    x, y = np.meshgrid(np.linspace(-100.0, 100.0, 120), np.linspace(-100.0, 100.0, 120))
    plane = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    with pytest.raises(mlw.NoFaceError) as raised:
        mlw.fit(model, plane, config={"threads": 1})
    assert isinstance(raised.value, mlw.InvalidInputError)
    with pytest.raises(mlw.InvalidInputError, match="landmarks"):
        mlw.fit(model, plane, landmarks={"nose_tip": (0.0, 0.0, 0.0)}, config={"threads": 1})


def test_the_configs_initialisation_section_sets_what_the_pose_search_accepts(source_dir):
    # the sample is found with 88.7 % of the mean face within 3 mm; demanding 99 % refuses it, in fit() and in a
    # tracker's first frame, as in mlw_fit and mlw_track
    model = mlw.load_model()
    scan = mlw.load_mesh(os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0.bnt.gz"))
    strict = {"fit": {"threads": 1}, "initialisation": {"min_coverage": 0.99}}
    with pytest.raises(mlw.NoFaceError, match="at least 99 %"):
        mlw.fit(model, scan, config=strict)
    with pytest.raises(mlw.NoFaceError, match="at least 99 %"):
        mlw.SequenceTracker(model, strict).track(scan)
    with pytest.raises(mlw.InvalidInputError, match="unknown initialisation parameter 'initialisation.min_coverag'"):
        mlw.fit(model, scan, config={"initialisation": {"min_coverag": 0.9}})


def test_a_hand_over_an_eye_is_refused_unless_the_scan_is_declared_occluded(source_dir):
    # As mlw_fit --occluded: the sample with the face points within 35 mm of the left inner eye corner hidden and a
    # palm-and-forearm sheet 35 mm in front of it
    sample = os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0")
    model = mlw.load_model()
    scan = mlw.load_mesh(sample + ".bnt.gz")
    corner = mlw.load_landmarks(sample + ".lm3")["eye_left_inner_corner"]
    face = scan.vertices[np.linalg.norm(scan.vertices[:, :2] - corner[:2], axis=1) > 35.0]
    u, v = np.meshgrid(np.arange(-35.0, 145.0, 1.5), np.arange(-35.0, 35.0, 1.5))
    u, v = u.ravel(), v.ravel()
    keep = ((u < 35.0) & (u * u + v * v <= 35.0 * 35.0)) | ((u >= 35.0) & (np.abs(v) <= 24.5))
    u, v = u[keep], v[keep]
    hand = corner + np.column_stack([u, v, 35.0 - 0.004 * (u * u + v * v) / (1.0 + 0.004 * np.abs(u))])
    points = np.vstack([face, hand])
    quick = {"threads": 1, "surface_passes": [1, 1, 1, 1, 1, 1]}
    with pytest.raises(mlw.NoFaceError):
        mlw.fit(model, points, config=quick)
    result = mlw.fit(model, points, config=quick, occluded=True)
    assert result.initialisation["occlusion_aware"] is True, result.initialisation
    assert "occlusion-aware" in result.initialisation["method"]
    # uncovered, the nose tip is found where the annotation has it (measured: under 2 mm)
    assert np.linalg.norm(result.landmarks["nose_tip"] - mlw.load_landmarks(sample + ".lm3")["nose_tip"]) < 6.0


def test_a_sequence_starts_without_landmarks_from_the_face_found_on_its_first_frame(source_dir):
    # As mlw_track does for a sequence with no landmark file (BU-4DFE): frame 0's pose from the scan's geometry,
    # the next frame tracked from it
    model = mlw.load_model()
    scan = mlw.load_mesh(os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0.bnt.gz"))
    tracker = mlw.SequenceTracker(model, {"threads": 1})
    first = tracker.track(scan)
    assert tracker.last_tracking == "first" and tracker.frames_tracked == 1
    found = first.initialisation
    assert found is not None and found["method"].startswith("automatic"), found
    alone = mlw.fit(model, scan, config={"threads": 1}).initialisation
    assert found["method"] == alone["method"] and abs(found["scale"] - alone["scale"]) < 1e-12
    assert len(first.landmarks) >= 20  # every template landmark, as fit() without landmarks
    assert np.median(first.distances[first.has_correspondence]) < 1.0

    moved = mlw.Mesh(scan.vertices + np.array([2.0, -1.0, 0.5]), scan.faces, normals=scan.normals, mask=scan.mask)
    second = tracker.track(moved)
    assert tracker.last_tracking == "tracked" and second.initialisation is None
    assert len(second.landmarks) == len(first.landmarks)  # every template landmark on a frame without landmarks
    assert np.median(second.distances[second.has_correspondence]) < 1.0
    shift = second.similarity[:3, 3] - first.similarity[:3, 3]
    np.testing.assert_allclose(shift, [2.0, -1.0, 0.5], atol=0.5)
