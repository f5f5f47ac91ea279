# mlw_synth scans, unseen noisy set: the evaluation set that no training or tuning of ours has seen.
#   build/apps/mlw_synth scans --set unseen_noisy --out /tmp/eval/unseen_noisy
# - expressions that no training database holds (pcl/mlwave/synth/unseen_expressions.h): random asymmetric mixtures
#   of the whole ICT kit (MIX), one-sided prototypes (ASYM), speech-like mouth shapes (SPEECH), and shapes that no
#   recipe uses (HELD);
# - fresh identities (their own seed and index range), a third of them scaled 1.6x beyond the +/- 2 sigma of the
#   identity space;
# - landmark annotation noise of 1.2 mm per axis (2.1 mm RMS in 3D), true scale (exactly 1), pose up to +/- 20 deg;
# - stronger scanner noise than the seen sets: 0.4 mm depth noise, more spikes and holes.
# Never tune on this set: parameters are chosen on scans_validation.yaml (docs/fitting/prior_calibration.md).
format: pcl_mlwave_synth_config
version: 1
set: scans
scan_set: noisy
seed: 4099
count: 10                     # identities, bs000..bs009
first_identity: 500000        # apart from the database (0..), the seen sets (100000..) and validation (300000..)
coupling: identity_dependent
identity_modes: 100
expressions: [MIX, MIX, ASYM, ASYM, SPEECH, SPEECH, HELD]
facial_hair_fraction: 0.3
facial_hair_amplitude: 1.5
landmark_noise: 1.2           # mm per axis
wide_identity_fraction: 0.33
wide_identity_factor: 1.6
pose: {max_rotation_deg: 20, max_translation: 30, max_scale_change: 0}
camera: {distance: 700, target_valid_points: 38500}
noise: {depth_sigma: 0.4, outlier_fraction: 0.004, outlier_max_offset: 25, holes: 6, hole_radius_px: 7,
        grazing_dropout_cos: 0.26, bump_scale_px: 2}
decimals: 4
threads: 0
