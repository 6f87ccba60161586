patchseg_add_test(test_geodesic SOURCES ich_geodesic_test.cpp)

# The comparison with CGAL's Surface_mesh_shortest_path compiles slowly, so it is
# its own executable, built only when CGAL is installed.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  patchseg_add_test(test_geodesic_cgal SOURCES ich_geodesic_cgal_test.cpp LIBS CGAL::CGAL gmp mpfr)
endif()
