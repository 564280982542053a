# Tests of banet_eval (label eval; the install check: label install). The tool needs
# OpenCV with calib3d; without it the top-level CMakeLists.txt skips both.
if(NOT BANET_BUILD_EVAL)
  message(STATUS "tests/eval skipped: banet_eval is not built (OpenCV calib3d missing)")
  return()
endif()

set(_data ${CMAKE_CURRENT_SOURCE_DIR}/../data)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_fixture64 ${_data}/banet2d_fixture_64x96.safetensors)
set(_fixture70 ${_data}/banet2d_fixture_70x100.safetensors)
# The runs scored against the fixtures' PyTorch disparity name the fixture weights: the
# default model is the shipped one once models/banet2d.safetensors exists.
set(_weights ${_data}/banet2d_fixture_weights.safetensors)
# tests/cli/CMakeLists.txt makes a change in models/ re-run the configure step.
set(_shipped ${CMAKE_SOURCE_DIR}/models/banet2d.safetensors)

# --- unit tests of the tool's pieces (metrics, ground truth, --scale, SGBM fill, options,
# pair list, error map, table)
file(GLOB _unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(banet_eval_tests ${_unit_sources})
target_link_libraries(banet_eval_tests PRIVATE banet_eval_support GTest::gtest_main)
# cli_test_paths.h: the per-process scratch folder the cli unit tests use too.
target_include_directories(banet_eval_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
target_compile_options(banet_eval_tests PRIVATE ${BANET_WARNINGS})
target_compile_definitions(banet_eval_tests PRIVATE
                           BANET_CLI_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
gtest_discover_tests(banet_eval_tests PROPERTIES LABELS eval DISCOVERY_TIMEOUT 60)

# --- inputs and checks of the tool runs below
add_executable(eval_check eval_check.cpp)
target_link_libraries(eval_check PRIVATE banet_internal banet_eval_support)
target_compile_options(eval_check PRIVATE ${BANET_WARNINGS})
if(BANET_SANITIZE)
  foreach(t banet_eval_tests eval_check)
    target_sources(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sanitizer/sanitizer_defaults.cpp)
  endforeach()
endif()

# banet_eval_test(NAME ...): banet_tool_test (tests/cli/tool_test.cmake) with label eval unless the
# arguments name another LABEL.
include(${CMAKE_CURRENT_SOURCE_DIR}/../cli/tool_test.cmake)
function(banet_eval_test name)
  banet_tool_test(${name} LABEL eval ${ARGN})
endfunction()

set(_tool $<TARGET_FILE:banet_eval>)
set(_check $<TARGET_FILE:eval_check>)
set(_cli_check $<TARGET_FILE:cli_check>)
file(MAKE_DIRECTORY ${_work})

# Inputs: the fixture pairs as PNG (tests/cli's exporter) with their PyTorch disparity as
# ground truth (PFM, KITTI PNG), and a texture shifted by 6 px with an 8-bit "x 4" GT.
banet_eval_test(EvalSetup.Pair64x96 RC 0 GIVES eval_inputs
  COMMAND ${_cli_check} export ${_fixture64} . f64)
banet_eval_test(EvalSetup.Pair70x100 RC 0 GIVES eval_inputs
  COMMAND ${_cli_check} export ${_fixture70} . f70)
banet_eval_test(EvalSetup.Gt64x96Pfm RC 0 GIVES eval_inputs
  COMMAND ${_check} fixture-gt ${_fixture64} f64_gt.pfm)
banet_eval_test(EvalSetup.Gt70x100Pfm RC 0 GIVES eval_inputs
  COMMAND ${_check} fixture-gt ${_fixture70} f70_gt.pfm)
banet_eval_test(EvalSetup.Gt70x100Kitti RC 0 GIVES eval_inputs
  COMMAND ${_check} fixture-gt ${_fixture70} f70_gt.png)
banet_eval_test(EvalSetup.ShiftedTexture RC 0 GIVES eval_inputs
  COMMAND ${_check} shifted . shift 128 48 6)
file(WRITE ${_work}/pairs.txt
  "# left right gt (relative to this file)\n"
  "f64_left.png f64_right.png f64_gt.pfm\n"
  "\n"
  "f70_left.png   f70_right.png   f70_gt.png   # KITTI 16-bit\n")
file(WRITE ${_work}/missing.txt
  "f64_left.png f64_right.png f64_gt.pfm\n\nf64_left.png f64_right.png no_gt.pfm\n")
file(WRITE ${_work}/empty.txt "# no pairs\n\n")
file(WRITE ${_work}/two_fields.txt "f64_left.png f64_right.png\n")

# --- exit codes
banet_eval_test(EvalExit.NoArgumentsIsUsage RC 2 COMMAND ${_tool} OUTPUT "usage: banet_eval")
banet_eval_test(EvalExit.HelpIsOk RC 0 COMMAND ${_tool} --help
  OUTPUT "--error-map DIR.*example.*exit codes: 0 ok")
banet_eval_test(EvalExit.VersionIsOk RC 0 COMMAND ${_tool} --version
  OUTPUT "banet_eval ${PROJECT_VERSION} \\(libbanet ${PROJECT_VERSION}\\)")
banet_eval_test(EvalExit.UnknownOptionIsUsage RC 2 COMMAND ${_tool} --list pairs.txt --frobnicate
  OUTPUT "unknown argument '--frobnicate'")
banet_eval_test(EvalExit.ScaleAboveOneIsUsage RC 2 COMMAND ${_tool} --list pairs.txt --scale 2
  OUTPUT "--scale needs a number in \\(0, 1\\]")
banet_eval_test(EvalExit.MissingGtIsInput RC 3 NEEDS eval_inputs
  COMMAND ${_tool} --left f64_left.png --right f64_right.png --gt no_gt.pfm
  OUTPUT "no_gt.pfm: no such file")
banet_eval_test(EvalExit.ListMissingFileIsInput RC 3 NEEDS eval_inputs
  COMMAND ${_tool} --list missing.txt OUTPUT "missing.txt:3: .*no_gt.pfm: no such file")
banet_eval_test(EvalExit.EmptyListIsInput RC 3 COMMAND ${_tool} --list empty.txt
  OUTPUT "empty.txt: no pairs in the list")
banet_eval_test(EvalExit.BadListLineIsInput RC 3 COMMAND ${_tool} --list two_fields.txt
  OUTPUT "two_fields.txt:1: expected \"left right gt\", found 2")
banet_eval_test(EvalExit.GtSizeMismatchIsInput RC 3 NEEDS eval_inputs
  COMMAND ${_tool} --left f64_left.png --right f64_right.png --gt f70_gt.pfm
  OUTPUT "the ground truth differs in size: f70_gt.pfm is 100x70, f64_left.png is 96x64")
banet_eval_test(EvalExit.WrongGtFormatIsInput RC 3 NEEDS eval_inputs
  COMMAND ${_tool} --left shift_left.png --right shift_right.png --gt shift_gt4.png
          --gt-format kitti
  OUTPUT "shift_gt4.png: a 1-channel 8-bit image is not --gt-format kitti")
banet_eval_test(EvalExit.MissingModelIsModel RC 4 NEEDS eval_inputs
  COMMAND ${_tool} --model no_such_model.safetensors --list pairs.txt OUTPUT "BANET_MODEL_FILE")

# --- a list run with every output, then checks of its files
banet_eval_test(EvalRun.ListWithEveryOutput RC 0 NEEDS eval_inputs GIVES eval_list
  COMMAND ${_tool} --model ${_weights} --list pairs.txt --per-pair --json run/list.json
          --error-map run/maps --sgbm-disparities 16
  FORBID "UNTRAINED"
  OUTPUT "model [^ ]*banet2d_fixture_weights\\.safetensors on .*\\[1/2\\] f64_left: EPE [0-9.]+ px, D1 .*\\(SGBM EPE.*\\[2/2\\] f70_left: .*StereoSGBM.*\nf64_left +6144 .*\nf70_left .*\nall .*\nmean ")
banet_eval_test(EvalOutput.JsonHasEveryField RC 0 NEEDS eval_list
  COMMAND ${_check} json run/list.json)
# The ground truth is the fixture's PyTorch disparity and docs/model.md holds the library
# to 1e-3 px on every pixel of it, so the EPE is at most 1e-3 and nothing is bad.
banet_eval_test(EvalOutput.FixtureGtGivesNoError RC 0 NEEDS eval_list
  COMMAND ${_check} json-range run/list.json /pairs/0/banet/epe 0 1e-3)
banet_eval_test(EvalOutput.FixtureGtGivesNoBadPixel RC 0 NEEDS eval_list
  COMMAND ${_check} json-range run/list.json /totals/banet/pixel_weighted/bad1 0 0)
# The KITTI PNG rounds the disparity to 1/256 px: at most 1/512 px more than the above.
banet_eval_test(EvalOutput.KittiGtWithinRounding RC 0 NEEDS eval_list
  COMMAND ${_check} json-range run/list.json /pairs/1/banet/epe 0 0.002954)
banet_eval_test(EvalOutput.ErrorMapIsColour RC 0 NEEDS eval_list
  COMMAND ${_cli_check} size run/maps/f64_left_error.png 96 64 3 8u)
banet_eval_test(EvalOutput.SgbmErrorMapIsColour RC 0 NEEDS eval_list
  COMMAND ${_cli_check} size run/maps/f70_left_sgbm_error.png 100 70 3 8u)
banet_eval_test(EvalOutput.DisparityMapHasLegend RC 0 NEEDS eval_list
  COMMAND ${_cli_check} color run/maps/f64_left_disp.png 96 64)

# --- --attention: the histogram of the attention map over every pixel of the pair
banet_eval_test(EvalRun.Attention RC 0 NEEDS eval_inputs GIVES eval_attention
  COMMAND ${_tool} --left f70_left.png --right f70_right.png --gt f70_gt.pfm --no-sgbm
          --attention --json run/attention.json
  OUTPUT "Attention map A .*\nall +mean [0-9.]+. < 0.1: [0-9.]+ %, > 0.9: [0-9.]+ %. bins [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+ [0-9.]+\n")
# (No ';' in an OUTPUT regex: CMake would split the argument there and check the first part
# only.) The map is at the image's size (100x70), and the fixture's has no NaN.
banet_eval_test(EvalOutput.AttentionCoversEveryPixel RC 0 NEEDS eval_attention
  COMMAND ${_check} json-range run/attention.json /totals/attention/pixels 7000 7000)
banet_eval_test(EvalOutput.AttentionHasNoNan RC 0 NEEDS eval_attention
  COMMAND ${_check} json-range run/attention.json /pairs/0/attention/nan_pixels 0 0)

# tools/accuracy_tables.py renders docs/accuracy.md's tables from these reports (standard
# library only): a change of the JSON that breaks it fails here, not in a later session.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  set(_tables ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/accuracy_tables.py)
  banet_eval_test(EvalOutput.AccuracyTablesOfAListWithSgbm RC 0 NEEDS eval_list
    COMMAND ${_tables} "two pairs" run/list.json
    OUTPUT "### two pairs.*\\| BANet-2D, `banet2d_fixture_weights.safetensors` \\| [0-9.*]+ .*\\| StereoSGBM, `--sgbm auto` \\([0-9.]+ % dense, filled\\) \\|.*2 pair\\(s\\), 13 144 known pixels.*\\| block 7, HH \\|")
  banet_eval_test(EvalOutput.AccuracyTablesOfTheAttention RC 0 NEEDS eval_attention
    COMMAND ${_tables} "attention" run/attention.json
    OUTPUT "\\| A \\| 0.0–0.1 \\|.*\\| % of pixels \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\|.*\\(7 000 pixels\\)")
else()
  message(STATUS "tests/eval: no Python 3, the accuracy tables are not checked")
endif()

# --- --no-sgbm, --scale, 8-bit ground truth with --gt-scale, --quiet
banet_eval_test(EvalRun.NoSgbm RC 0 NEEDS eval_inputs GIVES eval_no_sgbm
  COMMAND ${_tool} --list pairs.txt --no-sgbm --json run/no_sgbm.json FORBID "SGBM")
banet_eval_test(EvalOutput.NoSgbmJsonFieldsAreNull RC 0 NEEDS eval_no_sgbm
  COMMAND ${_check} json run/no_sgbm.json no-sgbm)
# --cache-dir reaches the library (tests/cli: CliCache.* check loading and storing).
banet_eval_test(EvalRun.CacheDirIsUsed RC 0 NEEDS eval_inputs
  COMMAND ${_tool} --left f70_left.png --right f70_right.png
          --gt f70_gt.pfm --no-sgbm --cache-dir run/kcache
  OUTPUT "banet_eval: kernel cache run/kcache: [0-9]+ program\\(s\\) loaded, [0-9]+ compiled")
banet_eval_test(EvalRun.HalfScale RC 0 NEEDS eval_inputs GIVES eval_half
  COMMAND ${_tool} --scale 0.5 --left f70_left.png --right f70_right.png --gt f70_gt.pfm
          --no-sgbm --json run/half.json --error-map run/half)
banet_eval_test(EvalOutput.HalfScaleWidth RC 0 NEEDS eval_half
  COMMAND ${_check} json-range run/half.json /pairs/0/width 50 50)
banet_eval_test(EvalOutput.HalfScaleErrorMapSize RC 0 NEEDS eval_half
  COMMAND ${_cli_check} size run/half/f70_left_error.png 50 35 3 8u)
banet_eval_test(EvalRun.Png8GtScaleQuiet RC 0 NEEDS eval_inputs GIVES eval_png8
  COMMAND ${_tool} --quiet --left shift_left.png --right shift_right.png --gt shift_gt4.png
          --gt-scale 4 --sgbm-disparities 16 --json run/shift.json
  FORBID "\\[1/1\\]|model .* on ")
# x < 6 has no ground truth (0 in the PNG): (128 - 6) * 48 known pixels.
banet_eval_test(EvalOutput.Png8UnknownSkipped RC 0 NEEDS eval_png8
  COMMAND ${_check} json-range run/shift.json /totals/banet/pixel_weighted/valid_pixels 5856 5856)
# SGBM matches a whole-pixel shift of noise exactly but for the right border, where the
# clamped right image repeats a column (measured 0.08 px). 0.25 px leaves room for OpenCV
# versions; a wrong --gt-scale (gt 24 px instead of 6) would give about 18 px.
banet_eval_test(EvalOutput.SgbmFindsTheShift RC 0 NEEDS eval_png8
  COMMAND ${_check} json-range run/shift.json /totals/sgbm/pixel_weighted/epe 0 0.25)

# --- --sgbm auto (the default) and fixed on the 6 px shift: auto reports the six
# configurations, numDisparities 16 from the ground truth's maximum (6 px), and its choice.
banet_eval_test(EvalRun.SgbmAutoReportsEveryConfiguration RC 0 NEEDS eval_inputs GIVES eval_auto
  COMMAND ${_tool} --left shift_left.png --right shift_right.png --gt shift_gt4.png
          --gt-scale 4 --json run/auto.json
  OUTPUT "StereoSGBM configurations tried.*shift_left +block 3, SGBM, 16 disparities .*block 3, HH, 16 disparities .*block 5, SGBM, .*block 5, HH, .*block 7, SGBM, .*block 7, HH, 16 disparities .*chosen.*\nall +block 3, SGBM .*lowest EPE overall")
banet_eval_test(EvalOutput.SgbmAutoChoiceFindsTheShift RC 0 NEEDS eval_auto
  COMMAND ${_check} json-range run/auto.json /totals/sgbm/pixel_weighted/epe 0 0.25)
banet_eval_test(EvalOutput.SgbmAutoJsonListsTheTrials RC 0 NEEDS eval_auto
  COMMAND ${_check} json-equals run/auto.json /pairs/0/sgbm_trials/5/mode "\"MODE_HH\"")
banet_eval_test(EvalRun.SgbmFixed RC 0 NEEDS eval_inputs GIVES eval_fixed
  COMMAND ${_tool} --left shift_left.png --right shift_right.png --gt shift_gt4.png
          --gt-scale 4 --sgbm fixed --sgbm-disparities 16 --json run/fixed.json
  OUTPUT "OpenCV StereoSGBM" FORBID "configurations tried")
banet_eval_test(EvalOutput.SgbmFixedIsGrey3Way RC 0 NEEDS eval_fixed
  COMMAND ${_check} json-equals run/fixed.json /sgbm_parameters/mode "\"MODE_SGBM_3WAY\"")

# --- the default model (docs/cli.md, "Default model"): the shipped one when the source tree
# has it, else the fixture weights with the UNTRAINED warning (the report says which).
if(EXISTS ${_shipped})
  banet_eval_test(EvalDefault.PicksShippedModel RC 0 NEEDS eval_inputs GIVES eval_default
    COMMAND ${_tool} --left f64_left.png --right f64_right.png --gt f64_gt.pfm --no-sgbm
            --json run/default.json
    OUTPUT "banet_eval: model [^ ]*/models/banet2d\\.safetensors on " FORBID "UNTRAINED")
  banet_eval_test(EvalOutput.DefaultIsNotFixture RC 0 NEEDS eval_default
    COMMAND ${_check} json-equals run/default.json /model/untrained_fixture false)
else()
  banet_eval_test(EvalDefault.FallsBackToFixture RC 0 NEEDS eval_inputs GIVES eval_default
    COMMAND ${_tool} --left f64_left.png --right f64_right.png --gt f64_gt.pfm --no-sgbm
            --json run/default.json
    OUTPUT "UNTRAINED fixture weights\n  [^ ]*/tests/data/banet2d_fixture_weights\\.safetensors\n.*model [^ ]*/tests/data/banet2d_fixture_weights\\.safetensors on ")
  banet_eval_test(EvalOutput.DefaultIsFixture RC 0 NEEDS eval_default
    COMMAND ${_check} json-equals run/default.json /model/untrained_fixture true)
  banet_eval_test(EvalOutput.FallbackGivesNoError RC 0 NEEDS eval_default
    COMMAND ${_check} json-range run/default.json /pairs/0/banet/epe 0 1e-3)
endif()

# --- banet_eval is installed next to banet_stereo (label install)
if(NOT BANET_SANITIZE)
  add_test(NAME EvalInstall.ToolIsInstalled
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
            -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install -P
            ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
  set_tests_properties(EvalInstall.ToolIsInstalled PROPERTIES LABELS install)
endif()
