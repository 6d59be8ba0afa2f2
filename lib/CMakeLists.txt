# tinygltf, built here from Debian's header (see import/tinygltf_impl.cpp for why not its .so).
add_library(skinbake_tinygltf STATIC import/tinygltf_impl.cpp)
target_include_directories(skinbake_tinygltf SYSTEM PUBLIC /usr/include/stb)
target_compile_options(skinbake_tinygltf PRIVATE -w)  # third-party code: its warnings are not ours
target_link_libraries(skinbake_tinygltf PUBLIC nlohmann_json::nlohmann_json stb)

# libskinbake: scene model, importers, animation sampling, skinning, reports.
add_library(skinbake_lib STATIC
  scene/scene.cpp
  import/assimp_import.cpp
  import/collada_file.cpp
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
  PRIVATE skinbake_tinygltf assimp::assimp pugixml::pugixml)

configure_file(core/version.h.in core/version.h @ONLY)
