mcpl_test(raster_tests rasterizer_test.cpp)
target_link_libraries(raster_tests PRIVATE mcpl::raster mcpl::runtime)
target_sources(raster_tests PRIVATE raster_core_test.cpp unary_unit_test.cpp)
