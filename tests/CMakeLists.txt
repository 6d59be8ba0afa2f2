# Unit tests (tests/unit mirrors lib/) and end-to-end tests that drive the real binary (tests/e2e).
include(GoogleTest)

set(SKINBAKE_TEST_VENV "/opt/skinbake/test-venv" CACHE PATH
    "Python venv with usd-core, for reading USD caches back (scripts/setup.sh makes it)")
set(SKINBAKE_SHARED_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH
    "Third-party test assets (tests that need them skip when the folder is absent)")

add_library(skinbake_test_support STATIC support/run_command.cpp support/temp_dir.cpp support/broken_assets.cpp support/gltf_json.cpp support/image_read.cpp support/nudged_asset.cpp support/morph_assets.cpp support/weights_rig.cpp support/checked_frames.cpp)
target_include_directories(skinbake_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(peak_rss support/peak_rss.cpp)
add_dependencies(skinbake_test_support peak_rss)
target_compile_definitions(skinbake_test_support PUBLIC
  SKINBAKE_SHARED_ASSETS="${SKINBAKE_SHARED_ASSETS}"
  SKINBAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SKINBAKE_BINARY="$<TARGET_FILE:skinbake>"
  SKINBAKE_MAKE_TUBE="$<TARGET_FILE:make_tube>"
  SKINBAKE_PEAK_RSS="$<TARGET_FILE:peak_rss>"
  SKINBAKE_TEST_VENV="${SKINBAKE_TEST_VENV}")
target_link_libraries(skinbake_test_support PUBLIC skinbake_lib skinbake_authoring skinbake_tinygltf GTest::gtest GTest::gtest_main
                      PkgConfig::OpenImageIO)

set(UNIT_TESTS
  unit/core_memory_budget_test.cpp
  unit/core_thread_pool_test.cpp
  unit/scene_test.cpp
  unit/scene_scene_wire_test.cpp
  unit/import_isolated_import_test.cpp
  unit/cache_cache_reader_test.cpp
  unit/cache_cache_writer_test.cpp
  unit/import_assimp_import_test.cpp
  unit/import_collada_file_test.cpp
  unit/import_gltf_accessor_test.cpp
  unit/import_gltf_import_test.cpp
  unit/import_gltf_bad_input_test.cpp
  unit/import_influence_packing_test.cpp
  unit/import_shared_collada_assets_test.cpp
  unit/import_shared_gltf_assets_test.cpp
  unit/anim_sampler_test.cpp
  unit/anim_polar_decomposition_test.cpp
  unit/anim_pose_test.cpp
  unit/anim_frame_range_test.cpp
  unit/skin_skin_weights_test.cpp
  unit/skin_cpu_skinner_test.cpp
  unit/skin_fast_skinner_test.cpp
  unit/skin_morph_test.cpp
  unit/skin_precision_test.cpp
  unit/skin_gpu_skinner_test.cpp
  unit/gl_shader_source_test.cpp
  unit/image_image_io_test.cpp
  unit/image_png_encoder_test.cpp
  unit/report_scene_info_test.cpp
  unit/jobs_shard_test.cpp
  unit/jobs_batch_test.cpp
  unit/vat_vat_layout_test.cpp
  unit/image_palette_test.cpp
  unit/render_texture_mipmaps_test.cpp
  unit/render_screen_rect_test.cpp
  unit/render_render_sequence_test.cpp
)
add_executable(unit_tests ${UNIT_TESTS})
target_link_libraries(unit_tests PRIVATE skinbake_test_support skinbake_tinygltf ZLIB::ZLIB ${CMAKE_DL_LIBS})
# Holds the dynamic loader's lock inside dlopen() for skin_fast_skinner_test.cpp.
add_library(loader_lock_module MODULE support/loader_lock_module.cpp)
add_dependencies(unit_tests loader_lock_module)
target_compile_definitions(unit_tests PRIVATE
  SKINBAKE_LOADER_LOCK_MODULE="$<TARGET_FILE:loader_lock_module>")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)

add_executable(e2e_tests e2e/cli_info_test.cpp e2e/cli_bake_test.cpp e2e/cli_render_test.cpp e2e/render_golden_test.cpp e2e/cli_weights_test.cpp e2e/cli_diff_test.cpp e2e/example_test.cpp e2e/cli_deformation_test.cpp e2e/cli_help_test.cpp e2e/cli_reliability_test.cpp e2e/cli_startup_test.cpp e2e/cli_usd_test.cpp e2e/cli_shard_test.cpp e2e/cli_batch_test.cpp e2e/cli_vat_test.cpp e2e/cli_video_test.cpp e2e/cli_annotations_test.cpp e2e/cli_passes_test.cpp e2e/cli_cameras_test.cpp)
target_link_libraries(e2e_tests PRIVATE skinbake_test_support skinbake_tinygltf)
add_dependencies(e2e_tests skinbake make_tube)
gtest_discover_tests(e2e_tests DISCOVERY_TIMEOUT 60)

# The Debian package, the unpacked install and the container's runtime stage (tests/package).
add_test(NAME Package.DebBuildsInstallsAndRuns
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/deb_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Sanitizer builds: the leak check survives threads holding dynamic TLS at exit (tests/sanitizer).
if(SKINBAKE_SANITIZE)
  add_library(dynamic_tls_module MODULE sanitizer/dynamic_tls_module.cpp)
  add_executable(dynamic_tls_leak_check sanitizer/dynamic_tls_leak_check.cpp)
  target_link_libraries(dynamic_tls_leak_check PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
  add_test(NAME Sanitizer.LeakCheckSurvivesDynamicTls
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/dynamic_tls_test.sh
                   $<TARGET_FILE:dynamic_tls_leak_check> $<TARGET_FILE:dynamic_tls_module>)
endif()

# Scale-out on real schedulers (tests/scheduler): a private Slurm cluster, GNU parallel, and the
# Kubernetes and AWS Batch examples run once per index. Exit 77 = skipped (tool not installed).
foreach(test slurm parallel container_index)
  add_test(NAME Scheduler.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scheduler/${test}_test.sh
                   $<TARGET_FILE:skinbake> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Scheduler.${test} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
