# Writes OUTPUT: a C++ file defining `const char* <NAME>` for each INPUTS
# file (NAME = file name with '-' and '.' as '_'), as raw string literals.
set(content "// Generated from kiosk/shaders by EmbedText.cmake.\nnamespace volfocus::kiosk {\n")
foreach(input ${INPUTS})
  get_filename_component(name ${input} NAME)
  string(REPLACE "-" "_" name ${name})
  string(REPLACE "." "_" name ${name})
  file(READ ${input} text)
  string(APPEND content "extern const char* const ${name};\nconst char* const ${name} = R\"glsl(${text})glsl\";\n")
endforeach()
string(APPEND content "}\n")
file(WRITE ${OUTPUT}.tmp "${content}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
