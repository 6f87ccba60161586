# OpenCL C sources, embedded into the patchseg_kernels library at build time.
# Add each new .cl file here, relative to this folder.
set(PATCHSEG_KERNEL_FILES
  smoke/smoke_axpy.cl
  raster/raster_grid.cl
  raster/raster_cells.cl
  nn/im2col.cl
  nn/winograd.cl
  nn/winograd4.cl
  nn/direct_conv.cl
  nn/conv_layout.cl
  nn/bias.cl
  nn/relu.cl
  nn/max_pool.cl
  nn/softmax_xent.cl
  nn/sgd.cl
  nn/batch_norm.cl
  nn/dropout.cl
  nn/mirror_rows.cl
  nn/spectral_diffusion.cl
  nn/adam.cl
  nn/weighted_xent.cl
  nn/conv2d.cl
  nn/residual_add.cl
  nn/global_avg_pool.cl
)

add_library(patchseg_kernels STATIC ${PROJECT_SOURCE_DIR}/host/cl/kernel_source.cpp)
add_library(PatchSeg::kernels ALIAS patchseg_kernels)
target_include_directories(patchseg_kernels PUBLIC ${PROJECT_SOURCE_DIR})
patchseg_embed_kernels(TARGET patchseg_kernels BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
                       FILES ${PATCHSEG_KERNEL_FILES})
patchseg_warnings(patchseg_kernels)
