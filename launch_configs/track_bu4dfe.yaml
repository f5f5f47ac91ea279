# mlw_track parameters: BU-4DFE-style motion sequences (paper sections 5.3 and 6.4), with the pose tracked from
# the surface on every frame and the identity free on every frame (issue 14).
#   build/apps/mlw_track --input SEQUENCES --output tracked --config launch_configs/track_bu4dfe.yaml
# The first frame is a full static fit with the calibrated static settings (fit_static.yaml); every later frame
# starts from the previous one (identity and expression free) with the temporal term rho_T |X - X_prev|^2 / |X| on, and its
# similarity refined from the dense surface before every surface pass, so the head may turn on frames without
# landmarks. Unknown keys are errors.
fit:
  solver: level                   # level: one Ceres problem per level; paper: each coefficient on its own
  # Initialisation (frames with landmarks): landmarks + prior + smoothing on levels 0..2, similarity re-solved.
  landmark_last_level: 2
  landmark_passes: 4
  landmark_smoothing_weight: 1000
  landmark_box_half_width: 1.0    # lambda, in training standard deviations (paper: 1)
  # Surface fitting: nearest neighbours recomputed every pass; level j gets 6 - j passes.
  surface_passes: [6, 5, 4, 3, 2, 1]
  smoothing_weight: 0             # rho_S (the paper's tracking uses the static fit's 0)
  surface_box_half_width: 3       # lambda (paper: 0.5), widened as in fit_static.yaml
  surface_landmark_weight: 0.03   # rho_L during surface fitting: annotations are 2-3 mm off
  # Pose from the surface on every frame: before every surface pass of levels 0..5 the similarity is refined from
  # the dense point-to-plane correspondences (robust, Huber 1 mm), starting from the previous frame's pose.
  similarity_refinement_last_level: 5
  similarity_refinement_iterations: 5
  similarity_refinement_scale: true
  scale_prior_sigma: 0.02
  max_correspondence_distance: 10 # tau, mm
  max_normal_angle_deg: 180
  vertex_sampling_levels: 2
  landmark_weight: 1.0            # rho_L during initialisation
  # rho_T (paper: 1). 0.2: with the pose from the surface, rho_T = 1 lags a changing expression (25 fps head-motion
  # sequence: 73 % of the vertices within 1 mm on the worst frame, jitter 0.75x the truth's), 0 jitters (1.69x the
  # truth's); 0.2 gives 78 % and 1.05x (README, "Head motion on frames without landmarks").
  temporal_weight: 0.2
  # Where |X - X_prev|^2 is measured: coefficients (rho_T d_c |s_c - s_c,prev|^2 per wavelet coefficient, d_c its
  # basis function's squared norm) gives the vertex form's accuracy and jitter at a fraction of its rows (the
  # paper's vertices form: 3 rows per vertex, 3x the surface term's): validation sequence 90.5 / 87.5 % -> 90.6 /
  # 88.8 % within 1 mm, jitter 1.05x -> 1.04x, 5.8 -> 2.9 s per tracked frame.
  temporal_term: coefficients
  max_solver_iterations: 10
  solver_function_tolerance: 1e-3  # a solve stops when an iteration lowers the cost by less (paper: 1e-6)
  max_linear_solver_iterations: 20
  initial_trust_region_radius: 0.1
  threads: 0                      # all cores; a fixed count gives reproducible (resumable) results
  min_landmarks: 4
  max_landmark_surface_distance: 15   # mm; a frame whose landmarks fail this is tracked without them
  correct_mirrored_landmarks: true
track:
  # K: identity fitted on frames 0..K-1 and then fixed to the mean of their identity weights (the paper's
  # suggested extension); 1: identity from the first frame only, as in the paper; 0: free on every frame.
  # 0: the model's 3 expression components per coefficient cannot hold an expression it never saw, and a fixed
  # identity leaves the fit nothing else (unseen head-motion sequences, % of the corresponded vertices within
  # 1 mm of the truth, mean / worst frame: 1 -> 83.9 / 61.9 % and 90.8 / 84.6 %; 0 with this file's other
  # settings -> 96.2 / 93.4 % and 94.8 / 92.4 %, at 2.0-2.4 mm RMS of identity drift; README, "Head motion on
  # frames without landmarks").
  identity_frames: 0
  # rho_P: the pose steps of every frame after the first are pulled towards the pose the last two frames' motion
  # predicts (constant velocity), weighted as rho_L against the surface; 0: none. On a smooth face the surface holds
  # the pose loosely in some directions and the pose and the shape trade within them from frame to frame (jitter).
  # Chosen on nine validation sequences as the largest weight tried whose mean accuracy stays within 0.2 points of
  # none: 0.003 -> 93.8 / 90.9 % (mean / worst frame, averaged) and jitter 0.87x, against 93.7 / 90.7 % and 0.94x
  # without; 0.01 -> -0.5 points, 0.03 -> -2.2 (README, "Head motion on frames without landmarks").
  pose_prior_weight: 0.003
  # Surface passes per level of the frames after the first (the first: fit.surface_passes). A tracked frame starts
  # next to its answer: [6, 5, 4, 1, 1, 1] lost 0.1 points on the tuning and gained 0.2 on the validation
  # sequence against the first frame's schedule, at 2.1 instead of 2.9 s per tracked frame (session 6). Level 5
  # (the finest detail, a third of a tracked frame's time) is left as the previous frame had it: on the nine
  # validation sequences 93.7 / 90.7 % (mean / worst frame) against 93.8 / 90.9 % with one level-5 pass, at
  # 0.63x the time per tracked frame, one thread (bench_track: 0.58-0.63x; session 14, README "Tracked frames without
  # level 5"). A degraded frame's refit runs fit.surface_passes, every level.
  surface_passes: [6, 5, 4, 1, 1, 0]
  # Vertex sampling per level of the frames after the first (fit.vertex_sampling_levels_per_level's meaning; later
  # levels: fit.vertex_sampling_levels): level 3's terms at the vertices of level 4, level 4's at its own (a quarter
  # each). A tracked frame's pairs only follow the face from the last frame, and its time was mostly those levels'
  # Jacobians: 0.70x the time per tracked frame (one thread), on the nine validation sequences 93.54 / 90.55 %
  # against 93.70 / 90.69 % (93.20 / 90.07 against 93.40 / 90.26 without landmark files; session 15, README
  # "Sparser levels 3 and 4 in tracked frames"). A degraded frame's refit samples as the first frame does.
  vertex_sampling_levels_per_level: [2, 2, 2, 1, 0]
  # Landmark name table; auto: by format (.bnd -> landmarks/bu3dfe_bnd.yaml, .lm3 -> bosphorus.yaml, text: template names).
  landmark_mapping: auto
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
  # The symmetry stage of mlw_fit (fit_static.yaml) on the first frame: off, since on the nine validation sequences
  # without landmarks it cost 0.6 points (93.5 -> 92.9 % within 1 mm, mean of the frames; worst 90.4 -> 89.7).
  symmetry_refinement: false
