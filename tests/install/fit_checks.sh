# Checks shared by the install tests (sourced): an installed mlw_fit and mlw_info on the installed sample.
# fail MESSAGE: one clear line on stderr, exit 1.
fail () {
  echo "install test: $*" >&2
  exit 1
}

# check_installed_tools BIN SHARE WORK: BIN/mlw_fit --help names the installed data; BIN/mlw_fit fits the sample
# under SHARE from the unrelated folder WORK/elsewhere with no flags but --scan/--landmarks/--output, and the fit is
# sane (every output, the grid's vertex count, all 22 landmarks used, close to the scan); BIN/mlw_info reads the
# installed model.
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
  grep -q '^landmarks_used: 22$' "$out/fit.report.yaml" ||
    fail "$out/fit.report.yaml does not report 22 landmarks used:"$'\n'"$(head -20 "$out/fit.report.yaml")"
  # Median distance of the fitted vertices that found a scan point: the sample fits to well under a millimetre.
  local median
  median="$(awk -F, 'NR > 1 && $5 == 1 { print $4 }' "$out/fit.distances.csv" | sort -g |
    awk '{ v[NR] = $1 } END { if (NR < 10000) print "none"; else print v[int((NR + 1) / 2)] }')"
  [ "$median" != none ] || fail "$out/fit.distances.csv has too few vertices with a correspondence"
  awk -v m="$median" 'BEGIN { exit !(m < 1.0) }' ||
    fail "median distance of the fit to the scan is $median mm, expected under 1 mm"

  local info
  info="$("$bin/mlw_info" "$share/models/default.mlw.gz" 2>&1)" || fail "installed mlw_info failed: $info"
  grep -q "24897" <<<"$info" || fail "mlw_info does not describe the 24897-coefficient default model:"$'\n'"$info"
  echo "install test: $bin/mlw_fit fitted the installed sample ($vertices vertices, median $median mm to the scan)"
}
