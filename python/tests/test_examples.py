"""The plain-numpy example runs as the README says, here on the small test model so that it takes a second."""

import os
import re
import subprocess
import sys


def test_numpy_example_fits_the_face_it_made(source_dir, small_model_path):
    example = os.path.join(source_dir, "python", "examples", "numpy_face.py")
    run = subprocess.run([sys.executable, example, "--model", str(small_model_path), "--threads", "1"],
                         check=True, capture_output=True, text=True)
    scale = float(re.search(r"scale ([0-9.]+) \(true 1.0\)", run.stdout).group(1))
    median, rms = map(float, re.search(r"median ([0-9.]+), RMS ([0-9.]+)", run.stdout).groups())
    assert abs(scale - 1.0) < 0.02, run.stdout
    assert median < 1.0 and rms < 1.5, run.stdout  # 0.44 and 0.83 mm measured; noise 0.24 mm, 40 % of points gone
