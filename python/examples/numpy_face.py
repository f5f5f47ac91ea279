#!/usr/bin/env python3
"""Plain numpy, no mesh library: make a face with the model, turn it into a noisy, holed, posed point cloud,
fit the model to the cloud and measure the fit against the face it came from.

From the repository root, after scripts/setup.sh:

    PYTHONPATH=build/python python3 python/examples/numpy_face.py

Every array is numpy: vertices (N, 3) in mm in the template's grid order, weights (rank, coefficients), the
similarity a 4 x 4 matrix, landmarks {name: (x, y, z)}.
"""

import argparse

import numpy as np

import pcl_mlwave as mlw


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default=None, help="model file (default: the shipped models/default.mlw.gz)")
    parser.add_argument("--seed", type=int, default=2014)
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)

    model = mlw.load_model(args.model)
    print(model)

    # A face near the training distribution: every coefficient's weights at mean + 0.5 sd * N(0, 1).
    identity = model.identity_mean + 0.5 * model.identity_stddev * rng.standard_normal(model.identity_mean.shape)
    expression = model.expression_mean + 0.5 * model.expression_stddev * rng.standard_normal(
        model.expression_mean.shape)
    face, faces = model.synthesize(identity, expression)

    # Pose it (10 degrees about a tilted axis, a shift; scale 1, as a scan in mm holds a face: the default config's
    # scale prior keeps the fit there and lets the identity weights explain the size) and scan it: the vertices that
    # carry data, a random 60 % of them, a round hole around the nose tip, 0.2 mm of noise.
    R, scale, t = rotation((0.2, 1.0, 0.1), np.radians(10.0)), 1.0, np.array([3.0, -5.0, 400.0])
    posed = scale * face @ R.T + t
    keep = (model.mask == 0) & (rng.random(len(posed)) < 0.6)
    landmarks = {name: scale * R @ p + t for name, p in model.landmarks(face).items()}
    nose = landmarks.get("nose_tip", posed[keep].mean(axis=0))
    size = np.ptp(posed[keep], axis=0).max()
    keep &= np.linalg.norm(posed - nose, axis=1) > 0.05 * size
    points = posed[keep] + rng.normal(scale=0.002 * size, size=(keep.sum(), 3))
    landmarks = {name: p + rng.normal(scale=0.005 * size, size=3) for name, p in landmarks.items()}
    print(f"scan: {len(points)} points of {len(posed)}, {len(landmarks)} landmarks")

    result = mlw.fit(model, points, landmarks=landmarks, config={"threads": args.threads})

    # The fit is on the same grid as the face it came from: compare vertex by vertex where the template has data.
    errors = np.linalg.norm(result.vertices - posed, axis=1)[model.mask == 0]
    print(f"fit: {result.report['total_seconds']:.2f} s, scale {result.scale:.4f} (true {scale}), "
          f"rotation error {np.degrees(np.arccos(np.clip((np.trace(result.rotation.T @ R) - 1) / 2, -1, 1))):.2f} deg")
    print(f"vertex error to the true face: median {np.median(errors):.3f}, RMS {np.sqrt(np.mean(errors ** 2)):.3f}, "
          f"90th percentile {np.percentile(errors, 90):.3f} (mm for the shipped model)")


if __name__ == "__main__":
    main()
