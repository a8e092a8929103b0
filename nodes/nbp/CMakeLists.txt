add_library(mcpl_nbp INTERFACE)
add_library(mcpl::nbp ALIAS mcpl_nbp)
target_include_directories(mcpl_nbp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_nbp INTERFACE mcpl::geometry mcpl::model mcpl::raster)
