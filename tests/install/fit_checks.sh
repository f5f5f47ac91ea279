# Checks shared by the install tests (sourced): an installed mlw_fit and mlw_info on the installed sample.
# fail MESSAGE: one clear line on stderr, exit 1.
fail () {
  echo "install test: $*" >&2
  exit 1
}

# check_installed_tools BIN SHARE WORK: BIN/mlw_fit --help names the installed data; BIN/mlw_fit fits the sample
# under SHARE from the unrelated folder WORK/elsewhere with no flags but --scan/--landmarks/--output, with the
# installed model and config, and the fit is sane (every output, the grid's vertex count, all 22 landmarks used,
# close to the scan); BIN/mlw_info reads the installed model.
check_installed_tools () {
  local bin="$1" share="$2" work="$3"
  local file
  for file in models/default.mlw.gz launch_configs/fit_static.yaml launch_configs/fit_smooth.yaml \
    launch_configs/track_bu4dfe.yaml launch_configs/train_default.yaml launch_configs/landmarks/bosphorus.yaml \
    launch_configs/landmarks/bu3dfe_bnd.yaml launch_configs/synth/expressions.yaml \
    data/sample/bs000_E_HAPPY_0.bnt.gz data/sample/bs000_E_HAPPY_0.lm3 data/sample/bs000_E_HAPPY_0_gt.obj.gz; do
    [ -f "$share/$file" ] || fail "$share/$file was not installed"
  done

  local help
  help="$("$bin/mlw_fit" --help 2>&1)" || fail "$bin/mlw_fit --help failed: $help"
  for file in models/default.mlw.gz launch_configs/fit_static.yaml launch_configs/landmarks/bosphorus.yaml; do
    grep -qF -- "$share/$file" <<<"$help" || fail "mlw_fit --help does not name $share/$file:"$'\n'"$help"
  done
  grep -qF "$share (install prefix;" <<<"$help" || fail "mlw_fit --help does not say it uses the install prefix:"$'\n'"$help"

  mkdir -p "$work/elsewhere"
  local sample="$share/data/sample/bs000_E_HAPPY_0"
  (cd "$work/elsewhere" && "$bin/mlw_fit" --scan "$sample.bnt.gz" --landmarks "$sample.lm3" --output out/fit.obj) \
    > "$work/fit.log" 2>&1 || fail "installed mlw_fit failed:"$'\n'"$(cat "$work/fit.log")"
  local out="$work/elsewhere/out"
  for file in fit.obj fit.weights.txt fit.transform.txt fit.distances.csv fit.landmarks.txt fit.report.yaml; do
    [ -s "$out/$file" ] || fail "mlw_fit wrote no $out/$file"
  done
  local vertices
  vertices="$(grep -c '^v ' "$out/fit.obj")"
  [ "$vertices" -eq 24897 ] || fail "$out/fit.obj has $vertices vertices, not the grid's 129 x 193 = 24897"
  # The report: the installed model and config were used, and the fit is sane (the sample's fit lies well under
  # 2 mm from the scan surface over its 19,506 unmasked vertices, the landmarks about 1.5 mm from the model's).
  local report="$out/fit.report.yaml"
  grep -qxF "model: \"$share/models/default.mlw.gz\"" "$report" ||
    fail "$report does not name the installed model:"$'\n'"$(head -12 "$report")"
  grep -qxF "config: \"$share/launch_configs/fit_static.yaml\"" "$report" ||
    fail "$report does not name the installed launch config:"$'\n'"$(head -12 "$report")"
  grep -qx 'landmarks_used: 22' "$report" || fail "$report does not report the 22 landmarks of the sample as used"
  local fitted median landmark_rms matched
  fitted="$(awk '/^scan_distance:/ { s = 1 } s && $1 == "vertices:" { print $2; exit }' "$report")"
  median="$(awk '/^scan_distance:/ { s = 1 } s && $1 == "median_mm:" { print $2; exit }' "$report")"
  landmark_rms="$(awk '$1 == "landmark_rms_mm:" { print $2; exit }' "$report")"
  [ -n "$fitted" ] && [ -n "$median" ] && [ -n "$landmark_rms" ] ||
    fail "$report lacks scan_distance.vertices/median_mm or similarity.landmark_rms_mm"
  matched="$(awk -F, 'NR > 1 && $5 == 1' "$out/fit.distances.csv" | wc -l)"
  awk -v n="$fitted" -v m="$median" -v l="$landmark_rms" -v c="$matched" \
    'BEGIN { exit !(n > 15000 && m < 2.0 && l < 3.0 && c > 10000) }' ||
    fail "implausible fit: $fitted vertices measured (expected > 15000), median $median mm to the scan (< 2)," \
      "landmark RMS $landmark_rms mm (< 3), $matched vertices with a correspondence (> 10000)"

  local info
  info="$("$bin/mlw_info" "$share/models/default.mlw.gz" 2>&1)" || fail "installed mlw_info failed: $info"
  grep -qE "coefficients +24897 multilinear models" <<<"$info" || fail "mlw_info does not describe the 24897-coefficient default model:"$'\n'"$info"
  echo "install test: $bin/mlw_fit fitted the installed sample ($vertices vertices, $matched matched, median $median mm" \
    "to the scan, landmark RMS $landmark_rms mm)"
}
