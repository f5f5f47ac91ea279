# BU-3DFE / BU-4DFE .bnd rows (0-based, named "0".."82" by the reader) -> pcl_mlwave face template landmarks.
#
# Layout of the 83 points (groups from menpo's BU-3DFE labeller, point types from Deep-MVLM's
# docs/BU-3DFE_landmark_info.txt, 1-based there, 0-based here):
#   0-7 first eye (0 inner corner, 1-3 upper lid, 4 outer corner, 5-7 lower lid), 8-15 second eye
#   (8 inner, 12 outer), 16-25 and 26-35 eyebrows, 36-38 and 39-41 nose sides (39 alar crest),
#   42-47 nose base (42 subnasale, 44 the other alar crest), 48-59 outer lips (48 and 54 corners,
#   51 upper lip middle, 57 lower lip middle), 60-67 inner lips, 68-82 face contour (75 pogonion).
# Sides: menpo calls rows 0-7 the right eye (subject's right, as in its Multi-PIE labeller); the other
# rows named "L" by Deep-MVLM together with rows 0-7 (39 alar crest, 48 mouth corner) are taken to lie on
# that same side. The two sources disagree on naming, so verify on one real scan with
# pcl::mlwave::compareHandedness.
# Left out as not identifiable from these sources: lid, brow and nose-side points, the inner lips,
# and the contour except the pogonion. BU's 83 points have no nose tip.
format: pcl_mlwave_landmark_mapping
version: 1
dataset: bu3dfe_bnd
landmarks:
  0: eye_right_inner_corner    # = multipie_39
  4: eye_right_outer_corner    # = multipie_36
  8: eye_left_inner_corner     # = multipie_42
  12: eye_left_outer_corner    # = multipie_45
  39: nose_peak_right          # alar crest
  42: multipie_33              # subnasale
  44: nose_peak_left           # alar crest
  48: mouth_right_corner       # = multipie_48
  51: upper_lip_outer_middle   # = multipie_51
  54: mouth_left_corner        # = multipie_54
  57: lower_lip_outer_middle   # = multipie_57
  75: chin_middle              # pogonion
# The other rows: known, no template point.
unmapped: [1, 2, 3, 5, 6, 7, 9, 10, 11, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 40, 41, 43, 45, 46, 47, 49, 50, 52, 53, 55, 56, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 76, 77, 78, 79, 80, 81, 82]
