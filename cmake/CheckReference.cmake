# Fails when the committed scenario reference differs from what `gpsatt keys` prints now.
#   cmake -DGPSATT=<gpsatt> -DREFERENCE=<scenarios/REFERENCE.md> -P CheckReference.cmake
execute_process(COMMAND ${GPSATT} keys OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gpsatt keys failed (${rc})")
endif()
file(READ ${REFERENCE} committed)
if(NOT generated STREQUAL committed)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/REFERENCE.generated.md "${generated}")
  message(FATAL_ERROR
    "${REFERENCE} is not what the key table gives (sim/scenario/keys*.cpp); the table's "
    "version is in ${CMAKE_CURRENT_BINARY_DIR}/REFERENCE.generated.md. Regenerate with:\n"
    "  ${GPSATT} keys > ${REFERENCE}")
endif()
