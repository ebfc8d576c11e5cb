# The study pipelines (shell scripts composing mkmedium and sphdiff, plotted with gnuplot) and the
# two small helpers they need: report_field (reads sphdiff's JSON report, so no jq or python is
# needed) and tau_powerfit (the GSL fit of tau = n^(1-b), paper Fig. 11).
# The quick mode of every pipeline runs as a ctest (label "examples"), --fresh so that every case
# really runs each time.
add_executable(report_field helpers/report_field.cpp)
target_link_libraries(report_field PRIVATE nlohmann_json::nlohmann_json)
add_executable(tau_powerfit helpers/tau_powerfit.cpp)
target_link_libraries(tau_powerfit PRIVATE GSL::gsl)
add_executable(laminate_columns helpers/laminate_columns.cpp)
target_link_libraries(laminate_columns PRIVATE poresph::solver CLI11::CLI11)
add_executable(subvoxel_study helpers/subvoxel_study.cpp)
target_link_libraries(subvoxel_study PRIVATE poresph::solver poresph::geom CLI11::CLI11)
add_executable(subvoxel_cell helpers/subvoxel_cell.cpp)
target_link_libraries(subvoxel_cell PRIVATE poresph::solver poresph::geom Eigen3::Eigen CLI11::CLI11)
add_executable(plate_laminate helpers/plate_laminate.cpp)
target_link_libraries(plate_laminate PRIVATE poresph::solver poresph::geom Eigen3::Eigen CLI11::CLI11)

