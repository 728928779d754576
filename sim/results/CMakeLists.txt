# Trial records, summaries and plots (no simulator needed: `coop summarize` and tests use it alone).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3 REQUIRED)
add_library(coop_results STATIC src/record.cpp src/stats.cpp src/summary.cpp src/plots.cpp)
add_library(coop::results ALIAS coop_results)
coop_install(coop_results)
target_include_directories(coop_results PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_results PUBLIC coop::scenario coop::behaviors opencv_core opencv_imgproc
                      PRIVATE coop::observer nlohmann_json::nlohmann_json coop::options)
# The figures are drawn by tools/plots/coop_plots.py with matplotlib. Debian's python3-matplotlib
# serves /usr/bin/python3 (a python3 earlier on PATH, e.g. pyenv's, may lack it); $COOP_PYTHON
# overrides at run time. The source-tree script is the fallback after the installed one.
set(COOP_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with matplotlib")
target_compile_definitions(coop_results PRIVATE COOP_PYTHON_DEFAULT="${COOP_PYTHON}"
    COOP_PLOT_SCRIPT_SOURCE="${PROJECT_SOURCE_DIR}/tools/plots/coop_plots.py")
