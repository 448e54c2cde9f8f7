# Text files embedded in a library as raw string literals, one per file and
# named after it, in the order given; the generated file is rebuilt whenever
# one of them changes. Used as
#
#   include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
#   volfocus_embed_text(OUTPUT file.cpp INPUTS a.glsl b.glsl FROM "shaders/*.glsl"
#                       HEADER render/ShaderSources.h NAMESPACE volfocus::render
#                       TYPE ShaderSource ARRAY kShaders FUNCTION embeddedShaders DELIMITER volfocus_glsl)
#
# which runs this file as a script (cmake -P) at build time with the same
# arguments as -D definitions.

if(NOT CMAKE_SCRIPT_MODE_FILE)
  set(VOLFOCUS_EMBED_TEXT_SCRIPT ${CMAKE_CURRENT_LIST_FILE})

  function(volfocus_embed_text)
    cmake_parse_arguments(ARG "" "OUTPUT;FROM;HEADER;NAMESPACE;TYPE;ARRAY;FUNCTION;DELIMITER" "INPUTS" ${ARGN})
    if(NOT ARG_INPUTS)
      message(FATAL_ERROR "No files to embed: ${ARG_FROM} is empty")
    endif()
    add_custom_command(
      OUTPUT ${ARG_OUTPUT}
      COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARG_OUTPUT} "-DINPUTS=${ARG_INPUTS}" "-DFROM=${ARG_FROM}"
              -DHEADER=${ARG_HEADER} -DNAMESPACE=${ARG_NAMESPACE} -DTYPE=${ARG_TYPE} -DARRAY=${ARG_ARRAY}
              -DFUNCTION=${ARG_FUNCTION} -DDELIMITER=${ARG_DELIMITER} -P ${VOLFOCUS_EMBED_TEXT_SCRIPT}
      DEPENDS ${ARG_INPUTS} ${VOLFOCUS_EMBED_TEXT_SCRIPT}
      COMMENT "Embedding ${ARG_FROM}"
      VERBATIM)
  endfunction()
  return()
endif()

set(body "// Generated from ${FROM} by cmake/EmbedText.cmake. Do not edit.\n")
string(APPEND body "#include \"${HEADER}\"\n\nnamespace ${NAMESPACE} {\nnamespace {\n")
string(APPEND body "const ${TYPE} ${ARRAY}[] = {\n")
foreach(input IN LISTS INPUTS)
  get_filename_component(name ${input} NAME)
  file(READ ${input} text)
  string(FIND "${text}" ")${DELIMITER}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${input} contains the raw string delimiter )${DELIMITER}\"")
  endif()
  string(APPEND body "    {\"${name}\", R\"${DELIMITER}(${text})${DELIMITER}\"},\n")
endforeach()
string(APPEND body "};\n} // namespace\n\n")
string(APPEND body "std::span<const ${TYPE}> ${FUNCTION}() { return ${ARRAY}; }\n\n")
string(APPEND body "} // namespace ${NAMESPACE}\n")
file(WRITE ${OUTPUT}.tmp "${body}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
