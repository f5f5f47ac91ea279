#!/usr/bin/env bash
# Remakes the README's screenshots (docs/images/): a noisy-scan fit, an occluded-scan fit and a tracked
# sequence frame, each fitted with the shipped default model and coloured by its distance to the ground truth.
#   scripts/make_screenshots.sh [WORK_DIR]     (needs ICT-FaceKit for the occluded scan and the sequence)
# Run from the repository root after scripts/setup.sh. Uses xvfb-run for the offscreen renders.
set -euo pipefail
work="${1:-out/screenshots}"
bin=build/apps
view=(xvfb-run -a -s "-screen 0 1280x1024x24" "$bin/mlw_view" --size 800 600 --range 0 3)
mkdir -p "$work" docs/images

# 1. The shipped noisy sample scan.
"$bin/mlw_fit" --scan data/sample/bs000_E_HAPPY_0.bnt.gz --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
  --output "$work/noisy_fit.obj" -q
"${view[@]}" --scan data/sample/bs000_E_HAPPY_0.bnt.gz --fit "$work/noisy_fit.obj" \
  --fit-landmarks "$work/noisy_fit.landmarks.txt" --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
  --ground-truth data/sample/bs000_E_HAPPY_0_gt.obj.gz --hide scan --screenshot docs/images/noisy_fit.png

# 2. An occluded scan (a hand over the mouth), fitted with smoothing.
"$bin/mlw_synth" scans --set occluded --count 1 -o "$work/occluded" --quiet
scan=$(ls "$work"/occluded/bs*/bs*_O_MOUTH_0.bnt | head -1)
"$bin/mlw_fit" --scan "$scan" --landmarks "${scan%.bnt}.lm3" --config launch_configs/fit_smooth.yaml \
  --output "$work/occluded_fit.obj" -q
"${view[@]}" --scan "$scan" --fit "$work/occluded_fit.obj" --ground-truth "${scan%.bnt}_gt.obj" \
  --side-by-side --screenshot docs/images/occluded_fit.png

# 3. A tracked sequence (8 frames of a happy expression, the fewest mlw_synth makes), frame 4.
"$bin/mlw_synth" sequences --count 1 --frames 8 --expressions HA -o "$work/sequence" --quiet
"$bin/mlw_track" --input "$work/sequence" --output "$work/tracked" --quiet
seq_dir=$(dirname "$(ls "$work"/tracked/*/*/frames.csv | head -1)")
"${view[@]}" --sequence "$seq_dir" --frame 4 --screenshot docs/images/sequence_frame.png
echo "wrote docs/images/{noisy_fit,occluded_fit,sequence_frame}.png"
