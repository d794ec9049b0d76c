# The library as users see it: one target, motiondb::motiondb.
#
# Inside this build the pipeline stages stay separate static libraries that
# link only the stages before them (motiondb_helpers.cmake), so the dependency
# direction is still enforced. Users get their objects combined into ONE static
# archive, libmotiondb.a, rather than eleven pieces to link in order.
#
# Why static rather than a shared library: motiondb is an embedded database
# (like SQLite or LMDB, compiled into its host), its C++ API is young and
# makes no ABI promise between minor versions (a versioned .so with a SONAME
# would promise what a 0.x library cannot keep), and every internal symbol of
# a shared C++ library would be exported without a visibility map. A static
# archive links what the program uses, and the program's headers and code
# always come from the same version (motiondb/version.h).
#
# Users find it by find_package(motiondb) (motiondbConfig.cmake, which finds
# the dependencies below with find_dependency), by pkg-config (motiondb.pc) or
# by add_subdirectory(motiondb) (the same alias, defined here).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(MOTIONDB_LIBRARY_STAGES GLOBAL PROPERTY MOTIONDB_LIBRARY_STAGES)
set(objects)
foreach(stage IN LISTS MOTIONDB_LIBRARY_STAGES)
  list(APPEND objects $<TARGET_OBJECTS:${stage}>)
endforeach()
add_library(motiondb_library STATIC ${objects})
add_dependencies(motiondb_library ${MOTIONDB_LIBRARY_STAGES})
set_target_properties(motiondb_library PROPERTIES OUTPUT_NAME motiondb EXPORT_NAME motiondb)
target_include_directories(motiondb_library INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(motiondb_library INTERFACE cxx_std_20)
# What the stages' objects call outside motiondb. The public headers need none
# of these (nor Eigen, Spectra, FlatBuffers or nlohmann-json, which are
# header-only and internal): a user links them, never includes them. A stage
# that links a new library adds it here and to motiondbConfig.cmake.in.
set(MOTIONDB_LINK_DEPENDENCIES LMDB::LMDB xxhash::xxhash zstd::libzstd_shared TinyGLTF::TinyGLTF Threads::Threads)
target_link_libraries(motiondb_library PRIVATE ${MOTIONDB_LINK_DEPENDENCIES})
add_library(motiondb::motiondb ALIAS motiondb_library)

if(NOT MOTIONDB_INSTALL)
  return()
endif()

set(MOTIONDB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/motiondb)
file(GLOB MOTIONDB_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/include/motiondb/*.h)
install(FILES ${MOTIONDB_PUBLIC_HEADERS} ${PROJECT_BINARY_DIR}/include/motiondb/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motiondb)
install(TARGETS motiondb_library EXPORT motiondbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT motiondbTargets NAMESPACE motiondb:: DESTINATION ${MOTIONDB_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/motiondbConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motiondbConfig.cmake INSTALL_DESTINATION ${MOTIONDB_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same major.minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motiondbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/motiondbConfig.cmake
  ${PROJECT_BINARY_DIR}/motiondbConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindLMDB.cmake
  ${PROJECT_SOURCE_DIR}/cmake/Findxxhash.cmake
  DESTINATION ${MOTIONDB_CMAKE_DIR})

# From <prefix>/<libdir>/pkgconfig back to <prefix>, so `--prefix P` at install
# time needs no reconfiguring.
file(RELATIVE_PATH MOTIONDB_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" MOTIONDB_PC_TO_PREFIX "${MOTIONDB_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/motiondb.pc.in ${PROJECT_BINARY_DIR}/motiondb.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/motiondb.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
