# Authoring helpers and the generators of the bundled example assets.
add_library(skinbake_authoring STATIC gltf_builder.cpp)
target_include_directories(skinbake_authoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skinbake_authoring PUBLIC skinbake_tinygltf glm::glm)

add_executable(make_tube tube/make_tube.cpp)
target_link_libraries(make_tube PRIVATE skinbake_authoring)
