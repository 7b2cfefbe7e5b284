# cmake -DOUTPUT=file -DSOURCES="a.cpp;b.cpp" -P forwarded_commands.cmake
# Writes the commands that the SOURCES register, as C++ initialisers {"name", "summary"}, one a line:
# the light volchange lists them in its help and hands them to volchange-full.
set(forwarded "")
foreach(source ${SOURCES})
  file(STRINGS ${source} lines REGEX "^VOLCHANGE_COMMAND\\(")
  foreach(line ${lines})
    if(NOT line MATCHES "^VOLCHANGE_COMMAND\\((\"[^\"]+\"), *(\"[^\"]*\")")
      message(FATAL_ERROR "${source}: VOLCHANGE_COMMAND(\"name\", \"summary\", ...) must have its name and summary on its first line")
    endif()
    string(APPEND forwarded "{${CMAKE_MATCH_1}, ${CMAKE_MATCH_2}},\n")
  endforeach()
endforeach()
file(CONFIGURE OUTPUT ${OUTPUT} CONTENT "${forwarded}")
