"""The shipped sample scan fitted from Python equals mlw_fit's fit of the same files (one thread on both sides:
results depend on the thread count). The only full-size fits of the Python tests: about 10 s each."""

import os
import subprocess

import numpy as np

import pcl_mlwave as mlw


def test_python_fit_of_the_shipped_sample_equals_mlw_fit(tmp_path, source_dir, mlw_fit_tool):
    sample = os.path.join(source_dir, "data", "sample", "bs000_E_HAPPY_0")
    output = tmp_path / "fit.obj"
    subprocess.run([mlw_fit_tool, "--scan", sample + ".bnt.gz", "--landmarks", sample + ".lm3", "--output",
                    str(output), "--threads", "1", "--quiet"], check=True)

    model = mlw.load_model()
    result = mlw.fit(model, mlw.load_mesh(sample + ".bnt.gz"), landmarks=mlw.load_landmarks(sample + ".lm3"),
                     config={"threads": 1})

    tool = mlw.load_mesh(output)  # OBJ numbers are shortest round-trip text: exact
    assert tool.vertices.shape == result.vertices.shape == (129 * 193, 3)
    np.testing.assert_allclose(result.vertices, tool.vertices, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(result.mesh().faces, tool.faces)
    identity, expression = mlw.load_fit_weights(tmp_path / "fit.weights.txt")
    np.testing.assert_allclose(result.identity_weights, identity, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.expression_weights, expression, rtol=0, atol=1e-9)
    np.testing.assert_allclose(result.similarity, mlw.load_similarity(tmp_path / "fit.transform.txt"), rtol=0, atol=1e-9)
    tool_landmarks = mlw.load_landmarks(tmp_path / "fit.landmarks.txt")
    assert list(tool_landmarks) == list(result.landmarks)
    for name, position in result.landmarks.items():
        np.testing.assert_allclose(position, tool_landmarks[name], rtol=0, atol=1e-9)
    # and the fit is a good one: most fitted vertices lie within 1 mm of a scan point
    used = result.has_correspondence
    assert used.sum() > 15000 and np.median(result.distances[used]) < 1.0
