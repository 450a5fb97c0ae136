# Install the current build into a temporary prefix, build the out-of-tree example plugin
# (examples/plugins/pusher) against it, check the pkg-config file, and run the installed tool
# with the plugin.
ss_add_test(install_pusher SOURCES test_install.c TIMEOUT 300)
target_compile_definitions(install_pusher PRIVATE
  SS_CMAKE="${CMAKE_COMMAND}"
  SS_C_COMPILER="${CMAKE_C_COMPILER}"
  SS_PKG_CONFIG="${PKG_CONFIG_EXECUTABLE}"
  SS_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  SS_INSTALL_INCLUDEDIR="${CMAKE_INSTALL_INCLUDEDIR}"
  SS_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}"
  SS_INSTALL_PLUGIN_SUBDIR="${STAGESEP_PLUGIN_SUBDIR}"
  SS_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/install_work")
