# motiondb_view: the pictures (stick figures, ISOMAP curves, evaluation plots)
# drawn over the public API's positions and curves. A client of the library
# like the CLI, not a stage of the engine: it needs nothing internal.
find_package(PNG REQUIRED)                                  # PNG::PNG (libpng-dev)
find_package(GIF REQUIRED)                                  # GIF::GIF (libgif-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)         # stb_truetype (libstb-dev)
set(MOTIONDB_FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf CACHE FILEPATH
    "The TrueType font raster pictures are lettered in (fonts-dejavu-core)")
if(NOT EXISTS ${MOTIONDB_FONT})
  message(FATAL_ERROR "motiondb: the font ${MOTIONDB_FONT} is missing (apt-get install fonts-dejavu-core, "
                      "or set MOTIONDB_FONT to a TrueType font)")
endif()

include(${PROJECT_SOURCE_DIR}/cmake/motiondb_embed.cmake)
add_library(motiondb_view STATIC canvas.cc figure.cc image_codec.cc pictures.cc)
motiondb_embed(motiondb_view motiondb_view_fonts FILES DejaVuSans.ttf ${MOTIONDB_FONT})
target_include_directories(motiondb_view PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/include)
target_link_libraries(motiondb_view PUBLIC motiondb_core PRIVATE PNG::PNG GIF::GIF PkgConfig::STB)
