# mlw_synth scans, unseen occluded set: the 4 occluders over unseen expressions of unseen identities, with the
# annotation noise, true scale and noise of scans_unseen_noisy.yaml. Landmarks an occluder hides are absent.
#   build/apps/mlw_synth scans --set unseen_occluded --out /tmp/eval/unseen_occluded
format: pcl_mlwave_synth_config
version: 1
set: scans
scan_set: occluded
seed: 4099
count: 10
first_identity: 500000        # the people of the unseen noisy set
coupling: identity_dependent
identity_modes: 100
occlusions: [eye, glasses, mouth, hair]
occluded_expressions: [MIX, SPEECH, ASYM, HELD]
landmark_noise: 1.2
wide_identity_fraction: 0.33
wide_identity_factor: 1.6
pose: {max_rotation_deg: 20, max_translation: 30, max_scale_change: 0}
camera: {distance: 700, target_valid_points: 38500}
noise: {depth_sigma: 0.4, outlier_fraction: 0.004, outlier_max_offset: 25, holes: 6, hole_radius_px: 7,
        grazing_dropout_cos: 0.26, bump_scale_px: 2}
decimals: 4
threads: 0
