# The Observer: colour blobs → raw pixel points on an overwrite board; checkerboard calibration
# and the floor mapper; the thesis's trial metrics. Free of Box2D and OSMesa: it runs on a real
# webcam as well as on rendered frames.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

# The thresholds alone (header-only, plain C++): what a scenario holds without linking OpenCV.
add_library(coop_observer_config INTERFACE)
add_library(coop::observer_config ALIAS coop_observer_config)
coop_install(coop_observer_config HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/config/include)
target_include_directories(coop_observer_config
                           INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/config/include>)
target_compile_features(coop_observer_config INTERFACE cxx_std_17)

file(GLOB observer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_observer STATIC ${observer_sources})
add_library(coop::observer ALIAS coop_observer)
coop_install(coop_observer)
target_include_directories(coop_observer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_observer PUBLIC coop::observer_config coop::platform opencv_core
                                           opencv_imgproc opencv_calib3d
                                    PRIVATE coop::options)
