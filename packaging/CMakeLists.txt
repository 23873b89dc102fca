# packaging/: what `cmake --install` lays out besides the executable (desktop entry, icon,
# AppStream metainfo, man page, copyright), and the CPack configuration: `cpack -G DEB` in the build
# directory (or `cmake --build build --target package`) produces build/waterbed_<version>-1_<arch>.deb.
# .ci/package builds, installs and checks that package.
include(GNUInstallDirs)

set(WATERBED_APP_ID io.github.waterbed.Waterbed)
set(WATERBED_RESOURCES ${CMAKE_SOURCE_DIR}/resources)

install(FILES ${WATERBED_RESOURCES}/${WATERBED_APP_ID}.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${WATERBED_RESOURCES}/icons/${WATERBED_APP_ID}.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${WATERBED_RESOURCES}/${WATERBED_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/copyright
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/waterbed)

# The man page is installed gzipped (Debian policy 12.1); -n keeps the archive reproducible.
find_program(WATERBED_GZIP gzip)
if(WATERBED_GZIP)
  set(WATERBED_MAN_GZ ${CMAKE_CURRENT_BINARY_DIR}/waterbed.1.gz)
  add_custom_command(
    OUTPUT ${WATERBED_MAN_GZ}
    COMMAND ${WATERBED_GZIP} -9 -n -c ${CMAKE_CURRENT_SOURCE_DIR}/waterbed.1 > ${WATERBED_MAN_GZ}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/waterbed.1
    COMMENT "Compressing the man page"
    VERBATIM)
  add_custom_target(waterbed_manpage ALL DEPENDS ${WATERBED_MAN_GZ})
  install(FILES ${WATERBED_MAN_GZ} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/waterbed.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

set(CPACK_PACKAGE_NAME waterbed)
set(CPACK_PACKAGE_VENDOR "Waterbed developers")
set(CPACK_PACKAGE_CONTACT "Waterbed developers <dev@waterbed.local>")
set(CPACK_PACKAGE_HOMEPAGE_URL "https://github.com/waterbed/waterbed")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Local loop shaping with narrow-band disturbance observers")
# CPack writes each line of this text as a Debian description line (indented, "." for the empty
# line between paragraphs); the first line of the Description field is the summary above.
set(CPACK_PACKAGE_DESCRIPTION
    "Waterbed designs the Q filter of narrow-band disturbance observers (DOB) and
pseudo Youla-Kucera loops: direct Diophantine and multi-Q designs with alpha,
beta, detuning and fixed zeros. It evaluates Q and the sensitivity functions
with and without the DOB, also under plant-model mismatch, and the waterbed
effect (Bode integral, peak amplification, attenuation per band) to full
precision, so narrow clustered notches stay exact.

It simulates the adaptive DOB (RLS and output-error adaptation) and exports
the coefficients as JSON, CSV, MATLAB/Octave, Python/SciPy or a C header.
The design window shows live plots with undo; every computation is also
available from the command line without a display.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${CPACK_PACKAGE_HOMEPAGE_URL}")
# Linked libraries come from dpkg-shlibdeps. Qt loads its plugins at run time, so they are not
# seen there: libqt6svg6 holds the SVG image-format and icon-engine plugins (the window icon, SVG
# export); the xcb and offscreen platform plugins ship in libqt6gui6, which shlibdeps finds.
# qt6-wayland holds the native Wayland platform plugin (without it Qt runs through XWayland).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6svg6 (>= 6.4)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-wayland")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
