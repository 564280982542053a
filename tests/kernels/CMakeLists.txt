# Offline compile checks of the fp16-arithmetic programs. No OpenCL driver reachable here
# has cl_khr_fp16 (PoCL 3.1, rusticl, Oclgrind), so every kernel family is compiled with
# Debian's clang as OpenCL C 1.2 with cl_khr_fp16 enabled, in the macros the runtime passes
# for BANET_PRECISION_FP16 (host/runtime/kernel_config.cpp), for buffer and image storage.
# The per-family specialisation macros take one representative value each (a kernel whose
# macros are missing fails with #error, so a new family must be listed here).
find_program(BANET_CLANG NAMES clang clang-14)
if(NOT BANET_CLANG)
  message(STATUS "clang not found: the offline fp16 kernel checks (label fp16_offline) are off")
  return()
endif()

file(GLOB _banet_cl_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cl_kernels/*.cl)
set(_fp16_macros -DFLT=half -DFLT_IS_HALF=1 -DACC=half -DACC_IS_HALF=1 -DFP16_EMULATED=0
                 -DCB=4 -DUSE_FMA=1 -DGPU_TILES=1)
# One value per specialisation macro any family needs (KSIZE 3, stride 2, sigmoid with a
# residual: the branchiest epilogue; D = 48 as BANet-2D; the GPU tile widths; ReLU6
# expansions and depthwise convs as the inverted-residual blocks have; a local tile of 16
# work-items over 3 hidden blocks).
set(_spec_macros -DKSIZE=3 -DSTRIDE=2 -DACT=3 -DHAS_RESIDUAL=1 -DHAS_CONFIDENCE=1
                 -DDISPARITIES=48 -DTW=2 -DOB=1 -DTB=2 -DEXPAND_ACT=2 -DDW_ACT=2
                 -DHIDDEN_BLOCKS=3 -DLOCAL_TILES=16)
# The volume forms: taps and strides in depth; and with a one-channel volume's depth in the
# channel lanes (conv2d reads one, conv_transpose2d writes one).
set(_volume_macros -DSLICES=1 -DKSIZE_D=3)
set(_depth_lanes_macros ${_volume_macros} -DIN_DEPTH_LANES=1 -DOUT_DEPTH_LANES=1)
foreach(_cl IN LISTS _banet_cl_files)
  get_filename_component(_family ${_cl} NAME_WE)
  # Winograd is built in fp32 only (host/ops/conv2d_winograd.h says why; the kernel refuses
  # half with #error): there is no fp16 program of it to check.
  if(_family STREQUAL "conv2d_winograd")
    continue()
  endif()
  foreach(_storage buffer image)
    set(_image 0)
    if(_storage STREQUAL "image")
      set(_image 1)
    endif()
    add_test(NAME KernelFp16Offline.${_family}_${_storage}
      COMMAND ${BANET_CLANG} -x cl -cl-std=CL1.2 -Xclang -finclude-default-header
              -Xclang -cl-ext=+cl_khr_fp16 -fsyntax-only -Werror
              -include ${CMAKE_SOURCE_DIR}/cl_kernels/common.clh ${_fp16_macros}
              -DSTORAGE_IMAGE=${_image} ${_spec_macros} ${_cl})
    set_tests_properties(KernelFp16Offline.${_family}_${_storage} PROPERTIES LABELS fp16_offline)
    # The families with a volume form (BANet-3D, host/tensor/volume.h) again in that form.
    if(_family MATCHES "^(conv2d|conv_transpose2d)$")
      foreach(_form volume depth_lanes)
        add_test(NAME KernelFp16Offline.${_family}_${_storage}_${_form}
          COMMAND ${BANET_CLANG} -x cl -cl-std=CL1.2 -Xclang -finclude-default-header
                  -Xclang -cl-ext=+cl_khr_fp16 -fsyntax-only -Werror
                  -include ${CMAKE_SOURCE_DIR}/cl_kernels/common.clh ${_fp16_macros}
                  -DSTORAGE_IMAGE=${_image} ${_spec_macros} ${_${_form}_macros} ${_cl})
        set_tests_properties(KernelFp16Offline.${_family}_${_storage}_${_form} PROPERTIES
                             LABELS fp16_offline)
      endforeach()
    endif()
  endforeach()
endforeach()
