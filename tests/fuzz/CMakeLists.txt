# libFuzzer targets for the readers of untrusted files (BANET_FUZZ=ON, clang; run them with
# scripts/fuzz.sh). None opens an OpenCL device: they link libbanet but call only parsers.
set(BANET_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                     -fno-omit-frame-pointer)

# The parsers live in these libraries: coverage instrumentation there is what lets libFuzzer
# steer into them. The sanitizer link flags travel with banet, so every executable of this
# build tree that links it still links.
foreach(lib banet banet_stereo_support)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${BANET_FUZZ_FLAGS})
  endif()
endforeach()
target_link_options(banet INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)

add_custom_target(banet_fuzz_targets)

# fuzz_<name>.cpp becomes the executable fuzz_<name>; the seeds are corpus/<name>/.
function(banet_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${BANET_FUZZ_FLAGS}
                                              ${BANET_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${BANET_FUZZ_FLAGS})
  add_dependencies(banet_fuzz_targets fuzz_${name})
endfunction()

banet_fuzz_target(safetensors banet_internal)
banet_fuzz_target(binary_cache banet_internal)
if(BANET_BUILD_STEREO)
  banet_fuzz_target(pfm banet_stereo_support)
  banet_fuzz_target(image banet_stereo_support)
else()
  message(WARNING "tests/fuzz: fuzz_pfm and fuzz_image need OpenCV; not built")
endif()
