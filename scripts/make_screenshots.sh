#!/usr/bin/env bash
# Remakes the README's screenshots (docs/images/): a noisy-scan fit (and its turntable strip), an occluded-scan fit,
# a tracked sequence frame with its per-frame plot, the sample ground truth against its scan, and the shape-space
# explorer moving towards two fitted faces; fitted with the shipped default model.
#   scripts/make_screenshots.sh [WORK_DIR]     (needs ICT-FaceKit for everything but parts 1 and 4)
# Run from the repository root after scripts/setup.sh. Uses xvfb-run for the offscreen renders.
set -euo pipefail
work="${1:-out/screenshots}"
bin=build/apps
view=(xvfb-run -a -s "-screen 0 1280x1024x24" "$bin/mlw_view" --size 800 600 --range 0 3)
mkdir -p "$work" docs/images

# 1. The shipped noisy sample scan: the fit (a .ply: its filled vertices flagged, drawn grey) over the opaque scan,
#    coloured by the distance to the ground truth; the caption's detail-region line needs the model (--model).
"$bin/mlw_fit" --scan data/sample/bs000_E_HAPPY_0.bnt.gz --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
  --output "$work/noisy_fit.ply" -q
"${view[@]}" --scan data/sample/bs000_E_HAPPY_0.bnt.gz --fit "$work/noisy_fit.ply" --model \
  --fit-landmarks "$work/noisy_fit.landmarks.txt" --landmarks data/sample/bs000_E_HAPPY_0.lm3 \
  --ground-truth data/sample/bs000_E_HAPPY_0_gt.obj.gz --screenshot docs/images/noisy_fit.png
xvfb-run -a -s "-screen 0 1280x1024x24" "$bin/mlw_view" --range 0 3 --scan data/sample/bs000_E_HAPPY_0.bnt.gz \
  --fit "$work/noisy_fit.ply" --ground-truth data/sample/bs000_E_HAPPY_0_gt.obj.gz --hide caption bar landmarks \
  --size 260 320 --turntable 5 --screenshot docs/images/noisy_fit_turntable.png

# 2. An occluded scan (a hand over the mouth), fitted with smoothing, scan and fit side by side.
"$bin/mlw_synth" scans --set occluded --count 1 -o "$work/occluded" --quiet
scan=$(ls "$work"/occluded/bs*/bs*_O_MOUTH_0.bnt | head -1)
"$bin/mlw_fit" --scan "$scan" --landmarks "${scan%.bnt}.lm3" --config launch_configs/fit_smooth.yaml \
  --output "$work/occluded_fit.ply" -q
"${view[@]}" --scan "$scan" --fit "$work/occluded_fit.ply" --ground-truth "${scan%.bnt}_gt.obj" \
  --side-by-side --screenshot docs/images/occluded_fit.png

# 3. A tracked sequence (8 frames of a happy expression, the fewest mlw_synth makes), frame 4, coloured by its
#    distance to that frame's ground truth, with the plot of every frame's residual and jitter under it.
"$bin/mlw_synth" sequences --count 1 --frames 8 --expressions HA -o "$work/sequence" --quiet
"$bin/mlw_track" --input "$work/sequence" --output "$work/tracked" --quiet
seq_dir=$(dirname "$(ls "$work"/tracked/*/*/frames.csv | head -1)")
truth_dir="$work/sequence/ground_truth/${seq_dir#"$work"/tracked/}"
"${view[@]}" --sequence "$seq_dir" --ground-truth "$truth_dir" --frame 4 --screenshot docs/images/sequence_frame.png

# 4. The sample ground truth coloured by its distance to the sample scan (the README's mlw_view example).
xvfb-run -a -s "-screen 0 1280x1024x24" "$bin/mlw_view" --scan data/sample/bs000_E_HAPPY_0.bnt.gz \
  --fit data/sample/bs000_E_HAPPY_0_gt.obj.gz --landmarks data/sample/bs000_E_HAPPY_0.lm3 --hide scan \
  --size 800 600 --screenshot docs/images/sample_gt_distance_to_scan.png

# 5. The explorer with face directions: two held-out faces fitted in the model frame (their ground truth), the
#    identity all the way to the first one's, the expression to the second one's.
"$bin/mlw_synth" scans --set noisy --count 2 -o "$work/faces" --quiet
faces=()
for item in bs000/bs000_E_SURPRISE_0 bs001/bs001_E_HAPPY_0; do
  "$bin/mlw_fit" --scan "$work/faces/${item}_gt.obj" --landmarks "$work/faces/$item.lm3" --frame model \
    --output "$work/faces/$(basename "$item").obj" -q
  faces+=("$work/faces/$(basename "$item").weights.txt")
done
xvfb-run -a -s "-screen 0 1280x1024x24" "$bin/mlw_view" --model --faces "${faces[@]}" --identity 1 1 --expression 2 1 \
  --hide landmarks --size 800 600 --screenshot docs/images/explorer_faces.png
echo "wrote docs/images/{noisy_fit,noisy_fit_turntable,occluded_fit,sequence_frame,sample_gt_distance_to_scan,explorer_faces}.png"
