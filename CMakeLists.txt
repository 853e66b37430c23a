cmake_minimum_required(VERSION 3.20)
project(rayfilm VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(RAYFILM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(RAYFILM_TESTS "Build the tests" ON)
option(RAYFILM_FUZZ "Build the fuzz targets (tests/fuzz; clang's libFuzzer, with RAYFILM_SANITIZE)" OFF)
# The Python package's extension (src/python/, python/rayfilm/): `pip install .` builds it
# through scikit-build-core (pyproject.toml), which sets this.
option(RAYFILM_PYTHON "Build the Python extension module (nanobind)" OFF)
if(RAYFILM_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the core is linked into a shared module
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
if(RAYFILM_SANITIZE)
  # UBSan's reports are errors: a test that trips one fails
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RAYFILM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAYFILM_FUZZ needs clang (libFuzzer): CXX=clang++ CC=clang cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenCL REQUIRED)
find_package(OpenEXR REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED CONFIG)
# OpenImageIO through pkg-config: Debian 12's CMake package of it names the command-line tools of
# another package (openimageio-tools) and fails without them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(ZLIB REQUIRED)
find_package(embree 3 REQUIRED CONFIG)

# Kernel sources are embedded into the binary (STYLE 3).
file(GLOB RF_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/shared/*.h ${CMAKE_SOURCE_DIR}/src/kernels/*.cl)
set(RF_EMBEDDED ${CMAKE_BINARY_DIR}/generated/embedded_sources.cpp)
string(REPLACE ";" "|" RF_KERNEL_SOURCES_ARG "${RF_KERNEL_SOURCES}")
add_custom_command(
  OUTPUT ${RF_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${RF_KERNEL_SOURCES_ARG}" -DOUTPUT=${RF_EMBEDDED} -P ${CMAKE_SOURCE_DIR}/cmake/embed_sources.cmake
  DEPENDS ${RF_KERNEL_SOURCES} ${CMAKE_SOURCE_DIR}/cmake/embed_sources.cmake
  COMMENT "Embedding kernel sources"
  VERBATIM)

add_library(rayfilm_core STATIC
  src/device/cl_check.cpp
  src/device/device.cpp
  src/device/program.cpp
  src/device/layout_check.cpp
  src/device/backend.cpp
  src/device/opencl_backend.cpp
  src/device/opencl_scene.cpp
  src/device/opencl_sort.cpp
  src/device/native_backend.cpp
  src/device/native_passes.cpp
  src/device/embree_scene.cpp
  src/util/work_queue.cpp
  src/util/parallel_radix.cpp
  src/shared/rf_sobol_host.cpp
  src/scene/scene.cpp
  src/scene/bvh.cpp
  src/scene/builtin.cpp
  src/scene/shapes.cpp
  src/scene/mesh_io.cpp
  src/scene/image_io.cpp
  src/scene/mitsuba_xml.cpp
  src/scene/scene_file.cpp
  src/scene/mitsuba/xml.cpp
  src/scene/mitsuba/transform.cpp
  src/scene/mitsuba/spectrum.cpp
  src/scene/mitsuba/builder.cpp
  src/scene/mitsuba/bsdfs.cpp
  src/scene/mitsuba/textures.cpp
  src/scene/mitsuba/emitters.cpp
  src/scene/mitsuba/shapes.cpp
  src/scene/mitsuba/sensors.cpp
  src/film/film.cpp
  src/film/scatter.cpp
  src/film/disk_film.cpp
  src/film/placement.cpp
  src/app/bench_film.cpp
  src/film/output.cpp
  src/render/integrator.cpp
  src/render/chain_state.cpp
  src/render/markov.cpp
  src/render/record_pipeline.cpp
  src/render/render.cpp
  src/render/checkpoint.cpp
  src/util/index_range.cpp
  src/render/index_source.cpp
  src/render/multi_device.cpp
  src/render/render_options.cpp
  src/film/film_file.cpp
  src/app/merge.cpp
  src/film/image_tools.cpp
  src/film/image_file.cpp
  src/scene/exr_header.cpp
  src/util/progress.cpp
  src/util/paths.cpp
  src/util/host_memory.cpp
  src/util/check.cpp
  src/util/cpus.cpp
  ${RF_EMBEDDED})
target_include_directories(rayfilm_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
# Invariant checks (RF_CHECK, shared/rf_platform.h): on in debug and sanitizer builds.
target_compile_definitions(rayfilm_core PUBLIC $<$<OR:$<CONFIG:Debug>,$<BOOL:${RAYFILM_SANITIZE}>>:RF_CHECKS=1>)
target_compile_definitions(rayfilm_core PUBLIC CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(rayfilm_core PUBLIC OpenCL::OpenCL OpenEXR::OpenEXR OpenEXR::OpenEXRCore PNG::PNG Threads::Threads tinyxml2::tinyxml2
                                          ZLIB::ZLIB embree ${CMAKE_DL_LIBS})

# Image decoding (OpenImageIO and its ~250 libraries) is a module loaded on first use, so that
# they cost nothing at start-up (src/scene/image_decoder.h); beside the program in the build.
add_library(rayfilm_images MODULE src/scene/image_decoder.cpp src/scene/exr_header.cpp)
target_include_directories(rayfilm_images PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(rayfilm_images PRIVATE PkgConfig::OpenImageIO OpenEXR::OpenEXRCore)
set_target_properties(rayfilm_images PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(rayfilm_core PRIVATE RF_IMAGE_MODULE_PATH="$<TARGET_FILE:rayfilm_images>")
add_dependencies(rayfilm_core rayfilm_images)

# The native device's passes and its ray packing are compiled for the build machine's vector
# instructions (RAYFILM_NATIVE_ARCH=OFF: for the baseline x86-64, a binary that runs on any x86-64),
# and without errno for math functions: a square root is then one instruction, not one with a
# branch to the library for negative arguments (the same results; 1.2 % fewer cycles for pt).
option(RAYFILM_NATIVE_ARCH "Compile the native CPU device for this machine's instruction set" ON)
if(RAYFILM_NATIVE_ARCH)
  set_source_files_properties(src/device/native_backend.cpp src/device/native_passes.cpp src/device/embree_scene.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=native;-fno-math-errno")
endif()

# MPI (Open MPI from Debian): `mpirun rayfilm render` splits a render over ranks (src/mpi/world.h).
# Without an MPI library the same interface is a world of one process.
option(RAYFILM_MPI "Build with MPI where an MPI library is installed" ON)
if(RAYFILM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(RAYFILM_MPI AND MPI_CXX_FOUND)
  add_library(rayfilm_world STATIC src/mpi/world_mpi.cpp)
  target_link_libraries(rayfilm_world PUBLIC rayfilm_core MPI::MPI_CXX)
else()
  add_library(rayfilm_world STATIC src/mpi/world_none.cpp)
  target_link_libraries(rayfilm_world PUBLIC rayfilm_core)
endif()

# The render job every front end runs (src/job/): planned from a scene and a request, run on
# the devices, under MPI over ranks. It calls the world's interface; the command links the
# MPI world (rayfilm_world), the Python module a world of one process (rayfilm_world_single).
add_library(rayfilm_job STATIC src/job/render_job.cpp src/job/summary.cpp)
target_link_libraries(rayfilm_job PUBLIC rayfilm_core)
add_library(rayfilm_world_single STATIC src/mpi/world_none.cpp)
target_link_libraries(rayfilm_world_single PUBLIC rayfilm_core)

add_executable(rayfilm src/app/main.cpp)
target_link_libraries(rayfilm PRIVATE rayfilm_job rayfilm_world CLI11::CLI11)

if(RAYFILM_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_rayfilm NB_STATIC src/python/module.cpp)
  target_link_libraries(_rayfilm PRIVATE rayfilm_job rayfilm_world_single)
  if(NOT SKBUILD)
    # In a build tree (make build): the package assembled in BUILD/python/rayfilm, the sources
    # linked and the extension beside them, so that tests/python runs against this build's core
    # (tests/CMakeLists.txt, Python.Package) without compiling it again; the image module is
    # found at its build path (RF_IMAGE_MODULE_PATH).
    set(RF_PY_PACKAGE ${CMAKE_BINARY_DIR}/python/rayfilm)
    set_target_properties(_rayfilm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RF_PY_PACKAGE})
    file(GLOB RF_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/rayfilm/*)
    foreach(f ${RF_PY_SOURCES})
      get_filename_component(n ${f} NAME)
      file(MAKE_DIRECTORY ${RF_PY_PACKAGE})
      file(CREATE_LINK ${f} ${RF_PY_PACKAGE}/${n} SYMBOLIC)
    endforeach()
  endif()
  # the image module beside the extension, where the core looks for it (scene/image_io.cpp)
  install(TARGETS _rayfilm rayfilm_images LIBRARY DESTINATION rayfilm)
  nanobind_add_stub(_rayfilm_stub MODULE _rayfilm OUTPUT _rayfilm.pyi PYTHON_PATH $<TARGET_FILE_DIR:_rayfilm>
                    DEPENDS _rayfilm rayfilm_images)
  install(FILES ${CMAKE_BINARY_DIR}/_rayfilm.pyi DESTINATION rayfilm)
  if(SKBUILD)
    # pip install also puts the `rayfilm` command on the environment's PATH, with its image
    # module where the program looks for it (bin/../lib/rayfilm/)
    install(TARGETS rayfilm RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
    install(TARGETS rayfilm_images LIBRARY DESTINATION ${SKBUILD_DATA_DIR}/lib/rayfilm)
  endif()
endif()

if(RAYFILM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RAYFILM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

find_package(benchmark CONFIG QUIET)
if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
