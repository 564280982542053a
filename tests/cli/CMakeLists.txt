# Tests of banet_stereo (label cli) and of the install tree (label install). The tool and
# these tests need OpenCV; without it the top-level CMakeLists.txt skips both.
if(NOT BANET_BUILD_STEREO)
  message(STATUS "tests/cli skipped: banet_stereo is not built (OpenCV missing)")
  return()
endif()

set(_data ${CMAKE_CURRENT_SOURCE_DIR}/../data)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_run ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set(_fixture64 ${_data}/banet2d_fixture_64x96.safetensors)
set(_fixture70 ${_data}/banet2d_fixture_70x100.safetensors)
# The runs compared with the fixtures' PyTorch disparity name the fixture weights: the
# default model is the shipped one once models/banet2d.safetensors exists.
set(_weights ${_data}/banet2d_fixture_weights.safetensors)
set(_shipped ${CMAKE_SOURCE_DIR}/models/banet2d.safetensors)
# A model added to or removed from models/ changes the CliDefault test below and the
# install rule (cmake/install.cmake globs models/ at configure time): configure again.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models)

# --- unit tests of the tool's pieces (options, PFM, KITTI PNG, colour map, depth, list)
file(GLOB _unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(banet_cli_tests ${_unit_sources})
target_link_libraries(banet_cli_tests PRIVATE banet_stereo_support GTest::gtest_main)
target_compile_options(banet_cli_tests PRIVATE ${BANET_WARNINGS})
target_compile_definitions(banet_cli_tests PRIVATE
                           BANET_CLI_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
gtest_discover_tests(banet_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# --- the checks the tests below run on the tool's files (OpenCV reads them back)
add_executable(cli_check cli_check.cpp)
target_link_libraries(cli_check PRIVATE banet_internal banet_stereo_support)
target_compile_options(cli_check PRIVATE ${BANET_WARNINGS})
if(BANET_SANITIZE)
  foreach(t banet_cli_tests cli_check)
    target_sources(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sanitizer/sanitizer_defaults.cpp)
  endforeach()
endif()

# banet_cli_test(NAME ...): banet_tool_test (tests/cli/tool_test.cmake) with label cli unless the
# arguments name another LABEL.
include(${CMAKE_CURRENT_SOURCE_DIR}/tool_test.cmake)
function(banet_cli_test name)
  banet_tool_test(${name} LABEL cli ${ARGN})
endfunction()

set(_tool $<TARGET_FILE:banet_stereo>)
set(_check $<TARGET_FILE:cli_check>)
file(MAKE_DIRECTORY ${_work})

# Inputs: the fixture pairs as PNG/PPM, broken inputs, a pair list (paths relative to it).
banet_cli_test(CliSetup.ExportPair64x96 RC 0 GIVES cli_inputs
  COMMAND ${_check} export ${_fixture64} . f64)
banet_cli_test(CliSetup.ExportPair70x100 RC 0 GIVES cli_inputs
  COMMAND ${_check} export ${_fixture70} . f70)
banet_cli_test(CliSetup.BadInputs RC 0 GIVES cli_inputs COMMAND ${_check} bad-inputs .)
file(WRITE ${_work}/pairs.txt
  "# left right output (relative to this file)\n"
  "f64_left.png f64_right.png list/f64.pfm\n"
  "\n"
  "f70_left.png   f70_right.png   list/f70.png   # KITTI PNG\n")
file(WRITE ${_work}/bad_pairs.txt "f64_left.png f64_right.png\n")

# --- exit codes
banet_cli_test(CliExit.NoArgumentsIsUsage RC 2 COMMAND ${_tool} OUTPUT "usage: banet_stereo")
banet_cli_test(CliExit.HelpIsOk RC 0 COMMAND ${_tool} --help OUTPUT "exit codes: 0 ok")
banet_cli_test(CliExit.VersionIsOk RC 0 COMMAND ${_tool} --version
  OUTPUT "banet_stereo ${PROJECT_VERSION} \\(libbanet ${PROJECT_VERSION}\\)")
banet_cli_test(CliExit.UnknownOptionIsUsage RC 2 COMMAND ${_tool} --frobnicate
  OUTPUT "unknown argument '--frobnicate'")
banet_cli_test(CliExit.MissingValueIsUsage RC 2 COMMAND ${_tool} --left a.png --right
  OUTPUT "--right needs a value")
# The machine's set-up is wrong, not the command line nor the files: the device exit code.
banet_cli_test(CliExit.BadDeviceEnvironmentIsDevice RC 5 NEEDS cli_inputs
  COMMAND ${CMAKE_COMMAND} -E env BANET_DEVICE=0:-1
          ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png --output d.pfm
  OUTPUT "BANET_DEVICE_NOT_FOUND: .*BANET_DEVICE='0:-1'")
banet_cli_test(CliExit.MissingKernelDirIsDevice RC 5 NEEDS cli_inputs
  COMMAND ${CMAKE_COMMAND} -E env BANET_KERNEL_DIR=/nonexistent/banet-kernels
          ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png --output d.pfm
  OUTPUT "BANET_OPENCL_ERROR: .*cannot read kernel override")
banet_cli_test(CliExit.FifoModelIsModel RC 4 NEEDS cli_inputs cli_fifo
  COMMAND ${_tool} --model model.fifo --left f64_left.png --right f64_right.png --output d.pfm
  OUTPUT "model.fifo' is a FIFO")
banet_cli_test(CliSetup.Fifo RC 0 GIVES cli_fifo
  COMMAND sh -c "rm -f model.fifo && mkfifo model.fifo")
set_tests_properties(CliExit.FifoModelIsModel PROPERTIES TIMEOUT 60)  # it hung before
banet_cli_test(CliExit.BadDeviceSpecIsUsage RC 2
  COMMAND ${_tool} --left a.png --right b.png --output d.pfm --device fast
  OUTPUT "--device needs auto, cpu, gpu or PLATFORM:DEVICE")
banet_cli_test(CliExit.BadOutputExtensionIsUsage RC 2
  COMMAND ${_tool} --left a.png --right b.png --output d.txt OUTPUT "needs a .pfm")
banet_cli_test(CliExit.DepthWithoutFocalIsUsage RC 2
  COMMAND ${_tool} --left a.png --right b.png --depth z.pfm --baseline 0.1
  OUTPUT "--depth needs --focal")
banet_cli_test(CliExit.MissingImageIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --left missing.png --right f64_right.png --output d.pfm
  OUTPUT "missing.png: no such file")
banet_cli_test(CliExit.UndecodableImageIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --left not_an_image.png --right f64_right.png --output d.pfm
  OUTPUT "not_an_image.png: not an image")
banet_cli_test(CliExit.MismatchedSizesIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --left f64_left.png --right narrow.png --output d.pfm
  OUTPUT "differs in size: f64_left.png is 96x64, narrow.png is 95x64")
banet_cli_test(CliExit.TooSmallIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --left tiny.png --right tiny.png --output d.pfm
  OUTPUT "16x16 is smaller than the 32x32")
banet_cli_test(CliExit.MissingModelIsModel RC 4 NEEDS cli_inputs
  COMMAND ${_tool} --model no_such_model.safetensors --left f64_left.png --right f64_right.png
          --output d.pfm
  OUTPUT "BANET_MODEL_FILE")
banet_cli_test(CliExit.CorruptModelIsModel RC 4 NEEDS cli_inputs
  COMMAND ${_tool} --model not_an_image.png --left f64_left.png --right f64_right.png
          --output d.pfm
  OUTPUT "BANET_MODEL_FORMAT")
banet_cli_test(CliExit.AbsentDeviceIsDevice RC 5 NEEDS cli_inputs
  COMMAND ${_tool} --device 9:9 --left f64_left.png --right f64_right.png --output d.pfm
  OUTPUT "BANET_DEVICE_NOT_FOUND")
banet_cli_test(CliExit.UnwritableOutputIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --left f64_left.png --right f64_right.png --output f64_left.png/d.pfm
  OUTPUT "cannot create folder")
banet_cli_test(CliExit.BadListLineIsInput RC 3 NEEDS cli_inputs
  COMMAND ${_tool} --list bad_pairs.txt OUTPUT "bad_pairs.txt:1: expected \"left right output\"")

# --- one run writing every output, then checks of each file
banet_cli_test(CliRun.FixturePairAllOutputs RC 0 NEEDS cli_inputs GIVES cli_outputs
  COMMAND ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png
          --output run/disp.pfm --color run/color.png --attention run/attention.png
          --confidence run/confidence.png --focal 100 --baseline 0.25 --depth run/depth.pfm
          --timings
  OUTPUT "model [^ ]*banet2d_fixture_weights\\.safetensors on [^\n]*\nbanet_stereo: config: fp32, (buffer|image) storage, cb (4|8|16), (fma|mad), (cpu|gpu) tiles\nbanet_stereo: network: BANet-2D \\(D = 48, max disparity 192 px, 5\\.[0-9] M weights\\)\n.*96x64, disparity.*timings: total [0-9.]+ ms. features [0-9.]+ ms,.* \\(stage times: (device timestamps|host clock)"
  FORBID "UNTRAINED")
# --cache-dir: an empty cache is filled, the next run loads every program from it and
# compiles none; a cache that cannot be created warns and the run still succeeds. FORBID
# names the tool's own warnings: PoCL's compiler prints "N warnings generated." on a cold
# POCL_CACHE_DIR (fresh CI).
banet_cli_test(CliCache.Clear RC 0 GIVES cli_cache_empty COMMAND ${CMAKE_COMMAND} -E rm -rf kcache)
banet_cli_test(CliCache.FirstRunCompilesAndStores RC 0 NEEDS cli_inputs cli_cache_empty
  GIVES cli_cache_full
  COMMAND ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png
          --output cache/first.pfm --cache-dir kcache
  OUTPUT "kernel cache kcache: 0 program\\(s\\) loaded, [1-9][0-9]* compiled\n"
  FORBID "banet_stereo: warning")
banet_cli_test(CliCache.SecondRunLoadsEverything RC 0 NEEDS cli_inputs cli_cache_full
  COMMAND ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png
          --output cache/second.pfm --cache-dir kcache
  OUTPUT "kernel cache kcache: [1-9][0-9]* program\\(s\\) loaded, 0 compiled\n"
  FORBID "banet_stereo: warning")
banet_cli_test(CliCache.UnusableDirWarnsAndRuns RC 0 NEEDS cli_inputs
  COMMAND ${_tool} --model ${_weights} --quiet --left f64_left.png --right f64_right.png
          --output cache/blocked.pfm --cache-dir f64_left.png/kcache
  OUTPUT "banet_stereo: warning: kernel cache: cache directory f64_left.png/kcache cannot be created")

# --- the kernel configuration: flags, --config, the line that reports it, refusals
# Images with GPU tiles and fma, as the golden group Configs/Banet2dGoldenLayouts/
# f32_cb4_img_gpu runs them: the programs are in the suite's PoCL cache (a configuration of
# its own cost ~45 s of builds). mad is SpecOverridesFlags'.
banet_cli_test(CliConfig.FlagsChooseIt RC 0 NEEDS cli_inputs GIVES cli_config
  COMMAND ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png
          --output config/image.pfm --storage image --cb auto --muladd fma --tiles gpu
  OUTPUT "banet_stereo: config: fp32, image storage, cb 4, fma, gpu tiles\n")
banet_cli_test(CliConfig.ImageStorageMatchesFixture RC 0 NEEDS cli_config
  COMMAND ${_check} golden ${_fixture64} config/image.pfm 1e-3)
banet_cli_test(CliConfig.SpecOverridesFlags RC 0 NEEDS cli_inputs
  COMMAND ${_tool} --model ${_weights} --left f64_left.png --right f64_right.png
          --output config/spec.pfm --cb 16 --muladd fma --config cb=8,muladd=mad,tiles=cpu
  OUTPUT "banet_stereo: config: fp32, buffer storage, cb 8, mad, cpu tiles\n")
banet_cli_test(CliConfig.QuietPrintsNoConfig RC 0 NEEDS cli_inputs
  COMMAND ${_tool} --model ${_weights} --quiet --left f64_left.png --right f64_right.png
          --output config/quiet.pfm
  FORBID "config:")
# fp16 arithmetic needs cl_khr_fp16, which the test devices (PoCL's CPU device, rusticl's
# llvmpipe) lack: refused as a device problem, not run in another precision.
banet_cli_test(CliConfig.Fp16WithoutTheExtensionIsDevice RC 5
  COMMAND ${_tool} --model ${_weights} --left a.png --right b.png --output d.pfm
          --precision fp16
  OUTPUT "BANET_UNSUPPORTED: banet_create: fp16 arithmetic needs the cl_khr_fp16 extension")
banet_cli_test(CliConfig.ImagesWithCb8IsUsage RC 2
  COMMAND ${_tool} --left a.png --right b.png --output d.pfm --storage image --cb 8
  OUTPUT "--storage image holds 4 channels per texel: it needs --cb 4 or auto, got --cb 8")
banet_cli_test(CliConfig.ConflictInTheSpecIsUsage RC 2
  COMMAND ${_tool} --model ${_weights} --left a.png --right b.png --output d.pfm --cb 8
          --config storage=image
  OUTPUT "the kernel configuration is not usable: banet_create: image storage holds 4 channels per texel")
banet_cli_test(CliConfig.BadSpecIsUsage RC 2
  COMMAND ${_tool} --model ${_weights} --left a.png --right b.png --output d.pfm
          --config cb=5
  OUTPUT "options->config: config 'cb=5': 'cb=5' is not gpu, cpu, cb=4\\|8\\|16")
banet_cli_test(CliConfig.BadFlagValueIsUsage RC 2
  COMMAND ${_tool} --left a.png --right b.png --output d.pfm --muladd fms
  OUTPUT "--muladd needs auto, fma or mad")

# banet_devices: the configuration auto picks on each device (Runtime::defaultConfig).
banet_cli_test(CliDevices.PrintsTheAutoConfig RC 0
  COMMAND $<TARGET_FILE:banet_devices>
  OUTPUT "auto config: +f32_cb(4|8|16)_[a-z_]+ \\(fp32, (buffer|image) storage, cb (4|8|16), (fma|mad), (cpu|gpu) tiles\\)")

# Same weights as the PFM above: CliOutput.KittiPngIsPfmTimes256 compares the two.
banet_cli_test(CliRun.KittiPng RC 0 NEEDS cli_inputs GIVES cli_outputs
  COMMAND ${_tool} --model ${_weights} --quiet --left f64_left.ppm --right f64_right.ppm
          --output run/disp.png
  FORBID "model .* on ")
# The fixture's disparity comes from PyTorch in float32; docs/model.md holds the library to
# 1e-3 px on every pixel. The PNG input is lossless, so the same bound applies here.
banet_cli_test(CliOutput.PfmMatchesFixtureDisparity RC 0 NEEDS cli_outputs
  COMMAND ${_check} golden ${_fixture64} run/disp.pfm 1e-3)
banet_cli_test(CliOutput.KittiPngIsPfmTimes256 RC 0 NEEDS cli_outputs
  COMMAND ${_check} kitti run/disp.pfm run/disp.png)
banet_cli_test(CliOutput.DepthIsFocalTimesBaselineOverDisparity RC 0 NEEDS cli_outputs
  COMMAND ${_check} depth run/disp.pfm run/depth.pfm 100 0.25)
banet_cli_test(CliOutput.ColorHasLegend RC 0 NEEDS cli_outputs
  COMMAND ${_check} color run/color.png 96 64)
banet_cli_test(CliOutput.AttentionIsGray8 RC 0 NEEDS cli_outputs
  COMMAND ${_check} size run/attention.png 96 64 1 8u)
banet_cli_test(CliOutput.ConfidenceIsGray8 RC 0 NEEDS cli_outputs
  COMMAND ${_check} size run/confidence.png 96 64 1 8u)

# --- --scale and --list
banet_cli_test(CliRun.HalfScale RC 0 NEEDS cli_inputs GIVES cli_scaled
  COMMAND ${_tool} --scale 0.5 --left f70_left.png --right f70_right.png --output run/half.pfm
  OUTPUT "50x35, disparity")
banet_cli_test(CliOutput.HalfScaleSize RC 0 NEEDS cli_scaled
  COMMAND ${_check} size run/half.pfm 50 35 1 32f)
banet_cli_test(CliList.TwoPairsWithProgress RC 0 NEEDS cli_inputs GIVES cli_list
  COMMAND ${_tool} --model ${_weights} --list pairs.txt
  OUTPUT "\\[1/2\\] .*f64_left.png -> .*list/f64.pfm: 96x64.*\\[2/2\\] .*list/f70.png: 100x70.*frames/s.*2 of 2 pairs done in [0-9.]+ s \\([0-9.]+ frames/s\\)")
banet_cli_test(CliList.FirstPairMatchesFixture RC 0 NEEDS cli_list
  COMMAND ${_check} golden ${_fixture64} list/f64.pfm 1e-3)
banet_cli_test(CliList.SecondPairIsKittiPng RC 0 NEEDS cli_list
  COMMAND ${_check} size list/f70.png 100 70 1 16u)

# --- the default model (docs/cli.md, "Default model"): the shipped one when the source tree
# has it, else the fixture weights with the UNTRAINED warning. The installed tool's choice,
# and its fallback once the installed model is gone: InstallTree.ConsumersBuildAndRun.
if(EXISTS ${_shipped})
  banet_cli_test(CliDefault.PicksShippedModel RC 0 NEEDS cli_inputs
    COMMAND ${_tool} --left f64_left.png --right f64_right.png --output run/default.pfm
    OUTPUT "banet_stereo: model [^ ]*/models/banet2d\\.safetensors on " FORBID "UNTRAINED")
else()
  banet_cli_test(CliDefault.FallsBackToFixture RC 0 NEEDS cli_inputs GIVES cli_default
    COMMAND ${_tool} --left f64_left.png --right f64_right.png --output run/default.pfm
    OUTPUT "UNTRAINED fixture weights\n  [^ ]*/tests/data/banet2d_fixture_weights\\.safetensors\n.*model [^ ]*/tests/data/banet2d_fixture_weights\\.safetensors on ")
  banet_cli_test(CliOutput.FallbackMatchesFixtureDisparity RC 0 NEEDS cli_default
    COMMAND ${_check} golden ${_fixture64} run/default.pfm 1e-3)
endif()

# --- the install tree and a consumer project built against it (label install). Not in a
# BANET_SANITIZE build: its libbanet needs the sanitizer runtime, which an outside
# consumer does not link (the packaging is the same in both builds).
if(NOT BANET_SANITIZE)
  add_test(NAME InstallTree.ConsumersBuildAndRun
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install
            -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DPAIR=${_work}/f64
            -DCHECK=${_check} -DFIXTURE=${_fixture64} -DC_COMPILER=${CMAKE_C_COMPILER}
            -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DSHIPPED=${_shipped}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(InstallTree.ConsumersBuildAndRun PROPERTIES
    LABELS install ENVIRONMENT "${BANET_TEST_ENV}" TIMEOUT 300
    FIXTURES_REQUIRED "cli_inputs;${BANET_DEFAULT_PROGRAMS}")  # tests/CMakeLists.txt
endif()
