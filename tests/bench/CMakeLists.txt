# Smoke test of banet_bench (label bench): one tiny pass, then a C++ check that the JSON
# holds every field. No timing is asserted. The bench sets its own fresh POCL_CACHE_DIR
# (it measures the cold start), so this costs one full set of program builds.
add_executable(bench_json_check ${CMAKE_CURRENT_SOURCE_DIR}/bench_json_check.cpp)
target_link_libraries(bench_json_check PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(bench_json_check PRIVATE ${BANET_WARNINGS})

set(_bench_json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)
set(_bench_plot ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.png)
set(_bench_args --model ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors
                --size 64x64 --size 96x32 --warmup 0 --runs 1 --json ${_bench_json})
set(_check_args ${_bench_json})
if(OpenCV_FOUND)
  list(APPEND _bench_args --plot ${_bench_plot})
  list(APPEND _check_args ${_bench_plot})
endif()

add_test(NAME BenchSmoke.runs_at_64x64 COMMAND banet_bench ${_bench_args})
# The suite's PoCL setting (tests/CMakeLists.txt); the bench's start-up probes keep it.
set_tests_properties(BenchSmoke.runs_at_64x64 PROPERTIES ENVIRONMENT "${BANET_TEST_ENV}"
  LABELS bench TIMEOUT 600 FIXTURES_SETUP bench_json PASS_REGULAR_EXPRESSION "slowest of"
  FIXTURES_REQUIRED ${BANET_DEFAULT_PROGRAMS}  # tests/CMakeLists.txt
  COST 100)  # 100-130 s (four cold starts): started first, a cold parallel run ends sooner
add_test(NAME BenchSmoke.json_has_every_field COMMAND bench_json_check ${_check_args})
set_tests_properties(BenchSmoke.json_has_every_field PROPERTIES
  LABELS bench FIXTURES_REQUIRED bench_json)
# --config reaches the runtime: a buffer CB 8 configuration with mad() on any device (the
# CPU default is cb 16 with fma), reported in the JSON (config, and each launch's
# precision, storage, local size). It is one the golden tests run
# (Configs/Banet2dGoldenLayouts/f32_cb8_mad_cpu), so its programs are in the suite's PoCL
# cache: a configuration of its own cost a third set of the network's builds (~60 s).
# --no-startup: the cold start-up is runs_at_64x64's to check.
set(_bench_config_json ${CMAKE_CURRENT_BINARY_DIR}/bench_config.json)
add_test(NAME BenchSmoke.runs_a_config_spec
  COMMAND banet_bench --model ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors
          --size 64x64 --warmup 0 --runs 1 --config cb=8,storage=buffer,muladd=mad,tiles=cpu
          --no-startup --json ${_bench_config_json})
set_tests_properties(BenchSmoke.runs_a_config_spec PROPERTIES ENVIRONMENT "${BANET_TEST_ENV}"
  LABELS bench TIMEOUT 600 FIXTURES_SETUP bench_config_json COST 100
  PASS_REGULAR_EXPRESSION "config f32_cb8_mad_cpu from --config cb=8,storage=buffer,muladd=mad,tiles=cpu.*kernel times: (device timestamps|host clock)")
add_test(NAME BenchSmoke.config_json_has_every_field
  COMMAND bench_json_check ${_bench_config_json} --config-prefix f32_cb8_mad_cpu --no-startup)
set_tests_properties(BenchSmoke.config_json_has_every_field PROPERTIES
  LABELS bench FIXTURES_REQUIRED bench_config_json)
# --pass-per-line (bench/peers/run_peers.py takes its passes in turn with the other peers'):
# "ready" after the warm-up, one answer per request line, an error line for a size it was
# not started with (and it goes on), blank lines skipped, exit at end of input.
add_test(NAME BenchSmoke.pass_per_line_answers_each_line
  COMMAND sh -c "printf '64x48\\n32x32\\n\\n64x48\\n' | \"$1\" --model \"$2\" --size 64x48 --warmup 0 --no-startup --pass-per-line && echo exit-0"
          sh $<TARGET_FILE:banet_bench> ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors)
set_tests_properties(BenchSmoke.pass_per_line_answers_each_line PROPERTIES
  ENVIRONMENT "${BANET_TEST_ENV}" LABELS bench TIMEOUT 300
  FIXTURES_REQUIRED ${BANET_DEFAULT_PROGRAMS}  # tests/CMakeLists.txt
  PASS_REGULAR_EXPRESSION "ready\n64x48 [0-9]+[.][0-9][0-9][0-9]\nerror '32x32' is not a size of this run's --size\n64x48 [0-9]+[.][0-9][0-9][0-9]\nexit-0")
# bench/ab_passes.py (A/B of banet_bench set-ups, pass by pass over --pass-per-line), with
# the standard library only: two set-ups at a tiny size, an environment word among them.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME BenchSmoke.ab_passes_compares_two_setups
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab_passes.py --size 64x48 --runs 2
            --gap-ms 0 "$<TARGET_FILE:banet_bench>" "POCL_AFFINITY=1 $<TARGET_FILE:banet_bench> --fusion none")
  set_tests_properties(BenchSmoke.ab_passes_compares_two_setups PROPERTIES
    ENVIRONMENT "${BANET_TEST_ENV}" LABELS bench TIMEOUT 300
    FIXTURES_REQUIRED ${BANET_DEFAULT_PROGRAMS}  # tests/CMakeLists.txt
    PASS_REGULAR_EXPRESSION "64x48, 2 rounds, passes in turn\n[^\n]*banet_bench +median +[0-9.]+ ms +min +[0-9.]+ ms +vs first 1[.]000\nPOCL_AFFINITY=1 [^\n]*--fusion none +median")
