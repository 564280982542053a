# Label rusticl: the operator, runtime, golden-model and C API tests on a second OpenCL
# implementation, Mesa's rusticl on llvmpipe (a CPU device: another compiler, another
# work-group scheduler, fp16 and image support of its own). Each test is one process that
# runs a group of GoogleTest cases, so each group builds its kernels once.
if(BANET_SANITIZE)
  # The sanitizer run checks our host code; the plain build's rusticl tests cover the device.
  message(STATUS "BANET_SANITIZE: the rusticl tests (label rusticl) are not registered")
  return()
endif()
# BANET_RUSTICL_ICD: found by tests/CMakeLists.txt, which also moves configurations here.
if(NOT BANET_RUSTICL_ICD)
  message(STATUS "rusticl not found (no rusticl.icd): the rusticl tests (label rusticl) are "
                 "not registered (Debian: apt-get install mesa-opencl-icd)")
  return()
endif()
message(STATUS "rusticl found (${BANET_RUSTICL_ICD}): registering the rusticl tests "
               "(label rusticl)")

# rusticl lists llvmpipe only when asked to; its shader cache stays in the build tree.
set(BANET_MESA_SHADER_CACHE_DIR ${CMAKE_BINARY_DIR}/mesa-shader-cache CACHE PATH
    "Mesa (rusticl) shader cache the tests use (inside the build tree by default)")
set(_rusticl_env "${BANET_TEST_ENV}" "RUSTICL_ENABLE=llvmpipe"
                 "MESA_SHADER_CACHE_DIR=${BANET_MESA_SHADER_CACHE_DIR}")

# llvmpipe runs a BANet-2D forward at 64x96 in about 20 s (PoCL: 70 ms at 96x224), so the
# model and API groups keep the small pairs and leave out the tests that run many
# forwards; what they leave out is device-independent or covered by a group here.
# The operator groups run every case. With cold caches the label took 362 s of test time
# (2-core Xeon, 2026-12-21, in scripts/test.sh's ctest -j2: about 3 minutes of the run).
set(_ops Conv2d Conv3d PointwiseConv DepthwiseConv DepthwiseProject ExpandDepthwise ConvTranspose2d
         ConvTranspose3d CorrelationVolume L2Normalize
         DisparityRegression ContextUpsample DeconvContextUpsample BilateralSplit Elementwise
         ResizeBilinear
         CropOutput ImageInput)
# The operators in four of their ten kernel configurations: GPU launch sizes on float buffers
# and on float images (the GPU-like driver's own), half buffers with CPU tiles (its half
# loads and stores) and emulated fp16 arithmetic on half images (the closest this machine
# comes to an Adreno's fp16 images). They run here only (BANET_RUSTICL_ONLY_CONFIGS,
# tests/CMakeLists.txt); PoCL (label unit) runs the others: the float buffers with CPU tiles
# (cb 4, 8, 16), f16s_cb4_img_gpu (f16e_cb4_img_gpu's images without the rounding of the
# arithmetic) and f16e_cb8_cpu (f16s_cb8_cpu's loads and stores with that rounding).
set(_configs ${BANET_RUSTICL_ONLY_CONFIGS})
set(_groups)
foreach(family IN LISTS _ops)
  set(filter "${family}*")
  foreach(config IN LISTS _configs)
    string(APPEND filter ":Ops/${family}*${config}")
  endforeach()
  list(APPEND _groups "ops.${family}|banet_tests|${filter}")
