# ctest Docs.ReadmeSnippetsAreTheCompiledExamples: every block of README.md introduced by a line
# "<!-- examples/NAME -->" followed by a ```cpp fence must equal examples/NAME byte for byte,
# so the snippet a reader copies is the program ctest compiles and runs.
# Usage: cmake -DSOURCE_DIR=DIR [-DREADME=FILE] -P readme_snippets.cmake
if(NOT README)
  set(README ${SOURCE_DIR}/README.md)
endif()
file(READ ${README} text)
string(REGEX MATCHALL "<!-- examples/[A-Za-z0-9_.]+ -->" markers "${text}")
if(NOT markers)
  message(FATAL_ERROR "${README}: no <!-- examples/NAME --> snippet marker")
endif()
foreach(marker ${markers})
  string(REGEX REPLACE "<!-- (examples/[A-Za-z0-9_.]+) -->" "\\1" name "${marker}")
  set(opening "${marker}\n```cpp\n")
  string(FIND "${text}" "${opening}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${README}: ${marker} is not followed by a ```cpp fence")
  endif()
  string(LENGTH "${opening}" opening_length)
  math(EXPR begin "${at} + ${opening_length}")
  string(SUBSTRING "${text}" ${begin} -1 rest)
  string(FIND "${rest}" "```" end)
  string(SUBSTRING "${rest}" 0 ${end} block)
  file(READ ${SOURCE_DIR}/${name} source)
  if(NOT "${block}" STREQUAL "${source}")
    message(STATUS "differs: ${name}")  # one unwrapped line for ctest to match
    message(FATAL_ERROR "${README}: the block after ${marker} differs from ${name}; "
                        "copy the file into the README verbatim")
  endif()
  message(STATUS "${name}: the README block is the file")
endforeach()
