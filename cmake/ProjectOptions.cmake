# One place for the language standard, warnings and sanitizers of every project target.
option(RELOC_WERROR "Treat compiler warnings as errors" OFF)
set(RELOC_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(RELOC_FUZZ "Build the fuzz targets with libFuzzer (clang only; tests/fuzz)" OFF)

# Sanitizers and fuzzing instrument every target, the generated topic and scenario code included
# (it is what parses a peer's bytes), so they are set for the whole tree, not per target.
if(RELOC_SANITIZE)
  add_compile_options(-fsanitize=${RELOC_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${RELOC_SANITIZE})
endif()
if(RELOC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RELOC_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

function(reloc_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(RELOC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# An executable that lands in build/bin/ under the given name.
function(reloc_executable target)
  cmake_parse_arguments(ARG "" "OUTPUT_NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  reloc_target_defaults(${target})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
endfunction()

# Targets that must not see DDS (DESIGN.md, layering): the cores, reloc::app and the in-process
# tools. The test build.layering checks what they include and link.
function(reloc_no_dds)
  set_property(GLOBAL APPEND PROPERTY RELOC_NO_DDS_TARGETS ${ARGN})
endfunction()
