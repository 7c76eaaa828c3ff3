# reloc_fastddsgen(OUT_SOURCES IDL_DIR OUT_DIR idl...) runs fastddsgen at build time.
# -cs: case-sensitive names; -replace: never keep stale outputs (see DESIGN.md, Fast DDS notes).
# One command for all files: fastddsgen also regenerates every included file, so per-file
# commands run in parallel would write the same outputs concurrently.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(reloc_fastddsgen out_sources idl_dir out_dir)
  file(MAKE_DIRECTORY ${out_dir})
  set(inputs)
  set(outputs)
  set(sources)
  foreach(idl ${ARGN})
    get_filename_component(base ${idl} NAME_WE)
    list(APPEND inputs ${idl_dir}/${idl})
    list(APPEND outputs ${out_dir}/${base}.h ${out_dir}/${base}.cxx ${out_dir}/${base}PubSubTypes.h
         ${out_dir}/${base}PubSubTypes.cxx)
    list(APPEND sources ${out_dir}/${base}.cxx ${out_dir}/${base}PubSubTypes.cxx)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -cs -replace -I ${idl_dir} -d ${out_dir} ${inputs}
    DEPENDS ${inputs}
    COMMENT "fastddsgen: generating C++ for ${ARGN}"
    VERBATIM)
  set(${out_sources} ${sources} PARENT_SCOPE)
endfunction()
