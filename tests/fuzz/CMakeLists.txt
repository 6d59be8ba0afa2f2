# libFuzzer harnesses (-DSKINBAKE_FUZZ=ON with clang; scripts/fuzz.sh builds and runs them), and
# their replay over tests/fuzz/regressions as ordinary tests in every build.
set(SKINBAKE_FUZZ_HARNESSES fuzz_gltf fuzz_collada_file fuzz_collada_import fuzz_cache_reader
                            fuzz_image_reader)
foreach(harness ${SKINBAKE_FUZZ_HARNESSES})
  if(SKINBAKE_FUZZ)
    add_executable(${harness} ${harness}.cpp)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(replay_${harness} ${harness}.cpp replay_main.cpp)
    set(target replay_${harness})
    target_link_libraries(${target} PRIVATE skinbake_lib)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
      add_test(NAME FuzzRegressions.${harness}
               COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
    endif()
  endif()
  if(SKINBAKE_FUZZ)
    target_link_libraries(${harness} PRIVATE skinbake_lib)
    target_include_directories(${harness} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endforeach()
