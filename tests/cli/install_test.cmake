# The install tree end to end: `cmake --install` into a fresh prefix, the files a consumer
# needs are there, the consumer project (tests/cli/consumer) builds against it with
# find_package(banet), the C program also builds from banet.pc alone, and both it and the
# installed banet_stereo run the fixture pair.
#   cmake -DBUILD_DIR=... -DWORK=... -DCONSUMER=... -DPAIR=dir/f64 -DCHECK=cli_check
#         -DFIXTURE=fixture.safetensors -DC_COMPILER=cc -DLIBDIR=lib -P install_test.cmake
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

# 3. The installed tool finds the installed fixture weights by itself.
run(${prefix}/bin/banet_stereo --left ${PAIR}_left.png --right ${PAIR}_right.png
    --output ${WORK}/installed.pfm)
if(NOT run_output MATCHES "UNTRAINED fixture weights.*share/banet/fixture")
  message(FATAL_ERROR "the installed banet_stereo did not use the installed fixture weights")
endif()
run(${CHECK} golden ${FIXTURE} ${WORK}/installed.pfm 1e-3)
message("install tree OK: ${prefix}")
