find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(rayfilm_tests
  test_sampling.cpp
  test_geometry.cpp
  test_bsdf.cpp
  test_film.cpp
  test_film_store.cpp
  test_device.cpp
  test_render.cpp
  test_native.cpp
  test_integrators.cpp
  test_scene_files.cpp
  test_filters.cpp
  test_lights.cpp
  test_assets.cpp
  test_mlt.cpp
  test_checkpoint.cpp
  test_distributed.cpp
  test_image_tools.cpp
  test_equivalence.cpp
  test_seams.cpp)
target_link_libraries(rayfilm_tests PRIVATE rayfilm_job rayfilm_world_single GTest::gtest_main OpenEXR::OpenEXR)
target_include_directories(rayfilm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rayfilm_tests PRIVATE RF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(RAYFILM_SANITIZE)
  # The sanitizer pass renders its converging images at fewer samples (test_util.h, kSanitizedSppDivisor).
  target_compile_definitions(rayfilm_tests PRIVATE RF_TEST_SANITIZED=1)
endif()
# Three tiers (tests/README.md), each a label: `quick`, what runs in seconds (make test-quick);
# `standard`, the converging renders that make test runs too (parity with Mitsuba on the native
# device, the two devices' equivalence, integrator agreement, the Metropolis chains); `full`,
# what only make test-full runs (parity on the OpenCL device, the devices' statistical
# agreement, pip install). The gtest names below are gtest filters; a test not named is quick.
set(RF_STANDARD_TESTS
    "SceneFiles/Parity.MatchesMitsubaOnNative/*:SceneFiles/ParityMlt.MatchesMitsubaOnNative/cbox:SceneFiles/ParityMlt.MatchesMitsubaOnNative/meshes:SceneFiles/ParityMlt.MatchesMitsubaOnNative/rough:SceneFiles/ParityMlt.MatchesMitsubaOnNative/textured:SceneFiles.ParityCatchesAReflectanceTwoPercentOff:SceneFiles.BrighterEmittersScaleTheRenderExactly:Devices/SameSamples.*:Integrators.FurnaceIsExactForLtAndIbpt:Integrators.UnlimitedDepthCostsOnlyTheBouncesPathsUse:Integrators.IbptBeatsPtOnTheCaustic:Integrators.LightPathAccounting:Integrators.LightTracerDeviceMatchesHost:Integrators.LightTracingMissesOnlySpecularFirstVertices:Integrators.PointLightInASphereIsExact:Filters.SharpEdgeProfileIsTheKernelsMass:Pipeline.EverySampleIsCountedOnce:Pipeline.CopyAndMapTransfersGiveTheSameImage:Sampling.SobolImagePositionsBeatRandomOnesAtEqualSamples:Mlt.BootstrapAndImageAreUnbiasedInTheFurnace:Mlt.SameSeedSameImage:Mlt.ChainMemoryDoesNotGrowWithResolution:Mlt.ImageDoesNotDependOnThePassSplit")
set(RF_FULL_TESTS
    "SceneFiles/Parity.MatchesMitsuba/*:SceneFiles/ParityMlt.MatchesMitsuba/*:SceneFiles/ParityMlt.MatchesMitsubaOnNative/door:Devices/NativeAgreement.*:Integrators.PtLtAndIbptConvergeToTheSameImage:Integrators.PssmltAndMmltConvergeToIbpt")
gtest_discover_tests(rayfilm_tests TEST_FILTER "-${RF_STANDARD_TESTS}:${RF_FULL_TESTS}" DISCOVERY_TIMEOUT 120
                     PROPERTIES TIMEOUT 1200 LABELS quick)
gtest_discover_tests(rayfilm_tests TEST_FILTER "${RF_STANDARD_TESTS}" DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1200
                     LABELS standard)
gtest_discover_tests(rayfilm_tests TEST_FILTER "${RF_FULL_TESTS}" DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1200
                     LABELS full)

add_executable(sobol_dump sobol_dump.cpp ${CMAKE_SOURCE_DIR}/src/shared/rf_sobol_host.cpp)
target_include_directories(sobol_dump PRIVATE ${CMAKE_SOURCE_DIR}/src)

# `python3` from PATH: the interpreter scripts/install-deps.sh installed SciPy for.
add_test(NAME Sobol.EqualsScipyJoeKuo COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sobol_scipy.py $<TARGET_FILE:sobol_dump>)
add_test(NAME Layers.ImportsGoOneWay COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR}/src)
add_test(NAME Cli.BadInputAndOutputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rayfilm>)
set_tests_properties(Cli.BadInputAndOutputs PROPERTIES TIMEOUT 600 LABELS standard)
add_test(NAME Cli.FullDiskDuringAnOutOfCoreRender COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:rayfilm>)
set_tests_properties(Cli.FullDiskDuringAnOutOfCoreRender PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS quick)
set_tests_properties(Sobol.EqualsScipyJoeKuo Layers.ImportsGoOneWay PROPERTIES LABELS quick)

# Writes the teapot mesh of the teapot parity scene (scripts/render_mitsuba_refs.py).
add_executable(teapot_ply teapot_ply.cpp)
target_link_libraries(teapot_ply PRIVATE rayfilm_core)

# Checkpoints and resume through the command: renders killed and resumed, interrupts, refusals.
add_test(NAME Cli.KilledRendersResumeExactly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:rayfilm>)
set_tests_properties(Cli.KilledRendersResumeExactly PROPERTIES TIMEOUT 600 LABELS standard)

# One render split every way (--part and merge, several devices, MPI ranks) against it whole.
add_test(NAME Cli.SplitRendersGiveTheWholeImage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/split_test.sh $<TARGET_FILE:rayfilm>)
set_tests_properties(Cli.SplitRendersGiveTheWholeImage PROPERTIES TIMEOUT 900 LABELS standard)

# The Python package (tests/python): in make test, pytest against the package assembled in this
# build tree (CMakeLists.txt, RAYFILM_PYTHON: the extension links this build's core, no second
# compile); in make test-full also `pip install` of the checkout into a fresh virtual
# environment, as a user installs it, with the packaging's own tests. Not under the
# sanitizers: the interpreter is not built with them.
if(TARGET _rayfilm AND NOT RAYFILM_SANITIZE)
  add_test(NAME Python.Package
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_rayfilm.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_hostile.py
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(Python.Package PROPERTIES TIMEOUT 900 LABELS standard
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RAYFILM_CLI=$<TARGET_FILE:rayfilm>")
endif()
if(NOT RAYFILM_SANITIZE)
  add_test(NAME Python.PipInstall COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:rayfilm>)
  set_tests_properties(Python.PipInstall PROPERTIES TIMEOUT 1800 LABELS full)
endif()

# The hostile-input suite (tests/hostile/README.md): one test per class of input, each case
# with what it expects (a one-line refusal that leaves every input as it was, a located
# warning, or a render), large inputs made by generators.
foreach(class outputs scene_xml meshes_images checkpoints_merge faults)
  add_test(NAME Hostile.${class} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run.sh $<TARGET_FILE:rayfilm> ${class}
                                         $<BOOL:${RAYFILM_SANITIZE}>)
  set_tests_properties(Hostile.${class} PROPERTIES TIMEOUT 600 LABELS quick)
endforeach()
