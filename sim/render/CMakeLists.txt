# Off-screen cameras (OSMesa/llvmpipe): the Observer's overhead webcam and the robots' eyes,
# plus the time-lapse and video products.
find_package(PkgConfig REQUIRED)
# Only libOSMesa: it exports the whole GL API. libGL (glvnd) or GLU before it would route every
# call to stubs that draw nothing. (OpenCV's core pulls libGLX/libGLdispatch, which export no
# gl* drawing entry points: harmless.)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)

add_library(coop_render STATIC
  src/camera_model.cpp
  src/render_context.cpp
  src/mesh_builder.cpp
  src/scene_meshes.cpp
  src/lens.cpp
  src/eye_lens.cpp
  src/overhead_region.cpp
  src/scene_renderer.cpp
  src/time_lapse.cpp
  src/video.cpp)
add_library(coop::render ALIAS coop_render)
coop_install(coop_render)
target_include_directories(coop_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(coop_render PUBLIC coop::world coop::scenario ${OpenCV_LIBS}
                                  PRIVATE PkgConfig::OSMESA coop::options)
