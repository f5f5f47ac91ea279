# mlw_synth scans, validation set: where fitting parameters are chosen (docs/fitting/prior_calibration.md), never
# the evaluation sets. Held-out identities of their own seed and index range, training recipes at random
# intensities beside freshly drawn unseen kinds (their own seed, so no evaluation scan recurs), annotation noise,
# true scale and the unseen sets' scanner noise.
#   build/apps/mlw_synth scans --set validation --out /tmp/eval/validation
format: pcl_mlwave_synth_config
version: 1
set: scans
scan_set: noisy
seed: 77
count: 4
first_identity: 300000
coupling: identity_dependent
identity_modes: 100
expressions: [AN, HA, SU, MIX, ASYM, SPEECH, HELD]
intensity: [0.5, 1.0]
facial_hair_fraction: 0.25
facial_hair_amplitude: 1.5
landmark_noise: 1.2
wide_identity_fraction: 0.33
wide_identity_factor: 1.6
pose: {max_rotation_deg: 20, max_translation: 30, max_scale_change: 0}
camera: {distance: 700, target_valid_points: 38500}
noise: {depth_sigma: 0.4, outlier_fraction: 0.004, outlier_max_offset: 25, holes: 6, hole_radius_px: 7,
        grazing_dropout_cos: 0.26, bump_scale_px: 2}
decimals: 4
threads: 0
