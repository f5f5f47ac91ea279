# mlw_fit / mlw_eval parameters: the smoothed fit (rho_S = 100, paper section 5) with the calibrated settings for faces, expressions and poses that
# no training saw (docs/fitting/prior_calibration.md: chosen on the validation set, scripts/calibrate_prior.sh);
# fit_paper.yaml keeps the paper's constants for comparison.
#   build/apps/mlw_fit --scan data/sample/bs000_E_HAPPY_0.bnt.gz --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
#     --output fit.obj --config launch_configs/fit_smooth.yaml
fit:
  solver: level                   # level: one Ceres problem per level; paper: each coefficient on its own
  # Initialisation: landmarks + prior + smoothing on levels 0..2, similarity re-solved before every pass.
  landmark_last_level: 2
  landmark_passes: 4
  landmark_smoothing_weight: 1000
  landmark_box_half_width: 1.0    # lambda, in training standard deviations (paper: 1)
  # Surface fitting: nearest neighbours recomputed every pass; level j gets 6 - j passes.
  surface_passes: [6, 5, 4, 3, 2, 1]
  smoothing_weight: 100           # rho_S (the paper: 0 or 100)
  surface_box_half_width: 3       # lambda (paper: 0.5), widened to hold the initialisation's values
  surface_loss: none              # robust loss of the surface term in the weight solves (none, huber, cauchy)
  surface_loss_scale: 1.0         # mm
  surface_landmark_weight: 0.03   # rho_L during surface fitting (paper: 1): annotations are 2-3 mm off
  # Pose from the surface: before every surface pass of levels 0..5 the similarity is refined from the dense
  # point-to-plane correspondences (robust, Huber 1 mm) with the landmarks as a term.
  similarity_refinement_last_level: 5
  similarity_refinement_iterations: 5
  similarity_refinement_scale: true
  scale_prior_sigma: 0.02         # scans in mm hold faces at scale 1; the identity weights explain the size
  max_correspondence_distance: 10 # tau, mm
  max_normal_angle_deg: 180       # 180: no normal test (the reference MLW fitter has none)
  vertex_sampling_levels: 2       # level-l problems use the vertices of level l+2 (-1: all, the reference)
  landmark_weight: 1.0            # rho_L during initialisation
  max_solver_iterations: 10      # Levenberg-Marquardt iterations per solve, at most
  # Active-set rounds: each solve runs in rounds of 3 iterations, the weights that sit on their box bound with the
  # cost pushing outwards held before each round. Ceres projects steps computed without the bounds onto the box,
  # and with a third of the weights on a bound the smoothed solves crawled through all 10 iterations. With the
  # rounds and a solve stopped once an iteration lowers the cost by under 0.1 %: the validation sets' figures up
  # by 1.4-5.2 points at 0.6-0.8x the time, the unseen test sets mixed (docs/ARCHITECTURE.md, "Fitting speed").
  active_set_iterations: 3
  solver_function_tolerance: 1e-3
  max_linear_solver_iterations: 20  # conjugate-gradient steps per iteration (level problems)
  initial_trust_region_radius: 0.1  # small: large steps projected onto the box bounds get rejected
  threads: 0                      # all cores
  min_landmarks: 4
  max_landmark_surface_distance: 15   # mm; a landmark farther from every scan point is an error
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
