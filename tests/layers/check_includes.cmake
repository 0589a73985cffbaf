# The folders' dependency rules (each folder's CMakeLists.txt) as a test: every famvr header
# a source file includes ("folder/...") must come from a folder its own folder may use.
# Run as: cmake -DSOURCE_DIR=<repository> -P check_includes.cmake (fails listing every breach).
#
# rule: <folder>=<allowed folder>|<allowed folder>... (the folder itself is always allowed)
set(rules
  "base="
  "core="
  "fitting=base|core"
  "studies/common="
  "studies/distributed=base"
  "studies/io=base|core"
  # The command layer and its two front ends (issue 27): the front ends use the layer, never
  # each other; the layer uses neither.
  "studies/commands=base|core|fitting|studies/common|studies/io|studies/distributed|studies/sampling|studies/sweep|studies/maps|studies/tuning|studies/gsa|studies/export|studies/uncertainty"
  "studies/cli=base|core|studies/commands|studies/io|studies/distributed"
  "python=base|core|studies/commands|studies/io|studies/sweep"
)
set(breaches "")
foreach(rule ${rules})
  string(REGEX REPLACE "=.*" "" folder "${rule}")
  string(REGEX REPLACE "^[^=]*=" "" more "${rule}")
  string(REPLACE "|" ";" more "${more}")
  set(allowed ${folder} ${more})
  list(JOIN allowed ", " allowed_text)
  file(GLOB sources "${SOURCE_DIR}/${folder}/*.h" "${SOURCE_DIR}/${folder}/*.cpp")
  if(NOT sources)
    list(APPEND breaches "${folder}/: no sources found (is SOURCE_DIR right?)")
  endif()
  foreach(source ${sources})
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach(line ${includes})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" header "${line}")
      set(ok FALSE)
      foreach(a ${allowed})
        string(LENGTH "${a}/" len)
        string(SUBSTRING "${header}" 0 ${len} head)
        if(head STREQUAL "${a}/")
          set(ok TRUE)
        endif()
      endforeach()
      # Generated headers (no folder: famvr_build_info.h) and headers of the file's own folder
      # named without a path are not famvr folders.
      if(NOT header MATCHES "/")
        set(ok TRUE)
      endif()
      if(NOT ok)
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${source}")
        list(APPEND breaches "${rel} includes \"${header}\" (${folder}/ may use: ${allowed_text})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(breaches)
  list(JOIN breaches "\n  " text)
  message(FATAL_ERROR "famvr: the folders' dependency rules are broken:\n  ${text}")
endif()
message(STATUS "famvr: every include follows the folders' dependency rules")
