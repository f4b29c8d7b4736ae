# Fails when an include runs across the layers the build keeps apart:
#  - estimators/ (the software under test) sees the truth only through
#    models/measurement_record.hpp, as a real receiver sees only its record, and nothing of sim/;
#  - models/ (the truth) includes nothing of estimators/ or sim/;
#  - models/measurement_record.hpp, the boundary itself, includes nothing of the project's;
#  - numerics/ (functions of numbers alone, which both sides may use) includes nothing of
#    models/, estimators/ or sim/;
#  - sim/ is layered, each folder on those below it alone: io (files, formats, statistics) <
#    scenario (reading, validation, dispersion) < engine (the loop, integrators, recording) <
#    campaign (Monte Carlo: definition, journal, executor, merge, sweep) < studies (identify,
#    tune, lut, report, paper) < main.cpp.
# Run with -DROOT=<a source tree>; the tests also run it on a tree that breaks each rule.
set(violations "")
function(check_folder folder forbidden allowed)
  set(found "${violations}")
  file(GLOB_RECURSE sources "${ROOT}/${folder}/*.hpp" "${ROOT}/${folder}/*.cpp")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS lines)
      # The folder at the start of the path or after a '/' ("../sim/run.hpp" too).
      if(line MATCHES "[\"</](${forbidden})/" AND NOT (allowed AND line MATCHES "${allowed}"))
        file(RELATIVE_PATH rel "${ROOT}" "${source}")
        set(found "${found}\n  ${rel}: ${line}")
      endif()
    endforeach()
  endforeach()
  set(violations "${found}" PARENT_SCOPE)
endfunction()
check_folder(estimators "models|sim" "[\"<]models/measurement_record\\.hpp[\">]")
check_folder(models "estimators|sim" "")
check_folder(numerics "models|estimators|sim" "")
check_folder(sim/io "sim/(scenario|engine|campaign|studies)" "")
check_folder(sim/scenario "sim/(engine|campaign|studies)" "")
check_folder(sim/engine "sim/(campaign|studies)" "")
check_folder(sim/campaign "sim/studies" "")
if(EXISTS "${ROOT}/models/measurement_record.hpp")
  file(STRINGS "${ROOT}/models/measurement_record.hpp" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line IN LISTS lines)
    set(violations "${violations}\n  models/measurement_record.hpp: ${line}")
  endforeach()
endif()
if(violations)
  message(FATAL_ERROR "an include crosses a layer (estimators/ may include only "
                      "models/measurement_record.hpp from the truth side and nothing of sim/; "
                      "models/ nothing of estimators/ or sim/; the record nothing of the "
                      "project's; numerics/ nothing of models/, estimators/ or sim/; each folder "
                      "of sim/ nothing of a folder above it):"
                      "${violations}")
endif()
