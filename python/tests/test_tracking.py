"""SequenceTracker from Python on the small test model: state across frames, landmarks only on the first frame."""

import numpy as np
import pytest

import pcl_mlwave as mlw

from conftest import apply, dense_scan, random_weights, similarity_matrix

CONFIG = {"threads": 1, "vertex_sampling_levels": -1, "max_correspondence_distance": 15.0,
          "landmark_smoothing_weight": 0.0, "temporal_weight": 1.0,
          # The paper's pose handling and constants (track_bu4dfe.yaml refines the pose from the surface, with the
          # calibrated static settings): the similarity of frames without landmarks is kept, which the bindings'
          # test checks bit for bit.
          "similarity_refinement_last_level": -1, "surface_box_half_width": 0.5, "surface_landmark_weight": 1.0}


def frames(model, count):
    """A face whose expression moves a little from frame to frame, under one similarity: (truth, points, landmarks)."""
    identity, expression = random_weights(model, 0.3, 11)
    _, step = random_weights(model, 0.1, 12)
    similarity = similarity_matrix(0.95, (0.0, 1.0, 0.1), -0.2, (5.0, 3.0, -20.0))
    out = []
    for f in range(count):
        shape, _ = model.synthesize(identity, expression + f * (step - model.expression_mean))
        truth = apply(similarity, shape)
        landmarks = {name: apply(similarity, p) for name, p in model.landmarks(shape).items()}
        out.append((truth, dense_scan(model, truth), landmarks))
    return out


def rms(a, b):
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def test_tracks_frames_from_the_previous_one_with_the_identity_fixed(small_model):
    sequence = frames(small_model, 3)
    tracker = mlw.SequenceTracker(small_model, CONFIG, identity_frames=1)  # the paper's (the default frees it)
    assert tracker.frames_tracked == 0 and tracker.identity_frames == 1 and tracker.temporal_weight == 1.0
    with pytest.raises(mlw.NoFaceError):
        tracker.track(sequence[0][1])  # without landmarks the face is searched: the small model's is not accepted
    assert tracker.frames_tracked == 0

    first = tracker.track(sequence[0][1], landmarks=sequence[0][2])
    assert tracker.frames_tracked == 1 and tracker.last_tracking == "first" and tracker.last_degradation == ""
    np.testing.assert_array_equal(tracker.identity_weights, first.identity_weights)
    np.testing.assert_array_equal(tracker.similarity, first.similarity)
    assert rms(first.vertices, sequence[0][0]) < 0.3

    for f in (1, 2):
        result = tracker.track(sequence[f][1])  # no landmarks: the similarity is kept
        assert tracker.frames_tracked == f + 1 and tracker.last_tracking == "tracked"
        np.testing.assert_array_equal(result.identity_weights, first.identity_weights)
        np.testing.assert_array_equal(result.similarity, first.similarity)
        np.testing.assert_array_equal(tracker.expression_weights, result.expression_weights)
        assert rms(result.vertices, sequence[f][0]) < 0.5
        assert rms(result.vertices, sequence[f][0]) < rms(first.vertices, sequence[f][0])  # it followed the motion

    with pytest.raises(mlw.InvalidInputError, match="points"):
        tracker.track(np.zeros((5, 2)))
    assert tracker.frames_tracked == 3  # a failed frame leaves the state as it was


def test_tracking_options_come_from_the_config_and_the_keyword(small_model):
    default = mlw.SequenceTracker(small_model)  # launch_configs/track_bu4dfe.yaml
    assert default.temporal_weight == 0.2 and default.identity_frames == 0
    assert mlw.SequenceTracker(small_model, {"track": {"identity_frames": 3}}).identity_frames == 3
    assert mlw.SequenceTracker(small_model, CONFIG, identity_frames=2).identity_frames == 2
    assert mlw.SequenceTracker(small_model, {"temporal_weight": 0.0}).temporal_weight == 0.0
    with pytest.raises(mlw.InvalidInputError, match="identity_frames"):
        mlw.SequenceTracker(small_model, CONFIG, identity_frames=-1)
    assert mlw.SequenceTracker(small_model, CONFIG, identity_frames=0).identity_frames == 0  # free on every frame
    with pytest.raises(mlw.InvalidInputError, match="unknown key 'track.identity_frame'"):
        mlw.SequenceTracker(small_model, {"track": {"identity_frame": 3}})
