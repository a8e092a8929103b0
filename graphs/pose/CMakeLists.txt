# The pose-estimation graphs (NBP, rigid PF, part-based PF) and their two configuration files.
add_library(mcpl_pose src/config.cpp)
add_library(mcpl::pose ALIAS mcpl_pose)
target_include_directories(mcpl_pose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_pose PUBLIC mcpl::runtime mcpl::model mcpl::nbp mcpl::raster PRIVATE yaml-cpp)
mcpl_warnings(mcpl_pose)
