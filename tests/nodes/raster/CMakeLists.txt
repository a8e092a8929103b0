mcpl_test(raster_tests rasterizer_test.cpp)
target_link_libraries(raster_tests PRIVATE mcpl::raster mcpl::runtime mcpl::model mcpl::scene)
target_sources(raster_tests PRIVATE raster_core_test.cpp unary_unit_test.cpp culling_test.cpp)
target_compile_definitions(raster_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
