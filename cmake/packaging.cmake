# Install layout (GNUInstallDirs) and the Debian package (CPack): the binary, its man page and
# bash completion, both generated at build time from the binary itself, and the copyright notes.
include(GNUInstallDirs)

find_program(HELP2MAN help2man REQUIRED)
set(SKINBAKE_MAN ${CMAKE_BINARY_DIR}/skinbake.1)
set(SKINBAKE_COMPLETION ${CMAKE_BINARY_DIR}/skinbake.bash)
add_custom_command(
  OUTPUT ${SKINBAKE_MAN}
  COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/man_page.sh $<TARGET_FILE:skinbake> ${SKINBAKE_MAN}
  DEPENDS skinbake ${PROJECT_SOURCE_DIR}/cmake/man_page.sh
  COMMENT "Generating the skinbake(1) man page")
add_custom_command(
  OUTPUT ${SKINBAKE_COMPLETION}
  COMMAND $<TARGET_FILE:skinbake> --bash-completion > ${SKINBAKE_COMPLETION}
  DEPENDS skinbake
  COMMENT "Generating the bash completion")
add_custom_target(skinbake_docs ALL DEPENDS ${SKINBAKE_MAN} ${SKINBAKE_COMPLETION})

install(TARGETS skinbake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Where image/image_io.cpp looks for it, relative to the installed binary.
install(TARGETS skinbake_image_codec LIBRARY DESTINATION ${SKINBAKE_IMAGE_CODEC_INSTALL_DIR})
install(FILES ${SKINBAKE_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${SKINBAKE_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME skinbake)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/copyright ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME skinbake)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "skinbake developers <skinbake@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "headless batch baker for skinned, animated assets")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "skinbake steps the keyframe animation of skinned assets (glTF, COLLADA, FBX) without a \
window: it renders image sequences, bakes vertex caches (PC2, MDD, NPY, OBJ), draws weight \
visualisations and compares outputs with goldens, skinning on the GPU through offscreen EGL or \
OSMesa (Mesa llvmpipe where there is no GPU).")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
# Depends: what dpkg-shlibdeps finds in the binary, plus the GL libraries skinbake dlopen()s at
# run time (no tool can see those): EGL with Mesa's vendor library and drivers (llvmpipe), OSMesa;
# and the font labels are drawn with.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl1, libegl-mesa0, libgl1-mesa-dri, libosmesa6, fonts-dejavu-core")
include(CPack)
