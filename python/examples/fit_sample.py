#!/usr/bin/env python3
"""Fit the shipped model to the shipped sample scan (Bosphorus-style .bnt + .lm3), as mlw_fit does.

From the repository root, after scripts/setup.sh:

    PYTHONPATH=build/python python3 python/examples/fit_sample.py --output out/sample_fit_python.obj

Writes the fitted face (template faces, masked vertices left out of them) and its weights, and prints the fit's
similarity, landmark error and the distances of the fitted vertices to the scan.
"""

import argparse
import os

import numpy as np

import pcl_mlwave as mlw


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="out/sample_fit_python.obj", help="fitted mesh (.obj .ply .off .wrl)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    args = parser.parse_args()

    sample = mlw.data_file("data/sample/bs000_E_HAPPY_0")
    model = mlw.load_model()  # models/default.mlw.gz
    scan = mlw.load_mesh(sample + ".bnt.gz")  # a range image, triangulated between neighbouring pixels
    landmarks = mlw.load_landmarks(sample + ".lm3")  # Bosphorus labels renamed to the template's names
    print(f"{model}\nscan: {scan}\n{len(landmarks)} landmarks: {', '.join(landmarks)}")

    result = mlw.fit(model, scan, landmarks=landmarks, config={"threads": args.threads})

    os.makedirs(os.path.dirname(args.output) or ".", exist_ok=True)
    base = os.path.splitext(args.output)[0]
    mlw.save_fit_weights(base + ".weights.txt", result.identity_weights, result.expression_weights)
    mlw.save_mesh(args.output, result.mesh())

    used = result.has_correspondence
    distances = result.distances[used]
    report = result.report
    print(f"fitted in {report['total_seconds']:.2f} s ({len(report['passes'])} passes, "
          f"{'converged' if result.converged else 'not converged'}); similarity scale {result.scale:.4f}, "
          f"landmark RMS {report['similarity_landmark_rms']:.2f} mm")
    print(f"distance to the nearest scan point over {used.sum()} vertices: median {np.median(distances):.2f} mm, "
          f"{100.0 * np.mean(distances < 1.0):.1f} % under 1 mm")
    print(f"wrote {args.output} and {base}.weights.txt")


if __name__ == "__main__":
    main()
