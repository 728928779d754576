# Off-screen cameras (OSMesa/llvmpipe): the Observer's overhead webcam and the robots' eyes,
# plus the time-lapse and video products.
#
# Neither libOSMesa nor OpenCV's imgcodecs/videoio is linked: together they are ~100 MB resident
# and ~0.3 s of start-up in every process, which a projected trial (no frame rendered, nothing
# written) does not need. The first RenderContext loads libOSMesa (src/gl_loader.cpp); the first
# picture or video written loads the module coop_media (src/media_module.cpp), which links
# imgcodecs and videoio. docs/experiments.md (Speed) has the measurements.
find_package(PkgConfig REQUIRED)
# Only OSMesa's headers: libOSMesa exports the whole GL API. libGL (glvnd) or GLU loaded
# before it would route every call to stubs that draw nothing.
pkg_check_modules(OSMESA REQUIRED osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)

add_library(coop_media MODULE src/media_module.cpp)
target_link_libraries(coop_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
set_target_properties(coop_media PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
install(TARGETS coop_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/coop)

add_library(coop_render STATIC
  src/camera_model.cpp
  src/gl_loader.cpp
  src/render_context.cpp
  src/mesh_builder.cpp
  src/scene_meshes.cpp
  src/lens.cpp
  src/eye_lens.cpp
  src/overhead_region.cpp
  src/scene_renderer.cpp
  src/time_lapse.cpp
  src/media_loader.cpp
  src/video.cpp)
add_library(coop::render ALIAS coop_render)
coop_install(coop_render)
# Programs that link coop_render find the module in this tree (or beside them when installed).
add_dependencies(coop_render coop_media)
file(RELATIVE_PATH media_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/coop/coop_media.so)
target_compile_definitions(coop_render PRIVATE
    COOP_MEDIA_MODULE_FROM_BINDIR="${media_from_bindir}"
    COOP_MEDIA_MODULE_BUILT="$<TARGET_FILE:coop_media>"
    COOP_MEDIA_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/coop/coop_media.so")
target_include_directories(coop_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                 ${OSMESA_INCLUDE_DIRS})
target_link_libraries(coop_render PUBLIC coop::world coop::scenario opencv_core opencv_imgproc
                                         opencv_calib3d ${CMAKE_DL_LIBS}
                                  PRIVATE coop::options)
