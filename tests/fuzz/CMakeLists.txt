# tests/fuzz/: fuzz targets for every parser of user input (issue 11). With WATERBED_FUZZ=ON
# (clang; .ci/fuzz) each target links libFuzzer; otherwise it links replay_main.cpp, a plain
# driver. Either way ctest replays the checked-in corpus (seeds from the presets and the docs,
# and every input a fuzzer ever found) once, so a fixed finding stays fixed in the normal suite.
set(WATERBED_FUZZ_TARGETS project_fuzz cli_fuzz tf_text_fuzz frf_fuzz mat_fuzz)

add_executable(project_fuzz project_fuzz.cpp json_mutator.cpp)
target_include_directories(project_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(project_fuzz PRIVATE waterbed_io)

# The option handling of app/ (compiled in: app/ is an executable, not a library).
add_executable(cli_fuzz cli_fuzz.cpp ${PROJECT_SOURCE_DIR}/app/cli_common.cpp
                        ${PROJECT_SOURCE_DIR}/app/loop_options.cpp
                        ${PROJECT_SOURCE_DIR}/app/command.cpp)
target_include_directories(cli_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cli_fuzz PRIVATE waterbed_io)

# The importers of the user's loop (issue 13): coefficient text and tf/zpk/filt lines, the
# measured-FRF CSV (both core, Qt-free), and .mat files through libmatio (io/).
add_executable(tf_text_fuzz tf_text_fuzz.cpp)
target_link_libraries(tf_text_fuzz PRIVATE waterbed_core)
add_executable(frf_fuzz frf_fuzz.cpp)
target_link_libraries(frf_fuzz PRIVATE waterbed_core)
add_executable(mat_fuzz mat_fuzz.cpp)
target_include_directories(mat_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mat_fuzz PRIVATE waterbed_io)

foreach(t IN LISTS WATERBED_FUZZ_TARGETS)
  if(WATERBED_FUZZ)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${t} PRIVATE WATERBED_LIBFUZZER)
  else()
    target_sources(${t} PRIVATE replay_main.cpp)
  endif()
  string(REPLACE "_fuzz" "" corpus ${t})
  add_test(NAME fuzz.${corpus}_corpus
           COMMAND ${t} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
endforeach()
