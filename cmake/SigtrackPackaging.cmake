# Install rules and the Debian package (issue 11, "Install and deploy"). In a build folder,
# after building the executables:
#   cpack -G DEB                      -> sigtrack_<version>_<arch>.deb
#   cmake --install . --prefix DIR    -> the same tree under DIR (set SIGTRACK_PACKAGE_PREFIX=DIR
#                                        too, so that the systemd units point at DIR/bin)
# The package holds (prefix /usr):
#   bin/sig-*                       every executable (sigtrack_add_executable installs them)
#   share/sigtrack/config/          the default configuration (config/: node files, deployments,
#                                   scenes, the PUBLIC dev key for loopback)
#   share/sigtrack/deploy/          launch files for sig-launch, README, systemd/sigtrack.default
#   lib/systemd/system/             sigtrack@.service (one node), sigtrack.target
# and maintainer scripts (deploy/debian/) that create the `sigtrack` system user the units run as.
# sig-launch finds share/sigtrack/{config,deploy} beside its own bin/, so an installed launcher
# starts the installed nodes with the installed configuration.
include(GNUInstallDirs)

set(SIGTRACK_PACKAGE_PREFIX "/usr" CACHE PATH
    "Prefix the Debian package installs into (and the systemd units' program paths)")
set(SIGTRACK_INSTALL_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/sigtrack/config)
set(SIGTRACK_INSTALL_DEPLOY_DIR ${CMAKE_INSTALL_DATADIR}/sigtrack/deploy)
set(SIGTRACK_INSTALL_UNIT_DIR lib/systemd/system)

# The default configuration (its real path: a symlinked config/ would be installed as the link).
file(REAL_PATH ${PROJECT_SOURCE_DIR}/config SIGTRACK_CONFIG_SOURCE_DIR)
install(DIRECTORY ${SIGTRACK_CONFIG_SOURCE_DIR}/ DESTINATION ${SIGTRACK_INSTALL_CONFIG_DIR})

# Launch files and the systemd environment file example.
install(FILES
  ${PROJECT_SOURCE_DIR}/deploy/README.md
  ${PROJECT_SOURCE_DIR}/deploy/launch-local.yaml
  ${PROJECT_SOURCE_DIR}/deploy/launch-lan.yaml
  DESTINATION ${SIGTRACK_INSTALL_DEPLOY_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/sigtrack.default
  DESTINATION ${SIGTRACK_INSTALL_DEPLOY_DIR}/systemd)

# The systemd units, with the installed paths filled in.
set(SIGTRACK_UNIT_BIN_DIR ${SIGTRACK_PACKAGE_PREFIX}/${CMAKE_INSTALL_BINDIR})
set(SIGTRACK_UNIT_CONFIG_DIR ${SIGTRACK_PACKAGE_PREFIX}/${SIGTRACK_INSTALL_CONFIG_DIR})
set(SIGTRACK_UNIT_DOC_DIR ${SIGTRACK_PACKAGE_PREFIX}/${SIGTRACK_INSTALL_DEPLOY_DIR})
configure_file(${PROJECT_SOURCE_DIR}/deploy/systemd/sigtrack@.service.in
               ${PROJECT_BINARY_DIR}/deploy/systemd/sigtrack@.service @ONLY)
install(FILES
  ${PROJECT_BINARY_DIR}/deploy/systemd/sigtrack@.service
  ${PROJECT_SOURCE_DIR}/deploy/systemd/sigtrack.target
  DESTINATION ${SIGTRACK_INSTALL_UNIT_DIR})

# The Debian package.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "sigtrack")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Auditory-visual multi-speaker tracking for a robot head (the SIG humanoid's eight nodes)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "The eight sigtrack nodes (sig-sound, sig-face, sig-speaker, sig-stereo, sig-association, "
  "sig-attention, sig-motor, sig-viewer), the launcher sig-launch, the tools, the default "
  "configuration and systemd units, so that every machine of a robot runs the same binaries.")
set(CPACK_PACKAGE_CONTACT "sigtrack maintainers <sigtrack@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${SIGTRACK_PACKAGE_PREFIX})
set(CPACK_STRIP_FILES ON)  # RelWithDebInfo programs are ~15 MB each with their debug info
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
# Library dependencies from the programs themselves (dpkg-shlibdeps, in dpkg-dev); adduser for
# the maintainer scripts.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# The face cascades (sig-face), ALSA's configuration (dsnoop), ssh for sig-launch's LAN mode.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "opencv-data, alsa-utils, openssh-client")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
  ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
  ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
