# The paper's own fitting schedule and constants (section 5, the reference implementation: FACTS.md section 1),
# kept for comparison with the calibrated defaults of fit_static.yaml (docs/fitting/prior_calibration.md):
#   build/apps/mlw_fit --scan data/sample/bs000_E_HAPPY_0.bnt.gz --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
#     --output fit.obj --config launch_configs/fit_paper.yaml
# Pose from the landmarks only (fixed during surface fitting), a box of half a standard deviation, plain squares.
fit:
  solver: level                   # level: one Ceres problem per level; paper: each coefficient on its own
  landmark_last_level: 2
  landmark_passes: 4
  landmark_smoothing_weight: 1000
  landmark_box_half_width: 1.0    # lambda during initialisation (paper: 1)
  surface_passes: [6, 5, 4, 3, 2, 1]
  smoothing_weight: 0             # rho_S
  surface_box_half_width: 0.5     # lambda (paper: 0.5), widened to hold the initialisation's values
  surface_loss: none              # plain squares inside tau
  surface_landmark_weight: 1.0    # rho_L during surface fitting (paper: the same 1)
  similarity_refinement_last_level: -1   # -1: the similarity stays as the landmarks gave it
  scale_prior_sigma: 0            # no prior on the scale
  max_correspondence_distance: 10 # tau, mm
  max_normal_angle_deg: 180
  vertex_sampling_levels: 2
  landmark_weight: 1.0            # rho_L
  max_solver_iterations: 10
  solver_function_tolerance: 1e-6  # every solve runs its 10 iterations
  max_linear_solver_iterations: 20
  initial_trust_region_radius: 0.1
  threads: 0
  min_landmarks: 4
  max_landmark_surface_distance: 15
  correct_mirrored_landmarks: true
# Without landmarks (mlw_fit without --landmarks, mlw_batch items without a landmark file, a sequence's first frame
# in mlw_track, Python fit/track): the pose search of the mean face and when it refuses the scan
# (docs/fitting/automatic_initialisation.md; every field of AutomaticInitialisationOptions but threads is settable by
# its name, as loadAutomaticInitialisationOptions lists them).
initialisation:
  occluded: false                 # true: where the plain search refuses, search again occlusion-aware (--occluded)
  min_coverage: 0.45              # share of the mean-face core within 3 mm of the scan at the pose found
  min_scan_coverage: 0.4          # share of the nearby scan within 3 mm of the posed mean face
  max_residual: 18                # mm^2, robust two-way residual (faces 5-14; a hand at a wrong pose 21-26)
  max_close_residual: 4           # mm^2, the second acceptance route for occluded faces
  min_scale: 0.75                 # similarity scale of a scan in mm
  max_scale: 1.35
  ambiguity_ratio: 1.25           # a pose > 30 degrees off with a residual within this factor: ambiguous, refused
  # The symmetry stage: after the fit from the pose found, the scan's mirror plane is measured near the fitted face and
  # the fit redone from its upper-face landmarks made symmetric about it, where enough of the mirrored upper face
  # matches the scan (a hand over one eye does not): the face slides along a scan turned by yaw and roll otherwise.
  symmetry_refinement: true
  symmetry_radius: 80             # mm around the fitted nose tip ...
  symmetry_below_nose_tip: 10     # ... from this far below it upwards (the mouth moves asymmetrically)
  symmetry_min_inlier_share: 0.8  # share of the mirrored points within 3 mm of the scan
