# Fuzz targets (README.md here): libFuzzer programs over rayfilm's readers of untrusted files.
# With RAYFILM_SANITIZE they run under AddressSanitizer and UndefinedBehaviorSanitizer.
foreach(t scene_xml mesh image checkpoint spectrum film_file)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE rayfilm_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE RF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# The image target decodes in its own code, instrumented, rather than through the module.
target_sources(fuzz_image PRIVATE ${CMAKE_SOURCE_DIR}/src/scene/image_decoder.cpp)
target_link_libraries(fuzz_image PRIVATE PkgConfig::OpenImageIO)
set_target_properties(fuzz_image PROPERTIES ENABLE_EXPORTS ON)
add_custom_target(fuzz DEPENDS fuzz_scene_xml fuzz_mesh fuzz_image fuzz_checkpoint fuzz_spectrum fuzz_film_file)

# In the sanitizer build: each target's regressions and seeds replayed once (label quick: make
# test), and 30 s of fuzzing from the seeds (label full: make test-full).
foreach(t scene_xml mesh image checkpoint spectrum film_file)
  add_test(NAME FuzzReplay.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${t} 0 ${CMAKE_BINARY_DIR})
  set_tests_properties(FuzzReplay.${t} PROPERTIES TIMEOUT 300 LABELS quick)
  add_test(NAME Fuzz.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${t} 30 ${CMAKE_BINARY_DIR})
  set_tests_properties(Fuzz.${t} PROPERTIES TIMEOUT 300 LABELS full)
endforeach()
