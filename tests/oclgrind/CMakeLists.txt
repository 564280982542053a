# Label oclgrind: every operator family's kernel tests under Oclgrind (a simulating OpenCL
# device) with --data-races --uninitialized --check-api. Oclgrind exits 0 whatever it
# finds, so a test fails on any diagnostic in its output (FAIL_REGULAR_EXPRESSION).
# `oclgrind CMD` preloads Oclgrind's runtime in front of the ICD loader: CMD then sees one
# platform, Oclgrind's, with one GPU device, 0:0.
if(BANET_SANITIZE)
  # ASan must be the first library loaded; oclgrind's LD_PRELOAD comes before it.
  message(STATUS "BANET_SANITIZE: the oclgrind tests (label oclgrind) are not registered")
  return()
endif()
find_program(BANET_OCLGRIND oclgrind)
if(NOT BANET_OCLGRIND)
  message(STATUS "oclgrind not found: the oclgrind tests (label oclgrind) are not registered "
                 "(Debian: apt-get install oclgrind)")
  return()
endif()
message(STATUS "oclgrind found (${BANET_OCLGRIND}): registering the oclgrind tests "
               "(label oclgrind)")

# What Oclgrind 21.10 prints first for each kind of finding (its Logger starts every message
# on a line of its own; the patterns match without the line start, as a pipe can split it).
set(_oob "Invalid (read|write) of size")                  # out-of-bounds access
set(_race "data race at")                                 # Read-write / Write-write data race at
set(_uninit "[Uu]ninitialized (value|address|index)")     # --uninitialized, every message
set(_api "Oclgrind - ")                                   # --check-api: "... runtime error detected"
set(BANET_OCLGRIND_DIAGNOSTICS
    ${_oob} ${_race} ${_uninit} ${_api}
    "Invalid (read from|write to|memory load|memory store)"  # read-only, mapped, unaligned
    "Unaligned address"
    "divergence detected"                                    # barrier / async copy divergence
    "Work-item finished without waiting for events"
    "Oclgrind: "                                             # e.g. "N errors generated - suppressing"
    "OCLGRIND FATAL ERROR"                                   # e.g. an unsupported instruction
    "\\[Oclgrind\\]")                                        # the launcher's own failures

# --uninitialized needs -cl-opt-disable: optimised code holds `freeze`, which its shadow
# tracking does not support (OCLGRIND FATAL ERROR: Unsupported instruction: freeze).
set(_oclgrind_checks --build-options -cl-opt-disable --data-races --check-api)

# Per family: name | gtest suites | suites left out | whether --uninitialized runs. Every
# family runs its suites by name (Ops/<Family>* and <Family>*), so new cases and
# configurations join by themselves; all are small shapes (the largest image is 70x100), the
# label takes about two minutes. Two work-arounds keep --uninitialized on, for defects of
# Oclgrind 21.10 that flag correct code:
#  - Its shadow memory does not see clEnqueueFillBuffer, so a tensor only Runtime::allocate's
#    zero fill wrote (the *Errors suites launch on such) reads as "uninitialized"; and it
#    takes each host write as the buffer's whole shadow, so of a strided image that
#    clEnqueueWriteBufferRect sends up row by row only the last row counts as written. The
#    tests set BANET_WHOLE_WRITES=1: the runtime zeroes buffers by writing zeros and packs
#    strided uploads on the host into one write.
#  - Nor does it see host writes to images (clEnqueueWriteImage / clEnqueueFillImage; checked:
#    Ops/DepthwiseConv*_f32_cb4_img_gpu): image-storage configurations (test names with _img_)
#    run in a test of their own without --uninitialized, and the uninitialized one sets
#    BANET_CONFIG=storage=buffer so that defaultConfig() (the *Errors suites') is buffers on
#    Oclgrind's GPU device. The _images test runs the *Errors suites again in its default
#    image storage, with DisparityRegressionStability and CropOutputPlane (defaultConfig()
#    too). Out-of-bounds, races and API misuse are checked everywhere.
# Left out of --uninitialized, for an Oclgrind defect still:
#  - CorrelationVolume runs without --uninitialized: its pairSum builds a vector from two
#    half vectors, and that shufflevector crashes the --uninitialized plugin (SIGSEGV in
#    Uninitialized::instructionExecuted; `(float8)(a.lo, a.hi)` alone reproduces it).
set(BANET_OCLGRIND_FAMILIES
    "Conv2d|Ops/Conv2dTest*:Conv2dErrors*||uninit"
    "Conv2dWinograd|Ops/Conv2dWinograd*:Conv2dWinograd*||uninit"
    "Conv3d|Ops/Conv3d*:Conv3d*||uninit"
    "PointwiseConv|Ops/PointwiseConv*:PointwiseConv*||uninit"
    "DepthwiseConv|Ops/DepthwiseConv*:DepthwiseConv*||uninit"
    "ExpandDepthwise|Ops/ExpandDepthwise*:ExpandDepthwise*||uninit"
    "DepthwiseProject|Ops/DepthwiseProject*:DepthwiseProject*||uninit"
    "ConvTranspose2d|Ops/ConvTranspose2d*:ConvTranspose2d*||uninit"
    "ConvTranspose3d|Ops/ConvTranspose3d*:ConvTranspose3d*||uninit"
    "CorrelationVolume|Ops/CorrelationVolume*:CorrelationVolume*||no-uninit"
    "L2Normalize|Ops/L2Normalize*:L2Normalize*||uninit"
    "DisparityRegression|Ops/DisparityRegression*:DisparityRegression*|DisparityRegressionStability.*|uninit"
    "ContextUpsample|Ops/ContextUpsample*:ContextUpsample*||uninit"
    "DeconvContextUpsample|Ops/DeconvContextUpsample*:DeconvContextUpsample*||uninit"
    "BilateralSplit|Ops/BilateralSplit*:BilateralSplit*||uninit"
    "Elementwise|Ops/Elementwise*:Elementwise*||uninit"
    "ResizeBilinear|Ops/ResizeBilinear*:ResizeBilinear*||uninit"
    "CropOutput|Ops/CropOutput*:CropOutput*|CropOutputPlane.*|uninit"
    "ImageInput|Ops/ImageInput*:ImageInput*||uninit")

