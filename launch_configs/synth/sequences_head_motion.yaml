# mlw_synth sequences: tracking test sequences with realistic head motion (issue 14): +-15 deg yaw, +-8 deg pitch,
# +-10 mm sway, blinks, speech-like mouth motion and expressions no training saw (synth/unseen_expressions.h:
# MIX, ASYM, SPEECH, HELD), landmarks for frame 0 only. Sampled at 6 fps (every fourth frame of BU-4DFE's 25 fps)
# so that a few frames hold a large motion between frames.
#   build/apps/mlw_synth sequences --config launch_configs/synth/sequences_head_motion.yaml -o head_motion
format: pcl_mlwave_synth_config
version: 1
set: sequences
seed: 2014
count: 1
first_identity: 200000        # held out from the database and the scans
coupling: identity_dependent
identity_modes: 100
expressions: [MIX, SPEECH]
frames: 12
fps: 6
subject_prefix: F
head_motion: {yaw_deg: 15, pitch_deg: 8, roll_deg: 3, translation: 10}
blinks_per_minute: 15
speech: true
landmark_frames: first
pose: {max_rotation_deg: 10, max_translation: 10, max_scale_change: 0.03}
camera: {distance: 700, target_valid_points: 38500}
noise: {depth_sigma: 0.3, outlier_fraction: 0.002, outlier_max_offset: 25, holes: 4, hole_radius_px: 6,
        grazing_dropout_cos: 0.26, bump_scale_px: 2}
decimals: 4
threads: 0
