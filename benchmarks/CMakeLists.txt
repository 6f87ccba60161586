# Benchmark programs (never tests): each warms up, repeats, reports medians and
# times a peer beside the fast path. Results are JSON lines on stdout.
add_subdirectory(nn)
add_subdirectory(nn/layers)
add_subdirectory(host/geodesic)
add_subdirectory(host/descriptors)
add_subdirectory(host/patch)
add_subdirectory(raster)
