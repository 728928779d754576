# Projected sensing: the Observer's points and the eyes' red-blob readings from the camera
# models and the scene's geometry, no frame drawn (docs/cameras.md, "Projected sensing").
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(coop_projected STATIC src/solids.cpp src/regions.cpp src/projected_sensing.cpp)
add_library(coop::projected ALIAS coop_projected)
coop_install(coop_projected)
target_include_directories(coop_projected PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(coop_projected PUBLIC coop::world coop::scenario coop::render coop::observer
                                            ${OpenCV_LIBS} PRIVATE coop::options)