endforeach()
list(APPEND _groups
  # CPU tiles by a second compiler: the pointwise tiles the library picks on AVX-512 CPUs (6x2, 8x1; cb 8,
  # and 6x2 at cb 16, the default block) and Winograd F(4x4) with one output block x six
  # positions (cb 16) and two x two x one (cb 8), all five shapes each: 13 of the 130 tile
  # cases, which all run on PoCL (label unit). 70 s with a cold shader cache (2-core AMD EPYC,
  # 2026-12-25).
  "ops.cpu_tiles|banet_tests|Ops/PointwiseConvTest.MatchesEigenReference/tile6x2_f32_cb8_cpu:Ops/PointwiseConvTest.MatchesEigenReference/tile8x1_f32_cb8_cpu:Ops/PointwiseConvTest.MatchesEigenReference/tile6x2_f32_cb16_cpu:Ops/Conv2dWinogradTileTest.MatchesDirectReference/*_ob1_tt1_np6_f4_f32_cb16_cpu:Ops/Conv2dWinogradTileTest.MatchesDirectReference/*_ob2_tt2_np1_f4_f32_cb8_cpu"
  # RuntimeBinaryCache.ABinaryTheDriverRefusesIsRebuilt is left out: rusticl (Mesa 22.3)
  # panics on a binary it did not write ("unknown version", core/program.rs) instead of
  # returning CL_INVALID_BINARY, and the panic aborts the process.
  "runtime|banet_tests|BinaryCache*:RuntimeBinaryCache.*:Device.*:ClErrorNames.*:KernelSource.*:ProgramCache.*:Buffers.*:Launch.*:BlockedLayout.*:Half.*:DeviceTensorErrors.*:Layouts/*:-RuntimeBinaryCache.ABinaryTheDriverRefusesIsRebuilt"
  # The golden pair 64x96, every check, in fp32 and in emulated fp16 on buffers and images.
  # Left to PoCL: 70x100 (padding and cropping: host code and the crop kernel, whose
  # operator group runs here), 75x209 (40-60 s a test), fp16 storage on the device's
  # default layout (f16s_cb8_cpu's operator kernels run here), the shipped model (the
  # golden's kernels with other weights) and Banet2dGoldenRepeat (ten forwards at 96x224,
  # 12 min).
  "model.golden_f32|banet_tests|Fixtures/Banet2dGolden.DisparityMatchesPyTorch/pair_64x96:Fixtures/Banet2dGolden.IntermediatesMatchPyTorch/pair_64x96"
  # Emulated fp16 arithmetic on half images with GPU launch sizes (the Adreno-like form).
  # f16e_cb8_cpu's golden is PoCL's: its loads and stores run here in the f16s_cb8_cpu
  # operator groups, its arithmetic in this group (20 s of llvmpipe time saved).
  "model.golden_f16e|banet_tests|Configs/Banet2dGoldenF16.*/f16e_cb4_img_gpu_pair_64x96"
  # The network in the layouts with GPU launch sizes (the CPU-tile ones are PoCL's, as above).
  "model.layouts|banet_tests|Configs/Banet2dGoldenLayouts.*/f32_cb4_gpu:Configs/Banet2dGoldenLayouts.*/f32_cb4_img_gpu"
  # The loader's checks; RunsAnyInputSize (three sizes, 80 s) and ModulePrefixedKeys (two
  # loads and runs, 40 s) test loading, not the device.
  "model.loader|banet_tests|Banet2dGoldenWeights.*:Banet2dGraph.*:SafeTensors.*:WeightStore.*:-Banet2dGoldenWeights.RunsAnyInputSize:Banet2dGoldenWeights.ModulePrefixedKeysLoadAndGiveTheSameBits"
  # The C API's checks and its binary cache on this driver; ApiCompute's and ApiThreads'
  # pair runs (100-240 s each) repeat what the golden groups check.
  "api.errors|banet_api_tests|ApiErrors.*:ApiModelErrors.*:ApiComputeErrors.*:ApiCpp.FailuresThrowWithStatusAndMessage:ApiCompute.DeviceInfoAndNames:ApiCache.BadArguments:ApiCache.NoCacheDirWritesNothing:ApiCache.CppWrapperReportsTheSame"
  "api.cache|banet_api_tests|ApiCache.TheSecondCreateCompilesNothingAndComputesTheSame")

foreach(entry IN LISTS _groups)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 group)
  list(GET fields 1 target)
  list(GET fields 2 filter)
  add_test(NAME Rusticl.${group}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_on_named_device.sh
                   $<TARGET_FILE:banet_devices> llvmpipe $<TARGET_FILE:${target}>
                   --gtest_filter=${filter})
  # The model and API groups take 30-70 s each, the operator groups mostly a few: a cost
  # starts the long ones first, so a fresh build's parallel run ends sooner.
  set(cost 1)
  if(group MATCHES "^(model|api)[.]" OR group STREQUAL "ops.cpu_tiles")
    set(cost 60)
  endif()
  set_tests_properties(Rusticl.${group} PROPERTIES
    LABELS rusticl ENVIRONMENT "${_rusticl_env}" TIMEOUT 600 COST ${cost})
endforeach()
