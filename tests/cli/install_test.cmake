# The install tree end to end: `cmake --install` into a fresh prefix, the files a consumer
# needs are there, the consumer project (tests/cli/consumer) builds against it with
# find_package(banet), the C program also builds from banet.pc alone, and both it and the
# installed banet_stereo run the fixture pair; then the installed tool's default model: the
# installed shipped model, else (and once that is removed) the fallback.
#   cmake -DBUILD_DIR=... -DWORK=... -DCONSUMER=... -DPAIR=dir/f64 -DCHECK=cli_check
#         -DFIXTURE=fixture.safetensors -DC_COMPILER=cc -DLIBDIR=lib
#         -DSHIPPED=<source>/models/banet2d.safetensors -P install_test.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  list(JOIN ARGN " " shown)
  message("$ ${shown}\n${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (exit ${rc})")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f include/banet/banet.h include/banet/banet.hpp include/banet/version.h
          ${LIBDIR}/cmake/banet/banetConfig.cmake ${LIBDIR}/cmake/banet/banetConfigVersion.cmake
          ${LIBDIR}/cmake/banet/banetTargets.cmake ${LIBDIR}/pkgconfig/banet.pc
          bin/banet_stereo bin/banet_devices share/banet/fixture/banet2d_fixture_weights.safetensors)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install tree lacks ${f}")
  endif()
endforeach()
file(GLOB libs ${prefix}/${LIBDIR}/libbanet.*)
if(NOT libs)
  message(FATAL_ERROR "the install tree lacks ${LIBDIR}/libbanet.*")
endif()
set(shipped ${prefix}/share/banet/models/banet2d.safetensors)
if(EXISTS ${SHIPPED} AND NOT EXISTS ${shipped})
  message(FATAL_ERROR "the install tree lacks share/banet/models/banet2d.safetensors "
                      "(configure again: cmake/install.cmake globs models/ at configure time)")
endif()
# Shared builds: the consumers find libbanet.so here (the tools carry an RPATH).
set(ENV{LD_LIBRARY_PATH} ${prefix}/${LIBDIR})

run(${CHECK} centre ${FIXTURE})
string(STRIP "${run_output}" expected)
set(model ${prefix}/share/banet/fixture/banet2d_fixture_weights.safetensors)

# 1. CMake package.
run(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${C_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK}/consumer)
run(${WORK}/consumer/banet_consumer_c ${model} ${PAIR}_left.ppm ${PAIR}_right.ppm ${expected})
run(${WORK}/consumer/banet_consumer_cpp)

# 2. pkg-config only, the flags the issue names.
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
run(pkg-config --cflags --libs banet)
string(STRIP "${run_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run(${C_COMPILER} -std=c99 -Wall -Werror ${CONSUMER}/consumer.c -o ${WORK}/consumer_pc ${flags}
    -lm)
run(${WORK}/consumer_pc ${model} ${PAIR}_left.ppm ${PAIR}_right.ppm ${expected})

# 3. The installed tool on the installed fixture weights.
run(${prefix}/bin/banet_stereo --model ${model} --left ${PAIR}_left.png
    --right ${PAIR}_right.png --output ${WORK}/installed.pfm)
run(${CHECK} golden ${FIXTURE} ${WORK}/installed.pfm 1e-3)

# 4. The installed tool finds a model by itself (docs/cli.md, "Default model"). It names the
# places it resolved through /proc/self/exe, hence the real path of the prefix.
file(REAL_PATH ${prefix} real_prefix)
function(run_default name expected_model)
  run(${prefix}/bin/banet_stereo --left ${PAIR}_left.png --right ${PAIR}_right.png
      --output ${WORK}/${name}.pfm)
  string(FIND "${run_output}" "banet_stereo: model ${expected_model} on " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the installed banet_stereo did not pick ${expected_model}")
  endif()
  set(run_output "${run_output}" PARENT_SCOPE)
endfunction()
# The fallback: the installed fixture weights, with the warning, and they are the fixture's.
function(expect_fixture_fallback)
  set(fixture ${real_prefix}/share/banet/fixture/banet2d_fixture_weights.safetensors)
  run_default(fallback ${fixture})
  string(FIND "${run_output}" "UNTRAINED fixture weights\n  ${fixture}\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the installed banet_stereo did not warn of the UNTRAINED fixture")
  endif()
  run(${CHECK} golden ${FIXTURE} ${WORK}/fallback.pfm 1e-3)
endfunction()
function(expect_no_warning)
  if(run_output MATCHES "UNTRAINED")
    message(FATAL_ERROR "the installed banet_stereo warns of the UNTRAINED fixture")
  endif()
endfunction()
if(EXISTS ${shipped})
  run_default(shipped ${real_prefix}/share/banet/models/banet2d.safetensors)
  expect_no_warning()
  # Only this test's own prefix loses its model.
  file(REMOVE ${shipped})
  if(EXISTS ${SHIPPED})
    # The tool's next place is the source tree's models/ (compiled in), which has it: the
    # fixture fallback is out of reach here; CliDefault.* covers it without a source model.
    run_default(source ${SHIPPED})
    expect_no_warning()
  else()
    expect_fixture_fallback()
  endif()
else()
  expect_fixture_fallback()
endif()
message("install tree OK: ${prefix}")
