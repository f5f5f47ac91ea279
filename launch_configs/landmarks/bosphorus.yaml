# Bosphorus .lm3 labels -> pcl_mlwave face template landmarks.
#
# Bosphorus labels name the subject's left and right (the subject's left is the viewer's right; +x in
# the ICT-based template). Caution: two public Bosphorus readers map "left" labels to image-left
# Multi-PIE points instead; check one real scan with pcl::mlwave::compareHandedness before trusting
# this table (a Mirrored result means left and right must be swapped below).
# The 2 extra labels some scans carry (the ear lobes) are not mapped: they are listed under 'unmapped' at the end,
# and LandmarkMapping::apply skips them; any other label (a misspelling) is reported by the tools.
format: pcl_mlwave_landmark_mapping
version: 1
dataset: bosphorus
landmarks:
  Outer left eyebrow: eyebrow_left_outer          # = multipie_26
  Middle left eyebrow: eyebrow_left_middle        # = multipie_24
  Inner left eyebrow: eyebrow_left_inner          # = multipie_22
  Inner right eyebrow: eyebrow_right_inner        # = multipie_21
  Middle right eyebrow: eyebrow_right_middle      # = multipie_19
  Outer right eyebrow: eyebrow_right_outer        # = multipie_17
  Outer left eye corner: eye_left_outer_corner    # = multipie_45
  Inner left eye corner: eye_left_inner_corner    # = multipie_42
  Inner right eye corner: eye_right_inner_corner  # = multipie_39
  Outer right eye corner: eye_right_outer_corner  # = multipie_36
  Nose saddle left: nose_saddle_left              # ICT vertex 3533
  Nose saddle right: nose_saddle_right            # ICT vertex 1316
  Left nose peak: nose_peak_left                  # ICT vertex 2305 (alar crest)
  Nose tip: nose_tip                              # = multipie_30
  Right nose peak: nose_peak_right                # ICT vertex 64 (alar crest)
  Left mouth corner: mouth_left_corner            # = multipie_54
  Upper lip outer middle: upper_lip_outer_middle  # = multipie_51
  Right mouth corner: mouth_right_corner          # = multipie_48
  Upper lip inner middle: upper_lip_inner_middle  # = multipie_62
  Lower lip inner middle: lower_lip_inner_middle  # = multipie_66
  Lower lip outer middle: lower_lip_outer_middle  # = multipie_57
  Chin middle: chin_middle                        # ICT vertex 968 (pogonion)
unmapped: [Left ear lobe, Right ear lobe]