endif()
add_test(NAME BenchSmoke.rejects_a_bad_config COMMAND banet_bench --size 64x64 --config cb=5)
set_tests_properties(BenchSmoke.rejects_a_bad_config PROPERTIES
  LABELS bench PASS_REGULAR_EXPRESSION "--config: config 'cb=5'")
add_test(NAME BenchSmoke.rejects_a_bad_size COMMAND banet_bench --size 64by64)
set_tests_properties(BenchSmoke.rejects_a_bad_size PROPERTIES
  LABELS bench WILL_FAIL TRUE)
# The command line (host/tools/cli/command_line.h): every option in the help, usage errors
# with exit code 2 in the tools' words. No device is opened.
include(${CMAKE_CURRENT_SOURCE_DIR}/../cli/tool_test.cmake)
set(_work ${CMAKE_CURRENT_BINARY_DIR})
set(_bench $<TARGET_FILE:banet_bench>)
if(Python3_Interpreter_FOUND)
  banet_tool_test(BenchSmoke.ab_passes_names_a_missing_bench LABEL bench RC 1
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab_passes.py --runs 1
            ${_work}/no-such-dir/banet_bench
    OUTPUT "ab_passes.py: no banet_bench at .*no-such-dir/banet_bench \\(build it")
endif()
# bench_core_speed (are the cores equal now?): two threads, every window for both, a summary
# line each; a bad count is a usage error.
add_test(NAME BenchSmoke.core_speed_reports_each_thread
  COMMAND bench_core_speed --threads 2 --seconds 0.3 --window-ms 100)
set_tests_properties(BenchSmoke.core_speed_reports_each_thread PROPERTIES LABELS bench
  PASS_REGULAR_EXPRESSION "window  G multiply-adds/s per thread\n +0 +[0-9.]+ +[0-9.]+\n.*thread 0: median [0-9.]+, lowest [0-9.]+ G multiply-adds/s\nthread 1: median")
banet_tool_test(BenchSmoke.core_speed_rejects_zero_threads LABEL bench RC 2
  COMMAND $<TARGET_FILE:bench_core_speed> --threads 0
  OUTPUT "bench_core_speed: bad option --threads 0 \\(try --help\\)")
banet_tool_test(BenchOptions.HelpListsEveryOption LABEL bench RC 0 COMMAND ${_bench} --help
  OUTPUT "--model PATH.*--size WxH.*--warmup N.*--runs N.*--json OUT.json.*--plot OUT.png.*--device SPEC.*--config SPEC.*--fusion none.auto.strided.all.*--no-startup.*--peak-only.*--pass-per-line.*exit codes: 0 ok, 2 usage")
banet_tool_test(BenchOptions.UnknownOptionIsUsage LABEL bench RC 2
  COMMAND ${_bench} --frobnicate OUTPUT "banet_bench: unknown argument '--frobnicate' \\(try --help\\)")
banet_tool_test(BenchOptions.MissingValueIsUsage LABEL bench RC 2 COMMAND ${_bench} --runs
  OUTPUT "banet_bench: --runs needs a value")
banet_tool_test(BenchOptions.BadRunsIsUsage LABEL bench RC 2 COMMAND ${_bench} --runs 0
  OUTPUT "banet_bench: --runs needs an integer >= 1 \\(got '0'\\)")
# bench_pointwise (the per-operator tile bench): each op family once at a tiny size, a
# Winograd F(4x4) tile among them, and a tile the op refuses.
add_test(NAME BenchSmoke.pointwise_bench_runs_each_op
  COMMAND bench_pointwise --cb 16 --size 12x10 --runs 1 --ops pw,dw,wino --tiles 4x1
          --dw-tiles 2 --wino-tiles 0x0x0x0,1x1x6x4)
set_tests_properties(BenchSmoke.pointwise_bench_runs_each_op PROPERTIES
  ENVIRONMENT "${BANET_TEST_ENV}" LABELS bench TIMEOUT 300
  PASS_REGULAR_EXPRESSION "PointwiseConv TW4 OB1.*DepthwiseConv3x3 TW2.*Winograd F4 [0-9x]+ \\*.*Winograd F4 1x1x6 ")
add_test(NAME BenchSmoke.pointwise_bench_rejects_a_bad_tile
  COMMAND bench_pointwise --cb 16 --size 12x10 --runs 1 --ops wino --wino-tiles 1x1x5x4)
set_tests_properties(BenchSmoke.pointwise_bench_rejects_a_bad_tile PROPERTIES
  ENVIRONMENT "${BANET_TEST_ENV}" LABELS bench TIMEOUT 300
  PASS_REGULAR_EXPRESSION "bench_pointwise: .*tile must be")