if(PORESPH_BUILD_TESTS AND TARGET mkmedium AND TARGET sphdiff)
  # The top level enables testing after this directory is added; enable it here too so these count.
  enable_testing()
  foreach(pipeline validation_2d angle_sweep anisotropy_sweep porosity_sweep resolution_study converge)
    add_test(NAME examples.${pipeline}.quick
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${pipeline}.sh --quick --fresh --out ${CMAKE_CURRENT_BINARY_DIR}/quick/${pipeline}
              --mkmedium $<TARGET_FILE:mkmedium> --sphdiff $<TARGET_FILE:sphdiff>
              --report-field $<TARGET_FILE:report_field> --powerfit $<TARGET_FILE:tau_powerfit>)
    set_tests_properties(examples.${pipeline}.quick PROPERTIES LABELS examples TIMEOUT 300)
  endforeach()
  # A ladder that fits no machine (a 48 x 48 x 70 mm plate column down to dx = 0.025 mm: about
  # 1800 GiB) is refused with the estimate, exit 2, and its output directory is never created.
  add_test(NAME examples.converge.refuses_oversized
    COMMAND sh -c [=[out=$1; script=$2; shift 2; rm -rf "$out"; msg=$("$script" --out "$out" "$@" 2>&1); rc=$?; echo "$msg"
                 [ "$rc" -eq 2 ] && [ ! -e "$out" ] && echo "$msg" | grep -q "refused: finest level dx = 0.025 mm: .* need about [0-9.e+]* GiB"]=]
            sh ${CMAKE_CURRENT_BINARY_DIR}/quick/converge_refused ${CMAKE_CURRENT_SOURCE_DIR}/converge.sh --dx 0.4mm --levels 5
            --mkmedium $<TARGET_FILE:mkmedium> --sphdiff $<TARGET_FILE:sphdiff>
            --report-field $<TARGET_FILE:report_field> --powerfit $<TARGET_FILE:tau_powerfit> -- --plates --angle 45 --size 48mm,48mm,70mm)
  set_tests_properties(examples.converge.refuses_oversized PROPERTIES LABELS examples TIMEOUT 120)
  # converge_seeds.sh on the quick ladder given twice: the mean t0 is that ladder's t0, the seed sd 0.
  set_tests_properties(examples.converge.quick PROPERTIES FIXTURES_SETUP converge_quick)
  add_test(NAME examples.converge_seeds.two_copies
    COMMAND sh -c [=[script=$1; in=$2; out=$3; rm -rf "$out"
                 "$script" --out "$out" a="$in,$in" >/dev/null || exit 1
                 t0=$(sed -n 's/^t0=//p' "$in/richardson/tau_steady.txt")
                 awk -F, -v t0="$t0" 'NR == 2 { ok = ($3 - t0 < 1e-4 && t0 - $3 < 1e-4 && $4 == 0 && $6 == 2) }
                   END { if (!ok) { print "t0.csv does not hold the ladder t0 " t0 " with sd 0"; exit 1 } }' "$out/t0.csv" &&
                 [ -s "$out/figures/converge_seeds.png" ] && [ -s "$out/figures/converge_seeds.svg" ] &&
                 [ "$(wc -l <"$out/seeds.csv")" -eq 7 ] &&
                 ! "$script" --out "$out/bad" a=/nonexistent 2>/dev/null && [ ! -e "$out/bad" ]]=]
            sh ${CMAKE_CURRENT_SOURCE_DIR}/converge_seeds.sh ${CMAKE_CURRENT_BINARY_DIR}/quick/converge
            ${CMAKE_CURRENT_BINARY_DIR}/quick/converge_seeds)
  set_tests_properties(examples.converge_seeds.two_copies PROPERTIES LABELS examples TIMEOUT 60
    FIXTURES_REQUIRED converge_quick)
  # Bad options: one line on stderr, exit 2, nothing written (checked before the probe runs mkmedium).
  add_test(NAME examples.converge.bad_options
    COMMAND sh -c [=[out=$1; script=$2; rm -rf "$out"
                 for args in "--levels 1 -- --plates" "--levels 6 -- --plates" "--dx abc -- --plates" "--dx 0.2 -- --plates" \
                             "" "--" "-- --angle 45" "-- --plates --dx 0.1mm" "--lateral sides -- --plates" "--plates" \
                             "--dx 0.1mm -- --image none.npy --pore-value 1" "-- --image none.npy --coarsen 2"; do
                   err=$("$script" --out "$out" $args 2>&1 >/dev/null); rc=$?
                   [ "$rc" -eq 2 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [ ! -e "$out" ] || { echo "converge.sh $args: rc $rc: $err"; exit 1; }
                 done]=]
            sh ${CMAKE_CURRENT_BINARY_DIR}/quick/converge_bad ${CMAKE_CURRENT_SOURCE_DIR}/converge.sh)
  set_tests_properties(examples.converge.bad_options PROPERTIES LABELS examples TIMEOUT 60)
  # An image is only coarsened: a 2-D circle array exported at 0.05 mm, then the ladder of that
  # image at 4x, 2x and 1x its voxel size, reported as coarsenings; --dx with an image is refused
  # with the reason.
  add_test(NAME examples.converge.image_coarsening
    COMMAND sh -c [=[out=$1; script=$2; mk=$3; shift 3; rm -rf "$out"; mkdir -p "$out"
                 "$mk" --inline --dim 2 --size 6mm,6mm --dx 0.05mm -q -o "$out/ref.vdb" --export-image "$out/image.npy" || exit 1
                 "$script" --fresh --out "$out/ladder" --mkmedium "$mk" "$@" -- --image "$out/image.npy" --dx 0.05mm --pore-value 1 >/dev/null || exit 1
                 grep -q '"ladder_kind": "coarsening"' "$out/ladder/converge.json" &&
                 grep -q 'successive 2x coarsenings' "$out/ladder/converge.md" &&
                 [ "$(cut -d, -f2 "$out/ladder/converge.csv" | tr '
' ' ')" = "dx_mm 0.2 0.1 0.05 " ] &&
                 [ -s "$out/ladder/figures/converge.png" ] || { echo "no coarsening ladder in $out/ladder"; exit 1; }
                 err=$("$script" --out "$out/bad" --dx 0.1mm -- --image "$out/image.npy" --dx 0.05mm --pore-value 1 2>&1 >/dev/null)
                 [ $? -eq 2 ] && [ ! -e "$out/bad" ] && echo "$err" | grep -q "only coarsening applies" || { echo "--dx with an image: $err"; exit 1; }]=]
            sh ${CMAKE_CURRENT_BINARY_DIR}/quick/converge_image ${CMAKE_CURRENT_SOURCE_DIR}/converge.sh $<TARGET_FILE:mkmedium>
            --sphdiff $<TARGET_FILE:sphdiff> --report-field $<TARGET_FILE:report_field> --powerfit $<TARGET_FILE:tau_powerfit>)
  set_tests_properties(examples.converge.image_coarsening PROPERTIES LABELS examples TIMEOUT 300)
endif()