# Four configurations of the ten run here, one for each way a kernel addresses memory:
# f32_cb4_gpu (cb 4 blocks, GPU launch sizes, partial work-groups), f32_cb16_cpu (cb 16,
# CPU tiles), f16s_cb8_cpu (half buffers: vload_half/vstore_half, cb 8) and, in the _images
# test, f16s_cb4_img_gpu (half images with GPU launch sizes). The six left out address
# memory exactly as one of these does: f32_cb8_cpu and f32_cb4_cpu index as f16s_cb8_cpu and
# f32_cb4_gpu do, in float instead of half elements; f32_cb4_img_gpu reads and writes the
# texels f16s_cb4_img_gpu does (the image's channel type differs, not a coordinate);
# f32_cb8_mad_cpu and f16e_* change arithmetic only (USE_FMA, FP16_EMULATED:
# cl_kernels/common.clh), no index, barrier or store. Oclgrind simulates every work-item:
# the seven configurations run before took 555 s of 2 cores' time (2026-12-21, cold).
set(_same_accesses "*_mad_cpu*:*f16e_*:*f32_cb8_cpu*:*f32_cb4_cpu*:*f32_cb4_img_gpu*")

# Oclgrind is the only platform under its launcher: 0:0, named so a BANET_DEVICE of the
# caller's cannot pick another index.
set(_oclgrind_env "${BANET_TEST_ENV}" "BANET_DEVICE=0:0")

foreach(entry IN LISTS BANET_OCLGRIND_FAMILIES)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 family)
  list(GET fields 1 suites)
  list(GET fields 2 left_out)
  list(GET fields 3 mode)
  set(checks ${_oclgrind_checks})
  if(mode STREQUAL "uninit")
    list(APPEND checks --uninitialized)
  endif()
  set(negative "*_img_*:${_same_accesses}")
  if(left_out)
    string(APPEND negative ":${left_out}")
  endif()
  add_test(NAME Oclgrind.${family}
           COMMAND ${BANET_OCLGRIND} ${checks} $<TARGET_FILE:banet_tests>
                   --gtest_filter=${suites}:-${negative})
  set_tests_properties(Oclgrind.${family} PROPERTIES
    ENVIRONMENT "${_oclgrind_env};BANET_WHOLE_WRITES=1;BANET_CONFIG=storage=buffer")
  add_test(NAME Oclgrind.${family}_images
           COMMAND ${BANET_OCLGRIND} ${_oclgrind_checks} $<TARGET_FILE:banet_tests>
                   --gtest_filter=Ops/${family}*_img_*:${family}Errors.*:${family}Stability.*:${family}Plane.*:-${_same_accesses})
  set_tests_properties(Oclgrind.${family}_images PROPERTIES ENVIRONMENT "${_oclgrind_env}")
  set_tests_properties(Oclgrind.${family} Oclgrind.${family}_images PROPERTIES
    LABELS oclgrind TIMEOUT 600 FAIL_REGULAR_EXPRESSION "${BANET_OCLGRIND_DIAGNOSTICS}"
    COST 40)  # 10-130 s each: started before the short tests, a cold run ends sooner
endforeach()

# Canaries: a kernel that does each wrong thing on purpose must be caught by the very
# pattern above that names it, so a change in Oclgrind's wording shows as a failure here
# instead of as a label that silently passes everything.
add_executable(oclgrind_canary oclgrind_canary.cpp)
# banet_internal: OpenCL as libbanet has it (linked, or loaded at run time: opencl.h).
target_link_libraries(oclgrind_canary PRIVATE banet_internal)
target_compile_options(oclgrind_canary PRIVATE ${BANET_WARNINGS})
foreach(canary oob race uninit api)
  add_test(NAME OclgrindCanary.${canary}
           COMMAND ${BANET_OCLGRIND} ${_oclgrind_checks} --uninitialized
                   $<TARGET_FILE:oclgrind_canary> ${canary})
  # PASS_REGULAR_EXPRESSION ignores the exit code, so a canary that could not set itself
  # up (it prints "... failed") fails by FAIL_REGULAR_EXPRESSION, which takes precedence.
  set_tests_properties(OclgrindCanary.${canary} PROPERTIES
    LABELS oclgrind ENVIRONMENT "${_oclgrind_env}" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "${_${canary}}"
    FAIL_REGULAR_EXPRESSION "oclgrind_canary: .* failed")
endforeach()
