# Debian's libcpp-httplib-dev ships a pkg-config file but no CMake package; this module wraps it
# as the imported target httplib::httplib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PC_HTTPLIB QUIET cpp-httplib)
find_path(HTTPLIB_INCLUDE_DIR httplib.h HINTS ${PC_HTTPLIB_INCLUDE_DIRS})
find_library(HTTPLIB_LIBRARY NAMES cpp-httplib HINTS ${PC_HTTPLIB_LIBRARY_DIRS})
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(httplib REQUIRED_VARS HTTPLIB_INCLUDE_DIR HTTPLIB_LIBRARY
                                  VERSION_VAR PC_HTTPLIB_VERSION)
if(httplib_FOUND AND NOT TARGET httplib::httplib)
  add_library(httplib::httplib UNKNOWN IMPORTED)
  set_target_properties(httplib::httplib PROPERTIES
    IMPORTED_LOCATION "${HTTPLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${HTTPLIB_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "${PC_HTTPLIB_CFLAGS_OTHER}")
  # Debian's build enables OpenSSL, zlib and Brotli; the header needs the same macros as the .so.
  set_property(TARGET httplib::httplib PROPERTY INTERFACE_COMPILE_DEFINITIONS
    CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT)
  find_package(Threads REQUIRED)
  set_property(TARGET httplib::httplib PROPERTY INTERFACE_LINK_LIBRARIES Threads::Threads)
endif()
