# libskinbake: scene model, importers, animation sampling, skinning, reports.
add_library(skinbake_lib STATIC
  scene/scene.cpp
  import/gltf_accessor.cpp
  import/gltf_import.cpp
  import/influence_packing.cpp
  import/load_scene.cpp
  anim/sampler.cpp
  anim/pose.cpp
  anim/frame_range.cpp
  skin/skin_weights.cpp
  skin/cpu_skinner.cpp
  report/scene_info.cpp
)
set_target_properties(skinbake_lib PROPERTIES OUTPUT_NAME skinbake)
target_include_directories(skinbake_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# GLM's matrix decomposition lives in its "experimental" gtx extensions.
target_compile_definitions(skinbake_lib PUBLIC GLM_ENABLE_EXPERIMENTAL GLM_FORCE_CTOR_INIT)
target_link_libraries(skinbake_lib
  PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE TinyGLTF::TinyGLTF)

configure_file(core/version.h.in core/version.h @ONLY)
